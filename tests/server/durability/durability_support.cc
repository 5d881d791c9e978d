#include "tests/server/durability/durability_support.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <regex>
#include <thread>

#include "maps/map_server_io.h"

namespace autochair::durability {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Milliseconds left until `deadline`, at least 0.
int MsLeft(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() > 0 ? static_cast<int>(left.count()) : 0;
}

// The response in `raw` once it is complete: status, headers and the Content-Length body.
bool ParseResponse(const std::string& raw, HttpResponse& out) {
  const std::size_t end = raw.find("\r\n\r\n");
  if (end == std::string::npos) return false;
  const std::string head = raw.substr(0, end);
  if (head.compare(0, 5, "HTTP/") != 0) return false;
  const std::size_t sp = head.find(' ');
  if (sp == std::string::npos) return false;
  const int status = std::atoi(head.c_str() + sp + 1);
  std::size_t length = 0;
  bool has_length = false;
  std::size_t pos = head.find("\r\n");
  while (pos != std::string::npos && pos < head.size()) {
    const std::size_t next = head.find("\r\n", pos + 2);
    std::string line =
        head.substr(pos + 2, (next == std::string::npos ? head.size() : next) - pos - 2);
    for (std::size_t i = 0; i < line.size() && line[i] != ':'; ++i) {
      line[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(line[i])));
    }
    if (line.rfind("content-length:", 0) == 0) {
      length = std::strtoull(line.c_str() + 15, nullptr, 10);
      has_length = true;
    }
    pos = next;
  }
  // Every response of the server has a length; one without is not trusted as complete.
  if (!has_length || raw.size() - end - 4 < length) return false;
  out.status = status;
  out.body = raw.substr(end + 4, length);
  return true;
}

std::string Base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t b = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) b |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) b |= static_cast<std::uint8_t>(bytes[i + 2]);
    out += kAlphabet[(b >> 18) & 63];
    out += kAlphabet[(b >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(b >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[b & 63] : '=';
  }
  return out;
}

}  // namespace

std::string ServerBinary() { return std::string(AUTOCHAIR_BIN_DIR) + "/autochaird"; }

HttpResponse Http(int port, const std::string& method, const std::string& target,
                  const std::string& token, const std::string& body, double timeout_s) {
  HttpResponse out;
  const auto deadline =
      Clock::now() + std::chrono::microseconds(static_cast<long long>(timeout_s * 1e6));
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return out;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return out;
  }
  std::string request = method + " " + target +
                        " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                        "Content-Type: application/json\r\nContent-Length: " +
                        std::to_string(body.size()) + "\r\n";
  if (!token.empty()) request += "Authorization: Bearer " + token + "\r\n";
  request += "\r\n" + body;
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      ::close(fd);
      return out;
    }
    sent += static_cast<std::size_t>(n);
  }
  std::string raw;
  char buf[65536];
  while (!ParseResponse(raw, out)) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, MsLeft(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    raw.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

ServerProcess::~ServerProcess() {
  if (running()) Stop(SIGKILL);
}

nav::Status ServerProcess::Start(const Options& options, double timeout_s) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return nav::Status::Error("spawn", "pipe failed");
  std::vector<std::string> args = {ServerBinary(),  "--config", options.config_path,
                                   "--port",        "0",        "--data-dir",
                                   options.data_dir};
  if (!options.world.empty()) {
    args.push_back("--world");
    args.push_back(options.world);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Everything the child needs is prepared before fork: it only redirects and execs.
  const int log_fd = ::open(options.log_path.empty() ? "/dev/null" : options.log_path.c_str(),
                            O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const auto& e : options.env) env_strings.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid < 0) return nav::Status::Error("spawn", "fork failed");
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    if (log_fd >= 0) ::dup2(log_fd, STDERR_FILENO);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    if (options.ignore_sigxfsz) ::signal(SIGXFSZ, SIG_IGN);
    // A test that dies (a timeout) takes its server with it.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  if (log_fd >= 0) ::close(log_fd);
  pid_ = pid;
  stdout_fd_ = pipe_fds[0];
  const auto deadline =
      Clock::now() + std::chrono::microseconds(static_cast<long long>(timeout_s * 1e6));
  std::string text;
  static const std::regex kUrl("open http://localhost:(\\d+)");
  std::smatch m;
  char buf[4096];
  while (!std::regex_search(text, m, kUrl)) {
    pollfd p{stdout_fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, MsLeft(deadline));
    if (ready < 0 && errno == EINTR) continue;
    const ssize_t n = ready > 0 ? ::read(stdout_fd_, buf, sizeof buf) : 0;
    if (n <= 0) {
      const int status = Stop(SIGKILL);
      return nav::Status::Error(
          "spawn",
          "autochaird did not start (" +
              (ready == 0 ? std::string("timeout") : "wait status " + std::to_string(status)) +
              "); stdout: " + text + "; see " + options.log_path);
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  port_ = std::stoi(m[1].str());
  return nav::Status::Ok();
}

int ServerProcess::Stop(int signal) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, signal);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
  stdout_fd_ = -1;
  port_ = 0;
  return status;
}

nav::Result<std::string> CreateOperatorToken(const std::string& data_dir) {
  const std::string command = "'" + ServerBinary() +
                              "' token create --role operator --name durability --data-dir '" +
                              data_dir + "' 2>&1";
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return nav::Status::Error("spawn", "popen failed");
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (rc != 0 || out.rfind("ach_", 0) != 0) {
    return nav::Status::Error("token", "token create failed: " + out);
  }
  return out;
}

std::string WriteTestConfig(const std::string& path) {
  const nlohmann::json config = {
      {"server",
       {{"http", {{"bind_address", "127.0.0.1"}}},
        {"api", {{"rate_limit_per_s", 100000.0}, {"rate_limit_burst", 100000}}}}},
      {"log", {{"level", "warning"}}}};
  std::ofstream(path) << config.dump(2);
  return path;
}

nlohmann::json ImportBody(const std::string& name, const nav::Grid& grid, const std::string& note) {
  maps::MapServerMetadata meta;
  meta.image = name + ".pgm";
  meta.resolution = grid.resolution();
  meta.origin = grid.origin();
  const std::string pgm = maps::EncodePgm(maps::ImageFromGrid(grid, meta));
  return {{"name", name},
          {"yaml", maps::MapServerYaml(meta)},
          {"image_base64", Base64(pgm)},
          {"note", note}};
}

nav::Result<std::vector<std::int8_t>> CellsFromRawPgm(const std::string& pgm,
                                                      const nav::Grid& geometry) {
  auto image = maps::DecodePgm(pgm, "export");
  if (!image.ok()) return image.status();
  if (image->width != geometry.width() || image->height != geometry.height()) {
    return nav::Status::Error(
        "size", "export is " + std::to_string(image->width) + "x" + std::to_string(image->height));
  }
  maps::MapServerMetadata meta;
  meta.mode = maps::MapServerMode::kRaw;
  meta.resolution = geometry.resolution();
  meta.origin = geometry.origin();
  return maps::GridFromImage(*image, meta).cells();
}

std::uint64_t Checksum(const std::vector<std::int8_t>& cells) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::int8_t c : cells) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

HttpResponse WaitForJob(int port, const std::string& token, std::int64_t job, double timeout_s) {
  const auto start = Clock::now();
  while (SecondsSince(start) < timeout_s) {
    HttpResponse r = Http(port, "GET", "/api/v1/jobs/" + std::to_string(job), token);
    if (r.status == 0) return r;
    const auto j = r.Json();
    if (r.ok() && j.is_object()) {
      const std::string state = j.value("state", "");
      if (state == "done" || state == "failed") return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return {};
}

}  // namespace autochair::durability
