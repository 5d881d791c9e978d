#pragma once

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "maps/accounts.h"
#include "maps/database.h"
#include "maps/map_store.h"
#include "nav/core/clock.h"
#include "server/api/api_server.h"
#include "server/http/http_listener.h"
#include "server/runtime/runtime.h"

namespace autochair::server::api {

// An ApiServer over a fresh database and an empty runtime (no stages), with one token per
// role. Requests go straight to Handle(): no sockets.
class ApiFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("api_" + std::string(::testing::UnitTest::GetInstance()->current_test_suite()->name()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    auto db = maps::Database::Open((dir_ / "autochair.db").string(), maps::BundledMigrations());
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    db_ = std::move(db).value();
    store_ = std::make_unique<maps::MapStore>(*db_);
    accounts_ = std::make_unique<maps::AccountStore>(*db_);
    operator_ = *accounts_->CreateToken("olga", maps::Role::kOperator, "test");
    rider_ = *accounts_->CreateToken("rita", maps::Role::kRider, "test");
    viewer_ = *accounts_->CreateToken("vic", maps::Role::kViewer, "test");
    runtime_ = std::make_unique<Runtime>(RuntimeOptions{}, clock_);
    runtime_->Tick();
    ConfigureOptions(options_);
    api_ = std::make_unique<ApiServer>(ioc_, options_, *runtime_, *store_, *accounts_, 1 << 20);
  }
  void TearDown() override {
    api_.reset();
    db_.reset();
    std::filesystem::remove_all(dir_);
  }
  virtual void ConfigureOptions(ApiOptions& options) { options.rate_limit_burst = 1000; }

  Response Call(http::verb method, const std::string& target, const std::string& token,
                const std::string& body = "") {
    Request req{method, target, 11};
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    if (!body.empty()) req.set(http::field::content_type, "application/json");
    req.body() = body;
    req.prepare_payload();
    return api_->Handle(req, ClientInfo{"127.0.0.1"});
  }
  // For the socket tests: `handler` served on an ephemeral loopback port with a 4 KiB body
  // limit and two I/O threads; StopListening undoes it (before ApiFixture::TearDown).
  void Listen(RequestHandler& handler, HttpServerOptions http = {}) {
    http.bind_address = "127.0.0.1";
    http.port = 0;
    http.body_limit_bytes = 4096;
    auto listener = HttpListener::Open(ioc_, http, handler);
    ASSERT_TRUE(listener.ok()) << listener.status().ToString();
    listener_ = *listener;
    listener_->Start();
    for (int i = 0; i < 2; ++i) threads_.emplace_back([this] { ioc_.run(); });
  }
  void StopListening() {
    api_->Shutdown();
    if (listener_) listener_->Stop();
    ioc_.stop();
    for (auto& t : threads_) t.join();
    threads_.clear();
  }

  static nlohmann::json Json(const Response& res) {
    return nlohmann::json::parse(res.body(), nullptr, false);
  }
  static std::string ErrorCode(const Response& res) {
    auto j = Json(res);
    return j.contains("error") ? j["error"].value("code", "") : "";
  }

  std::filesystem::path dir_;
  std::unique_ptr<maps::Database> db_;
  std::unique_ptr<maps::MapStore> store_;
  std::unique_ptr<maps::AccountStore> accounts_;
  std::string operator_, rider_, viewer_;
  nav::ManualClock clock_;
  std::unique_ptr<Runtime> runtime_;
  boost::asio::io_context ioc_;
  ApiOptions options_;
  std::unique_ptr<ApiServer> api_;
  std::shared_ptr<HttpListener> listener_;  // Listen's
  std::vector<std::thread> threads_;
};

}  // namespace autochair::server::api
