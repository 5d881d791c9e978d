#include "server/app/service_notifier.h"

#include <systemd/sd-daemon.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "nav/core/log.h"

namespace autochair::server {

ServiceNotifier::ServiceNotifier(Clock::duration max_tick_gap) : max_tick_gap_(max_tick_gap) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && socket[0] != '\0';
  if (!enabled_) return;
  // > 0 when WATCHDOG_USEC is set and WATCHDOG_PID is absent or names this process.
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_timeout_ =
        std::chrono::duration_cast<Clock::duration>(std::chrono::microseconds(usec));
    if (watchdog_timeout_ < 2 * max_tick_gap_) {
      LOG_WARNING("systemd") << "watchdog timeout "
                             << std::chrono::duration<double>(watchdog_timeout_).count()
                             << " s is shorter than two late-tick limits ("
                             << std::chrono::duration<double>(2 * max_tick_gap_).count()
                             << " s): raise WatchdogSec or the control rate";
    }
  }
}

bool ServiceNotifier::Send(const char* message) {
  if (!enabled_) return false;
  const int r = sd_notify(0, message);
  if (r > 0) return true;
  if (!send_failed_.exchange(true)) {
    LOG_WARNING("systemd") << "sd_notify failed: "
                           << (r < 0 ? std::strerror(-r) : "NOTIFY_SOCKET not usable");
  }
  return false;
}

void ServiceNotifier::Ready(std::string_view status) {
  if (!enabled_) return;
  const std::string message = "READY=1\nSTATUS=" + std::string(status);
  if (!Send(message.c_str())) return;
  if (watchdog_timeout_.count() == 0) {
    LOG_INFO("systemd") << "ready (no watchdog)";
  } else {
    LOG_INFO("systemd")
        << "ready, watchdog "
        << std::chrono::duration_cast<std::chrono::milliseconds>(watchdog_timeout_).count()
        << " ms";
  }
}

bool ServiceNotifier::OnTick(Clock::time_point now) {
  if (watchdog_timeout_.count() == 0 || stopping_.load(std::memory_order_relaxed)) return false;
  const bool on_time = !have_previous_tick_ || now - previous_tick_ <= max_tick_gap_;
  const Clock::duration gap = have_previous_tick_ ? now - previous_tick_ : Clock::duration{0};
  have_previous_tick_ = true;
  previous_tick_ = now;
  if (!on_time) {
    ++late_ticks_;
    if (!late_) {
      late_ = true;
      const auto gap_ms = std::chrono::duration_cast<std::chrono::milliseconds>(gap).count();
      LOG_WARNING("systemd")
          << "control tick late (" << gap_ms << " ms after the previous one, "
          << "limit "
          << std::chrono::duration_cast<std::chrono::milliseconds>(max_tick_gap_).count()
          << " ms): watchdog pings withheld while ticks are late";
      Send(("STATUS=control loop late: tick " + std::to_string(gap_ms) + " ms after the previous")
               .c_str());
    }
    return false;
  }
  if (late_) {
    late_ = false;
    LOG_INFO("systemd") << "control ticks on time again: watchdog pings resumed";
    Send("STATUS=control loop on time");
  }
  if (have_ping_ && now - last_ping_ < ping_spacing()) return false;
  if (!Send("WATCHDOG=1")) return false;
  have_ping_ = true;
  last_ping_ = now;
  ++pings_sent_;
  return true;
}

void ServiceNotifier::Stopping() {
  if (stopping_.exchange(true)) return;
  Send("STOPPING=1\nSTATUS=stopping");
}

}  // namespace autochair::server
