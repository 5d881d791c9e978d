#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "nav/core/status.h"

namespace autochair::server::api {

// A long job's state as clients see it (GET /api/v1/jobs/{id} and the "progress" topic).
struct JobState {
  std::int64_t id = 0;
  std::string kind;                 // "map.import"
  std::string state;                // queued, running, done, failed
  double progress = 0;              // 0..1
  std::string stage;                // what it is doing now
  nlohmann::json result = nullptr;  // when done
  nav::Status error;                // when failed
};
nlohmann::json ToJson(const JobState& job);

// Runs long jobs one at a time on its own thread, keeping the newest 100 states. Each change
// of a job's state is passed to `on_change` (the WebSocket progress topic).
class JobRunner {
 public:
  using Report = std::function<void(double progress, const std::string& stage)>;
  using Work = std::function<nav::Result<nlohmann::json>(const Report&)>;

  explicit JobRunner(std::function<void(const JobState&)> on_change = {});
  ~JobRunner();
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  std::int64_t Submit(const std::string& kind, Work work);
  std::optional<JobState> Get(std::int64_t id) const;
  // Blocks until the job finished (tests).
  std::optional<JobState> Wait(std::int64_t id) const;

 private:
  void Loop();
  void Update(std::int64_t id, const std::function<void(JobState&)>& change);

  std::function<void(const JobState&)> on_change_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::int64_t, JobState> jobs_;
  std::deque<std::pair<std::int64_t, Work>> queue_;
  std::int64_t next_id_ = 1;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace autochair::server::api
