#include "server/api/ws_hub.h"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <chrono>
#include <deque>
#include <set>

#include "nav/core/log.h"

namespace autochair::server::api {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
using SteadyClock = std::chrono::steady_clock;

std::string WsEnvelope(const std::string& op, const nlohmann::json& id, const std::string& topic,
                       const nlohmann::json& msg) {
  nlohmann::json j = {{"op", op}};
  if (!id.is_null()) j["id"] = id;
  if (!topic.empty()) j["topic"] = topic;
  j["msg"] = msg;
  return j.dump();
}

namespace {

WsFrame TextFrame(const std::string& topic, const nlohmann::json& msg) {
  return {topic, std::make_shared<const std::string>(WsEnvelope("message", nullptr, topic, msg)),
          false};
}

}  // namespace

// One WebSocket client, on its own strand; the hub knows it by this interface.
class WsSession {
 public:
  virtual ~WsSession() = default;
  // Called with each tick's frames (any thread): sends the subscribed ones at their throttle.
  virtual void Offer(std::shared_ptr<const std::vector<WsFrame>> frames) = 0;
  virtual void Close() = 0;
};

namespace {

// A client over Next: beast::tcp_stream (ws://) or TlsStream (wss://).
template <class Next>
class WsStreamSession final : public WsSession,
                              public std::enable_shared_from_this<WsStreamSession<Next>> {
 public:
  WsStreamSession(Next stream, WsHub& hub, std::string account)
      : ws_(std::move(stream)), hub_(hub), account_(std::move(account)) {}
  using std::enable_shared_from_this<WsStreamSession<Next>>::shared_from_this;

  void Start(Request request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::server, "autochaird");
      res.set(http::field::sec_websocket_protocol, kWsSubprotocol);
    }));
    ws_.read_message_max(64 * 1024);
    auto req = std::make_shared<Request>(std::move(request));
    boost::asio::dispatch(ws_.get_executor(), [self = shared_from_this(), req] {
      self->ws_.async_accept(*req, [self, req](beast::error_code ec) { self->OnAccept(ec); });
    });
  }

  void Offer(std::shared_ptr<const std::vector<WsFrame>> frames) override {
    boost::asio::post(ws_.get_executor(), [self = shared_from_this(), frames] {
      const auto now = SteadyClock::now();
      for (const WsFrame& f : *frames) {
        auto it = self->subs_.find(f.topic);
        if (it == self->subs_.end()) continue;
        Subscription& sub = it->second;
        // Tiles of one map update all go out together; a throttle applies between updates.
        // On average one message per throttle period: each send schedules the next a period
        // after the last one was due, and a frame a quarter period early still goes (ticks
        // jitter; a strict check skipped every other 10 Hz tick for a 100 ms throttle).
        if (f.topic != "map" && f.topic != "progress" && f.topic != "events" &&
            now + sub.throttle / 4 < sub.next_due) {
          continue;
        }
        sub.next_due = std::max(sub.next_due + sub.throttle, now - sub.throttle);
        self->Enqueue(f.data, f.binary, true);
      }
    });
  }

  void Close() override {
    boost::asio::post(ws_.get_executor(), [self = shared_from_this()] {
      if (!self->open_) return;
      self->open_ = false;
      self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code) {});
    });
  }

 private:
  struct Subscription {
    SteadyClock::duration throttle{};
    SteadyClock::time_point next_due{};  // when the next message is due
  };
  struct Outgoing {
    std::shared_ptr<const std::string> data;
    bool binary = false;
    bool droppable = true;  // telemetry; replies to the client are not dropped
  };

  void OnAccept(beast::error_code ec) {
    if (ec) return;
    open_ = true;
    hub_.Register(shared_from_this());
    nlohmann::json hello = {{"version", "1"},
                            {"protocol", kWsSubprotocol},
                            {"topics", WsTopics()},
                            {"account", account_},
                            {"queue_capacity", hub_.options().ws_queue_capacity}};
    Reply("hello", nullptr, "", hello);
    Read();
  }

  void Read() {
    ws_.async_read(
        in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) return Closed();
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    HandleMessage(text);
    Read();
  }

  void Closed() {
    open_ = false;
    queue_.clear();
    hub_.Unregister(this);
  }

  void HandleMessage(const std::string& text) {
    const WsClientMessage m = ParseWsClientMessage(text);
    if (!m.status.ok()) return Error(m.id, m.status.code(), m.status.message());
    const nlohmann::json& id = m.id;
    const std::string& op = m.op;
    if (op == "ping") return Reply("pong", id, "", nlohmann::json::object());
    const std::vector<std::string>& topics = m.topics;
    const int throttle_ms = m.throttle_ms;
    for (const auto& t : topics) {
      if (op == "unsubscribe") {
        subs_.erase(t);
        continue;
      }
      subs_[t].throttle = std::chrono::milliseconds(throttle_ms);
    }
    Reply("ack", id, "", {{"op", op}, {"topics", topics}, {"throttle_ms", throttle_ms}});
    if (op == "subscribe") {
      // The current state at once, so a new client need not wait for a change.
      const auto now = SteadyClock::now();
      for (const auto& t : topics) {
        for (const WsFrame& f : hub_.Latest(t)) Enqueue(f.data, f.binary, true);
        subs_[t].next_due = now + subs_[t].throttle;
      }
    }
  }

  void Reply(const std::string& op, const nlohmann::json& id, const std::string& topic,
             const nlohmann::json& msg) {
    Enqueue(std::make_shared<const std::string>(WsEnvelope(op, id, topic, msg)), false, false);
  }
  void Error(const nlohmann::json& id, const std::string& code, const std::string& message) {
    Reply("error", id, "", {{"code", code}, {"message", message}});
  }

  void Enqueue(std::shared_ptr<const std::string> data, bool binary, bool droppable) {
    if (!open_) return;
    const std::size_t capacity = static_cast<std::size_t>(hub_.options().ws_queue_capacity);
    if (queue_.size() >= capacity) {
      // Drop the oldest telemetry that is not being written right now.
      auto victim = queue_.end();
      for (auto it = queue_.begin() + (writing_ ? 1 : 0); it != queue_.end(); ++it) {
        if (it->droppable) {
          victim = it;
          break;
        }
      }
      if (victim != queue_.end()) {
        queue_.erase(victim);
        hub_.metrics().Add("autochair_ws_dropped_messages_total", {});
      } else if (droppable) {
        hub_.metrics().Add("autochair_ws_dropped_messages_total", {});
        return;
      } else if (queue_.size() >= 2 * capacity) {
        // A client flooding requests without reading replies: close it.
        queue_.clear();
        return Close();
      }
    }
    queue_.push_back({std::move(data), binary, droppable});
    if (!writing_) Write();
  }

  void Write() {
    writing_ = true;
    ws_.binary(queue_.front().binary);
    ws_.async_write(
        boost::asio::buffer(*queue_.front().data),
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnWrite(ec); });
  }

  void OnWrite(beast::error_code ec) {
    writing_ = false;
    if (ec) return Closed();
    if (!queue_.empty()) queue_.pop_front();
    if (!queue_.empty() && open_) Write();
  }

  websocket::stream<Next> ws_;
  WsHub& hub_;
  std::string account_;
  beast::flat_buffer in_;
  std::map<std::string, Subscription> subs_;
  std::deque<Outgoing> queue_;
  bool writing_ = false;
  bool open_ = false;
};

}  // namespace

WsHub::WsHub(const ApiOptions& options, MetricsRegistry& metrics, const ThreadPriority& priority)
    : options_(options),
      metrics_(metrics),
      io_(std::make_unique<boost::asio::io_context>(1)),
      work_(boost::asio::make_work_guard(*io_)),
      strand_(boost::asio::make_strand(*io_)),
      thread_([this, priority] {
        if (nav::Status s = SetThreadPriority(priority); !s.ok()) {
          LOG_WARNING("ws") << "telemetry thread: " << s.message();
        }
        io_->run();
      }) {
  metrics_.Describe("autochair_ws_clients", "gauge", "WebSocket clients connected");
  metrics_.Describe("autochair_ws_dropped_messages_total", "counter",
                    "telemetry messages dropped from slow WebSocket clients' queues");
  metrics_.Set("autochair_ws_clients", {}, 0);
  metrics_.Add("autochair_ws_dropped_messages_total", {}, 0);
}

WsHub::~WsHub() { StopThread(); }

void WsHub::StopThread() {
  work_.reset();
  io_->stop();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

void WsHub::Accept(beast::tcp_stream stream, Request request, std::string account) {
  // The connection moves from the HTTP threads to the hub's: same socket, new executor.
  beast::error_code ec;
  auto& socket = stream.socket();
  const auto protocol = socket.local_endpoint(ec).protocol();
  if (ec) return;
  const auto fd = socket.release(ec);
  if (ec) return;
  beast::tcp_stream moved(boost::asio::make_strand(*io_));
  moved.socket().assign(protocol, fd, ec);
  if (ec) return;
  std::make_shared<WsStreamSession<beast::tcp_stream>>(std::move(moved), *this, std::move(account))
      ->Start(std::move(request));
}

void WsHub::Accept(TlsStream stream, Request request, std::string account) {
  // A TLS session cannot change executor (its state is bound to the socket's), so a secure
  // client's socket I/O stays on the HTTP threads; its frames are still built on the hub's.
  std::make_shared<WsStreamSession<TlsStream>>(std::move(stream), *this, std::move(account))
      ->Start(std::move(request));
}

void WsHub::Register(const std::shared_ptr<WsSession>& session) {
  std::lock_guard<std::mutex> lock(mutex_);
  sessions_.push_back(session);
  metrics_.Set("autochair_ws_clients", {}, static_cast<double>(sessions_.size()));
}

void WsHub::Unregister(const WsSession* session) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(sessions_, [&](const std::weak_ptr<WsSession>& w) {
    auto s = w.lock();
    return !s || s.get() == session;
  });
  metrics_.Set("autochair_ws_clients", {}, static_cast<double>(sessions_.size()));
}

int WsHub::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(sessions_.size());
}

void WsHub::CloseAll() {
  std::vector<std::shared_ptr<WsSession>> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& w : sessions_) {
      if (auto s = w.lock()) all.push_back(s);
    }
  }
  for (auto& s : all) s->Close();
  // The close handshakes run on the hub's thread; then it stops.
  const auto give_up = SteadyClock::now() + std::chrono::seconds(1);
  const bool on_hub_thread = thread_.get_id() == std::this_thread::get_id();
  while (!on_hub_thread && clients() > 0 && SteadyClock::now() < give_up && !io_->stopped()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  StopThread();
}

std::vector<WsFrame> WsHub::Latest(const std::string& topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = latest_.find(topic);
  return it == latest_.end() ? std::vector<WsFrame>{} : it->second;
}

void WsHub::Publish(std::shared_ptr<const Snapshot> snapshot) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::move(snapshot);
    if (broadcast_queued_) return;
    broadcast_queued_ = true;
  }
  // `this`, not a shared pointer: the hub joins its thread before it goes, and a handler still
  // queued then is dropped unrun (a shared pointer in it would keep the hub alive forever).
  boost::asio::post(strand_, [this] { Broadcast(); });
}

void WsHub::PublishSample(std::shared_ptr<const Snapshot> sample, double sample_ms) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_sample_ = std::move(sample);
    pending_sample_ms_ = sample_ms;
    if (sample_queued_) return;
    sample_queued_ = true;
  }
  // Posted before the tick's end-of-tick snapshot, so it runs first (the strand keeps order).
  boost::asio::post(strand_, [this] { BroadcastSample(); });
}

void WsHub::PublishMessage(const std::string& topic, const nlohmann::json& msg) {
  boost::asio::post(strand_, [this, topic, msg] {
    std::vector<WsFrame> frames = {TextFrame(topic, msg)};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_[topic] = frames;
    }
    Offer(std::move(frames));
  });
}

void WsHub::Broadcast() {
  std::shared_ptr<const Snapshot> snap;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    snap = std::move(pending_);
    broadcast_queued_ = false;
  }
  if (!snap) return;
  const Snapshot* prev = previous_.get();
  const RuntimeState& s = snap->state;
  // Status and pose go out first, on their own: every tick has them and clients steer by them,
  // so they must not wait behind the scan's JSON or PNG encoding below. Not when this tick's
  // early sample (or a newer one, if this snapshot waited) has sent them: once per tick, and
  // never older after newer.
  if (sample_tick_ < s.tick) OfferStatusAndPose(*snap, std::nullopt);

  std::map<std::string, std::vector<WsFrame>> frames;
  if (!prev || prev->state.nav.path != s.nav.path)
    frames["path"] = {TextFrame("path", PathMessage(*snap))};
  if (!prev || prev->state.perception != s.perception) {
    frames["scan"] = {TextFrame("scan", ScanMessage(*snap))};
  }
  const nlohmann::json goal = GoalMessage(*snap);
  nlohmann::json goal_key = goal;
  goal_key.erase("t");
  goal_key.erase("tick");
  if (goal_key.dump() != last_goal_) {
    last_goal_ = goal_key.dump();
    frames["goal"] = {TextFrame("goal", goal)};
  }
  const auto& door = s.nav.door;
  const std::string door_key =
      door.phase + "/" + std::to_string(door.sightings) + "/" + std::to_string(door.found);
  if (!prev || door_key != last_door_) {
    last_door_ = door_key;
    frames["door"] = {TextFrame("door", DoorMessage(*snap))};
  }
  if (!prev || prev->state.nav.obstacle_points != s.nav.obstacle_points)
    frames["obstacles"] = {TextFrame("obstacles", ObstaclesMessage(*snap))};
  if (s.nav.events_total != events_sent_) {
    frames["events"] = {TextFrame("events", EventsMessage(*snap, events_sent_))};
    events_sent_ = s.nav.events_total;
  }
  // Binary topics cost PNG encoding: only when they changed (and the local costmap at most
  // at 2 Hz; clients that want it slower throttle further).
  if (s.nav.local_costmap && (!prev || prev->state.nav.local_costmap != s.nav.local_costmap) &&
      s.tick % 5 == 0) {
    frames["local_costmap"] = {
        {"local_costmap",
         std::make_shared<const std::string>(CostmapFrame("local_costmap", *s.nav.local_costmap,
                                                          static_cast<std::uint64_t>(s.tick))),
         true}};
  }
  if (s.nav.global_costmap && (!prev || prev->state.nav.global_costmap != s.nav.global_costmap)) {
    std::vector<WsFrame> tiles;
    for (auto& t : tiler_.Changed(*s.nav.global_costmap, static_cast<std::uint64_t>(s.tick))) {
      tiles.push_back({"map", std::make_shared<const std::string>(std::move(t)), true});
    }
    if (!tiles.empty()) frames["map"] = std::move(tiles);
  }
  previous_ = snap;

  if (frames.empty()) return;
  std::vector<WsFrame> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [topic, list] : frames) {
      if (topic == "map") {
        std::vector<WsFrame> every;
        for (auto& t : tiler_.All()) {
          every.push_back({"map", std::make_shared<const std::string>(t), true});
        }
        latest_["map"] = std::move(every);
      } else if (topic != "events") {
        latest_[topic] = list;
      }
      all.insert(all.end(), list.begin(), list.end());
    }
  }
  Offer(std::move(all));
}

void WsHub::BroadcastSample() {
  std::shared_ptr<const Snapshot> sample;
  double sample_ms = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sample = std::move(pending_sample_);
    sample_ms = pending_sample_ms_;
    sample_queued_ = false;
  }
  if (!sample || sample->state.tick <= sample_tick_) return;
  sample_tick_ = sample->state.tick;
  OfferStatusAndPose(*sample, sample_ms);
}

void WsHub::OfferStatusAndPose(const Snapshot& snap, std::optional<double> sample_ms) {
  nlohmann::json status = StatusJson(snap);
  if (sample_ms) status["loop"]["sample_ms"] = *sample_ms;
  std::vector<WsFrame> frames = {TextFrame("status", status), TextFrame("pose", PoseMessage(snap))};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const WsFrame& f : frames) latest_[f.topic] = {f};
  }
  Offer(std::move(frames));
}

void WsHub::Offer(std::vector<WsFrame> frames) {
  auto shared = std::make_shared<const std::vector<WsFrame>>(std::move(frames));
  std::vector<std::shared_ptr<WsSession>> live;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& w : sessions_) {
      if (auto s = w.lock()) live.push_back(std::move(s));
    }
  }
  for (auto& s : live) s->Offer(shared);
}

}  // namespace autochair::server::api
