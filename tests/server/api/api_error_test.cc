// The HTTP edge's JSON bodies, and requests whose bytes are not UTF-8 (found by tests/fuzz).
#include "server/api/api_error.h"

#include <gtest/gtest.h>

#include "tests/server/api/api_fixture.h"

namespace autochair::server::api {
namespace {

TEST(ApiErrorTest, JsonBodyWithBytesThatAreNotUtf8BecomesReplacementCharacters) {
  const Request req{http::verb::get, "/x", 11};
  Response res;
  ASSERT_NO_THROW(res = JsonResponse(req, http::status::ok, {{"name", "caf\xe9"}}));
  EXPECT_EQ(nlohmann::json::parse(res.body())["name"], "caf\xEF\xBF\xBD");
}

class ApiBadBytesTest : public ApiFixture {};

// Found by tests/fuzz (http, corpus/http/crash-utf8-path): the 404 for such a path quoted it,
// its JSON threw outside the route handlers' catch, and the server terminated.
TEST_F(ApiBadBytesTest, PathThatIsNotUtf8IsAJson404) {
  Response res;
  ASSERT_NO_THROW(res = Call(http::verb::get, "/api/v1/openapi\xab\xab.json", ""));
  EXPECT_EQ(res.result(), http::status::not_found);
  EXPECT_EQ(ErrorCode(res), "not_found");
  ASSERT_NO_THROW(res = Call(http::verb::get, "/api/v1/maps/\xff", viewer_));
  EXPECT_EQ(res.result(), http::status::bad_request);  // not an id
  EXPECT_FALSE(Json(res).is_discarded()) << res.body();
}

TEST_F(ApiBadBytesTest, QueryValueThatIsNotUtf8IsNoInternalError) {
  for (const std::string target :
       {"/api/v1/audit?limit=%FF", "/api/v1/maps?x=%C3", "/api/v1/openapi.json?q=%80"}) {
    const Response res = Call(http::verb::get, target, operator_);
    EXPECT_NE(res.result(), http::status::internal_server_error) << target << ": " << res.body();
    EXPECT_FALSE(Json(res).is_discarded()) << target;
  }
}

}  // namespace
}  // namespace autochair::server::api
