#pragma once

#include "nav/core/status.h"
#include "server/config/config.h"
#include "server/runtime/runtime.h"

namespace autochair::server {

// Adds the stack's stages to the runtime in the order they run each tick, as the config asks
// (simulated or real devices). The one place that knows the whole pipeline.
nav::Status BuildStack(const Config& config, Runtime& runtime);

}  // namespace autochair::server
