// Health, metrics, the OpenAPI document, status, jobs and the audit log.
#include "server/api/api_error.h"
#include "server/api/api_json.h"
#include "server/api/api_server.h"
#include "server/api/telemetry.h"

namespace autochair::server::api {

using maps::Role;

nav::Result<int> LimitParam(const RouteRequest& req, int fallback) {
  auto it = req.query.find("limit");
  if (it == req.query.end()) return fallback;
  try {
    const int v = std::stoi(it->second);
    if (v >= 1 && v <= 1000) return v;
  } catch (const std::exception&) {
  }
  return BadRequest("limit must be an integer within 1..1000");
}

void AddSystemRoutes(Router& router, const ApiServer& api) {
  const ApiServer* a = &api;
  router.Add({http::verb::get, "/livez", std::nullopt, "Liveness: the process answers", "health",
              "", "", [](const RouteRequest& r) { return LivezResponse(r.http); }});
  router.Add({http::verb::get, "/readyz", std::nullopt,
              "Readiness: camera, drive, localization and storage are current (health+json)",
              "health", "", "Health", [a](const RouteRequest& r) { return a->Readyz(r.http); }});
  router.Add({http::verb::get, "/metrics",
              api.options().metrics_public ? std::nullopt : std::optional<Role>(Role::kViewer),
              "Prometheus metrics (text format)", "health", "", "",
              [a](const RouteRequest& r) { return a->Metrics(r.http); }});
  router.Add({http::verb::get, "/api/v1/openapi.json", std::nullopt, "This API's OpenAPI document",
              "system", "", "", [a](const RouteRequest& r) {
                return JsonResponse(r.http, http::status::ok, a->OpenApi());
              }});
  router.Add({http::verb::get, "/api/v1/status", Role::kViewer,
              "Mode, mission, pose and confidence, current goal, faults", "status", "", "Status",
              [a](const RouteRequest& r) {
                return JsonResponse(r.http, http::status::ok, StatusJson(*a->runtime().snapshot()));
              }});
  router.Add({http::verb::get, "/api/v1/jobs/{job}", Role::kViewer,
              "Progress of a long job (map import)", "system", "", "Job",
              [a](const RouteRequest& r) {
                auto id = IdParam(r, "job");
                if (!id.ok()) return ErrorResponse(r.http, id.status());
                auto job = a->jobs().Get(*id);
                if (!job) {
                  return ErrorResponse(r.http, nav::Status::Error("not_found", "no such job"));
                }
                return JsonResponse(r.http, http::status::ok, ToJson(*job));
              }});
  router.Add({http::verb::get, "/api/v1/audit", Role::kOperator,
              "Who did what, newest first (?limit=N)", "accounts", "", "",
              [a](const RouteRequest& r) {
                auto limit = LimitParam(r, 100);
                if (!limit.ok()) return ErrorResponse(r.http, limit.status());
                auto log = a->store().ListAudit(*limit);
                if (!log.ok()) return ErrorResponse(r.http, log.status());
                return JsonResponse(r.http, http::status::ok, ToJsonList(*log));
              }});
}

}  // namespace autochair::server::api
