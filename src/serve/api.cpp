#include "serve/api.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <optional>
#include <string_view>
#include <thread>
#include <variant>

#include <nlohmann/json.hpp>

#include "serve/frame_cache.h"
#include "serve/http_error.h"
#include "serve/multipart_form.h"
#include "serve/png_fast.h"
#include "serve/render_request.h"
#include "shadelab/report/contact_sheet.h"
#include "shadelab/lab/convergence.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/image_io.h"
#include "shadelab/render.h"

namespace shadelab::serve {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Nine significant digits give back the same float: a command line built
// from these headers renders with exactly the server's camera.
std::string exact(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
}
std::string vec_text(glm::vec3 v) { return exact(v.x) + "," + exact(v.y) + "," + exact(v.z); }

// Triangles tessellate() makes at `level`, at most (sphere level x level/2
// quads, torus level x level/2, plane level x level), known before building it.
std::uint64_t tessellation_triangles(int level) { return 2ull * static_cast<std::uint64_t>(level) * level; }

void check_size(const SceneSpec& spec, const Limits& limits) {
  const int w = spec.width.value_or(RenderSettings{}.width), h = spec.height.value_or(RenderSettings{}.height);
  if (w > limits.max_image_side || h > limits.max_image_side)
    throw HttpError(413, "image " + std::to_string(w) + "x" + std::to_string(h) + " is over the server's limit of " +
                             std::to_string(limits.max_image_side) + " pixels per side (serve --max-size)");
  // Frame color + depth + coverage, as resolve_scene estimates it.
  const double bytes = double(w) * h * (sizeof(glm::vec3) + sizeof(float) + 1);
  if (bytes > double(limits.max_memory_bytes))
    throw HttpError(413, "image " + std::to_string(w) + "x" + std::to_string(h) + " needs about " +
                             std::to_string(static_cast<long long>(bytes / (1 << 20))) + " MiB; the server's limit is " +
                             std::to_string(limits.max_memory_bytes >> 20) + " MiB (serve --max-memory-mb)");
}

void check_budget(Clock::time_point deadline, const char* stage) {
  if (Clock::now() > deadline)
    throw HttpError(503, std::string("the request's time budget ran out before ") + stage + "; try again or use a smaller image");
}

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Where a request's time went, milliseconds: the Server-Timing header
// (docs/serve.md). parse: reading, resolving and checking the request;
// queue: waiting for the render slot; mesh, exact: the renders (0 when
// from the cache); heatmap: the diffs and heatmaps, encode: the PNGs, both
// summed over a batch's panels, which make them side by side; finish: the
// wall time of diffs, heatmaps and PNGs together.
struct Stages {
  double parse = 0, queue = 0, mesh = 0, exact = 0, heatmap = 0, encode = 0, finish = 0;
};

std::string server_timing(const Stages& s) {
  std::string out;
  for (auto [name, v] : {std::pair{"parse", s.parse}, std::pair{"queue", s.queue}, std::pair{"mesh", s.mesh},
                         std::pair{"exact", s.exact}, std::pair{"heatmap", s.heatmap}, std::pair{"encode", s.encode},
                         std::pair{"finish", s.finish}}) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%s;dur=%.2f", out.empty() ? "" : ", ", name, v);
    out += buf;
  }
  return out;
}

// A request validated, resolved and checked against every limit:
// everything that comes before the render, done outside the queue.
struct Prepared {
  RenderRequest req;
  ResolvedScene rs;
  json key;  // the body as parsed minus what does not change a frame (the cache key's base)
};

Prepared prepare(RenderRequest req, json key, const ServeLimits& limits, int threads) {
  check_size(req.spec, limits.scene);
  if (req.shape && tessellation_triangles(req.level) > limits.scene.max_triangles)
    throw HttpError(413, "level " + std::to_string(req.level) + " makes up to " +
                             std::to_string(tessellation_triangles(req.level)) + " triangles; the server's limit is " +
                             std::to_string(limits.scene.max_triangles) + " (serve --max-triangles)");
  if (req.shape) frame_spec_for_shape(*req.shape, req.spec);

  RenderSettings base;
  base.threads = threads;
  ResolvedScene rs;
  try {
    rs = resolve_scene(req.spec, base, limits.scene);
  } catch (const UsageError& e) {
    throw HttpError(400, e.what());
  } catch (const InputError& e) {
    throw HttpError(400, e.what());
  }
  Scene& scene = rs.scene;
  // Shading cost grows with every light; the CLI has no bound, a server needs one.
  long long lights = 0;
  for (const Light& l : scene.lights)
    lights += std::holds_alternative<AreaLight>(l) ? static_cast<long long>(std::get<AreaLight>(l).samples_u) * std::get<AreaLight>(l).samples_v : 1;
  if (lights > limits.max_lights)
    throw HttpError(413, "the scene has " + std::to_string(lights) + " lights (area lights counted by their samples); the server's limit is " +
                             std::to_string(limits.max_lights));
  if (req.shape) {
    // As `shadelab compare --shape --levels`: the resolved scene with the
    // shape's tessellation in place of the mesh, materials kept.
    std::vector<Material> materials = scene.mesh.materials;
    scene.mesh = tessellate(*req.shape, req.level);
    scene.mesh.materials = materials;
  }
  if (scene.mesh.triangle_count() > limits.scene.max_triangles)
    throw HttpError(413, "the model has " + std::to_string(scene.mesh.triangle_count()) +
                             " triangles; the server's limit is " + std::to_string(limits.scene.max_triangles) +
                             " (serve --max-triangles)");
  key.erase("output");
  key.erase("heatmap_scale");
  return {std::move(req), std::move(rs), std::move(key)};
}

// One panel: the scene in `mode` (the scene's own when none), showing `output`.
struct PanelJob {
  const Prepared* scene;
  Shading mode;
  Output output;
  std::optional<double> heatmap_scale;
  std::shared_ptr<const CachedFrame> mesh, truth;  // the frames it needs, from frames()
};

PanelJob panel_job(const Prepared& p, std::optional<Shading> mode, Output output) {
  return {&p, mode.value_or(p.rs.settings.shading), output, p.req.heatmap_scale, nullptr, nullptr};
}

// Renders the frames a panel needs, or finds them in the cache. Cache keys:
// the body's key with the panel's mode; the exact render does not depend on
// the mode (except mask) nor on the tessellation level.
void frames(PanelJob& job, FrameCache& cache, Clock::time_point deadline, Stages& st) {
  const Prepared& p = *job.scene;
  json key = p.key;
  if (job.mode != p.rs.settings.shading || (p.key.contains("shading") && p.key["shading"].contains("mode")))
    key["shading"]["mode"] = shading_name(job.mode);
  const std::string mesh_key = "mesh " + key.dump();
  key.erase("level");
  key["shading"]["mode"] = job.mode == Shading::mask ? "mask" : "lit";
  const std::string exact_key = "exact " + key.dump();

  RenderSettings settings = p.rs.settings;
  settings.shading = job.mode;
  if (job.output != Output::exact && !(job.mesh = cache.get(mesh_key))) {
    check_budget(deadline, "rendering");
    const auto t0 = Clock::now();
    Renderer renderer(settings);
    const Frame& f = renderer.render(p.rs.scene);
    const double ms = ms_since(t0);
    job.mesh = std::make_shared<CachedFrame>(CachedFrame{image_of(f), Coverage(f.coverage.begin(), f.coverage.end()), ms});
    st.mesh += ms;
    cache.put(mesh_key, job.mesh);
  }
  if (p.req.shape && !(job.truth = cache.get(exact_key))) {
    check_budget(deadline, "the exact render");
    const auto t0 = Clock::now();
    Frame f;
    render_analytic(*p.req.shape, p.rs.scene, settings, f);
    const double ms = ms_since(t0);
    job.truth = std::make_shared<CachedFrame>(CachedFrame{image_of(f), Coverage(f.coverage.begin(), f.coverage.end()), ms});
    st.exact += ms;
    cache.put(exact_key, job.truth);
  }
}

struct PanelImage {
  std::vector<unsigned char> png;
  std::vector<std::pair<std::string, std::string>> headers;
  double heatmap_ms = 0, encode_ms = 0;
};

using PngEncoder = std::vector<std::uint8_t> (*)(int, int, const std::vector<glm::vec3>&);

DiffResult diff_of(const PanelJob& job) {
  return diff_images(job.mesh->image, job.truth->image, job.mesh->coverage, job.truth->coverage);
}

// The panel's image from its frames (the heatmap drawn here), PNG-encoded,
// and its headers. `diff`: the mesh against the exact render when already
// made (a mode's panel and its heatmap share one), else made here.
PanelImage finish(const PanelJob& job, const DiffResult* diff, PngEncoder encode) {
  const Prepared& p = *job.scene;
  const Scene& scene = p.rs.scene;
  PanelImage out;
  const Image* image = job.output == Output::exact ? &job.truth->image : &job.mesh->image;
  Image heatmap;
  auto t0 = Clock::now();
  if (job.output != Output::exact && p.req.shape) {
    std::optional<DiffResult> own;
    if (!diff) diff = &own.emplace(diff_of(job));
    const DiffResult& d = *diff;
    out.headers.emplace_back("X-Shadelab-Rmse", number(d.rmse));
    out.headers.emplace_back("X-Shadelab-Max-Error", number(d.max_abs));
    if (job.output == Output::heatmap) {
      const double scale = job.heatmap_scale ? *job.heatmap_scale : default_heatmap_scale(d);
      heatmap = render_heatmap(d, scale);
      image = &heatmap;
      out.headers.emplace_back("X-Shadelab-Heatmap-Scale", number(scale));
    }
  }
  out.heatmap_ms = ms_since(t0);
  t0 = Clock::now();
  out.png = encode(image->width, image->height, image->rgb);
  out.encode_ms = ms_since(t0);
  const double ms = job.output == Output::exact ? job.truth->ms : job.mesh->ms;
  out.headers.emplace_back("X-Shadelab-Triangles", std::to_string(job.output == Output::exact ? 0 : scene.mesh.triangle_count()));
  out.headers.emplace_back("X-Shadelab-Ms", number(ms));
  out.headers.emplace_back("X-Shadelab-Mode", shading_name(job.mode));
  out.headers.emplace_back("X-Shadelab-Eye", vec_text(scene.camera.eye));
  out.headers.emplace_back("X-Shadelab-Target", vec_text(scene.camera.target));
  out.headers.emplace_back("X-Shadelab-Near", exact(scene.camera.near));
  out.headers.emplace_back("X-Shadelab-Far", exact(scene.camera.far));
  out.headers.emplace_back("X-Shadelab-Size", std::to_string(p.rs.settings.width) + "x" + std::to_string(p.rs.settings.height));
  return out;
}

// job(i) for every i in [0, n) on `threads` threads (0: all cores); the
// first exception is thrown again here.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job) {
  const std::size_t workers = std::min<std::size_t>(n, threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(n);
  auto work = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void check_body(const std::string& body, const ServeLimits& limits) {
  if (body.size() > limits.max_body_bytes)
    throw HttpError(413, "the request body is " + std::to_string(body.size()) + " bytes; the limit is " +
                             std::to_string(limits.max_body_bytes));
}

ApiReply failure(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const HttpError& e) {
    return error_reply(e.status(), e.what());
  } catch (const std::invalid_argument& e) {  // the renderer refusing its settings
    return error_reply(400, e.what());
  } catch (const std::bad_alloc&) {
    return error_reply(413, "out of memory for this request");
  }
}

}  // namespace

ApiReply error_reply(int status, const std::string& message) {
  ApiReply r;
  r.status = status;
  r.body = json{{"error", message}}.dump();
  return r;
}

Api::Api(ModelDir models, ServeLimits limits, int threads, RenderQueue& queue)
    : models_(std::move(models)), limits_(limits), threads_(threads), queue_(queue), cache_(limits.cache_bytes) {}

ApiReply Api::models() const {
  json illum = json::array();
  for (const IlluminationInfo& m : illumination_models()) {
    json params = json::array();
    for (const IlluminationParamInfo& p : m.params)
      params.push_back({{"name", p.name},
                        {"summary", p.summary},
                        {"default", p.default_value},
                        {"min", p.min_value},
                        {"max", p.max_value},
                        {"min_open", p.min_open},
                        {"max_open", p.max_open}});
    illum.push_back({{"name", m.name}, {"summary", m.summary}, {"params", params}});
  }
  const Limits& l = limits_.scene;
  json j = {{"models", models_.names()},
            {"models_dir", models_.root()},
            {"illumination", illum},
            {"shapes", {"sphere:0,0,0,1", "torus:0,0,0,1,0.35", "plane:0,0,0,2"}},
            {"modes", {"mask", "flat", "gouraud", "phong"}},
            {"limits",
             {{"max_image_side", l.max_image_side},
              {"max_triangles", l.max_triangles},
              {"max_level", limits_.max_level},
              {"max_lights", limits_.max_lights},
              {"max_body_bytes", limits_.max_body_bytes},
              {"time_budget_ms", limits_.time_budget.count()}}}};
  ApiReply r;
  r.body = j.dump();
  return r;
}

ApiReply Api::render(const std::string& body) const {
  const Clock::time_point t_start = Clock::now(), deadline = t_start + limits_.time_budget;
  try {
    Stages st;
    check_body(body, limits_);
    RenderRequest req = parse_render_request(body, models_, limits_.max_level);  // before json::parse: it names a syntax error
    const Prepared p = prepare(std::move(req), json::parse(body), limits_, threads_);
    st.parse = ms_since(t_start);

    auto t0 = Clock::now();
    const RenderQueue::Slot slot = queue_.acquire(deadline);
    if (!slot) throw HttpError(503, "the server is busy (render queue full); try again");
    st.queue = ms_since(t0);
    PanelJob job = panel_job(p, std::nullopt, p.req.output);
    frames(job, cache_, deadline, st);
    t0 = Clock::now();
    PanelImage image = finish(job, nullptr, encode_png);
    st.heatmap = image.heatmap_ms;
    st.encode = image.encode_ms;
    st.finish = ms_since(t0);

    ApiReply reply;
    reply.content_type = "image/png";
    reply.body.assign(image.png.begin(), image.png.end());
    reply.headers = std::move(image.headers);
    reply.headers.emplace_back("Server-Timing", server_timing(st));
    return reply;
  } catch (...) {
    return failure(std::current_exception());
  }
}

ApiReply Api::panels(const std::string& body) const {
  const Clock::time_point t_start = Clock::now(), deadline = t_start + limits_.time_budget;
  try {
    Stages st;
    check_body(body, limits_);
    const PanelsRequest req = parse_panels_request(body, models_, limits_.max_level, limits_.max_panels);
    json key = json::parse(body);
    key.erase("panels");
    const Prepared p = prepare(req.scene, std::move(key), limits_, threads_);
    st.parse = ms_since(t_start);

    // One slot for the whole state: its renders one after another (each on
    // every render thread), then heatmaps and PNGs side by side.
    auto t0 = Clock::now();
    const RenderQueue::Slot slot = queue_.acquire(deadline);
    if (!slot) throw HttpError(503, "the server is busy (render queue full); try again");
    st.queue = ms_since(t0);
    std::vector<PanelJob> jobs;
    for (const PanelSpec& spec : req.panels) jobs.push_back(panel_job(p, spec.mode, spec.output));
    for (PanelJob& job : jobs) frames(job, cache_, deadline, st);
    check_budget(deadline, "the heatmaps and PNGs");
    t0 = Clock::now();
    // The diffs first, one per mesh frame (a mode's panel and its heatmap
    // share it), then every panel's heatmap and PNG, side by side.
    constexpr std::size_t kNone = static_cast<std::size_t>(-1);
    std::vector<std::size_t> diff_index(jobs.size(), kNone), owners;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (jobs[i].output == Output::exact || !p.req.shape) continue;
      for (std::size_t j : owners)
        if (jobs[j].mesh == jobs[i].mesh) diff_index[i] = j;
      if (diff_index[i] == kNone) owners.push_back(diff_index[i] = i);
    }
    std::vector<DiffResult> diffs(jobs.size());
    parallel_for(owners.size(), threads_, [&](std::size_t k) { diffs[owners[k]] = diff_of(jobs[owners[k]]); });
    st.heatmap = ms_since(t0);
    std::vector<PanelImage> images(jobs.size());
    parallel_for(jobs.size(), threads_, [&](std::size_t i) {
      images[i] = finish(jobs[i], diff_index[i] == kNone ? nullptr : &diffs[diff_index[i]], encode_png_fast);
    });
    st.finish = ms_since(t0);

    // Part "panels": each panel's headers and where its PNG lies in the
    // body ("bytes": [begin, end) from the end of this part); part "panelK": its PNG.
    std::vector<FormPart> parts(1);
    for (std::size_t i = 0; i < images.size(); ++i) {
      st.heatmap += images[i].heatmap_ms;
      st.encode += images[i].encode_ms;
      const std::string name = "panel" + std::to_string(i);
      parts.push_back({name, name + ".png", "image/png",
                       std::string_view(reinterpret_cast<const char*>(images[i].png.data()), images[i].png.size())});
    }
    const auto ranges = ranges_after_first(parts);
    json meta = json::array();
    for (std::size_t i = 0; i < images.size(); ++i) {
      json headers = json::object();
      for (const auto& [k, v] : images[i].headers) headers[k] = v;
      meta.push_back({{"headers", headers}, {"bytes", {ranges[i].first, ranges[i].second}}});
    }
    const std::string meta_text = json{{"panels", meta}}.dump();
    parts[0] = {"panels", "", "application/json", meta_text};
    MultipartForm form = multipart_form(parts);
    ApiReply reply;
    reply.content_type = std::move(form.content_type);
    reply.body = std::move(form.body);
    reply.headers.emplace_back("Server-Timing", server_timing(st));
    return reply;
  } catch (...) {
    return failure(std::current_exception());
  }
}

}  // namespace shadelab::serve
