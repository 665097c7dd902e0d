// `shadelab serve`: the interactive comparison page and its API on a local
// HTTP server (src/serve/). Binds 127.0.0.1 unless --host says otherwise;
// SIGINT / SIGTERM finish the requests in flight and exit 0.
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "cli/limit_flags.h"
#include "serve/api.h"
#include "serve/http_server.h"
#include "serve/model_dir.h"
#include "serve/render_queue.h"
#include "serve/reuse_freed_memory.h"
#include "shadelab/error.h"

namespace shadelab::cli {
namespace {

struct ServeArgs {
  std::string host = "127.0.0.1", models;
  ThreadsFlag threads;
  LimitFlags limits;  // --max-size, --max-triangles, --max-memory-mb: as render, with the server's defaults
  int port = 8080, queue = 16, http_threads = 32;
  long long max_body_kb = 0, budget_ms = 0;
};

int run(const ServeArgs& a) {
  serve::reuse_freed_memory();  // before the first thread
  const int threads = a.threads.parse();
  serve::ServeLimits limits;
  apply_limit_flags(a.limits, limits.scene);
  if (a.port < 0 || a.port > 65535) throw UsageError("--port must be in [0, 65535] (0: any free port)");
  if (a.queue < 0 || a.queue > 10000) throw UsageError("--queue must be in [0, 10000]");
  if (a.http_threads < 2 || a.http_threads > 1024) throw UsageError("--http-threads must be in [2, 1024]");
  if (a.max_body_kb) {
    if (a.max_body_kb < 1 || a.max_body_kb > 16384) throw UsageError("--max-body-kb must be in [1, 16384]");
    limits.max_body_bytes = static_cast<std::size_t>(a.max_body_kb) * 1024;
  }
  if (a.budget_ms) {
    if (a.budget_ms < 1 || a.budget_ms > 600000) throw UsageError("--time-budget-ms must be in [1, 600000]");
    limits.time_budget = std::chrono::milliseconds(a.budget_ms);
  }
  serve::ModelDir models = a.models.empty() ? serve::ModelDir() : serve::ModelDir(a.models);

  // SIGINT and SIGTERM go to one watcher thread (blocked here before any
  // thread starts, so every thread inherits the mask), which stops the server.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  serve::RenderQueue queue(1, static_cast<std::size_t>(a.queue));
  const serve::Api api(std::move(models), limits, threads, queue);
  serve::HttpServer server(api, a.http_threads);
  const int port = server.bind(a.host, a.port);
  if (port < 0) throw UsageError("cannot listen on " + a.host + ":" + std::to_string(a.port) + " (in use, or not an address of this machine)");
  if (!serve::is_loopback_host(a.host))
    warn("listening on " + a.host + ", not loopback: anyone who can reach this machine can use the server");
  const std::string shown = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
  std::cout << "shadelab serve: open http://" << shown << ":" << port << "/  (Ctrl-C stops)" << std::endl;

  // httplib's stop() does nothing before listening has begun, so a signal
  // that arrives that early is answered by stopping until run() returns.
  std::atomic<bool> finished{false};
  std::thread watcher([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    while (!finished) {
      server.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const bool ok = server.run();
  finished = true;
  // run() also returns when listening fails: wake a watcher still waiting.
  pthread_kill(watcher.native_handle(), SIGTERM);
  watcher.join();
  std::cerr << "shadelab serve: stopped\n";
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

void add_serve_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* cmd = add_command(app, "serve", "Interactive comparison page: flat, Gouraud and Phong side by side in the browser",
                              "Open the printed URL. API and controls: docs/serve.md.\n");
  cmd->add_option("--port", a->port, "TCP port (0: any free port)")->capture_default_str();
  cmd->add_option("--host", a->host, "address to bind; anything but loopback is reachable from outside (warned)")->capture_default_str();
  cmd->add_option("--models", a->models, "folder of OBJ models the page may show (only these files are read)");
  add_threads_flag(*cmd, a->threads);
  cmd->add_option("--queue", a->queue, "renders that may wait for the renderer; more get 503 at once")->capture_default_str();
  cmd->add_option("--http-threads", a->http_threads, "connections served at once")->capture_default_str();
  add_limit_flags(*cmd, a->limits, LimitSet::meshes, serve::ServeLimits::server_scene_limits());
  cmd->add_option("--max-body-kb", a->max_body_kb, "limit: request body in KiB (default 256)");
  cmd->add_option("--time-budget-ms", a->budget_ms, "limit: one request's time, waiting included (default 10000)");
  on_run(*cmd, exit_code, [a] { return run(*a); });
}

}  // namespace shadelab::cli
