// The JSON error body every refusal uses.
#include "server/http/http_types.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace autochair::server {
namespace {

TEST(HttpTypesTest, ErrorBodyIsTheDesignsJson) {
  const Request req{http::verb::get, "/x", 11};
  const Response res = MakeErrorResponse(req, http::status::not_found, "not_found", "no route");
  EXPECT_EQ(res.result(), http::status::not_found);
  EXPECT_EQ(res[http::field::content_type], "application/json");
  const auto j = nlohmann::json::parse(res.body());
  EXPECT_EQ(j["error"]["code"], "not_found");
  EXPECT_EQ(j["error"]["message"], "no route");
}

// Found by tests/fuzz (http): a message quoting a request path that is not UTF-8 made the JSON
// serializer throw, and nothing above caught it: one request ended the server.
TEST(HttpTypesTest, ErrorMessageThatIsNotUtf8BecomesReplacementCharacters) {
  const Request req{http::verb::get, "/x", 11};
  Response res;
  ASSERT_NO_THROW(res = MakeErrorResponse(req, http::status::not_found, "not_found",
                                          "no route for /api/\xab\xab.json"));
  const auto j = nlohmann::json::parse(res.body(), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << res.body();
  EXPECT_EQ(j["error"]["message"], "no route for /api/\xEF\xBF\xBD\xEF\xBF\xBD.json");
}

}  // namespace
}  // namespace autochair::server
