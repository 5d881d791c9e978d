#pragma once

#include <string>
#include <variant>

namespace autochair::server {

// Commands from the server threads into the stack, applied at the start of the next tick.
// Later modules add their own alternatives (goals, map edits, mode changes, ...).

// Latches the e-stop: the drive output is zero until a ResumeCommand.
struct StopCommand {
  std::string reason;  // shown to the rider, e.g. "STOP pressed on the tablet"
  std::string source;  // who asked (account name or subsystem)
};

// Releases a latched e-stop.
struct ResumeCommand {
  std::string source;
};

using Command = std::variant<StopCommand, ResumeCommand>;

}  // namespace autochair::server
