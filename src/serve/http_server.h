// The HTTP side of `shadelab serve` (cpp-httplib): routes, size limits,
// security headers, JSON errors. The work itself is the Api's.
//   GET /, /index.html, /app.js, /style.css   the compiled-in page
//   GET /api/models                           Api::models
//   POST /api/render                          Api::render
//   POST /api/panels                          Api::panels
#pragma once
#include <memory>
#include <string>

#include "serve/api.h"

namespace shadelab::serve {

class HttpServer {
 public:
  // `http_threads`: connections served at once (httplib's pool; renders
  // are limited separately by the RenderQueue behind the Api).
  HttpServer(const Api& api, int http_threads);
  ~HttpServer();

  // Binds host:port (port 0: any free port). Returns the port, or -1.
  int bind(const std::string& host, int port);
  // Serves until stop(); returns false if the server could not run.
  bool run();
  // From any thread (a signal watcher): finishes the requests in flight, then run() returns.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Loopback addresses need no warning; anything else is reachable from outside.
bool is_loopback_host(const std::string& host);

}  // namespace shadelab::serve
