#include "serve/api.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <variant>

#include <nlohmann/json.hpp>

#include "serve/frame_cache.h"
#include "serve/http_error.h"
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

struct Rendered {
  Image image;
  Coverage coverage;
  double ms = 0;
};

Rendered timed_render(Renderer& renderer, const Scene& scene, RenderSettings settings) {
  const auto t0 = Clock::now();
  renderer.set_settings(settings);
  const Frame& f = renderer.render(scene);
  return {image_of(f), Coverage(f.coverage.begin(), f.coverage.end()),
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count()};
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
  const Clock::time_point deadline = Clock::now() + limits_.time_budget;
  try {
    if (body.size() > limits_.max_body_bytes)
      throw HttpError(413, "the request body is " + std::to_string(body.size()) + " bytes; the limit is " +
                               std::to_string(limits_.max_body_bytes));
    RenderRequest req = parse_render_request(body, models_, limits_.max_level);
    check_size(req.spec, limits_.scene);
    if (req.shape && tessellation_triangles(req.level) > limits_.scene.max_triangles)
      throw HttpError(413, "level " + std::to_string(req.level) + " makes up to " +
                               std::to_string(tessellation_triangles(req.level)) + " triangles; the server's limit is " +
                               std::to_string(limits_.scene.max_triangles) + " (serve --max-triangles)");
    if (req.shape) frame_spec_for_shape(*req.shape, req.spec);

    RenderSettings base;
    base.threads = threads_;
    ResolvedScene rs;
    try {
      rs = resolve_scene(req.spec, base, limits_.scene);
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
    if (lights > limits_.max_lights)
      throw HttpError(413, "the scene has " + std::to_string(lights) + " lights (area lights counted by their samples); the server's limit is " +
                               std::to_string(limits_.max_lights));
    if (req.shape) {
      // As `shadelab compare --shape --levels`: the resolved scene with the
      // shape's tessellation in place of the mesh, materials kept.
      std::vector<Material> materials = scene.mesh.materials;
      scene.mesh = tessellate(*req.shape, req.level);
      scene.mesh.materials = materials;
    }
    if (scene.mesh.triangle_count() > limits_.scene.max_triangles)
      throw HttpError(413, "the model has " + std::to_string(scene.mesh.triangle_count()) +
                               " triangles; the server's limit is " + std::to_string(limits_.scene.max_triangles) +
                               " (serve --max-triangles)");

    const RenderQueue::Slot slot = queue_.acquire(deadline);
    if (!slot) throw HttpError(503, "the server is busy (render queue full); try again");
    check_budget(deadline, "rendering");

    // Cache keys: the body as parsed (keys sorted), minus what does not
    // change the frame. The exact render does not depend on the mode (except
    // mask) nor on the tessellation level.
    json key = json::parse(body);
    key.erase("output");
    key.erase("heatmap_scale");
    const std::string mesh_key = "mesh " + key.dump();
    key.erase("level");
    key["shading"]["mode"] = rs.settings.shading == Shading::mask ? "mask" : "lit";
    const std::string exact_key = "exact " + key.dump();

    ApiReply reply;
    reply.content_type = "image/png";
    std::shared_ptr<const CachedFrame> mesh, truth;
    if (req.output != Output::exact && !(mesh = cache_.get(mesh_key))) {
      Renderer renderer(rs.settings);
      const Rendered r = timed_render(renderer, scene, rs.settings);
      mesh = std::make_shared<CachedFrame>(CachedFrame{r.image, r.coverage, r.ms});
      cache_.put(mesh_key, mesh);
    }
    if (req.shape && !(truth = cache_.get(exact_key))) {
      check_budget(deadline, "the exact render");
      const auto t0 = Clock::now();
      Frame f;
      render_analytic(*req.shape, scene, rs.settings, f);
      truth = std::make_shared<CachedFrame>(CachedFrame{image_of(f), Coverage(f.coverage.begin(), f.coverage.end()),
                                                        std::chrono::duration<double, std::milli>(Clock::now() - t0).count()});
      cache_.put(exact_key, truth);
    }
    Rendered out;
    if (req.output == Output::exact) {
      out = {truth->image, {}, truth->ms};
    } else {
      out = {mesh->image, {}, mesh->ms};
      if (req.shape) {
        const DiffResult d = diff_images(mesh->image, truth->image, mesh->coverage, truth->coverage);
        reply.headers.emplace_back("X-Shadelab-Rmse", number(d.rmse));
        reply.headers.emplace_back("X-Shadelab-Max-Error", number(d.max_abs));
        if (req.output == Output::heatmap) {
          const double scale = req.heatmap_scale ? *req.heatmap_scale : default_heatmap_scale(d);
          out.image = render_heatmap(d, scale);
          reply.headers.emplace_back("X-Shadelab-Heatmap-Scale", number(scale));
        }
      }
    }
    const std::vector<unsigned char> png = encode_png(out.image.width, out.image.height, out.image.rgb);
    reply.body.assign(png.begin(), png.end());
    reply.headers.emplace_back("X-Shadelab-Triangles", std::to_string(req.output == Output::exact ? 0 : scene.mesh.triangle_count()));
    reply.headers.emplace_back("X-Shadelab-Ms", number(out.ms));
    reply.headers.emplace_back("X-Shadelab-Mode", shading_name(rs.settings.shading));
    reply.headers.emplace_back("X-Shadelab-Eye", vec_text(scene.camera.eye));
    reply.headers.emplace_back("X-Shadelab-Target", vec_text(scene.camera.target));
    reply.headers.emplace_back("X-Shadelab-Near", exact(scene.camera.near));
    reply.headers.emplace_back("X-Shadelab-Far", exact(scene.camera.far));
    reply.headers.emplace_back("X-Shadelab-Size", std::to_string(rs.settings.width) + "x" + std::to_string(rs.settings.height));
    return reply;
  } catch (const HttpError& e) {
    return error_reply(e.status(), e.what());
  } catch (const std::invalid_argument& e) {  // the renderer refusing its settings
    return error_reply(400, e.what());
  } catch (const std::bad_alloc&) {
    return error_reply(413, "out of memory for this request");
  }
}

}  // namespace shadelab::serve
