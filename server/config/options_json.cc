#include "server/config/options_json.h"

namespace autochair::server {

nav::Result<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() repeats the library's id; the byte offset is what a person needs.
    return nav::Status::Error("invalid_json",
                              source + ": not valid JSON near byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number too large for a double (1e999) is out_of_range, not a parse_error: without this
    // it escaped and ended the process. Only the library's id is cut from its message.
    const std::string what = e.what();
    const auto bracket = what.find("] ");
    return nav::Status::Error("invalid_json",
                              source + ": not valid JSON: " +
                                  (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

}  // namespace autochair::server
