// The API over real loopback sockets: HTTP keep-alive, body limits, WebSocket upgrade checks,
// subscribe/throttle, and a slow client that must not grow the server's memory.
#include <gtest/gtest.h>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <map>
#include <thread>

#include "server/http/http_listener.h"
#include "tests/server/api/api_fixture.h"

namespace autochair::server::api {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

class ApiLoopbackTest : public ApiFixture {
 protected:
  void SetUp() override {
    ApiFixture::SetUp();
    Listen(*api_);
  }
  void TearDown() override {
    StopListening();
    ApiFixture::TearDown();
  }
  void ConfigureOptions(ApiOptions& options) override {
    options.rate_limit_burst = 1000;
    options.ws_queue_capacity = 8;
    options.allowed_origins = {"https://tablet.example"};
  }

  Response Http(http::verb method, const std::string& target, const std::string& token,
                const std::string& body = "") {
    boost::asio::io_context io;
    beast::tcp_stream stream(io);
    stream.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), listener_->port()));
    Request req{method, target, 11};
    req.set(http::field::host, "127.0.0.1");
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    req.set(http::field::content_type, "application/json");
    req.body() = body;
    req.prepare_payload();
    http::write(stream, req);
    beast::flat_buffer buffer;
    Response res;
    beast::error_code ec;
    http::read(stream, buffer, res, ec);
    return res;
  }

  // Opens a WebSocket; returns the HTTP status of a refused upgrade, or 101.
  int OpenWs(websocket::stream<beast::tcp_stream>& ws, const std::string& token,
             const std::string& origin = "", const std::string& protocol = kWsSubprotocol) {
    ws.next_layer().connect(
        tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), listener_->port()));
    ws.set_option(websocket::stream_base::decorator([&](websocket::request_type& req) {
      if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
      if (!origin.empty()) req.set(http::field::origin, origin);
      req.set(http::field::sec_websocket_protocol, protocol);
    }));
    websocket::response_type res;
    beast::error_code ec;
    ws.handshake(res, "127.0.0.1", "/api/v1/ws", ec);
    return static_cast<int>(res.result_int());
  }

  // Status of a refused upgrade (Beast's handshake does not return the refusal's response).
  int UpgradeStatus(const std::string& token, const std::string& origin,
                    const std::string& protocol) {
    boost::asio::io_context io;
    beast::tcp_stream stream(io);
    stream.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), listener_->port()));
    Request req{http::verb::get, "/api/v1/ws", 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_version, "13");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    req.set(http::field::sec_websocket_protocol, protocol);
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    if (!origin.empty()) req.set(http::field::origin, origin);
    http::write(stream, req);
    beast::flat_buffer buffer;
    Response res;
    beast::error_code ec;
    http::read(stream, buffer, res, ec);
    return static_cast<int>(res.result_int());
  }

  static nlohmann::json ReadJson(websocket::stream<beast::tcp_stream>& ws) {
    beast::flat_buffer b;
    ws.read(b);
    if (ws.got_binary()) return {{"binary", true}};
    return nlohmann::json::parse(beast::buffers_to_string(b.data()));
  }

  void PublishTicks(int n) {
    for (int i = 0; i < n; ++i) {
      clock_.Advance(runtime_->period());
      runtime_->Tick();
      api_->OnTick(runtime_->snapshot());
    }
  }
};

TEST_F(ApiLoopbackTest, RoutesAnswerOverSockets) {
  EXPECT_EQ(Http(http::verb::get, "/livez", "").result(), http::status::ok);
  EXPECT_EQ(Http(http::verb::get, "/api/v1/status", viewer_).result(), http::status::ok);
  EXPECT_EQ(Http(http::verb::get, "/api/v1/status", "").result(), http::status::unauthorized);
  EXPECT_EQ(Http(http::verb::post, "/api/v1/maps", rider_, R"({"name":"x"})").result(),
            http::status::forbidden);
  EXPECT_EQ(Http(http::verb::post, "/api/v1/maps", operator_, R"({"name":"x"})").result(),
            http::status::created);
  EXPECT_EQ(Http(http::verb::post, "/api/v1/stop", viewer_).result(), http::status::accepted);
  // Too large for an ordinary route (4 KiB here), and nothing was created.
  Response big = Http(http::verb::post, "/api/v1/maps", operator_,
                      R"({"name":")" + std::string(8000, 'a') + "\"}");
  EXPECT_EQ(big.result(), http::status::payload_too_large);
  EXPECT_EQ(store_->ListMaps()->size(), 1u);
}

TEST_F(ApiLoopbackTest, WebSocketUpgradeNeedsTokenOriginAndSubprotocol) {
  EXPECT_EQ(UpgradeStatus("", "", kWsSubprotocol), 401);
  EXPECT_EQ(UpgradeStatus("ach_wrong", "", kWsSubprotocol), 401);
  EXPECT_EQ(UpgradeStatus(viewer_, "https://evil.example", kWsSubprotocol), 403);
  EXPECT_EQ(UpgradeStatus(viewer_, "", "other.v2"), 400);
  {
    boost::asio::io_context io;
    websocket::stream<beast::tcp_stream> ws(io);
    EXPECT_EQ(OpenWs(ws, viewer_, "https://tablet.example"), 101);
    const auto hello = ReadJson(ws);
    EXPECT_EQ(hello["op"], "hello");
    EXPECT_EQ(hello["msg"]["account"], "vic");
    EXPECT_EQ(hello["msg"]["topics"].size(), WsTopics().size());
  }
}

TEST_F(ApiLoopbackTest, SubscribeThrottleAndUnsubscribe) {
  boost::asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  ASSERT_EQ(OpenWs(ws, viewer_), 101);
  EXPECT_EQ(ReadJson(ws)["op"], "hello");
  ws.write(boost::asio::buffer(std::string(R"({"op":"subscribe","id":1,"topic":"lava"})")));
  const auto err = ReadJson(ws);
  EXPECT_EQ(err["op"], "error");
  EXPECT_EQ(err["id"], 1);
  ws.write(boost::asio::buffer(std::string(
      R"({"op":"subscribe","id":2,"topics":["pose","status"],"msg":{"throttle_ms":0}})")));
  const auto ack = ReadJson(ws);
  EXPECT_EQ(ack["op"], "ack");
  EXPECT_EQ(ack["id"], 2);
  // Snapshots waiting for broadcast are coalesced: publish one, read it, repeat.
  for (int round = 0; round < 3; ++round) {
    PublishTicks(1);
    int pose = 0, status = 0;
    while (pose < 1 || status < 1) {
      const auto m = ReadJson(ws);
      ASSERT_EQ(m["op"], "message");
      pose += m["topic"] == "pose";
      status += m["topic"] == "status";
      EXPECT_EQ(m["msg"]["tick"], runtime_->state().tick);
    }
  }
  // A long throttle lets nothing more through for now.
  ws.write(boost::asio::buffer(
      std::string(R"({"op":"subscribe","id":3,"topic":"pose","msg":{"throttle_ms":600000}})")));
  ws.write(boost::asio::buffer(std::string(R"({"op":"unsubscribe","id":4,"topic":"status"})")));
  ws.write(boost::asio::buffer(std::string(R"({"op":"ping","id":5})")));
  bool pong = false;
  int after = 0;
  while (!pong) {
    const auto m = ReadJson(ws);
    if (m["op"] == "pong") pong = true;
    if (m["op"] == "ack" && m["id"] == 4) PublishTicks(5);
    if (m["op"] == "message" && m["topic"] == "pose") ++after;
  }
  // The subscribe reply sends the latest pose once; the throttled ticks send none.
  EXPECT_LE(after, 1);
}

TEST_F(ApiLoopbackTest, EarlySamplesSendStatusAndPoseOncePerTick) {
  // As autochaird wires it: each tick's early sample goes to the API mid-tick.
  runtime_->MarkSamplePoint();
  runtime_->set_sample_listener([this](std::shared_ptr<const Snapshot> sample, double ms) {
    api_->OnSample(std::move(sample), ms);
  });
  boost::asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  ASSERT_EQ(OpenWs(ws, viewer_), 101);
  EXPECT_EQ(ReadJson(ws)["op"], "hello");
  ws.write(boost::asio::buffer(std::string(
      R"({"op":"subscribe","id":1,"topics":["pose","status"],"msg":{"throttle_ms":0}})")));
  EXPECT_EQ(ReadJson(ws)["op"], "ack");
  std::map<std::int64_t, int> statuses, poses;
  const std::int64_t first = runtime_->state().tick + 1;
  // Tick by tick: a second status of a tick would arrive before the next tick's (the hub's
  // strand keeps order), so reading up to each tick's status sees every duplicate.
  for (int i = 0; i < 4; ++i) {
    PublishTicks(1);
    const std::int64_t tick = runtime_->state().tick;
    while (statuses[tick] == 0) {
      const auto m = ReadJson(ws);
      if (m["op"] != "message") continue;
      const std::int64_t t = m["msg"]["tick"];
      if (m["topic"] == "status") {
        ++statuses[t];
        if (t >= first) {
          EXPECT_TRUE(m["msg"]["loop"].contains("sample_ms")) << "tick " << t;
        }
      }
      if (m["topic"] == "pose") ++poses[t];
    }
  }
  for (std::int64_t t = first; t < first + 4; ++t) EXPECT_EQ(statuses[t], 1) << "tick " << t;
  // Each pose follows its status (the last one may not have been read yet).
  for (std::int64_t t = first; t < first + 3; ++t) EXPECT_EQ(poses[t], 1) << "tick " << t;
}

TEST_F(ApiLoopbackTest, ObstaclesAndDoorTopicsAnswerASubscriber) {
  boost::asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  ASSERT_EQ(OpenWs(ws, viewer_), 101);
  const auto hello = ReadJson(ws);
  const auto& topics = hello["msg"]["topics"];
  EXPECT_NE(std::find(topics.begin(), topics.end(), "obstacles"), topics.end());
  PublishTicks(1);
  ws.write(boost::asio::buffer(
      std::string(R"({"op":"subscribe","id":1,"topics":["obstacles","door"]})")));
  EXPECT_EQ(ReadJson(ws)["op"], "ack");
  // The latest of each at once (no stages here: nobody walking, no door).
  std::map<std::string, nlohmann::json> got;
  while (got.size() < 2) {
    const auto m = ReadJson(ws);
    ASSERT_EQ(m["op"], "message");
    got[m["topic"]] = m["msg"];
  }
  EXPECT_TRUE(got["obstacles"]["moving"].is_array());
  EXPECT_TRUE(got["obstacles"]["points"].is_array());
  EXPECT_TRUE(got["door"]["door"].is_null());
}

TEST_F(ApiLoopbackTest, ASlowClientLosesOldTelemetryNotTheServer) {
  boost::asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  ASSERT_EQ(OpenWs(ws, viewer_), 101);
  EXPECT_EQ(ReadJson(ws)["op"], "hello");
  ws.write(boost::asio::buffer(std::string(
      R"({"op":"subscribe","id":1,"topics":["status","pose","scan","events","goal","path"]})")));
  EXPECT_EQ(ReadJson(ws)["op"], "ack");
  // Never read while thousands of messages are offered: the socket buffers fill, then the
  // queue (8 here) drops the oldest.
  const double before = api_->metrics().Get("autochair_ws_dropped_messages_total", {});
  // Paced, so the hub broadcasts each tick rather than coalescing a burst into one (how fast
  // the socket buffers fill then depends on nothing but the bytes sent).
  for (int i = 0;
       i < 20000 && api_->metrics().Get("autochair_ws_dropped_messages_total", {}) == before; ++i) {
    PublishTicks(1);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_GT(api_->metrics().Get("autochair_ws_dropped_messages_total", {}), before);
  // The server still answers, and the client still gets messages once it reads.
  EXPECT_EQ(Http(http::verb::get, "/livez", "").result(), http::status::ok);
  EXPECT_EQ(ReadJson(ws)["op"], "message");
}

}  // namespace
}  // namespace autochair::server::api
