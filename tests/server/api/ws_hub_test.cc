// The WebSocket hub without clients: its own thread turns snapshots (and early samples, for
// status and pose) into topic frames, and shutting it down stops that thread for good.
#include "server/api/ws_hub.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace autochair::server::api {
namespace {

std::shared_ptr<const Snapshot> SnapshotAtTick(std::int64_t tick, std::string mode = "") {
  auto snap = std::make_shared<Snapshot>();
  snap->state.tick = tick;
  if (!mode.empty()) snap->state.mode = mode;
  // A new path each tick: the path topic shows which end-of-tick snapshot was broadcast last.
  snap->state.nav.path = std::make_shared<const std::vector<nav::Pose2>>();
  return snap;
}

// The status frame the hub keeps for new subscribers, waiting (at most 10 s) for `want` to
// hold: the broadcast runs on the hub's thread.
std::string LatestStatus(const WsHub& hub, const std::function<bool(const std::string&)>& want,
                         const std::string& topic = "status") {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::string data;
  while (std::chrono::steady_clock::now() < give_up) {
    auto frames = hub.Latest(topic);
    data = frames.empty() ? "" : *frames.front().data;
    if (want(data)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return data;
}

TEST(WsHubTest, BroadcastsOnItsOwnThreadAndStopsAtCloseAll) {
  MetricsRegistry metrics;
  auto hub = std::make_shared<WsHub>(ApiOptions{}, metrics, ThreadPriority{});
  hub->Publish(SnapshotAtTick(7));
  const std::string first = LatestStatus(*hub, [](const std::string& s) { return !s.empty(); });
  ASSERT_FALSE(first.empty()) << "no status frame from the hub's thread";
  const auto status = nlohmann::json::parse(first);
  EXPECT_EQ(status["topic"], "status");
  EXPECT_EQ(status["msg"]["tick"], 7);
  ASSERT_EQ(hub->Latest("pose").size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(*hub->Latest("pose").front().data)["msg"]["tick"], 7);

  hub->CloseAll();
  EXPECT_EQ(hub->clients(), 0);
  hub->Publish(SnapshotAtTick(8));  // dropped: the hub has stopped
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(*hub->Latest("status").front().data, first);
  hub.reset();  // joins nothing twice, leaves nothing running
}

// The newest message of `topic` once the hub has broadcast tick `tick`'s path (the end-of-tick
// snapshot): the strand runs a tick's sample and snapshot in order, so both are done then.
nlohmann::json AfterTick(const WsHub& hub, std::int64_t tick, const std::string& topic) {
  const std::string path = LatestStatus(
      hub,
      [&](const std::string& s) {
        return !s.empty() && nlohmann::json::parse(s)["msg"]["tick"] == tick;
      },
      "path");
  EXPECT_FALSE(path.empty()) << "tick " << tick << " was not broadcast";
  const auto frames = hub.Latest(topic);
  return frames.empty() ? nlohmann::json() : nlohmann::json::parse(*frames.front().data);
}

TEST(WsHubTest, StatusAndPoseComeFromTheEarlySampleOncePerTick) {
  MetricsRegistry metrics;
  auto hub = std::make_shared<WsHub>(ApiOptions{}, metrics, ThreadPriority{});
  hub->PublishSample(SnapshotAtTick(7, "sample"), 1.5);
  hub->Publish(SnapshotAtTick(7, "end"));
  auto status = AfterTick(*hub, 7, "status");
  EXPECT_EQ(status["msg"]["mode"], "sample");
  EXPECT_EQ(status["msg"]["tick"], 7);
  EXPECT_EQ(status["msg"]["loop"]["sample_ms"], 1.5);
  EXPECT_EQ(AfterTick(*hub, 7, "pose")["msg"]["tick"], 7);

  // A tick without a sample: its snapshot sends status and pose (no sample_ms).
  hub->Publish(SnapshotAtTick(8, "end"));
  status = AfterTick(*hub, 8, "status");
  EXPECT_EQ(status["msg"]["mode"], "end");
  EXPECT_EQ(status["msg"]["tick"], 8);
  EXPECT_FALSE(status["msg"]["loop"].contains("sample_ms"));

  // A snapshot older than the newest sample (it waited) never sends an older status.
  hub->PublishSample(SnapshotAtTick(10, "sample"), 1.0);
  hub->Publish(SnapshotAtTick(9, "end"));
  status = AfterTick(*hub, 9, "status");
  EXPECT_EQ(status["msg"]["tick"], 10);
  EXPECT_EQ(status["msg"]["mode"], "sample");
  hub->CloseAll();
}

}  // namespace
}  // namespace autochair::server::api
