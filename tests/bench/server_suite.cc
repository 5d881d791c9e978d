// Suite `server`: the API server under load. Starts autochaird's parts in this process (the
// embedded default config: the simulated chair, ticking on the wall clock) on a loopback port
// with a temporary data folder, then loads it in three phases of --seconds each, one after
// another: GET /livez on 16 keep-alive connections, GET /api/v1/status with a token on 4, and
// 50 WebSocket clients subscribed to `pose` and `status` at 10 Hz.
// As in autochaird: the tick runs real-time (RealtimeRunner), the simulated camera renders on
// its own thread like a real camera driver (UseAsyncSimCamera: the tick takes the newest
// finished frame), the WebSocket hub sends from its own thread, and status and pose go out
// from each tick's early sample, taken once the devices, odometry and localization have run
// and before perception and navigation (Runtime::set_sample_listener). So status carries the
// navigation fields of the previous tick (what is in force at that moment); the other topics
// still come from the end-of-tick snapshot.
// ws_latency_p99_ms runs from the tick's start (`msg.t`: the clock the tick read before any
// stage ran, steady clock; the sample's pose is from the odometry read then) to the moment a
// client's read completes, so it includes the stages before the sample and the fan-out. The
// table also shows what is left after the sample (status carries the tick's start to the
// sample as loop.sample_ms; without a sample, the tick's duration). The 50 clients share one
// thread that only stores what it reads (parsed after the run), at the hub's priority: they
// stand for tablets with CPUs of their own, so their scheduling on this shared machine should
// not count as the server's latency. The clients still share the machine's cores with the
// server.
#include <stdlib.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "maps/accounts.h"
#include "maps/database.h"
#include "maps/map_store.h"
#include "nav/core/clock.h"
#include "server/api/api_server.h"
#include "server/http/http_listener.h"
#include "server/runtime/devices.h"
#include "server/runtime/realtime_runner.h"
#include "server/runtime/runtime.h"
#include "server/runtime/stack.h"
#include "tests/bench/bench_suite.h"

namespace autochair::bench {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using SteadyClock = std::chrono::steady_clock;

constexpr int kLivezConnections = 16;
constexpr int kStatusConnections = 4;
constexpr int kWsClients = 50;
constexpr int kWsThrottleMs = 100;  // 10 Hz per topic (the default of --ws-throttle-ms)
// A request or connect that takes longer counts as a connection error (the run must end).
constexpr auto kIoTimeout = std::chrono::seconds(10);

double MsSince(SteadyClock::time_point start, SteadyClock::time_point end) {
  return std::chrono::duration<double, std::milli>(end - start).count();
}

// A temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string templ =
        (std::filesystem::temp_directory_path() / "autochair-bench-XXXXXX").string();
    if (mkdtemp(templ.data())) path_ = templ;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// autochaird's parts in this process: the runtime with the configured stack on the wall
// clock, the database in a temporary folder, the API and its listener on a loopback port.
class InProcessServer {
 public:
  static nav::Result<std::unique_ptr<InProcessServer>> Start(server::Config config) {
    auto s = std::unique_ptr<InProcessServer>(new InProcessServer(config));
    if (s->data_.path().empty()) return nav::Status::Error("io", "cannot create a temp folder");
    config.server.data_dir = s->data_.path();
    auto devices = server::BuildStack(config, s->runtime_, s->clock_.Now());
    if (!devices.ok()) return devices.status();
    s->devices_ = *devices;
    // As autochaird runs it: the simulated camera renders on its own thread, like a real one.
    server::UseAsyncSimCamera(*s->devices_, config.sim);
    auto db = maps::Database::Open(s->data_.path() + "/autochair.db", maps::BundledMigrations());
    if (!db.ok()) return db.status();
    s->db_ = std::move(db).value();
    s->store_ = std::make_unique<maps::MapStore>(*s->db_);
    s->accounts_ = std::make_unique<maps::AccountStore>(*s->db_);
    auto token = s->accounts_->CreateToken("bench", maps::Role::kViewer, "bench");
    if (!token.ok()) return token.status();
    s->token_ = *token;
    s->api_ = std::make_unique<server::api::ApiServer>(
        s->ioc_, config.server.api, s->runtime_, *s->store_, *s->accounts_,
        static_cast<std::size_t>(config.server.http.body_limit_bytes));
    auto listener = server::HttpListener::Open(s->ioc_, config.server.http, *s->api_);
    if (!listener.ok()) return listener.status();
    s->listener_ = *listener;
    // A fresh database has no active map (autochaird's LoadActiveMap would find none).
    // Status and pose go out from each tick's early sample, as in autochaird.
    s->runtime_.set_sample_listener(
        [raw = s.get()](std::shared_ptr<const server::Snapshot> sample, double sample_ms) {
          raw->api_->OnSample(std::move(sample), sample_ms);
        });
    s->runner_ = std::make_unique<server::RealtimeRunner>(s->runtime_);
    s->runner_->set_after_tick([raw = s.get()] { raw->api_->OnTick(raw->runtime_.snapshot()); });
    s->runner_->Start();
    s->listener_->Start();
    for (int i = 0; i < config.server.http.threads; ++i) {
      s->threads_.emplace_back([raw = s.get()] { raw->ioc_.run(); });
    }
    // Measure a running chair: wait for the first tick (the world loads before it).
    const auto give_up = SteadyClock::now() + std::chrono::seconds(30);
    while (!s->runtime_.snapshot()) {
      if (SteadyClock::now() > give_up) return nav::Status::Error("timeout", "no first tick");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return s;
  }

  ~InProcessServer() {
    if (runner_) runner_->Stop();
    if (listener_) listener_->Stop();
    if (api_) api_->Shutdown();
    ioc_.stop();
    for (auto& t : threads_) t.join();
    api_.reset();
  }

  tcp::endpoint endpoint() const {
    return {asio::ip::make_address("127.0.0.1"), listener_->port()};
  }
  const std::string& token() const { return token_; }

 private:
  explicit InProcessServer(const server::Config& config)
      : ioc_(config.server.http.threads), runtime_(config.runtime, clock_) {}

  TempDir data_;
  asio::io_context ioc_;
  nav::WallClock clock_;
  server::Runtime runtime_;
  std::shared_ptr<server::Devices> devices_;  // the stages use them
  std::unique_ptr<maps::Database> db_;
  std::unique_ptr<maps::MapStore> store_;
  std::unique_ptr<maps::AccountStore> accounts_;
  std::string token_;
  std::unique_ptr<server::api::ApiServer> api_;
  std::shared_ptr<server::HttpListener> listener_;
  std::unique_ptr<server::RealtimeRunner> runner_;
  std::vector<std::thread> threads_;
};

// What one phase's connections saw (each connection writes only its own; read after the run).
struct HttpTally {
  std::int64_t ok = 0;
  std::int64_t other_status = 0;  // answered, but not 200 (429 when the limiter trips)
  std::int64_t errors = 0;        // connection failures
  std::vector<double> latency_ms;
};

// One keep-alive connection sending GET `target` back to back until `deadline`.
class HttpLoop {
 public:
  HttpLoop(asio::io_context& io, const std::string& target, const std::string& token,
           SteadyClock::time_point deadline, HttpTally& tally)
      : stream_(io), deadline_(deadline), tally_(tally) {
    request_ = {http::verb::get, target, 11};
    request_.set(http::field::host, "127.0.0.1");
    if (!token.empty()) request_.set(http::field::authorization, "Bearer " + token);
    request_.keep_alive(true);
  }

  void Start(const tcp::endpoint& endpoint) {
    stream_.expires_after(kIoTimeout);
    stream_.async_connect(endpoint, [this](beast::error_code ec) {
      if (ec) return Fail();
      Next();
    });
  }

 private:
  void Next() {
    sent_ = SteadyClock::now();
    if (sent_ >= deadline_) {
      beast::error_code ignored;
      stream_.socket().close(ignored);
      return;
    }
    response_ = {};
    stream_.expires_after(kIoTimeout);
    http::async_write(stream_, request_, [this](beast::error_code ec, std::size_t) {
      if (ec) return Fail();
      http::async_read(stream_, buffer_, response_, [this](beast::error_code ec, std::size_t) {
        if (ec) return Fail();
        tally_.latency_ms.push_back(MsSince(sent_, SteadyClock::now()));
        ++(response_.result() == http::status::ok ? tally_.ok : tally_.other_status);
        if (!response_.keep_alive()) return Fail();
        Next();
      });
    });
  }
  void Fail() {
    ++tally_.errors;
    beast::error_code ignored;
    stream_.socket().close(ignored);
  }

  beast::tcp_stream stream_;
  SteadyClock::time_point deadline_;
  HttpTally& tally_;
  http::request<http::empty_body> request_;
  http::response<http::string_body> response_;
  beast::flat_buffer buffer_;
  SteadyClock::time_point sent_;
};

struct HttpPhase {
  HttpTally total;
  double seconds = 0;
};

// `connections` keep-alive connections on one client thread for `seconds`.
HttpPhase LoadHttp(const InProcessServer& server, const std::string& target,
                   const std::string& token, int connections, double seconds) {
  asio::io_context io(1);
  const auto start = SteadyClock::now();
  const auto deadline = start + std::chrono::duration_cast<SteadyClock::duration>(
                                    std::chrono::duration<double>(seconds));
  std::vector<HttpTally> tallies(connections);
  std::vector<std::unique_ptr<HttpLoop>> loops;
  for (int i = 0; i < connections; ++i) {
    loops.push_back(std::make_unique<HttpLoop>(io, target, token, deadline, tallies[i]));
    loops.back()->Start(server.endpoint());
  }
  io.run();
  HttpPhase phase;
  phase.seconds = std::chrono::duration<double>(SteadyClock::now() - start).count();
  for (const HttpTally& t : tallies) {
    phase.total.ok += t.ok;
    phase.total.other_status += t.other_status;
    phase.total.errors += t.errors;
    phase.total.latency_ms.insert(phase.total.latency_ms.end(), t.latency_ms.begin(),
                                  t.latency_ms.end());
  }
  return phase;
}

// The measurement window of the WebSocket phase, steady-clock nanoseconds (set once every
// client has subscribed; messages outside it are not counted).
struct WsWindow {
  std::atomic<SteadyClock::rep> start{std::numeric_limits<SteadyClock::rep>::max()};
  std::atomic<SteadyClock::rep> end{std::numeric_limits<SteadyClock::rep>::max()};
  bool Contains(SteadyClock::time_point t) const {
    const auto n = t.time_since_epoch().count();
    return n >= start.load() && n < end.load();
  }
};

// One WebSocket client: upgrades with the token, subscribes to pose and status, and times
// every telemetry message from its tick (`msg.t`, the tick's steady-clock time in seconds) to
// its receipt here.
class WsClient {
 public:
  WsClient(asio::io_context& io, const std::string& token, int throttle_ms, const WsWindow& window)
      : ws_(io), token_(token), throttle_ms_(throttle_ms), window_(window) {}

  void Start(const tcp::endpoint& endpoint) {
    ws_.next_layer().async_connect(endpoint, [this](beast::error_code ec) {
      if (ec) return Failed();
      ws_.set_option(websocket::stream_base::decorator([this](websocket::request_type& req) {
        req.set(http::field::authorization, "Bearer " + token_);
        req.set(http::field::sec_websocket_protocol, server::api::kWsSubprotocol);
      }));
      ws_.async_handshake("127.0.0.1", "/api/v1/ws", [this](beast::error_code ec) {
        if (ec) return Failed();
        open_ = true;
        Read();
      });
    });
  }
  // Ends the client (on its I/O thread).
  void Stop() {
    stopping_ = true;
    if (failed_ || writing_) return;
    if (!open_) {
      // Still connecting: the pending connect or handshake fails and the client ends.
      beast::error_code ignored;
      beast::get_lowest_layer(ws_).socket().close(ignored);
      return;
    }
    ws_.async_close(websocket::close_code::normal, [](beast::error_code) {});
  }

  bool subscribed() const { return subscribed_.load(); }
  // Connected through the window and got telemetry in it.
  bool Served() const { return !failed_ && in_window_ > 0; }
  std::int64_t in_window() const { return in_window_; }
  const std::vector<double>& latency_ms() const { return latency_ms_; }
  const std::vector<double>& after_tick_ms() const { return after_tick_ms_; }

 private:
  void Read() {
    ws_.async_read(buffer_, [this](beast::error_code ec, std::size_t) {
      if (ec) return Failed();
      OnMessage(SteadyClock::now());
      buffer_.consume(buffer_.size());
      Read();
    });
  }

  void OnMessage(SteadyClock::time_point received) {
    if (ws_.got_binary()) return;
    std::string text = beast::buffers_to_string(buffer_.data());
    if (subscribed_) {
      // Telemetry is only kept here and parsed after the run, so 50 clients on one thread
      // read every message at once instead of queueing behind each other's JSON parsing.
      if (window_.Contains(received)) received_.push_back({received, std::move(text)});
      return;
    }
    const auto j = nlohmann::json::parse(text, nullptr, false);
    const std::string op = j.is_object() ? j.value("op", "") : "";
    if (op == "hello") {
      subscribe_ = nlohmann::json{{"op", "subscribe"},
                                  {"id", 1},
                                  {"topics", nlohmann::json::array({"pose", "status"})},
                                  {"msg", {{"throttle_ms", throttle_ms_}}}}
                       .dump();
      writing_ = true;
      ws_.async_write(asio::buffer(subscribe_), [this](beast::error_code ec, std::size_t) {
        writing_ = false;
        if (ec) return Failed();
        if (stopping_) Stop();
      });
    } else if (op == "ack") {
      subscribed_ = true;
    }
  }

 public:
  // Times the telemetry kept in the window (after the run, off the I/O thread).
  void Analyse() {
    for (const Received& r : received_) {
      const auto j = nlohmann::json::parse(r.text, nullptr, false);
      if (!j.is_object() || j.value("op", "") != "message") continue;
      const auto& msg = j["msg"];
      if (!msg.is_object() || !msg.contains("t") || !msg["t"].is_number()) continue;
      ++in_window_;
      const double now_s = std::chrono::duration<double>(r.at.time_since_epoch()).count();
      const double latency = (now_s - msg["t"].get<double>()) * 1000.0;
      latency_ms_.push_back(latency);
      // Status says how long the tick worked before it was published (to the early sample,
      // or the whole tick without one): what is left is the server's delivery.
      if (j.value("topic", "") == "status" && msg.contains("loop")) {
        const auto& loop = msg["loop"];
        const double before_ms = loop.contains("sample_ms") ? loop.value("sample_ms", 0.0)
                                                            : loop.value("last_tick_ms", 0.0);
        after_tick_ms_.push_back(latency - before_ms);
      }
    }
    received_.clear();
  }

 private:
  struct Received {
    SteadyClock::time_point at;
    std::string text;
  };

  void Failed() {
    if (!stopping_) failed_ = true;
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::string token_;
  int throttle_ms_;
  const WsWindow& window_;
  beast::flat_buffer buffer_;
  std::string subscribe_;
  bool open_ = false;  // upgraded
  bool writing_ = false;
  bool stopping_ = false;
  bool failed_ = false;  // closed or refused before we stopped it
  std::atomic<bool> subscribed_{false};
  std::vector<Received> received_;  // telemetry received in the window, not parsed yet
  std::int64_t in_window_ = 0;
  std::vector<double> latency_ms_;
  std::vector<double> after_tick_ms_;
};

struct WsPhase {
  int served = 0;
  int subscribed = 0;
  std::int64_t messages = 0;
  std::vector<double> latency_ms, after_tick_ms;
  double seconds = 0;
};

WsPhase LoadWebSockets(const InProcessServer& server, double seconds, int throttle_ms) {
  asio::io_context io(1);
  auto work = asio::make_work_guard(io);
  WsWindow window;
  std::vector<std::unique_ptr<WsClient>> clients;
  for (int i = 0; i < kWsClients; ++i) {
    clients.push_back(std::make_unique<WsClient>(io, server.token(), throttle_ms, window));
    clients.back()->Start(server.endpoint());
  }
  std::thread thread([&io] {
    // The clients stand for tablets, which have CPUs of their own: on this shared machine they
    // read at the priority the hub sends at, so their own scheduling is not counted as latency.
    (void)server::SetThreadPriority(server::kTelemetryPriority);
    io.run();
  });
  auto count_subscribed = [&] {
    int n = 0;
    for (const auto& c : clients) n += c->subscribed();
    return n;
  };
  // Everyone subscribed (or 10 s passed), then half a second for the latest-state replies.
  const auto give_up = SteadyClock::now() + std::chrono::seconds(10);
  while (count_subscribed() < kWsClients && SteadyClock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto start = SteadyClock::now() + std::chrono::milliseconds(500);
  const auto end = start + std::chrono::duration_cast<SteadyClock::duration>(
                               std::chrono::duration<double>(seconds));
  window.start = start.time_since_epoch().count();
  window.end = end.time_since_epoch().count();
  std::this_thread::sleep_until(end);
  asio::post(io, [&] {
    for (auto& c : clients) c->Stop();
  });
  work.reset();
  thread.join();

  WsPhase phase;
  phase.seconds = seconds;
  phase.subscribed = count_subscribed();
  for (const auto& c : clients) {
    c->Analyse();
    phase.served += c->Served();
    phase.messages += c->in_window();
    phase.latency_ms.insert(phase.latency_ms.end(), c->latency_ms().begin(), c->latency_ms().end());
    phase.after_tick_ms.insert(phase.after_tick_ms.end(), c->after_tick_ms().begin(),
                               c->after_tick_ms().end());
  }
  return phase;
}

// A /proc/self/status field in kB (VmRSS, VmHWM), as MiB; 0 when absent.
double ProcStatusMb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) {
      std::istringstream value(line.substr(field.size() + 1));
      double kb = 0;
      value >> kb;
      return kb / 1024.0;
    }
  }
  return 0.0;
}

nlohmann::json HttpCase(const std::string& name, int connections, const HttpPhase& p) {
  return {{"phase", name},
          {"connections", connections},
          {"seconds", p.seconds},
          {"ok", p.total.ok},
          {"non_200", p.total.other_status},
          {"connection_errors", p.total.errors},
          {"rps", p.total.ok / p.seconds},
          {"p50_ms", Percentile(p.total.latency_ms, 50)},
          {"p99_ms", Percentile(p.total.latency_ms, 99)}};
}

nav::Result<BenchReport> RunServerSuite(const BenchContext& ctx) {
  auto seconds = ctx.GetNumber("seconds", 3, 0.2, 600);
  if (!seconds.ok()) return seconds.status();
  auto throttle_ms = ctx.GetNumber("ws-throttle-ms", kWsThrottleMs, 0, 600000);
  if (!throttle_ms.ok()) return throttle_ms.status();
  server::Config config = ctx.config;
  config.sim.seed = static_cast<int>(ctx.seed);
  config.server.http.bind_address = "127.0.0.1";
  config.server.http.port = 0;
  config.server.api.print_first_token = false;
  // A flood from one address is what the limiter exists to refuse: lift it, count what is left.
  config.server.api.rate_limit_per_s = 1e6;
  config.server.api.rate_limit_burst = 1000000;
  config.server.api.ws_max_clients = std::max(config.server.api.ws_max_clients, kWsClients + 10);

  auto server = InProcessServer::Start(config);
  if (!server.ok()) return server.status();
  const InProcessServer& s = **server;

  const HttpPhase livez = LoadHttp(s, "/livez", "", kLivezConnections, *seconds);
  const HttpPhase status = LoadHttp(s, "/api/v1/status", s.token(), kStatusConnections, *seconds);
  const WsPhase ws = LoadWebSockets(s, *seconds, static_cast<int>(*throttle_ms));
  const double rss = ProcStatusMb("VmRSS");

  BenchReport report;
  report.Add("livez_rps", livez.total.ok / livez.seconds);
  report.Add("status_p99_ms", Percentile(status.total.latency_ms, 99));
  report.Add("ws_clients", ws.served);
  report.Add("ws_latency_p99_ms", Percentile(ws.latency_ms, 99));
  report.Add("rss_mb", rss);

  report.cases.push_back(HttpCase("livez", kLivezConnections, livez));
  report.cases.push_back(HttpCase("status", kStatusConnections, status));
  const double per_client_hz = ws.messages / (ws.seconds * kWsClients);
  report.cases.push_back({{"phase", "ws"},
                          {"clients", kWsClients},
                          {"subscribed", ws.subscribed},
                          {"served", ws.served},
                          {"throttle_ms", static_cast<int>(*throttle_ms)},
                          {"seconds", ws.seconds},
                          {"messages", ws.messages},
                          {"messages_per_client_per_s", per_client_hz},
                          {"latency_p50_ms", Percentile(ws.latency_ms, 50)},
                          {"latency_p99_ms", Percentile(ws.latency_ms, 99)},
                          {"after_tick_p50_ms", Percentile(ws.after_tick_ms, 50)},
                          {"after_tick_p99_ms", Percentile(ws.after_tick_ms, 99)}});
  report.cases.push_back({{"phase", "memory"}, {"rss_mb", rss}, {"hwm_mb", ProcStatusMb("VmHWM")}});

  std::ostringstream table;
  char line[256];
  table << "  phase   conns  ok/s      non-200  errors  p50 ms   p99 ms\n";
  auto row = [&](const char* name, int conns, const HttpPhase* p) {
    std::snprintf(line, sizeof line, "  %-6s  %5d  %8.0f  %7lld  %6lld  %7.2f  %7.2f\n", name,
                  conns, p->total.ok / p->seconds, static_cast<long long>(p->total.other_status),
                  static_cast<long long>(p->total.errors), Percentile(p->total.latency_ms, 50),
                  Percentile(p->total.latency_ms, 99));
    table << line;
  };
  row("livez", kLivezConnections, &livez);
  row("status", kStatusConnections, &status);
  std::snprintf(line, sizeof line,
                "  ws: %d/%d clients served, %.1f msg/s each (pose+status, throttle %d ms), "
                "tick->receipt p50 %.2f ms p99 %.2f ms, after the sample p99 %.2f ms\n",
                ws.served, kWsClients, per_client_hz, static_cast<int>(*throttle_ms),
                Percentile(ws.latency_ms, 50), Percentile(ws.latency_ms, 99),
                Percentile(ws.after_tick_ms, 99));
  table << line;
  report.table = table.str();
  return report;
}

}  // namespace

SuiteInfo ServerSuite() {
  return {"server",
          "the API server with the simulated chair under HTTP and WebSocket load (loopback)",
          {{"seconds", "load duration of each of the three phases, s (default 3)"},
           {"ws-throttle-ms", "the WebSocket clients' throttle_ms per topic (default 100: 10 Hz)"}},
          RunServerSuite};
}

}  // namespace autochair::bench
