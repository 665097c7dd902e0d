// The server's API, independent of HTTP: each call takes the request text
// and gives the status, content type, body and headers to answer with.
//   POST /api/render  scene JSON (+ render_request.h's keys) -> image/png
//   POST /api/panels  the same scene + "panels": [{mode, output}, ...] -> JSON
//                     of every panel's PNG (base64) and headers, rendered in
//                     one queue slot: the page's whole state in one request
//   GET  /api/models  the models of --models DIR, the illumination models
//                     and their parameters, the shapes, the limits -> JSON
// Errors are {"error": "..."} with 400 (bad parameter), 413 (over a size
// limit) or 503 (queue full, time budget spent). Renders answer with a
// Server-Timing header: where the request's time went, per stage.
#pragma once
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "serve/frame_cache.h"
#include "serve/model_dir.h"
#include "serve/render_queue.h"
#include "shadelab/limits.h"

namespace shadelab::serve {

struct ServeLimits {
  Limits scene = server_scene_limits();  // image side, triangles, memory, model files: as the CLI's, tighter defaults
  std::size_t max_body_bytes = 256 * 1024;
  std::size_t max_query_bytes = 2048;
  int max_level = 1024;                      // tessellation level of a shape
  int max_lights = 256;                      // lights of a scene, an area light counting its samples
  std::chrono::milliseconds time_budget{10000};  // per request, waiting included
  std::size_t cache_bytes = 64u << 20;       // recent frames kept (frame_cache.h); 0: none
  int max_panels = 16;                       // panels of one POST /api/panels

  static Limits server_scene_limits() {
    Limits l;
    l.max_image_side = 4096;
    l.max_triangles = 5'000'000;
    l.max_memory_bytes = 1ull << 30;
    return l;
  }
};

struct ApiReply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

ApiReply error_reply(int status, const std::string& message);

class Api {
 public:
  Api(ModelDir models, ServeLimits limits, int threads, RenderQueue& queue);
  ApiReply render(const std::string& body) const;
  ApiReply panels(const std::string& body) const;
  ApiReply models() const;
  const ServeLimits& limits() const { return limits_; }

 private:
  ModelDir models_;
  ServeLimits limits_;
  int threads_;
  RenderQueue& queue_;
  mutable FrameCache cache_;  // a slider step's panels share their renders
};

}  // namespace shadelab::serve
