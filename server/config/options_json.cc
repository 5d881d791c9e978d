#include "server/config/options_json.h"

namespace autochair::server {

nav::Result<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() repeats the library's id; the byte offset is what a person needs.
    return nav::Status::Error("invalid_json",
                              source + ": not valid JSON near byte " + std::to_string(e.byte));
  }
}

}  // namespace autochair::server
