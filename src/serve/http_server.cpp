#include "serve/http_server.h"

#include <dirent.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstdlib>

#include "serve/page_assets.h"

namespace shadelab::serve {
namespace {

void send(httplib::Response& res, const ApiReply& r) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  res.set_content(r.body, r.content_type);
}

void send_error(httplib::Response& res, int status, const std::string& message) { send(res, error_reply(status, message)); }

// A page on loopback can still be reached by another site through DNS
// rebinding (a hostile name resolving to 127.0.0.1): only Host names that
// are this machine's are served when the server is bound to loopback.
bool local_host_header(const std::string& host) {
  std::string name = host;
  if (!name.empty() && name.front() == '[') name = name.substr(0, name.find(']') + 1);
  else name = name.substr(0, name.find(':'));
  return name == "localhost" || name == "127.0.0.1" || name == "[::1]";
}

// cpp-httplib 0.11 listens with a backlog of 5 (compiled into the Debian
// library). A burst of connections then overflows the accept queue, the
// kernel falls back to SYN cookies, and some clients get a connection reset
// instead of an answer (seen with 200 concurrent requests). listen() on a
// socket that already listens only sets a new backlog: find the server's
// listening socket on `port` among this process's descriptors and widen it.
void widen_backlog(int port) {
  DIR* d = ::opendir("/proc/self/fd");
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const int fd = std::atoi(e->d_name);
    if (fd <= 2) continue;
    int listening = 0;
    socklen_t len = sizeof listening;
    if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &len) != 0 || !listening) continue;
    sockaddr_storage addr{};
    socklen_t alen = sizeof addr;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen) != 0) continue;
    const int p = addr.ss_family == AF_INET    ? ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port)
                  : addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                               : -1;
    if (p == port) ::listen(fd, SOMAXCONN);
  }
  ::closedir(d);
}

}  // namespace

bool is_loopback_host(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

struct HttpServer::Impl {
  const Api& api;
  httplib::Server server;
  bool loopback = true;
};

HttpServer::HttpServer(const Api& api, int http_threads) : impl_(new Impl{api, {}, true}) {
  httplib::Server& s = impl_->server;
  const ServeLimits& limits = api.limits();
  const int pool = std::max(2, http_threads);
  s.new_task_queue = [pool] { return new httplib::ThreadPool(static_cast<std::size_t>(pool)); };
  s.set_payload_max_length(limits.max_body_bytes);
  s.set_keep_alive_timeout(2);
  s.set_read_timeout(5, 0);
  s.set_write_timeout(5, 0);

  s.set_pre_routing_handler([this, &limits](const httplib::Request& req, httplib::Response& res) {
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Cache-Control", "no-store");
    if (impl_->loopback && !local_host_header(req.get_header_value("Host"))) {
      send_error(res, 403, "Host '" + req.get_header_value("Host") + "' is not this machine's; open http://127.0.0.1:PORT/");
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::size_t q = req.target.find('?');
    if (q != std::string::npos && req.target.size() - q - 1 > limits.max_query_bytes) {
      send_error(res, 414, "the query string is " + std::to_string(req.target.size() - q - 1) + " bytes; the limit is " +
                               std::to_string(limits.max_query_bytes));
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  for (const PageAsset& a : page_assets()) {
    auto serve_asset = [a](const httplib::Request&, httplib::Response& res) {
      res.set_header("Content-Security-Policy",
                     "default-src 'self'; img-src 'self' blob: data:; connect-src 'self' blob:; style-src 'self'; script-src 'self'");
      res.set_content(std::string(a.bytes), std::string(a.content_type));
    };
    s.Get(std::string(a.path), serve_asset);
    if (a.path == "/index.html") s.Get("/", serve_asset);
  }
  s.Get("/api/models", [this](const httplib::Request&, httplib::Response& res) { send(res, impl_->api.models()); });
  s.Post("/api/render", [this](const httplib::Request& req, httplib::Response& res) { send(res, impl_->api.render(req.body)); });
  s.Post("/api/panels", [this](const httplib::Request& req, httplib::Response& res) { send(res, impl_->api.panels(req.body)); });
  // Known paths with the wrong method.
  for (const std::string path : {"/api/render", "/api/panels"}) s.Get(path, [path](const httplib::Request&, httplib::Response& res) {
    send_error(res, 405, path + " takes POST with a JSON body");
  });
  for (const char* path : {"/api/models"}) s.Post(path, [](const httplib::Request&, httplib::Response& res) {
    send_error(res, 405, "/api/models takes GET");
  });

  // Statuses httplib sets itself (404, 413 for a long body, 400 for a bad
  // request line) get a JSON body too.
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string what = res.status == 404 ? "no such page or endpoint: " + req.path
                             : res.status == 413 ? std::string("the request body is over the limit")
                                                 : std::string("bad request");
    send_error(res, res.status, what);
  });
}

HttpServer::~HttpServer() = default;

int HttpServer::bind(const std::string& host, int port) {
  impl_->loopback = is_loopback_host(host);
  const int bound = port == 0 ? impl_->server.bind_to_any_port(host) : impl_->server.bind_to_port(host, port) ? port : -1;
  if (bound > 0) widen_backlog(bound);
  return bound;
}

bool HttpServer::run() { return impl_->server.listen_after_bind(); }

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace shadelab::serve
