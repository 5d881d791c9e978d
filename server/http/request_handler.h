#pragma once

#include "server/http/http_types.h"

namespace autochair::server {

// Turns one HTTP request into one response. It knows nothing of sockets, so it is unit-tested
// and fuzzed directly; the session only moves bytes.
class RequestHandler {
 public:
  Response Handle(const Request& request) const;
};

}  // namespace autochair::server
