#include "server/api/jobs.h"

namespace autochair::server::api {

nlohmann::json ToJson(const JobState& job) {
  nlohmann::json j = {{"id", job.id},       {"kind", job.kind},
                      {"state", job.state}, {"progress", job.progress},
                      {"stage", job.stage}, {"result", job.result}};
  j["error"] = job.error.ok()
                   ? nlohmann::json(nullptr)
                   : nlohmann::json{{"code", job.error.code()}, {"message", job.error.message()}};
  return j;
}

JobRunner::JobRunner(std::function<void(const JobState&)> on_change)
    : on_change_(std::move(on_change)), thread_([this] { Loop(); }) {}

JobRunner::~JobRunner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

std::int64_t JobRunner::Submit(const std::string& kind, Work work) {
  std::int64_t id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = next_id_++;
    jobs_[id] = JobState{id, kind, "queued", 0.0, "queued", nullptr, {}};
    queue_.emplace_back(id, std::move(work));
    while (jobs_.size() > 100) jobs_.erase(jobs_.begin());
  }
  changed_.notify_all();
  return id;
}

std::optional<JobState> JobRunner::Get(std::int64_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second;
}

std::optional<JobState> JobRunner::Wait(std::int64_t id) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] {
    auto it = jobs_.find(id);
    return it == jobs_.end() || it->second.state == "done" || it->second.state == "failed";
  });
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second;
}

void JobRunner::Update(std::int64_t id, const std::function<void(JobState&)>& change) {
  std::optional<JobState> copy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return;
    change(it->second);
    copy = it->second;
  }
  changed_.notify_all();
  if (on_change_) on_change_(*copy);
}

void JobRunner::Loop() {
  while (true) {
    std::pair<std::int64_t, Work> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    const std::int64_t id = job.first;
    Update(id, [](JobState& s) { s.state = "running"; });
    auto result = job.second([&](double progress, const std::string& stage) {
      Update(id, [&](JobState& s) {
        s.progress = progress;
        s.stage = stage;
      });
    });
    Update(id, [&](JobState& s) {
      if (result.ok()) {
        s.state = "done";
        s.progress = 1.0;
        s.stage = "done";
        s.result = *result;
      } else {
        s.state = "failed";
        s.error = result.status();
      }
    });
  }
}

}  // namespace autochair::server::api
