// Orchestrates the stages and the threads. Parallelism: vertices in blocks,
// triangles in fixed-size chunks, pixels in tiles; every tile walks the
// chunks in input order, so the image is the same for any thread count and
// tile size.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "illumination/lights.h"
#include "pipeline/binner.h"
#include "pipeline/owned_ranges.h"
#include "pipeline/rasterizer.h"
#include "pipeline/resolve.h"
#include "pipeline/shading_mode.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/render.h"
#include "shadelab/texture.h"

namespace shadelab {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

ShadeMaterial fold_terms(const Material& m, const Terms& terms, glm::vec3 ambient, const IlluminationModel& model) {
  ShadeMaterial s;
  s.ambient = terms.ambient ? m.ka * ambient : glm::vec3(0.0f);  // k_a I_a
  s.kd = terms.diffuse ? m.kd : glm::vec3(0.0f);
  s.ks = terms.specular ? m.ks : glm::vec3(0.0f);
  s.m = m.shininess;
  s.params = model_param_values(model, m.params);
  return s;
}

void validate(const RenderSettings& s, const Scene& scene) {
  if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
    throw std::invalid_argument("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                                " out of range [1, " + std::to_string(kMaxImageSide) + "]");
  // libgomp keeps per-thread start data on the stack: ~1e5 threads overflow it.
  if (s.threads < 0 || s.threads > kMaxThreads)
    throw std::invalid_argument("threads must be in [0, " + std::to_string(kMaxThreads) + "] (0 = all)");
  if (s.tile_size < 4 || s.tile_size > 1024) throw std::invalid_argument("tile size must be in [4, 1024]");
  if (!find_illumination_model(s.lighting)) throw std::invalid_argument("unknown illumination model '" + s.lighting + "'");
  const Mesh& m = scene.mesh;
  if (m.normals.size() != m.positions.size())
    throw std::invalid_argument("mesh has " + std::to_string(m.normals.size()) + " normals for " +
                                std::to_string(m.positions.size()) + " positions");
  if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
    throw std::invalid_argument("mesh has " + std::to_string(m.uvs.size()) + " texture coordinates for " +
                                std::to_string(m.positions.size()) + " positions");
  if (!m.vertex_material.empty() && m.vertex_material.size() != m.positions.size())
    throw std::invalid_argument("mesh vertex_material size does not match its positions");
  const Camera& c = scene.camera;
  if (!(c.near > 0.0f) || !(c.far > c.near) || !(c.fov_y_deg > 0.0f && c.fov_y_deg < 180.0f))
    throw std::invalid_argument("camera needs 0 < near < far and 0 < fov < 180");
}

}  // namespace

struct Renderer::Impl {
  RenderSettings settings;
  RenderStats stats;
  Frame frame;
  VertexBuffers vertices;
  std::vector<SetupChunk> chunks;
  std::vector<TileBins> bins;  // bins[c]: chunk c's pieces sorted into tiles
  std::vector<glm::vec3> flat_colors;
  std::vector<glm::vec3> flat_specular;  // textured flat
  std::vector<MaterialMaps> maps;        // per material, this frame's texture maps
  std::vector<glm::vec3> world_normals;  // Gouraud with Frame::normal asked for: per vertex
  std::vector<TileBuffers> tiles;  // one per thread
  std::vector<ResolveScratch> scratch;  // one per thread
  std::vector<const PieceRef*> chunk_refs;
  ShadeEnv env;
  std::vector<ShadeMaterial> materials;

  const Frame& render(const Scene& scene);
};

const Frame& Renderer::Impl::render(const Scene& scene) {
  const auto t_start = Clock::now();
  validate(settings, scene);
  // Every parallel region names its thread count: the host program's OpenMP
  // setting (omp_set_num_threads) is neither read nor changed.
  const int threads = settings.threads > 0 ? settings.threads : omp_get_num_procs();
  stats = RenderStats{};
  stats.threads = threads;
  const Mesh& mesh = scene.mesh;
  const Viewport vp(settings.width, settings.height);
  frame.resize(settings.width, settings.height);
  // Per-pixel outputs: sized when asked for, else empty (nothing to write).
  const std::size_t pixels = frame.color.size();
  if (settings.outputs.primitive) frame.primitive.resize(pixels); else frame.primitive.clear();
  if (settings.outputs.normal) frame.normal.resize(pixels); else frame.normal.clear();

  // Lighting environment: world space, local viewer at the eye.
  const IlluminationModel* model = find_illumination_model(settings.lighting);
  env.eye = scene.camera.eye;
  prepare_lights(scene.lights, env.lights);
  materials.clear();
  for (const Material& m : mesh.materials) materials.push_back(fold_terms(m, settings.terms, scene.ambient, *model));
  if (materials.empty()) materials.push_back(fold_terms(Material{}, settings.terms, scene.ambient, *model));
  // Texture maps apply when asked for, the mesh has UVs and a material has a
  // map (mask mode has no color to scale); otherwise the frame is untextured.
  maps.assign(materials.size(), MaterialMaps{});
  bool textured = false;
  if (settings.textures && !mesh.uvs.empty() && settings.shading != Shading::mask)
    for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
      const Material& m = mesh.materials[i];
      maps[i].kd = m.map_kd && !m.map_kd->empty() ? m.map_kd.get() : nullptr;
      maps[i].ks = m.map_ks && !m.map_ks->empty() ? m.map_ks.get() : nullptr;
      textured |= maps[i].any();
    }

  // 1. vertices
  auto t0 = Clock::now();
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const bool two_sided = settings.two_sided != TwoSided::off;
  const ShadingMode& mode = shading_mode(settings.shading, two_sided, textured);
  // Gouraud's Frame::normal needs the vertices' world normals, which its
  // varyings (colors) do not keep.
  const bool vertex_normals = settings.outputs.normal && settings.shading == Shading::gouraud;
  if (vertex_normals) world_normals.resize(mesh.positions.size());
  VertexStageInput vin{&mesh, scene.model, scene.camera.projection(aspect) * scene.camera.view(), vp,
                       &mode, &env, &materials, model->shade, threads, maps.data(), model->shade_split,
                       vertex_normals ? world_normals.data() : nullptr};
  run_vertex_stage(vin, vertices);
  stats.ms_vertex = ms_since(t0);

  // 2-3. clipping, setup and binning, in chunks of input triangles (each
  // chunk binned by the thread that set it up, while its records are in cache)
  t0 = Clock::now();
  TileGrid grid;
  grid.tile = settings.tile_size;
  grid.tiles_x = (settings.width + grid.tile - 1) / grid.tile;
  grid.tiles_y = (settings.height + grid.tile - 1) / grid.tile;
  const std::uint32_t tri_count = static_cast<std::uint32_t>(mesh.triangles.size());
  const std::uint32_t chunk_count = (tri_count + kChunkTriangles - 1) / kChunkTriangles;
  if (chunk_count > 65535) throw std::invalid_argument("too many triangles");
  if (chunks.size() < chunk_count) chunks.resize(chunk_count);
  if (bins.size() < chunk_count) bins.resize(chunk_count);
  if (mode.face) flat_colors.resize(tri_count);
  if (mode.face && mode.textured) flat_specular.resize(tri_count);
  SetupInput sin{&mesh, &vertices, vp, settings.cull_back_faces, &mode, flat_colors.data(), &env, &materials,
                 model->shade, threads > 1, settings.two_sided, glm::determinant(glm::mat3(scene.model)) < 0.0f, flat_specular.data(),
                 maps.data(), model->shade_split};
  // Chunks shared as the vertex stage shares its blocks (owned_ranges.h):
  // a thread sets up the triangles whose vertices it transformed.
  OwnedRanges owned(chunk_count, threads);
#pragma omp parallel num_threads(threads)
  for (std::uint32_t c; owned.next(omp_get_thread_num(), c);) {
    const std::uint32_t begin = c * kChunkTriangles;
    setup_chunk(sin, begin, std::min(tri_count, begin + kChunkTriangles), chunks[c]);
    bin_chunk(chunks[c], grid, bins[c]);
  }
  stats.ms_setup = ms_since(t0);

  // 4-5. per tile: rasterize every binned piece in input order, then resolve
  t0 = Clock::now();
  if (tiles.size() < static_cast<std::size_t>(threads)) tiles.resize(static_cast<std::size_t>(threads));
  if (scratch.size() < static_cast<std::size_t>(threads)) scratch.resize(static_cast<std::size_t>(threads));
  chunk_refs.resize(chunk_count);
  for (std::uint32_t c = 0; c < chunk_count; ++c) chunk_refs[c] = chunks[c].refs.data();
  ResolveInput rin{&mesh, &vertices, &chunks, flat_colors.data(), &mode, scene.background,
                   settings.perspective_correct, settings.renormalize, &env, &materials, model->shade,
                   chunk_refs.data(), two_sided, flat_specular.data(), maps.data(), model->shade_split,
                   settings.outputs.primitive, settings.outputs.normal, vertex_normals ? world_normals.data() : nullptr};
  std::uint64_t fragments = 0, visible = 0;
  double raster_ms = 0, shade_ms = 0;
  std::atomic<std::uint64_t> tested{0};  // work done so far, against settings.max_fragments
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) reduction(+ : fragments, visible, raster_ms, shade_ms)
  for (int t = 0; t < grid.count(); ++t) {
    TileBuffers& tile = tiles[static_cast<std::size_t>(omp_get_thread_num())];
    const int tx = t % grid.tiles_x, ty = t / grid.tiles_x;
    const int x0 = tx * grid.tile, y0 = ty * grid.tile;
    const int tw = std::min(grid.tile, settings.width - x0), th = std::min(grid.tile, settings.height - y0);
    bool empty = true;  // no piece binned here: skip the tile buffers altogether
    for (std::uint32_t c = 0; c < chunk_count && empty; ++c)
      empty = bins[c].empty(t);
    if (empty) {
      const auto e0 = Clock::now();
      resolve_empty_tile(rin, x0, y0, tw, th, frame);
      shade_ms += ms_since(e0);
      continue;
    }
    const std::uint64_t spent = tested.load(std::memory_order_relaxed);
    if (spent > settings.max_fragments) continue;  // over budget: the frame is abandoned below
    const auto r0 = Clock::now();
    tile.reset(x0, y0, tw, th, grid.tile);
    tile.fragments = 0;
    tile.tested = 0;
    tile.tested_limit = settings.max_fragments - spent;
    tile.hierarchical = settings.hierarchical_depth;
    rasterize_tile(chunks, bins, chunk_count, t, tile, settings.perspective_correct);
    if (tested.fetch_add(tile.tested, std::memory_order_relaxed) + tile.tested > settings.max_fragments) continue;
    const auto r1 = Clock::now();
    visible += resolve_tile(rin, tile, frame, scratch[static_cast<std::size_t>(omp_get_thread_num())]);
    fragments += tile.fragments;
    raster_ms += std::chrono::duration<double, std::milli>(r1 - r0).count();
    shade_ms += ms_since(r1);
  }
  // Per-thread sums of tile time, scaled to wall time of the tile phase.
  const double tile_wall = ms_since(t0);
  const double busy = raster_ms + shade_ms;
  stats.ms_raster = busy > 0 ? tile_wall * raster_ms / busy : 0;
  stats.ms_shade = busy > 0 ? tile_wall * shade_ms / busy : 0;

  if (tested.load() > settings.max_fragments)
    throw LimitError("the frame needs more than " + std::to_string(settings.max_fragments) +
                     " depth-tested fragments (--max-fragments; " + std::to_string(tri_count) +
                     " triangles at " + std::to_string(settings.width) + "x" + std::to_string(settings.height) + ")");
  stats.fragments_tested = tested.load();
  stats.triangles_in = tri_count;
  for (std::uint32_t c = 0; c < chunk_count; ++c) {
    stats.triangles_setup += chunks[c].tris.size();
    stats.triangles_clipped += chunks[c].clipped;
  }
  stats.fragments = fragments;
  stats.pixels_shaded = visible;
  stats.ms_total = ms_since(t_start);
  return frame;
}

Renderer::Renderer(RenderSettings settings) : impl_(std::make_unique<Impl>()) { impl_->settings = std::move(settings); }
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
const Frame& Renderer::render(const Scene& scene) { return impl_->render(scene); }
const RenderStats& Renderer::stats() const { return impl_->stats; }
const RenderSettings& Renderer::settings() const { return impl_->settings; }
void Renderer::set_settings(const RenderSettings& settings) { impl_->settings = settings; }

Frame render(const Scene& scene, const RenderSettings& settings) {
  Renderer r(settings);
  return r.render(scene);
}

const char* shading_name(Shading s) {
  switch (s) {
    case Shading::mask: return "mask";
    case Shading::flat: return "flat";
    case Shading::gouraud: return "gouraud";
    case Shading::phong: return "phong";
  }
  return "?";
}

const char* shading_title(Shading s) {
  switch (s) {
    case Shading::mask: return "mask";
    case Shading::flat: return "flat";
    case Shading::gouraud: return "Gouraud";
    case Shading::phong: return "Phong";
  }
  return "?";
}

const char* two_sided_name(TwoSided t) {
  switch (t) {
    case TwoSided::off: return "off";
    case TwoSided::on: return "on";
    case TwoSided::automatic: return "auto";
  }
  return "?";
}

bool parse_two_sided(const std::string& name, TwoSided& out) {
  for (TwoSided t : {TwoSided::off, TwoSided::on, TwoSided::automatic})
    if (name == two_sided_name(t)) {
      out = t;
      return true;
    }
  return false;
}

bool parse_shading(const std::string& name, Shading& out) {
  for (Shading s : {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong})
    if (name == shading_name(s)) {
      out = s;
      return true;
    }
  return false;
}

}  // namespace shadelab
