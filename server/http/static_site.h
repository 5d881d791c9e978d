#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "nav/core/status.h"
#include "server/http/request_handler.h"

namespace autochair::server {

// The browser app (web/) served as static files. Every regular file under the root is read
// into memory once at start, so a request can only ever name a file that was listed then:
// no path from a request reaches the file system (no traversal, no symlink escapes, no races).
// Dot files and folders are skipped. Responses carry a strong ETag and "no-cache" (the module
// names are not content-hashed, so the browser revalidates; a 304 is cheap), nosniff and a
// same-origin Content-Security-Policy.
class StaticSite {
 public:
  struct File {
    std::string body;
    std::string content_type;
    std::string etag;  // quoted, e.g. "\"9f86d081884c7d65\""
  };

  // Reads the tree at `root`; not_found when it is not a folder, invalid_argument when it
  // holds more than `max_bytes` in all.
  static nav::Result<StaticSite> Load(const std::string& root, std::size_t max_bytes = 64 << 20);

  // The response to a GET or HEAD of a file of the site ("/" and "/dir/" are their
  // index.html), or nullopt when the request names no file (the caller answers it).
  std::optional<Response> Serve(const Request& request) const;

  std::size_t files() const { return files_.size(); }
  const std::string& root() const { return root_; }

 private:
  std::string root_;
  std::map<std::string, File, std::less<>> files_;  // by URL path: "/index.html"
};

// The media type of a file name by its extension ("application/octet-stream" when unknown).
std::string ContentTypeFor(std::string_view name);

// Where web/ is: `configured` when it is not empty; otherwise the first folder that exists of
// ./web (deploy/start runs in the checkout), <exe>/../share/autochair/web (an install) and
// <exe>/../../web (the build tree's build/bin). Empty when none exists.
std::string FindWebDir(const std::string& configured, const std::string& exe_path);

// The web app of this process: FindWebDir(configured, "/proc/self/exe"), loaded. Logs where it
// came from, or why there is none (nullopt: the API runs without it).
std::optional<StaticSite> LoadWebApp(const std::string& configured);

// Serves the site and hands every other request (and WebSocket upgrades) to `next`.
class StaticSiteHandler final : public RequestHandler {
 public:
  StaticSiteHandler(const StaticSite* site, const RequestHandler& next)
      : site_(site), next_(next) {}
  Response Handle(const Request& request, const ClientInfo& client) const override;
  using RequestHandler::Handle;
  std::size_t BodyLimit(const Request& headers) const override { return next_.BodyLimit(headers); }
  std::optional<Response> CheckUpgrade(const Request& request,
                                       const ClientInfo& client) const override {
    return next_.CheckUpgrade(request, client);
  }
  void TakeWebSocket(boost::beast::tcp_stream stream, Request request,
                     const ClientInfo& client) const override {
    next_.TakeWebSocket(std::move(stream), std::move(request), client);
  }
  void TakeSecureWebSocket(TlsStream stream, Request request,
                           const ClientInfo& client) const override {
    next_.TakeSecureWebSocket(std::move(stream), std::move(request), client);
  }

 private:
  const StaticSite* site_;  // null: no web app installed, everything goes to next
  const RequestHandler& next_;
};

}  // namespace autochair::server
