#include "nav/slam/carmen_log.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <numbers>

namespace autochair::nav::slam {
namespace {

// The old FLASER format: a SICK LMS sweeping 180 degrees in n beams, beam i at
// -90 deg + i * 180 deg / n (for n = 180: -90 deg .. 89 deg in 1 deg steps). The logs carry no
// angles; the shared corrected logs decide: matching each Intel and ACES scan against a map
// built from its predecessors at their corrected poses, this convention leaves no lateral bias
// (mean correction < 1 mm), while beams at the sectors' centres (-89.5 deg ..) leave 8 mm of
// sideways bias on Intel and 6 mm on ACES, the signature of a 0.5 deg rotated scan.
constexpr double kFieldOfView = std::numbers::pi;
constexpr int kMaxBeams = 10000;  // a guard against absurd counts, not a sensor limit

Status LineError(const std::string& source, int line, const std::string& what) {
  return Status::Error("bad_log", source + ":" + std::to_string(line) + ": " + what);
}

// Splits a line on blanks and tabs.
std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool ToDouble(std::string_view token, double& value) {
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

Result<CarmenScan> ParseFlaser(const std::vector<std::string_view>& tok, const std::string& source,
                               int line) {
  int n = 0;
  {
    const char* end = tok[1].data() + tok[1].size();
    auto [ptr, ec] = std::from_chars(tok[1].data(), end, n);
    if (ec != std::errc() || ptr != end || n < 1 || n > kMaxBeams) {
      return LineError(source, line,
                       "FLASER: beam count '" + std::string(tok[1]) + "' is not in 1.." +
                           std::to_string(kMaxBeams));
    }
  }
  // "FLASER n", n ranges, six pose numbers and the timestamp; host and logger time optional.
  const std::size_t needed = 2 + static_cast<std::size_t>(n) + 7;
  if (tok.size() < needed) {
    return LineError(source, line,
                     "FLASER: " + std::to_string(n) + " beams need at least " +
                         std::to_string(needed) + " fields, the line has " +
                         std::to_string(tok.size()));
  }
  CarmenScan out;
  out.line = line;
  out.scan.angle_increment = kFieldOfView / n;
  out.scan.angle_min = -0.5 * kFieldOfView;
  out.scan.ranges.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double r = 0;
    if (!ToDouble(tok[2 + i], r) || r < 0) {
      return LineError(source, line,
                       "FLASER: range " + std::to_string(i + 1) + " '" + std::string(tok[2 + i]) +
                           "' is not a non-negative number");
    }
    out.scan.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  static constexpr const char* kNames[] = {"x",      "y",          "theta",        "odom_x",
                                           "odom_y", "odom_theta", "ipc_timestamp"};
  double v[7];
  for (int k = 0; k < 7; ++k) {
    const std::string_view t = tok[2 + static_cast<std::size_t>(n) + k];
    if (!ToDouble(t, v[k])) {
      return LineError(
          source, line,
          std::string("FLASER: ") + kNames[k] + " '" + std::string(t) + "' is not a number");
    }
  }
  out.pose = Pose2(v[0], v[1], v[2]);
  out.odom_pose = Pose2(v[3], v[4], v[5]);
  out.scan.stamp_s = v[6];
  return out;
}

}  // namespace

bool IsGzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

Result<std::string> Gunzip(std::string_view bytes, const std::string& source) {
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) {
    return Status::Error("bad_log", source + ": cannot start gzip decoding");
  }
  std::string out;
  out.reserve(bytes.size() * 4);
  char buffer[1 << 16];
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  int rc = Z_OK;
  while (true) {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buffer, sizeof buffer - z.avail_out);
    if (rc == Z_STREAM_END) {
      if (z.avail_in == 0) break;
      inflateReset(&z);  // another gzip member follows
      continue;
    }
    if (rc != Z_OK) break;
    if (z.avail_in == 0 && z.avail_out != 0) {
      rc = Z_BUF_ERROR;  // the input ended inside a member
      break;
    }
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) {
    return Status::Error("bad_log", source + ": corrupt or truncated gzip data" +
                                        (z.msg ? std::string(" (") + z.msg + ")" : std::string()));
  }
  return out;
}

Result<CarmenLog> ParseCarmenText(std::string_view text, const std::string& source) {
  CarmenLog log;
  log.source = source;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (line.rfind("FLASER", 0) != 0) continue;
    const std::vector<std::string_view> tok = Tokens(line);
    if (tok[0] != "FLASER") continue;  // e.g. "FLASERX": another message
    if (tok.size() < 2) return LineError(source, line_number, "FLASER: no beam count");
    auto scan = ParseFlaser(tok, source, line_number);
    if (!scan.ok()) return scan.status();
    log.scans.push_back(std::move(scan).value());
  }
  if (log.scans.empty()) return Status::Error("bad_log", source + ": no FLASER message");
  return log;
}

Result<CarmenLog> ParseCarmenLog(std::string_view bytes, const std::string& source) {
  if (!IsGzip(bytes)) return ParseCarmenText(bytes, source);
  auto text = Gunzip(bytes, source);
  if (!text.ok()) return text.status();
  return ParseCarmenText(*text, source);
}

}  // namespace autochair::nav::slam
