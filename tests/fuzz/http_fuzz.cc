// Fuzzes the HTTP request handler: the bytes are what a client sends on a connection, parsed by
// Beast's request parser as the session does (server/http/http_session.cc), and every complete
// request is answered by a real ApiServer (server/api/api_server.h) over a database in a
// temporary folder and a runtime with no stages, as tests/server/api/api_fixture.h builds it.
//
// Several requests may follow each other in one input (keep-alive), so sequences such as
// "create a map, then edit it" are reachable. The bearer tokens "operator", "rider" and
// "viewer" are replaced by real tokens of that role, so the fuzzer reaches the routes behind
// authentication. State (the database, the rate limiter) persists between inputs; map imports
// are waited for, so their jobs run inside the input that started them.
#include <boost/asio/io_context.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <system_error>

#include "maps/accounts.h"
#include "maps/database.h"
#include "maps/map_store.h"
#include "nav/core/clock.h"
#include "server/api/api_server.h"
#include "server/runtime/runtime.h"

namespace {

namespace api = autochair::server::api;
namespace http = boost::beast::http;
namespace maps = autochair::maps;
using autochair::server::ClientInfo;
using autochair::server::Request;
using autochair::server::Response;

// The request parser's body limit: the ApiServer's own limits are what is under test, so the
// parser admits anything the input can hold.
constexpr std::uint64_t kParserBodyLimit = 1 << 24;

class Server {
 public:
  Server() {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/autochair_http_fuzz_XXXXXX";
    if (mkdtemp(templ.data()) == nullptr) std::abort();
    dir_ = templ;
    auto db = maps::Database::Open((dir_ / "autochair.db").string(), maps::BundledMigrations());
    if (!db.ok()) std::abort();
    db_ = std::move(db).value();
    store_ = std::make_unique<maps::MapStore>(*db_);
    accounts_ = std::make_unique<maps::AccountStore>(*db_);
    operator_ = *accounts_->CreateToken("olga", maps::Role::kOperator, "fuzz");
    rider_ = *accounts_->CreateToken("rita", maps::Role::kRider, "fuzz");
    viewer_ = *accounts_->CreateToken("vic", maps::Role::kViewer, "fuzz");
    runtime_ =
        std::make_unique<autochair::server::Runtime>(autochair::server::RuntimeOptions{}, clock_);
    runtime_->Tick();
    api::ApiOptions options;
    options.rate_limit_per_s = 1e6;  // 429s would hide every route behind them
    options.rate_limit_burst = 1000000;
    options.import_body_limit_mb = 1;
    api_ = std::make_unique<api::ApiServer>(ioc_, options, *runtime_, *store_, *accounts_, 1 << 16);
  }
  ~Server() {
    api_.reset();
    runtime_.reset();
    accounts_.reset();
    store_.reset();
    db_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  void Serve(Request& request) {
    const std::string auth(request[http::field::authorization]);
    for (const auto& [name, token] :
         {std::pair{"Bearer operator", &operator_}, std::pair{"Bearer rider", &rider_},
          std::pair{"Bearer viewer", &viewer_}}) {
      if (auth == name) request.set(http::field::authorization, "Bearer " + *token);
    }
    const Response res = api_->Handle(request, ClientInfo{"127.0.0.1"});
    if (res.result_int() < 100 || res.result_int() > 599) std::abort();
    if (res.result() == http::status::accepted) {
      // A map import: run the job now, inside this input.
      const auto body = nlohmann::json::parse(res.body(), nullptr, false);
      if (body.is_object() && body.contains("job") && body["job"].is_number_integer()) {
        (void)api_->jobs().Wait(body["job"].get<std::int64_t>());
      }
    }
    // Commands the request posted are applied, as the next tick would.
    clock_.Advance(std::chrono::milliseconds(100));
    runtime_->Tick();
  }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<maps::Database> db_;
  std::unique_ptr<maps::MapStore> store_;
  std::unique_ptr<maps::AccountStore> accounts_;
  std::string operator_, rider_, viewer_;
  autochair::nav::ManualClock clock_;
  std::unique_ptr<autochair::server::Runtime> runtime_;
  boost::asio::io_context ioc_;
  std::unique_ptr<api::ApiServer> api_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Server server;  // one server for the whole run; its folder goes at exit
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (int requests = 0; requests < 8 && !rest.empty(); ++requests) {
    http::request_parser<http::string_body> parser;
    parser.eager(true);
    parser.body_limit(kParserBodyLimit);
    boost::beast::error_code ec;
    std::size_t used = 0;
    while (!parser.is_done()) {
      // Every remaining byte is offered, so "need more" (or no progress) means the input ends
      // inside this message: that is the connection closing, which ends a body without a length.
      const std::size_t n =
          parser.put(boost::asio::buffer(rest.data() + used, rest.size() - used), ec);
      used += n;
      if (ec == http::error::need_more || (!ec && n == 0)) {
        ec = {};
        parser.put_eof(ec);
        break;
      }
      if (ec) break;
    }
    if (ec || !parser.is_done()) break;
    rest.remove_prefix(used);
    Request request = parser.release();
    server.Serve(request);
  }
  return 0;
}
