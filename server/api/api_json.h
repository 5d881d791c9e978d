#pragma once

#include <nlohmann/json.hpp>

#include "maps/accounts.h"
#include "maps/map_store.h"

namespace autochair::server::api {

// Store records as the API's JSON.
nlohmann::json ToJson(const maps::MapInfo& m);
nlohmann::json ToJson(const maps::MapVersionInfo& v);
nlohmann::json ToJson(const maps::DestinationRecord& d);
nlohmann::json ToJson(const maps::ZoneRecord& z);
nlohmann::json ToJson(const maps::GoalRecord& g);
nlohmann::json ToJson(const maps::AuditEntry& a);
nlohmann::json ToJson(const maps::Account& a);

// {x, y, yaw} at body[key] (yaw optional, 0): invalid_argument naming the key.
nav::Result<nav::Pose2> PoseFromJson(const nlohmann::json& body, const std::string& key);

template <typename T>
nlohmann::json ToJsonList(const std::vector<T>& items) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& i : items) out.push_back(ToJson(i));
  return out;
}

}  // namespace autochair::server::api
