#include "server/app/service_notifier.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace autochair::server {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using namespace std::chrono_literals;
using Clock = ServiceNotifier::Clock;

// Plays systemd: a unix datagram socket the notifier's NOTIFY_SOCKET points at.
class ServiceNotifierTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir_template[] = "/tmp/notify_test_XXXXXX";
    ASSERT_NE(mkdtemp(dir_template), nullptr);
    dir_ = dir_template;
    path_ = dir_ + "/notify";
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(fd_, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    ASSERT_LT(path_.size(), sizeof(addr.sun_path));
    std::strcpy(addr.sun_path, path_.c_str());
    ASSERT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
  void TearDown() override {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
    if (fd_ >= 0) close(fd_);
    unlink(path_.c_str());
    rmdir(dir_.c_str());
  }

  // As systemd starts a Type=notify unit with WatchdogSec=2.
  void UnderSystemd(const char* watchdog_usec = "2000000") {
    setenv("NOTIFY_SOCKET", path_.c_str(), 1);
    if (watchdog_usec) setenv("WATCHDOG_USEC", watchdog_usec, 1);
  }

  // Every datagram received so far (sd_notify sends synchronously: nothing is in flight).
  std::vector<std::string> Received() {
    std::vector<std::string> out;
    char buf[4096];
    while (true) {
      const ssize_t n = recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) break;
      out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

  std::string dir_, path_;
  int fd_ = -1;
  const Clock::time_point t0_ = Clock::time_point() + 1000s;
};

TEST_F(ServiceNotifierTest, OutsideSystemdSendsNothing) {
  setenv("WATCHDOG_USEC", "2000000", 1);  // a stray watchdog setting alone changes nothing
  ServiceNotifier notifier(200ms);
  EXPECT_FALSE(notifier.enabled());
  EXPECT_EQ(notifier.watchdog_timeout(), Clock::duration{0});
  notifier.Ready("listening");
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(notifier.OnTick(t0_ + i * 100ms));
  notifier.Stopping();
  EXPECT_THAT(Received(), IsEmpty());
  EXPECT_EQ(notifier.pings_sent(), 0);
}

TEST_F(ServiceNotifierTest, ReadyCarriesTheStatus) {
  UnderSystemd();
  ServiceNotifier notifier(200ms);
  EXPECT_TRUE(notifier.enabled());
  EXPECT_EQ(notifier.watchdog_timeout(), 2s);
  notifier.Ready("listening on 127.0.0.1:8080");
  EXPECT_THAT(Received(), ElementsAre("READY=1\nSTATUS=listening on 127.0.0.1:8080"));
}

TEST_F(ServiceNotifierTest, OnTimeTicksPingAQuarterOfTheTimeoutApart) {
  UnderSystemd();
  ServiceNotifier notifier(200ms);
  ASSERT_EQ(notifier.ping_spacing(), 500ms);
  // 10 Hz ticks for 2 s: pings at 0, 0.5, 1.0 and 1.5 s.
  std::vector<int> pinged_at_ms;
  for (int i = 0; i < 20; ++i) {
    if (notifier.OnTick(t0_ + i * 100ms)) pinged_at_ms.push_back(i * 100);
  }
  EXPECT_THAT(pinged_at_ms, ElementsAre(0, 500, 1000, 1500));
  EXPECT_THAT(Received(), ElementsAre("WATCHDOG=1", "WATCHDOG=1", "WATCHDOG=1", "WATCHDOG=1"));
  EXPECT_EQ(notifier.pings_sent(), 4);
  EXPECT_EQ(notifier.late_ticks(), 0);
}

TEST_F(ServiceNotifierTest, LateTicksWithholdThePing) {
  UnderSystemd();
  ServiceNotifier notifier(200ms);
  ASSERT_TRUE(notifier.OnTick(t0_));
  ASSERT_THAT(Received(), ElementsAre("WATCHDOG=1"));
  // The loop stalls for a second, then runs 300 ms apart: every tick is late, no pings, so
  // systemd's 2 s timeout runs out. One status line says why.
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(notifier.OnTick(t0_ + 1s + i * 300ms));
  const std::vector<std::string> late = Received();
  ASSERT_EQ(late.size(), 1u);
  EXPECT_THAT(late[0], HasSubstr("STATUS=control loop late"));
  EXPECT_THAT(late[0], Not(HasSubstr("WATCHDOG")));
  EXPECT_EQ(notifier.late_ticks(), 10);
  // On time again: the next tick pings at once.
  const Clock::time_point resumed = t0_ + 1s + 9 * 300ms + 100ms;
  EXPECT_TRUE(notifier.OnTick(resumed));
  EXPECT_THAT(Received(), ElementsAre("STATUS=control loop on time", "WATCHDOG=1"));
}

TEST_F(ServiceNotifierTest, OneSlowTickWithinTheLimitStillPings) {
  UnderSystemd();
  ServiceNotifier notifier(200ms);
  ASSERT_TRUE(notifier.OnTick(t0_));
  // 180 ms after the previous tick: slow but on time (and too soon after the ping to send).
  EXPECT_FALSE(notifier.OnTick(t0_ + 180ms));
  for (int i = 1; i <= 3; ++i) EXPECT_FALSE(notifier.OnTick(t0_ + 180ms + i * 100ms));
  EXPECT_TRUE(notifier.OnTick(t0_ + 580ms));
  EXPECT_EQ(notifier.late_ticks(), 0);
}

TEST_F(ServiceNotifierTest, NoWatchdogNoPings) {
  UnderSystemd(nullptr);
  ServiceNotifier notifier(200ms);
  EXPECT_TRUE(notifier.enabled());
  EXPECT_EQ(notifier.watchdog_timeout(), Clock::duration{0});
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(notifier.OnTick(t0_ + i * 100ms));
  EXPECT_THAT(Received(), IsEmpty());
}

TEST_F(ServiceNotifierTest, AWatchdogMeantForAnotherProcessIsIgnored) {
  UnderSystemd();
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  ServiceNotifier notifier(200ms);
  EXPECT_EQ(notifier.watchdog_timeout(), Clock::duration{0});
  EXPECT_FALSE(notifier.OnTick(t0_));
  EXPECT_THAT(Received(), IsEmpty());
}

TEST_F(ServiceNotifierTest, StoppingEndsThePings) {
  UnderSystemd();
  ServiceNotifier notifier(200ms);
  notifier.Ready("up");
  ASSERT_TRUE(notifier.OnTick(t0_));
  notifier.Stopping();
  notifier.Stopping();  // once only
  EXPECT_FALSE(notifier.OnTick(t0_ + 1s));
  EXPECT_THAT(Received(),
              ElementsAre("READY=1\nSTATUS=up", "WATCHDOG=1", "STOPPING=1\nSTATUS=stopping"));
}

TEST_F(ServiceNotifierTest, AGoneSocketIsNotFatal) {
  UnderSystemd();
  ServiceNotifier notifier(200ms);
  close(fd_);
  fd_ = -1;
  unlink(path_.c_str());
  notifier.Ready("up");
  EXPECT_FALSE(notifier.OnTick(t0_));
  EXPECT_EQ(notifier.pings_sent(), 0);
}

}  // namespace
}  // namespace autochair::server
