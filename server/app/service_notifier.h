#pragma once

#include <atomic>
#include <chrono>
#include <string_view>

namespace autochair::server {

// Tells systemd how the service is doing (sd_notify(3)) when it runs as a Type=notify unit
// (deploy/systemd/autochaird.service): READY=1 once the server listens and the control loop
// runs, WATCHDOG=1 from the control loop while its ticks come on time, STOPPING=1 at shutdown.
// A stalled or persistently late loop therefore stops the pings, and systemd kills and restarts
// the service after WatchdogSec. Outside systemd (NOTIFY_SOCKET unset) nothing is ever sent.
//
// The environment (NOTIFY_SOCKET, WATCHDOG_USEC, WATCHDOG_PID) is read once, at construction.
// OnTick() is called from the tick thread only; Ready() and Stopping() from any thread.
class ServiceNotifier {
 public:
  using Clock = std::chrono::steady_clock;

  // `max_tick_gap`: a tick that ends more than this after the previous one is late and sends
  // no ping (autochaird uses two control periods: one slow tick is not yet late).
  explicit ServiceNotifier(Clock::duration max_tick_gap);
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;

  // NOTIFY_SOCKET is set: a service manager listens.
  bool enabled() const { return enabled_; }
  // The watchdog timeout systemd set for this process (WATCHDOG_USEC, when WATCHDOG_PID is
  // absent or this process); zero when there is no watchdog.
  Clock::duration watchdog_timeout() const { return watchdog_timeout_; }
  // Pings are at least this far apart: a quarter of the timeout, so three may be lost or
  // delayed before systemd acts.
  Clock::duration ping_spacing() const { return watchdog_timeout_ / 4; }

  // READY=1 with a STATUS= line for `systemctl status` (e.g. "listening on 0.0.0.0:8080").
  void Ready(std::string_view status);
  // After every control tick, with the time it ended. Sends WATCHDOG=1 when the tick is on
  // time and the last ping is at least ping_spacing() old; returns whether it sent one.
  // A late tick sends none (and a STATUS= line saying so, once per late spell).
  bool OnTick(Clock::time_point now);
  // STOPPING=1; later ticks send nothing.
  void Stopping();

  long pings_sent() const { return pings_sent_; }
  long late_ticks() const { return late_ticks_; }

 private:
  // sd_notify(); logs the first failure only (a full or gone socket must not flood the log).
  bool Send(const char* message);

  bool enabled_ = false;
  Clock::duration watchdog_timeout_{0};
  Clock::duration max_tick_gap_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> send_failed_{false};
  // Tick thread only.
  bool have_previous_tick_ = false;
  Clock::time_point previous_tick_;
  bool have_ping_ = false;
  Clock::time_point last_ping_;
  bool late_ = false;
  long pings_sent_ = 0;
  long late_ticks_ = 0;
};

}  // namespace autochair::server
