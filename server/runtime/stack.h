#pragma once

#include <memory>

#include "nav/core/status.h"
#include "server/config/config.h"
#include "server/runtime/devices.h"
#include "server/runtime/runtime.h"

namespace autochair::server {

// Opens the configured devices and adds the stack's stages to the runtime in the order they
// run each tick. The one place that knows the whole pipeline. `start_time` is the clock's time
// now (the simulation starts there). Returns the devices, which live as long as the stages.
nav::Result<std::shared_ptr<Devices>> BuildStack(const Config& config, Runtime& runtime,
                                                 nav::Time start_time);

}  // namespace autochair::server
