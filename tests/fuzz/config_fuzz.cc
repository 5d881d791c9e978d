// Fuzzes the config parser (server/config/config.h ParseConfig): the JSON file a technician
// edits on the chair. A config that parses must print (ConfigToJson, autochaird
// --print-config) as JSON that parses back to the same config.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "server/config/config.h"

namespace server = autochair::server;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto config = server::ParseConfig(text, "fuzz.json");
  if (!config.ok()) return 0;
  const std::string printed = server::ConfigToJson(*config);
  auto again = server::ParseConfig(printed, "printed");
  if (!again.ok()) std::abort();
  if (server::ConfigToJson(*again) != printed) std::abort();
  return 0;
}
