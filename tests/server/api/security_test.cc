// Security of the API (issue 11): every mutating route refuses missing, wrong, revoked and
// under-privileged tokens; WebSocket upgrades from foreign origins are refused; static files
// cannot be reached by traversal; tokens never reach the log; large bodies get 413 and floods
// 429. Routes are taken from the router's own table, so a new route is covered automatically.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <unistd.h>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdio>
#include <fstream>
#include <regex>
#include <thread>

#include "nav/core/log.h"
#include "server/http/http_listener.h"
#include "server/http/static_site.h"
#include "tests/server/api/api_fixture.h"

namespace autochair::server::api {
namespace {

namespace beast = boost::beast;
using http::verb;
using tcp = boost::asio::ip::tcp;
using ::testing::HasSubstr;

bool Mutating(verb v) {
  return v == verb::post || v == verb::put || v == verb::patch || v == verb::delete_;
}

// "/api/v1/maps/{map}/versions/{version}" -> "/api/v1/maps/1/versions/1".
std::string FillPattern(const std::string& pattern) {
  return std::regex_replace(pattern, std::regex("\\{[^}]+\\}"), "1");
}

// A token of the right shape that no account holds.
const std::string kUnknownToken = "ach_" + std::string(43, 'Q');

void ExpectJsonError(const Response& res, http::status status, const std::string& code,
                     const std::string& what) {
  EXPECT_EQ(res.result(), status) << what << ": " << res.body();
  EXPECT_EQ(res[http::field::content_type], "application/json") << what;
  const auto j = nlohmann::json::parse(res.body(), nullptr, false);
  ASSERT_TRUE(j.is_object() && j.contains("error")) << what << ": " << res.body();
  EXPECT_EQ(j["error"].value("code", ""), code) << what;
  EXPECT_FALSE(j["error"].value("message", "").empty()) << what;
}

class SecurityTest : public ApiFixture {
 protected:
  void SetUp() override {
    ApiFixture::SetUp();
    revoked_ = *accounts_->CreateToken("eve", maps::Role::kOperator, "test");
    ASSERT_TRUE(accounts_->Revoke("eve", "test").ok());
  }
  std::string TokenOf(maps::Role role) const {
    switch (role) {
      case maps::Role::kViewer:
        return viewer_;
      case maps::Role::kRider:
        return rider_;
      case maps::Role::kOperator:
        return operator_;
    }
    return "";
  }
  std::vector<const Route*> MutatingRoutes() const {
    std::vector<const Route*> out;
    for (const Route& r : api_->router().routes()) {
      if (Mutating(r.method)) out.push_back(&r);
    }
    return out;
  }
  std::string revoked_;
};

TEST_F(SecurityTest, EveryMutatingRouteRefusesMissingWrongRevokedAndWeakTokens) {
  const auto routes = MutatingRoutes();
  // The table really is the API's (maps, places, motion, accounts all mutate).
  ASSERT_GE(routes.size(), 15u);
  const auto audit_before = store_->ListAudit(1000)->size();
  const auto accounts_before = accounts_->List()->size();
  for (const Route* r : routes) {
    const std::string target = FillPattern(r->pattern);
    const std::string what = std::string(http::to_string(r->method)) + " " + r->pattern;
    EXPECT_TRUE(r->min_role.has_value()) << what << " is open: it must need a token";
    if (!r->min_role) continue;

    const std::vector<std::pair<std::string, std::string>> refused = {
        {"", "no token"},
        {kUnknownToken, "unknown token"},
        {operator_ + "x", "altered operator token"},
        {operator_.substr(0, operator_.size() - 1), "truncated operator token"},
        {revoked_, "revoked operator token"}};
    for (const auto& [token, why] : refused) {
      Response res = Call(r->method, target, token, "{}");
      ExpectJsonError(res, http::status::unauthorized, "unauthenticated", what + " with " + why);
      EXPECT_THAT(std::string(res[http::field::www_authenticate]), HasSubstr("Bearer"))
          << what << " with " << why;
    }
    // Only "Authorization: Bearer" counts for REST: not another scheme, not the query string
    // (URLs end up in proxies' and browsers' histories).
    Request basic{r->method, target, 11};
    basic.set(http::field::authorization, "Basic " + operator_);
    basic.prepare_payload();
    ExpectJsonError(api_->Handle(basic, ClientInfo{"127.0.0.1"}), http::status::unauthorized,
                    "unauthenticated", what + " with a Basic header");
    ExpectJsonError(Call(r->method, target + "?access_token=" + operator_, "", "{}"),
                    http::status::unauthorized, "unauthenticated", what + " with a query token");
    // Every role below the route's own is forbidden.
    for (int role = 0; role < static_cast<int>(*r->min_role); ++role) {
      const auto weak = static_cast<maps::Role>(role);
      ExpectJsonError(Call(r->method, target, TokenOf(weak), "{}"), http::status::forbidden,
                      "forbidden", what + " as " + std::string(maps::ToString(weak)));
    }
  }
  // No refused request reached a handler: nothing written, no command to the stack.
  EXPECT_EQ(store_->ListAudit(1000)->size(), audit_before);
  EXPECT_EQ(accounts_->List()->size(), accounts_before);
  EXPECT_TRUE(store_->ListMaps()->empty());
  runtime_->Tick();
  EXPECT_FALSE(runtime_->state().estop_latched);
  EXPECT_FALSE(runtime_->state().initial_pose.has_value());
}

TEST_F(SecurityTest, ARevokedTokenStopsWorkingAtOnceOnEveryRoute) {
  Response made =
      Call(verb::post, "/api/v1/accounts", operator_, R"({"name":"tab","role":"operator"})");
  ASSERT_EQ(made.result(), http::status::created);
  const std::string token = Json(made)["token"];
  EXPECT_EQ(Call(verb::post, "/api/v1/maps", token, R"({"name":"a"})").result(),
            http::status::created);
  ASSERT_EQ(Call(verb::delete_, "/api/v1/accounts/tab", operator_).result(), http::status::ok);
  for (const Route* r : MutatingRoutes()) {
    ExpectJsonError(Call(r->method, FillPattern(r->pattern), token, "{}"),
                    http::status::unauthorized, "unauthenticated", "revoked on " + r->pattern);
  }
  EXPECT_EQ(store_->ListMaps()->size(), 1u);
}

TEST_F(SecurityTest, HandlerRefusesBodiesOverTheLimitToo) {
  // Requests that reach Handle() without a socket (tests, fuzzing) meet the same limits: 1 MiB
  // here for ordinary routes, import_body_limit_mb for map imports.
  const std::string big = R"({"name":")" + std::string((1 << 20) + 1, 'a') + "\"}";
  ExpectJsonError(Call(verb::post, "/api/v1/maps", operator_, big), http::status::payload_too_large,
                  "payload_too_large", "2 MiB map name");
  ExpectJsonError(Call(verb::post, "/api/v1/maps", "", big), http::status::payload_too_large,
                  "payload_too_large", "without a token");
  EXPECT_NE(Call(verb::post, "/api/v1/maps/import", operator_, big).result(),
            http::status::payload_too_large);
  EXPECT_TRUE(store_->ListMaps()->empty());
}

// --- floods (RateLimitTest in api_handler_test.cc covers a valid token's burst) ---

class FloodTest : public ApiFixture {
 protected:
  void ConfigureOptions(ApiOptions& options) override {
    options.rate_limit_burst = 5;
    options.rate_limit_per_s = 0.1;
  }
  Request Upgrade(const std::string& token) {
    Request req{verb::get, "/api/v1/ws", 11};
    req.set(http::field::host, "127.0.0.1:8080");
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_version, "13");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    req.set(http::field::sec_websocket_protocol, kWsSubprotocol);
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    return req;
  }
};

TEST_F(FloodTest, AFloodOfBadTokensGets429) {
  int unauthorized = 0, limited = 0;
  for (int i = 0; i < 12; ++i) {
    Response res = Call(verb::post, "/api/v1/stop", i % 2 ? kUnknownToken : "", "{}");
    if (res.result() == http::status::unauthorized) ++unauthorized;
    if (res.result() == http::status::too_many_requests) {
      ++limited;
      ExpectJsonError(res, http::status::too_many_requests, "rate_limited", "bad token flood");
      EXPECT_GE(std::stoi(std::string(res[http::field::retry_after])), 1);
    }
  }
  EXPECT_EQ(unauthorized, 5);
  EXPECT_EQ(limited, 7);
  // The address's budget is spent, an account's is not: the rider can still stop the chair.
  EXPECT_EQ(Call(verb::post, "/api/v1/stop", rider_, "{}").result(), http::status::accepted);
}

TEST_F(FloodTest, MutatingRoutesAreLimitedPerAccount) {
  int accepted = 0, limited = 0;
  for (int i = 0; i < 9; ++i) {
    const auto status = Call(verb::put, "/api/v1/mode", operator_, R"({"mode":"idle"})").result();
    accepted += status == http::status::accepted;
    limited += status == http::status::too_many_requests;
  }
  EXPECT_EQ(accepted, 5);
  EXPECT_EQ(limited, 4);
  // Another account has its own budget.
  EXPECT_EQ(Call(verb::post, "/api/v1/stop", rider_, "{}").result(), http::status::accepted);
}

TEST_F(FloodTest, AFloodOfRefusedWebSocketUpgradesGets429) {
  int unauthorized = 0, limited = 0;
  for (int i = 0; i < 8; ++i) {
    auto refusal = api_->CheckUpgrade(Upgrade(kUnknownToken), ClientInfo{"10.0.0.7"});
    ASSERT_TRUE(refusal.has_value());
    unauthorized += refusal->result() == http::status::unauthorized;
    limited += refusal->result() == http::status::too_many_requests;
  }
  EXPECT_EQ(unauthorized, 5);
  EXPECT_EQ(limited, 3);
  // A good token from the same address is still let in.
  EXPECT_FALSE(api_->CheckUpgrade(Upgrade(viewer_), ClientInfo{"10.0.0.7"}).has_value());
}

TEST(RateLimiterTest, RefillsAtItsRateAndCapsAtTheBurst) {
  RateLimiter limiter(2.0, 3);
  const auto t0 = RateLimiter::Clock::time_point{} + std::chrono::hours(1);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(limiter.Allow("a", t0)) << i;
  double retry = 0;
  EXPECT_FALSE(limiter.Allow("a", t0, &retry));
  EXPECT_NEAR(retry, 0.5, 1e-9);        // one token per 0.5 s at 2/s
  EXPECT_TRUE(limiter.Allow("b", t0));  // keys are independent
  EXPECT_FALSE(limiter.Allow("a", t0 + std::chrono::milliseconds(400)));
  EXPECT_TRUE(limiter.Allow("a", t0 + std::chrono::milliseconds(600)));
  // A long rest refills to the burst, never beyond it.
  const auto later = t0 + std::chrono::hours(2);
  int allowed = 0;
  while (limiter.Allow("a", later) && allowed < 100) ++allowed;
  EXPECT_EQ(allowed, 3);
}

// --- over real sockets ---

// Captures everything written to stderr (the log's sink) while alive.
class StderrCapture {
 public:
  StderrCapture() : path_(::testing::TempDir() + "/security_stderr.log") {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(fd, 2);
    ::close(fd);
  }
  ~StderrCapture() { Stop(); }
  std::string Stop() {
    if (saved_ >= 0) {
      std::fflush(stderr);
      ::dup2(saved_, 2);
      ::close(saved_);
      saved_ = -1;
    }
    std::ifstream in(path_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

 private:
  std::string path_;
  int saved_ = -1;
};

class SecurityLoopbackTest : public SecurityTest {
 protected:
  void SetUp() override {
    SecurityTest::SetUp();
    // A web app beside a secret: the traversal tests try to reach secret.txt and the dot file.
    const auto web = dir_ / "web";
    std::filesystem::create_directories(web / "js");
    std::ofstream(web / "index.html") << "INDEX-PAGE";
    std::ofstream(web / "js" / "app.js") << "APP-JS";
    std::ofstream(web / ".env") << "DOT-SECRET";
    std::ofstream(dir_ / "secret.txt") << "OUTSIDE-SECRET";
    auto site = StaticSite::Load(web.string());
    ASSERT_TRUE(site.ok()) << site.status().ToString();
    site_ = std::make_unique<StaticSite>(std::move(site).value());
    site_handler_ = std::make_unique<StaticSiteHandler>(site_.get(), *api_);

    Listen(*site_handler_);
  }
  void TearDown() override {
    StopListening();
    ApiFixture::TearDown();
  }
  void ConfigureOptions(ApiOptions& options) override {
    options.rate_limit_burst = 1000;
    options.allowed_origins = {"https://tablet.example"};
    options.import_body_limit_mb = 1;
  }
  std::string Host() const { return "127.0.0.1:" + std::to_string(listener_->port()); }

  // Writes raw bytes, reads one response (status 0 when none could be read).
  Response Raw(const std::string& bytes, bool* closed = nullptr) {
    boost::asio::io_context io;
    beast::tcp_stream stream(io);
    stream.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), listener_->port()));
    stream.expires_after(std::chrono::seconds(10));
    beast::error_code ec;
    boost::asio::write(stream, boost::asio::buffer(bytes), ec);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(16 << 20);
    http::read(stream, buffer, parser, ec);
    if (ec) return Response{};
    if (closed) {
      char byte;
      stream.socket().read_some(boost::asio::buffer(&byte, 1), ec);
      *closed = ec == boost::asio::error::eof || ec == boost::asio::error::connection_reset;
    }
    return parser.release();
  }
  Response Get(const std::string& target) {
    return Raw("GET " + target + " HTTP/1.1\r\nHost: " + Host() + "\r\nConnection: close\r\n\r\n");
  }
  Response Upgrade(const std::string& origin, const std::string& token,
                   const std::string& target = "/api/v1/ws",
                   const std::string& protocol = kWsSubprotocol, bool* closed = nullptr) {
    std::string req = "GET " + target + " HTTP/1.1\r\nHost: " + Host() +
                      "\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n"
                      "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                      "Sec-WebSocket-Protocol: " +
                      protocol + "\r\n";
    if (!token.empty()) req += "Authorization: Bearer " + token + "\r\n";
    if (!origin.empty()) req += "Origin: " + origin + "\r\n";
    return Raw(req + "\r\n", closed);
  }
  Response Post(const std::string& target, const std::string& token, const std::string& body) {
    std::string req =
        "POST " + target + " HTTP/1.1\r\nHost: " + Host() +
        "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
        "\r\n";
    if (!token.empty()) req += "Authorization: Bearer " + token + "\r\n";
    return Raw(req + "\r\n" + body);
  }

  std::unique_ptr<StaticSite> site_;
  std::unique_ptr<StaticSiteHandler> site_handler_;
};

TEST_F(SecurityLoopbackTest, WebSocketFromAForeignOriginIsRefused) {
  const std::vector<std::string> foreign = {
      "https://evil.example",
      "null",  // sandboxed frames and file:// pages
      "http://127.0.0.1.evil.example:" + std::to_string(listener_->port()),
      "http://evil.example:" + std::to_string(listener_->port()),
      "http://127.0.0.1:1",  // same host, another port: another origin
      "ftp://" + Host(),
      "https://tablet.example.evil",
      "https://tablet.example:444",
      "http://tablet.example"};
  for (const std::string& origin : foreign) {
    // The token is good and the subprotocol right: only the origin is wrong.
    bool closed = false;
    Response res = Upgrade(origin, operator_, "/api/v1/ws", kWsSubprotocol, &closed);
    ExpectJsonError(res, http::status::forbidden, "forbidden", "origin " + origin);
    EXPECT_TRUE(closed) << "origin " << origin << ": the connection stays open";
    EXPECT_NE(res[http::field::upgrade], "websocket");
  }
  EXPECT_EQ(api_->hub().clients(), 0);
  // The browser app's own origin, an allowed one and non-browser clients are let in.
  for (const std::string& origin :
       {"http://" + Host(), std::string("https://tablet.example"), std::string()}) {
    EXPECT_EQ(Upgrade(origin, operator_).result(), http::status::switching_protocols)
        << "origin '" << origin << "'";
  }
  // Beast's own client is refused just the same.
  boost::asio::io_context io;
  beast::websocket::stream<beast::tcp_stream> ws(io);
  ws.next_layer().connect(
      tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), listener_->port()));
  ws.set_option(beast::websocket::stream_base::decorator([&](beast::websocket::request_type& req) {
    req.set(http::field::authorization, "Bearer " + operator_);
    req.set(http::field::origin, "https://evil.example");
    req.set(http::field::sec_websocket_protocol, kWsSubprotocol);
  }));
  beast::error_code ec;
  ws.handshake(Host(), "/api/v1/ws", ec);
  EXPECT_TRUE(ec) << "a foreign origin completed the handshake";
}

TEST_F(SecurityLoopbackTest, StaticFilesCannotBeReachedByTraversal) {
  const std::string abs_secret = (dir_ / "secret.txt").string();
  const std::vector<std::string> targets = {
      "/../secret.txt",
      "/js/../../secret.txt",
      "/js/../index.html",  // even a traversal that stays inside is not resolved
      "/./index.html",
      "/%2e%2e/secret.txt",
      "/%2E%2E/secret.txt",
      "/..%2fsecret.txt",
      "/%2e%2e%2fsecret.txt",
      "/js/%2e%2e/%2e%2e/secret.txt",
      "/%252e%252e/secret.txt",    // double encoded
      "/%c0%ae%c0%ae/secret.txt",  // overlong UTF-8 dots
      "/..\\secret.txt",           // backslashes
      "/js\\..\\..\\secret.txt",
      "/%5c..%5csecret.txt",
      "/js%5c..%5cindex.html",
      abs_secret,  // absolute paths
      "/" + abs_secret,
      "/etc/passwd",
      "//etc/passwd",
      "http://127.0.0.1/../secret.txt",  // absolute-form target
      "file:///etc/passwd",
      "/index.html%00",  // NUL
      "/index.html%00.js",
      "/%00/../secret.txt",
      "/.env",  // dot files are never served
      "/%2eenv",
      "/js/.%2e/.env",
  };
  for (const std::string& target : targets) {
    Request req{verb::get, target, 11};
    EXPECT_FALSE(site_->Serve(req).has_value()) << target;
    Response res = Get(target);
    EXPECT_TRUE(res.result() == http::status::not_found ||
                res.result() == http::status::bad_request)
        << target << " answered " << res.result_int();
    EXPECT_EQ(res[http::field::content_type], "application/json") << target;
    for (const char* secret : {"OUTSIDE-SECRET", "DOT-SECRET", "root:", "INDEX-PAGE"}) {
      EXPECT_THAT(res.body(), ::testing::Not(HasSubstr(secret))) << target;
    }
  }
  // Raw control bytes in the request line never reach the site.
  for (const std::string& line : {std::string("GET /index.html\0.js HTTP/1.1", 28),
                                  std::string("GET /..\\secret.txt\r HTTP/1.1")}) {
    Response res = Raw(line + "\r\nHost: " + Host() + "\r\n\r\n");
    EXPECT_THAT(res.body(), ::testing::Not(HasSubstr("SECRET")));
    EXPECT_THAT(res.body(), ::testing::Not(HasSubstr("INDEX-PAGE")));
  }
  // The site itself still answers.
  EXPECT_EQ(Get("/").body(), "INDEX-PAGE");
  EXPECT_EQ(Get("/index.html").body(), "INDEX-PAGE");
  EXPECT_EQ(Get("/js/app.js").body(), "APP-JS");
}

TEST_F(SecurityLoopbackTest, BodiesOverTheLimitGet413BeforeAuthentication) {
  const std::string big = R"({"name":")" + std::string(5000, 'a') + "\"}";
  for (const std::string& token : {operator_, std::string(), kUnknownToken}) {
    bool closed = false;
    std::string req =
        "POST /api/v1/maps HTTP/1.1\r\nHost: " + Host() +
        "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(big.size()) +
        "\r\n";
    if (!token.empty()) req += "Authorization: Bearer " + token + "\r\n";
    Response res = Raw(req + "\r\n" + big, &closed);
    ExpectJsonError(res, http::status::payload_too_large, "payload_too_large",
                    "token '" + token + "'");
    EXPECT_TRUE(closed);
  }
  // A declared length far over the limit is refused from the header alone.
  Response huge = Raw("POST /api/v1/maps HTTP/1.1\r\nHost: " + Host() +
                      "\r\nContent-Type: application/json\r\nContent-Length: 10000000000\r\n"
                      "Authorization: Bearer " +
                      operator_ + "\r\n\r\n");
  ExpectJsonError(huge, http::status::payload_too_large, "payload_too_large", "declared 10 GB");
  // Chunked bodies have no length up front; they are cut off at the limit all the same.
  std::string chunked = "POST /api/v1/maps HTTP/1.1\r\nHost: " + Host() +
                        "\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n"
                        "Authorization: Bearer " +
                        operator_ + "\r\n\r\n";
  for (int i = 0; i < 5; ++i) chunked += "400\r\n" + std::string(1024, ' ') + "\r\n";
  chunked += "0\r\n\r\n";
  ExpectJsonError(Raw(chunked), http::status::payload_too_large, "payload_too_large", "chunked");
  // Map imports have their own, larger limit (1 MiB here): 100 KiB reaches the route ...
  Response mid = Post("/api/v1/maps/import", operator_,
                      R"({"name":"m","yaml":")" + std::string(100 << 10, 'x') + "\"}");
  EXPECT_NE(mid.result(), http::status::payload_too_large) << mid.body();
  // ... and more than 1 MiB does not.
  Response over = Post("/api/v1/maps/import", operator_,
                       R"({"name":"m","yaml":")" + std::string((1 << 20) + 1, 'x') + "\"}");
  ExpectJsonError(over, http::status::payload_too_large, "payload_too_large", "import");
  // Headers have a limit too (16 KiB): 431, not a parse error.
  Response headers = Raw("GET /api/v1/status HTTP/1.1\r\nHost: " + Host() +
                         "\r\nX-Filler: " + std::string(20000, 'h') + "\r\n\r\n");
  ExpectJsonError(headers, http::status::request_header_fields_too_large, "header_too_large",
                  "20 KB header");
  EXPECT_TRUE(store_->ListMaps()->empty());
}

TEST_F(SecurityLoopbackTest, TokensNeverReachTheLog) {
  const nav::LogLevel level = nav::MinLogLevel();
  nav::SetMinLogLevel(nav::LogLevel::kDebug);
  std::vector<std::string> tokens = {operator_, rider_, viewer_, revoked_};
  std::string captured;
  {
    StderrCapture capture;
    LOG_INFO("test") << "capture-marker";
    // Good, refused, unknown, malformed and failing requests, each carrying a token.
    for (const std::string& t : tokens) {
      Post("/api/v1/maps", t, R"({"name":"m"})");
      Post("/api/v1/goals", t, "{not json");
      Get("/api/v1/status?access_token=" + t);
      Get("/api/v1/nowhere?token=" + t);
      Raw("DELETE /api/v1/status HTTP/1.1\r\nHost: " + Host() + "\r\nAuthorization: Bearer " + t +
          "\r\nConnection: close\r\n\r\n");
      Raw("GARBAGE /" + t + " HTTP/9\r\n\r\n");
      Post("/api/v1/maps", t, std::string(5000, 'a'));  // 413
      Upgrade("", t);                                   // accepted
      Upgrade("https://evil.example", t);               // refused: origin
      Upgrade("", t, "/api/v1/ws?access_token=" + t, kWsSubprotocol);
      Upgrade("", "", "/api/v1/ws", std::string(kWsSubprotocol) + ", autochair.token." + t);
      Upgrade("", "", "/api/v1/ws", "autochair.token." + t);  // refused: no subprotocol
      Upgrade("", "", "/api/v1/ws?access_token=" + t + "x", kWsSubprotocol);  // refused: token
    }
    Post("/api/v1/stop", kUnknownToken, "{}");
    // A token made, used, revoked and used again.
    Response made = Post("/api/v1/accounts", operator_, R"({"name":"tab","role":"rider"})");
    ASSERT_EQ(made.result(), http::status::created) << made.body();
    const std::string token = Json(made)["token"];
    tokens.push_back(token);
    EXPECT_EQ(Post("/api/v1/stop", token, "{}").result(), http::status::accepted);
    Raw("DELETE /api/v1/accounts/tab HTTP/1.1\r\nHost: " + Host() + "\r\nAuthorization: Bearer " +
        operator_ + "\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(Post("/api/v1/stop", token, "{}").result(), http::status::unauthorized);
    api_->Shutdown();  // WebSocket clients closed while capturing
    captured = capture.Stop();
  }
  nav::SetMinLogLevel(level);
  ASSERT_THAT(captured, HasSubstr("capture-marker"));  // the capture works
  tokens.push_back(kUnknownToken);
  for (const std::string& t : tokens) {
    EXPECT_EQ(captured.find(t), std::string::npos) << "a token in the log:\n" << captured;
    // Nor a recognisable part of one (the random part after "ach_").
    EXPECT_EQ(captured.find(t.substr(4, 12)), std::string::npos) << "part of a token in the log:\n"
                                                                 << captured;
  }
}

}  // namespace
}  // namespace autochair::server::api
