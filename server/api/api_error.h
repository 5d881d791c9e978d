#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "nav/core/status.h"
#include "server/http/http_types.h"

namespace autochair::server::api {

// The one place a Status code becomes an HTTP status (the design's error convention).
http::status HttpStatusFor(const nav::Status& status);
// {"error": {"code", "message"}} with the status HttpStatusFor chooses.
Response ErrorResponse(const Request& request, const nav::Status& status);
Response JsonResponse(const Request& request, http::status code, const nlohmann::json& body);

// Parses a request body as a JSON object; invalid_json / invalid_argument otherwise.
nav::Result<nlohmann::json> ParseJsonObject(const Request& request);
// The same, refusing keys outside `known` (OnlyKeys): the body of a route with fixed fields.
nav::Result<nlohmann::json> ParseJsonObject(const Request& request,
                                            std::initializer_list<const char*> known);

// Typed reads of a JSON object's fields: invalid_argument naming the field when it is absent
// (for the required ones), of the wrong type or not finite.
nav::Result<double> NumberField(const nlohmann::json& body, const std::string& key);
nav::Result<double> NumberField(const nlohmann::json& body, const std::string& key,
                                double fallback);
nav::Result<std::string> StringField(const nlohmann::json& body, const std::string& key);
// Refuses keys outside `known` (a typo must not be ignored silently).
nav::Status OnlyKeys(const nlohmann::json& body, std::initializer_list<const char*> known);

inline nav::Status BadRequest(const std::string& message) {
  return nav::Status::Error("invalid_argument", message);
}

}  // namespace autochair::server::api
