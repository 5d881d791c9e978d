// Accounts and tokens.
#include "server/api/api_error.h"
#include "server/api/api_json.h"
#include "server/api/api_server.h"

namespace autochair::server::api {

using maps::Role;

void AddAccountRoutes(Router& router, const ApiServer& api) {
  const ApiServer* a = &api;
  router.Add({http::verb::get, "/api/v1/me", Role::kViewer, "The caller's account", "accounts", "",
              "Account", [](const RouteRequest& r) {
                return JsonResponse(r.http, http::status::ok, ToJson(*r.caller.account));
              }});
  router.Add({http::verb::get, "/api/v1/accounts", Role::kOperator, "List accounts", "accounts", "",
              "", [a](const RouteRequest& r) {
                auto list = a->accounts().List();
                if (!list.ok()) return ErrorResponse(r.http, list.status());
                return JsonResponse(r.http, http::status::ok, ToJsonList(*list));
              }});
  router.Add({http::verb::post, "/api/v1/accounts", Role::kOperator,
              "Create a token (and its account when new); the token is shown only here", "accounts",
              "TokenRequest", "", [a](const RouteRequest& r) {
                auto body = ParseJsonObject(r.http);
                if (!body.ok()) return ErrorResponse(r.http, body.status());
                if (auto s = OnlyKeys(*body, {"name", "role"}); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                auto name = StringField(*body, "name");
                auto role_text = StringField(*body, "role");
                if (!name.ok()) return ErrorResponse(r.http, name.status());
                if (!role_text.ok()) return ErrorResponse(r.http, role_text.status());
                const auto role = maps::ParseRole(*role_text);
                if (!role) {
                  return ErrorResponse(r.http,
                                       BadRequest("role must be operator, rider or viewer"));
                }
                auto token = a->accounts().CreateToken(*name, *role, r.caller.name());
                if (!token.ok()) return ErrorResponse(r.http, token.status());
                return JsonResponse(r.http, http::status::created,
                                    {{"name", *name}, {"role", *role_text}, {"token", *token}});
              }});
  router.Add({http::verb::delete_, "/api/v1/accounts/{name}", Role::kOperator,
              "Revoke every token of an account", "accounts", "", "", [a](const RouteRequest& r) {
                const std::string& name = r.params.at("name");
                if (auto s = a->accounts().Revoke(name, r.caller.name()); !s.ok()) {
                  return ErrorResponse(r.http, s);
                }
                return JsonResponse(r.http, http::status::ok, {{"revoked", name}});
              }});
}

}  // namespace autochair::server::api
