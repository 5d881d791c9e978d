#include "server/runtime/thread_priority.h"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace autochair::server {

nav::Status SetThreadPriority(const ThreadPriority& priority) {
  std::string refused;
  if (priority.realtime > 0) {
    sched_param param{};
    param.sched_priority = priority.realtime;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err == 0) return nav::Status::Ok();
    refused = "real-time priority " + std::to_string(priority.realtime) + " refused (" +
              std::strerror(err) + "); ";
  } else {
    // Back to an ordinary thread (a real-time one may have created this one).
    sched_param param{};
    (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  }
  // PRIO_PROCESS with a thread id sets that one thread (the Linux per-thread nice).
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  if (setpriority(PRIO_PROCESS, tid, priority.nice) != 0) {
    return nav::Status::Error("permission_denied", refused + "nice " +
                                                       std::to_string(priority.nice) +
                                                       " refused (" + std::strerror(errno) + ")");
  }
  if (!refused.empty()) {
    return nav::Status::Error("permission_denied",
                              refused + "running at nice " + std::to_string(priority.nice));
  }
  return nav::Status::Ok();
}

}  // namespace autochair::server
