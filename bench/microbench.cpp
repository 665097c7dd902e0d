// Google Benchmark microbenchmarks of the pipeline's kernels, on the issue-5
// scene (UV sphere, 1920x1080), single-threaded:
//   vertex stage, triangle setup + binning, rasterization of every tile,
//   the shading kernel (per instruction-set variant), whole frames.
//   shadelab_microbench [--benchmark_filter=...]
// The ISA argument of the kernel benchmarks: 0 baseline (SSE2), 1 AVX2,
// 2 AVX-512; a variant the CPU lacks is skipped.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <optional>

#include "bench_scene.h"
#include "illumination/lights.h"
#include "pipeline/binner.h"
#include "pipeline/rasterizer.h"
#include "pipeline/resolve.h"
#include "pipeline/triangle_setup.h"
#include "pipeline/vertex_stage.h"
#include "shadelab/illumination.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

constexpr int kW = 1920, kH = 1080;

// The stages' inputs for one mesh, built once and cached.
struct Prepared {
  Scene scene;
  ShadeEnv env;
  std::vector<ShadeMaterial> materials;
  std::optional<VertexStageInput> vin;
  VertexBuffers vb;
  TileGrid grid;
  std::vector<SetupChunk> chunks;
  std::vector<TileBins> bins;
  std::uint32_t chunk_count = 0;

  explicit Prepared(int segments) : scene(bench::issue5_scene(segments, segments)) {
    env.eye = scene.camera.eye;
    prepare_lights(scene.lights, env.lights);
    const Material& m = scene.mesh.materials[0];
    ShadeMaterial sm;
    sm.ambient = m.ka * scene.ambient, sm.kd = m.kd, sm.ks = m.ks, sm.m = m.shininess;
    materials = {sm};
    const Viewport vp(kW, kH);
    vin.emplace(VertexStageInput{&scene.mesh, scene.model,
                           scene.camera.projection(static_cast<float>(kW) / kH) * scene.camera.view(), vp,
                           &shading_mode(Shading::phong), &env, &materials, find_illumination_model("blinn-phong")->shade});
    run_vertex_stage(*vin, vb);
    grid.tile = 128, grid.tiles_x = (kW + 127) / 128, grid.tiles_y = (kH + 127) / 128;
    const auto n = static_cast<std::uint32_t>(scene.mesh.triangles.size());
    chunk_count = (n + kChunkTriangles - 1) / kChunkTriangles;
    chunks.resize(chunk_count);
    bins.resize(chunk_count);
    const SetupInput sin = setup_input();
    for (std::uint32_t c = 0; c < chunk_count; ++c) {
      setup_chunk(sin, c * kChunkTriangles, std::min(n, (c + 1) * kChunkTriangles), chunks[c]);
      bin_chunk(chunks[c], grid, bins[c]);
    }
  }
  SetupInput setup_input() const {
    return SetupInput{&scene.mesh, &vb, Viewport(kW, kH), false, &shading_mode(Shading::phong), nullptr, &env,
                      &materials, vin->shade};
  }
};

Prepared& prepared(int segments) {
  static std::map<int, std::unique_ptr<Prepared>> cache;
  auto& p = cache[segments];
  if (!p) p = std::make_unique<Prepared>(segments);
  return *p;
}

bool use_isa(benchmark::State& state, int arg) {
  const auto want = static_cast<KernelIsa>(arg);
  if (set_kernel_isa(want) != want) {
    state.SkipWithError("instruction set not supported by this CPU");
    return false;
  }
  state.SetLabel(kernel_isa_name(want));
  return true;
}

void BM_VertexStage(benchmark::State& state) {
  Prepared& p = prepared(static_cast<int>(state.range(0)));
  VertexBuffers vb;
  for (auto _ : state) {
    run_vertex_stage(*p.vin, vb);
    benchmark::DoNotOptimize(vb.screen.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.scene.mesh.positions.size()));
}
BENCHMARK(BM_VertexStage)->Arg(224)->Arg(708)->Unit(benchmark::kMillisecond);

void BM_SetupAndBin(benchmark::State& state) {
  Prepared& p = prepared(static_cast<int>(state.range(0)));
  const SetupInput sin = p.setup_input();
  const auto n = static_cast<std::uint32_t>(p.scene.mesh.triangles.size());
  std::vector<SetupChunk> chunks(p.chunk_count);
  std::vector<TileBins> bins(p.chunk_count);
  for (auto _ : state) {
    for (std::uint32_t c = 0; c < p.chunk_count; ++c) {
      setup_chunk(sin, c * kChunkTriangles, std::min(n, (c + 1) * kChunkTriangles), chunks[c]);
      bin_chunk(chunks[c], p.grid, bins[c]);
    }
    benchmark::DoNotOptimize(chunks.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_SetupAndBin)->Arg(224)->Arg(708)->Unit(benchmark::kMillisecond);

// Every tile of the frame: clear, rasterize its pieces (depth test, ids, weights).
void BM_RasterAllTiles(benchmark::State& state) {
  Prepared& p = prepared(static_cast<int>(state.range(0)));
  if (!use_isa(state, static_cast<int>(state.range(1)))) return;
  TileBuffers tile;
  std::uint64_t fragments = 0;
  for (auto _ : state) {
    for (int t = 0; t < p.grid.count(); ++t) {
      const int ts = p.grid.tile, x0 = (t % p.grid.tiles_x) * ts, y0 = (t / p.grid.tiles_x) * ts;
      tile.reset(x0, y0, std::min(ts, kW - x0), std::min(ts, kH - y0), ts);
      tile.fragments = 0;
      rasterize_tile(p.chunks, p.bins, p.chunk_count, t, tile, true);
      fragments += tile.fragments;
    }
  }
  set_kernel_isa(best_kernel_isa());
  // A tile geometry that disagrees with the binning rasterizes nothing (this
  // benchmark once timed empty tiles): refuse to report such a run.
  if (fragments == 0) state.SkipWithError("no fragments: tiles do not match the binning grid");
  state.counters["fragments/frame"] = static_cast<double>(fragments) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RasterAllTiles)
    ->ArgsProduct({{224, 708}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

// One batch of kShadeBatch points through the lecture's model, two lights.
void BM_ShadeBatch(benchmark::State& state) {
  Prepared& p = prepared(224);
  if (!use_isa(state, static_cast<int>(state.range(0)))) return;
  ShadeBatch in;
  for (int i = 0; i < kShadeBatch; ++i) {
    const float a = 0.05f * static_cast<float>(i);
    const glm::vec3 n = glm::normalize(glm::vec3(std::sin(a), std::cos(a) * 0.5f, 0.8f));
    in.px[i] = n.x, in.py[i] = n.y, in.pz[i] = n.z;
    in.nx[i] = n.x, in.ny[i] = n.y, in.nz[i] = n.z;
  }
  for (auto _ : state) {
    ShadeBatch b = in;
    p.vin->shade(p.env, p.materials[0], b, kShadeBatch);  // blinn-phong
    benchmark::DoNotOptimize(b.r);
  }
  set_kernel_isa(best_kernel_isa());
  state.SetItemsProcessed(state.iterations() * kShadeBatch);
}
BENCHMARK(BM_ShadeBatch)->Arg(0)->Arg(1)->Arg(2);

// Whole frames through the public API (vertex .. resolve), single-threaded.
void BM_Frame(benchmark::State& state) {
  Prepared& p = prepared(static_cast<int>(state.range(0)));
  RenderSettings rs;
  rs.width = kW, rs.height = kH, rs.threads = 1;
  rs.shading = state.range(1) ? Shading::phong : Shading::gouraud;
  state.SetLabel(shading_name(rs.shading));
  Renderer r(rs);
  for (auto _ : state) benchmark::DoNotOptimize(r.render(p.scene).color.data());
}
BENCHMARK(BM_Frame)->ArgsProduct({{224, 708}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
