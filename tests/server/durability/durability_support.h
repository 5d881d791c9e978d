#pragma once

// The real autochaird as a child process, and a small HTTP client for it: what the durability
// tests need to start the server on a data folder, kill it at any moment and look at what it
// left on disk.

#include <sys/types.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "nav/core/grid.h"
#include "nav/core/status.h"

namespace autochair::durability {

// The built server binary (build/bin/autochaird).
std::string ServerBinary();

// One HTTP exchange. status 0: no complete response (refused, reset, cut short, timed out):
// the request may or may not have taken effect, and nothing was acknowledged.
struct HttpResponse {
  int status = 0;
  std::string body;
  nlohmann::json Json() const { return nlohmann::json::parse(body, nullptr, false); }
  bool ok() const { return status >= 200 && status < 300; }
};

// One request on a fresh loopback connection. A response counts only when its headers and its
// whole Content-Length body arrived.
HttpResponse Http(int port, const std::string& method, const std::string& target,
                  const std::string& token, const std::string& body = "", double timeout_s = 10.0);

// autochaird on the simulated chair, started by fork/exec.
class ServerProcess {
 public:
  struct Options {
    std::string data_dir;
    std::string config_path;       // JSON config (rate limits, log level)
    std::string world;             // --world
    std::string log_path;          // stderr is appended here
    std::vector<std::string> env;  // extra KEY=VALUE for the child
    bool ignore_sigxfsz = false;   // for tests that lower its RLIMIT_FSIZE
  };
  ServerProcess() = default;
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Starts and waits (up to timeout_s) until it prints the URL it listens on.
  nav::Status Start(const Options& options, double timeout_s = 20.0);
  // Sends `signal` and reaps the child; returns its wait status.
  int Stop(int signal);
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  int port() const { return port_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  int stdout_fd_ = -1;
};

// Creates an operator token in a data folder with `autochaird token create` (before the first
// start, so the server prints none).
nav::Result<std::string> CreateOperatorToken(const std::string& data_dir);

// A config for tests: loopback only, no rate limit in the way, warnings only.
std::string WriteTestConfig(const std::string& path);

// Body of POST /api/v1/maps/import for `grid` (a trinary PGM, so the stored grid is `grid`
// exactly when its cells are -1, 0 or 100).
nlohmann::json ImportBody(const std::string& name, const nav::Grid& grid, const std::string& note);

// The cells of an export of map.pgm?mode=raw (bottom row first), or an error.
nav::Result<std::vector<std::int8_t>> CellsFromRawPgm(const std::string& pgm,
                                                      const nav::Grid& geometry);

// FNV-1a over cells: the content checksum the tests compare.
std::uint64_t Checksum(const std::vector<std::int8_t>& cells);

// Polls GET /api/v1/jobs/{job} until it is done or failed; the job JSON, or status 0 when the
// server went away.
HttpResponse WaitForJob(int port, const std::string& token, std::int64_t job,
                        double timeout_s = 20.0);

}  // namespace autochair::durability
