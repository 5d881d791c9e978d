#include "server/http/request_handler.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace autochair::server {
namespace {

Request Make(http::verb verb, const std::string& target) {
  Request req{verb, target, 11};
  req.keep_alive(true);
  return req;
}

TEST(RequestHandlerTest, LivezAnswersOk) {
  RequestHandler handler;
  const Response res = handler.Handle(Make(http::verb::get, "/livez"));
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res.body(), "ok\n");
  EXPECT_TRUE(res.keep_alive());
  EXPECT_EQ(handler.Handle(Make(http::verb::get, "/livez?probe=1")).result(), http::status::ok);
}

TEST(RequestHandlerTest, LivezRefusesOtherMethods) {
  const Response res = RequestHandler().Handle(Make(http::verb::post, "/livez"));
  EXPECT_EQ(res.result(), http::status::method_not_allowed);
  EXPECT_EQ(res[http::field::allow], "GET, HEAD");
}

TEST(RequestHandlerTest, UnknownRoutesGetTheJsonError) {
  const Response res = RequestHandler().Handle(Make(http::verb::get, "/nope"));
  EXPECT_EQ(res.result(), http::status::not_found);
  EXPECT_EQ(res[http::field::content_type], "application/json");
  const auto body = nlohmann::json::parse(res.body());
  EXPECT_EQ(body["error"]["code"], "not_found");
  EXPECT_EQ(body["error"]["message"], "no route for /nope");
}

}  // namespace
}  // namespace autochair::server
