#include "server/api/api_error.h"

#include <cmath>
#include <map>

namespace autochair::server::api {

http::status HttpStatusFor(const nav::Status& status) {
  static const std::map<std::string, http::status> kTable = {
      {"invalid_argument", http::status::bad_request},
      {"invalid_json", http::status::bad_request},
      {"bad_map_yaml", http::status::bad_request},
      {"missing_map_field", http::status::bad_request},
      {"bad_map_field", http::status::bad_request},
      {"bad_map_image", http::status::bad_request},
      {"unsupported_map", http::status::unprocessable_entity},
      {"unauthenticated", http::status::unauthorized},
      {"forbidden", http::status::forbidden},
      {"not_found", http::status::not_found},
      {"method_not_allowed", http::status::method_not_allowed},
      {"already_exists", http::status::conflict},
      {"conflict", http::status::conflict},
      {"mission_active", http::status::conflict},
      {"estop_latched", http::status::conflict},
      {"no_active_map", http::status::conflict},
      {"payload_too_large", http::status::payload_too_large},
      {"unsupported_media_type", http::status::unsupported_media_type},
      {"rate_limited", http::status::too_many_requests},
      {"not_implemented", http::status::not_implemented},
      {"queue_full", http::status::service_unavailable},
      {"unavailable", http::status::service_unavailable},
      // The data folder's disk is full, or it cannot be written: the request was fine, the
      // server cannot store it now.
      {"storage_full", http::status::insufficient_storage},
      {"storage_read_only", http::status::service_unavailable},
  };
  auto it = kTable.find(status.code());
  return it == kTable.end() ? http::status::internal_server_error : it->second;
}

Response JsonResponse(const Request& request, http::status code, const nlohmann::json& body) {
  // Strings from the request (a percent-decoded query value) need not be UTF-8: U+FFFD, not a
  // throw (server/http/http_types.cc, MakeErrorResponse).
  return MakeTextResponse(request, code,
                          body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                          "application/json");
}

Response ErrorResponse(const Request& request, const nav::Status& status) {
  return MakeErrorResponse(request, HttpStatusFor(status), status.code(), status.message());
}

nav::Result<nlohmann::json> ParseJsonObject(const Request& request) {
  const auto type = request[http::field::content_type];
  if (!type.empty() && type.substr(0, 16) != "application/json") {
    return nav::Status::Error("unsupported_media_type",
                              "the body must be application/json, not " + std::string(type));
  }
  nlohmann::json body = nlohmann::json::parse(request.body(), nullptr, false);
  if (body.is_discarded()) return nav::Status::Error("invalid_json", "the body is not valid JSON");
  if (!body.is_object()) return BadRequest("the body must be a JSON object");
  return body;
}

nav::Result<nlohmann::json> ParseJsonObject(const Request& request,
                                            std::initializer_list<const char*> known) {
  auto body = ParseJsonObject(request);
  if (!body.ok()) return body;
  if (auto s = OnlyKeys(*body, known); !s.ok()) return s;
  return body;
}

nav::Result<double> NumberField(const nlohmann::json& body, const std::string& key) {
  auto it = body.find(key);
  if (it == body.end()) return BadRequest("missing field '" + key + "'");
  if (!it->is_number()) return BadRequest("field '" + key + "' must be a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) return BadRequest("field '" + key + "' must be finite");
  return v;
}

nav::Result<double> NumberField(const nlohmann::json& body, const std::string& key,
                                double fallback) {
  if (!body.contains(key)) return fallback;
  return NumberField(body, key);
}

nav::Result<std::string> StringField(const nlohmann::json& body, const std::string& key) {
  auto it = body.find(key);
  if (it == body.end()) return BadRequest("missing field '" + key + "'");
  if (!it->is_string()) return BadRequest("field '" + key + "' must be a string");
  return it->get<std::string>();
}

nav::Status OnlyKeys(const nlohmann::json& body, std::initializer_list<const char*> known) {
  for (const auto& [key, value] : body.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) return BadRequest("unknown field '" + key + "'");
  }
  return nav::Status::Ok();
}

}  // namespace autochair::server::api
