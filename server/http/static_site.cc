#include "server/http/static_site.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nav/core/log.h"

namespace autochair::server {
namespace {

namespace fs = std::filesystem;

// Connections go to this server only (REST and its WebSocket); canvases draw blob: images.
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; img-src 'self' blob: data:; connect-src 'self'; "
    "style-src 'self'; script-src 'self'; object-src 'none'; base-uri 'none'; "
    "frame-ancestors 'none'";

std::string Etag(const std::string& body) {
  // FNV-1a, 64 bit: an ETag only needs to change with the content.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[20];
  std::snprintf(out, sizeof(out), "\"%016llx\"", static_cast<unsigned long long>(h));
  return out;
}

bool Hidden(const fs::path& relative) {
  for (const auto& part : relative) {
    if (!part.empty() && part.string().front() == '.') return true;
  }
  return false;
}

// "/a/b%20c.js?x" -> "/a/b c.js"; nullopt for anything that is not a plain absolute path.
std::optional<std::string> DecodePath(std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  if (target.empty() || target.front() != '/') return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < target.size(); ++i) {
    char c = target[i];
    if (c == '%') {
      if (i + 2 >= target.size()) return std::nullopt;
      const std::string hex(target.substr(i + 1, 2));
      char* end = nullptr;
      const long v = std::strtol(hex.c_str(), &end, 16);
      if (hex.size() != 2 || end != hex.c_str() + 2) return std::nullopt;
      c = static_cast<char>(v);
      i += 2;
    }
    if (c == '\0' || c == '\\') return std::nullopt;
    out += c;
  }
  return out;
}

}  // namespace

std::string ContentTypeFor(std::string_view name) {
  static const std::map<std::string, std::string, std::less<>> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".webmanifest", "application/manifest+json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".woff2", "font/woff2"},
      {".txt", "text/plain; charset=utf-8"},
      {".md", "text/plain; charset=utf-8"}};
  const std::size_t dot = name.rfind('.');
  const std::size_t slash = name.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) {
    return "application/octet-stream";
  }
  auto it = types.find(name.substr(dot));
  return it == types.end() ? "application/octet-stream" : it->second;
}

nav::Result<StaticSite> StaticSite::Load(const std::string& root, std::size_t max_bytes) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    return nav::Status::Error("not_found", "web app folder '" + root + "' does not exist");
  }
  StaticSite site;
  site.root_ = root;
  std::size_t total = 0;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const fs::path relative = it->path().lexically_relative(root);
    if (Hidden(relative)) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    File file;
    file.body = bytes.str();
    total += file.body.size();
    if (total > max_bytes) {
      return nav::Status::Error("invalid_argument",
                                "web app folder '" + root + "' is larger than the limit");
    }
    const std::string url = "/" + relative.generic_string();
    file.content_type = ContentTypeFor(url);
    file.etag = Etag(file.body);
    site.files_[url] = std::move(file);
  }
  if (ec) return nav::Status::Error("storage_error", "cannot read '" + root + "': " + ec.message());
  return site;
}

std::optional<Response> StaticSite::Serve(const Request& request) const {
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    return std::nullopt;
  }
  auto path = DecodePath({request.target().data(), request.target().size()});
  if (!path) return std::nullopt;
  if (path->back() == '/') *path += "index.html";
  auto it = files_.find(*path);
  if (it == files_.end()) return std::nullopt;
  const File& file = it->second;

  const bool fresh = request[http::field::if_none_match] == file.etag;
  Response res{fresh ? http::status::not_modified : http::status::ok, request.version()};
  res.set(http::field::server, "autochaird");
  res.set(http::field::content_type, file.content_type);
  res.set(http::field::etag, file.etag);
  res.set(http::field::cache_control, "no-cache");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Referrer-Policy", "no-referrer");
  res.set("Content-Security-Policy", kContentSecurityPolicy);
  res.keep_alive(request.keep_alive());
  if (fresh) return res;
  if (request.method() == http::verb::head) {
    res.content_length(file.body.size());
    return res;
  }
  res.body() = file.body;
  res.prepare_payload();
  return res;
}

std::string FindWebDir(const std::string& configured, const std::string& exe_path) {
  if (!configured.empty()) return configured;
  std::error_code ec;
  // canonical() resolves /proc/self/exe and any symlink to the binary.
  fs::path exe = fs::canonical(exe_path, ec);
  if (ec) exe = exe_path;
  const fs::path exe_dir = exe.parent_path();
  for (const fs::path& candidate : {fs::path("web"), exe_dir / ".." / "share" / "autochair" / "web",
                                    exe_dir / ".." / ".." / "web"}) {
    if (fs::is_directory(candidate, ec) && fs::exists(candidate / "index.html", ec)) {
      return candidate.lexically_normal().string();
    }
  }
  return "";
}

std::optional<StaticSite> LoadWebApp(const std::string& configured) {
  const std::string dir = FindWebDir(configured, "/proc/self/exe");
  if (dir.empty()) {
    LOG_WARNING("http") << "web app not served: no web/ folder found (set server.web_dir)";
    return std::nullopt;
  }
  auto site = StaticSite::Load(dir);
  if (!site.ok()) {
    LOG_WARNING("http") << "web app not served: " << site.status().message();
    return std::nullopt;
  }
  LOG_INFO("http") << "web app: " << site->files() << " files from " << dir;
  return std::move(site).value();
}

Response StaticSiteHandler::Handle(const Request& request, const ClientInfo& client) const {
  if (site_) {
    if (auto res = site_->Serve(request)) return std::move(*res);
  }
  return next_.Handle(request, client);
}

}  // namespace autochair::server
