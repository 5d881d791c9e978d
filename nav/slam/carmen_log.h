#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/core/status.h"
#include "nav/slam/range_scan.h"

namespace autochair::nav::slam {

// One FLASER message of a CARMEN log:
//   FLASER n r1 .. rn x y theta odom_x odom_y odom_theta ipc_timestamp [ipc_hostname logger_ts]
// The old front-laser format carries no angles: its n beams span 180 degrees, beam i at
// -90 deg + i * 180 deg / n (see carmen_log.cc for the evidence).
struct CarmenScan {
  RangeScan scan;   // stamp_s = ipc_timestamp
  Pose2 pose;       // x y theta: the robot's pose in the log's world frame (corrected logs: truth)
  Pose2 odom_pose;  // odom_x odom_y odom_theta: the robot's raw odometry pose
  int line = 0;     // 1-based line of the message in the log
};

struct CarmenLog {
  std::string source;  // the name errors and reports use (usually the file path)
  std::vector<CarmenScan> scans;
};

// A whole log given as its bytes: gzip-compressed (recognised by the gzip magic) or plain text.
// Messages other than FLASER (ODOM, PARAM, NEFF, comments, ...) are skipped. A malformed
// FLASER line, corrupt gzip data or a log without scans is an error ("bad_log") naming
// `source` and the line. Reading the bytes from disk is the caller's job: nav/ opens no files.
Result<CarmenLog> ParseCarmenLog(std::string_view bytes, const std::string& source);

// The same for text already decompressed.
Result<CarmenLog> ParseCarmenText(std::string_view text, const std::string& source);

// True when the bytes start with the gzip magic (1f 8b).
bool IsGzip(std::string_view bytes);
// Decompresses gzip data (several concatenated members included).
Result<std::string> Gunzip(std::string_view bytes, const std::string& source);

}  // namespace autochair::nav::slam
