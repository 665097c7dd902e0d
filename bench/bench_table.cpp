// The benchmark table of issue 5: the UV-sphere scene at 1920x1080, 100k and
// 1M triangles, Gouraud and Phong, 1 and 2 threads; then how the frame time
// grows with the triangle count and with the resolution.
//
//   bench_table [--frames N] [--warmup N] [--no-scaling] [--only-scaling] [--no-gl]
//
// With the llvmpipe harness built (gl_reference.h), each 2-thread row of the
// issue table also renders the same scene with Mesa llvmpipe (LP_NUM_THREADS
// = 2) in the same child process, right after shadelab's frames: its median,
// min and max over as many frames, the ratio shadelab / llvmpipe of the
// medians, and how closely the two images agree (2/255 on >= 99.5 % of the
// pixels both cover is the issue's bar).
//
// Each group of cases runs in a child process (fork), so the peak resident
// memory reported for it is that of generating its mesh and rendering it,
// measured by the kernel (wait4 ru_maxrss), not an estimate.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "gl_reference.h"
#include "pipeline/build_info.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

#ifndef SHADELAB_BUILD_TYPE
#define SHADELAB_BUILD_TYPE "unknown"
#endif

struct Config {
  int segments;
  int width, height;
  Shading shading;
  int threads;
};

struct Result {
  double med = 0, min = 0, max = 0;
  double cpu = 0;  // median process CPU time per frame (all threads), ms
  double vertex = 0, setup = 0, raster = 0, shade = 0;  // medians of the per-stage times
  std::uint64_t triangles = 0, shaded = 0;
  // llvmpipe, same scene and mode (2-thread rows, when the harness is built)
  bool gl = false;
  double gl_med = 0, gl_min = 0, gl_max = 0;
  double gl_within_2 = 0;  // fraction of pixels covered in both within 2/255
  std::uint64_t gl_mismatch = 0;  // pixels covered in one image only
  double gl_max_abs = 0;          // largest channel error, in 8-bit steps
  double shadelab_peak_mib = 0;   // the child's own peak RSS, without llvmpipe's process (0: llvmpipe did not run)
};

int g_frames = 30, g_warmup = 5;
bool g_gl = true;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// CPU time, ms: unlike wall time it does not grow while the machine's other
// load keeps our threads waiting. The whole process (every thread) for
// multi-threaded frames; the calling thread alone for 1-thread frames, which
// run there entirely (the process total would also count the idle OpenMP
// worker still spinning after the previous, interleaved 2-thread frame).
double cpu_ms(bool whole_process) {
  timespec ts{};
  clock_gettime(whole_process ? CLOCK_PROCESS_CPUTIME_ID : CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Renders the configs (same image size and mode, different thread counts)
// with one Renderer, in turns of kTurn frames each: 1 thread, 2 threads, 1,
// 2, ... The machine drifts between a fast and a slow state over minutes
// (see docs/performance.md); taking turns lets both thread counts see the
// same states, so their ratio (the speed-up column) does not depend on which
// one happened to run in the slow phase. The first frame of each turn is not
// counted: right after a switch the caches hold what the other thread count
// left (alternating single frames made 1 thread look up to 25 % slower).
// One Renderer keeps the peak memory that of one render.
constexpr int kTurn = 5;

#ifdef SHADELAB_HAVE_OSMESA
// llvmpipe's frames of `c` (same warm-up and frame counts as shadelab's), and
// its image against shadelab's `frame`, in a child process of its own, so
// that llvmpipe's memory and threads never count in (or run beside) the
// shadelab rows measured after it; its context is the process' first, so
// it sets LP_NUM_THREADS.
void measure_gl(const Scene& scene, const Config& c, const Frame& frame, Result& o) {
  int fds[2];
  if (pipe(fds) != 0) std::abort();
  std::fflush(stdout);
  static bool named = false;  // the context's renderer is printed once
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    bench::GlReference gl(c.width, c.height, c.threads);
    if (!named) std::printf("  (llvmpipe context: %s)\n", gl.renderer().c_str());
    std::fflush(stdout);  // this process leaves by _exit
    gl.load(scene);
    for (int i = 0; i < g_warmup; ++i) gl.render(c.shading);
    std::vector<double> ms;
    for (int i = 0; i < g_frames; ++i) ms.push_back(gl.render(c.shading));
    Result g;
    g.gl = true;
    g.gl_med = median(ms);
    g.gl_min = *std::min_element(ms.begin(), ms.end());
    g.gl_max = *std::max_element(ms.begin(), ms.end());
    const bench::GlAgreement a = bench::compare_with_gl(bench::frame_image(frame), gl.image());
    g.gl_within_2 = a.within_2;
    g.gl_mismatch = a.coverage_mismatch;
    g.gl_max_abs = a.max_abs * 255.0;
    _exit(write(fds[1], &g, sizeof g) == static_cast<ssize_t>(sizeof g) ? 0 : 1);
  }
  close(fds[1]);
  named = true;
  Result g;
  std::size_t got = 0;
  while (got < sizeof g) {
    const ssize_t n = read(fds[0], reinterpret_cast<char*>(&g) + got, sizeof g - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof g || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "llvmpipe child failed\n");
    return;
  }
  o.gl = true;
  o.gl_med = g.gl_med, o.gl_min = g.gl_min, o.gl_max = g.gl_max;
  o.gl_within_2 = g.gl_within_2, o.gl_mismatch = g.gl_mismatch, o.gl_max_abs = g.gl_max_abs;
}
#endif

std::vector<Result> measure(const Scene& scene, const std::vector<Config>& cs) {
  RenderSettings rs;
  rs.width = cs[0].width, rs.height = cs[0].height, rs.shading = cs[0].shading;
  Renderer r(rs);
  const auto use = [&](const Config& c) {
    rs.threads = c.threads;
    r.set_settings(rs);
  };
  for (const Config& c : cs) {
    use(c);
    for (int i = 0; i < g_warmup; ++i) r.render(scene);
  }
  struct Samples {
    std::vector<double> total, cpu, vert, setup, raster, shade;
  };
  std::vector<Samples> smp(cs.size());
  for (int done = 0; done < g_frames; done += kTurn)
    for (std::size_t k = 0; k < cs.size(); ++k) {
      use(cs[k]);
      r.render(scene);  // the switch's frame, not counted
      Samples& m = smp[k];
      const bool whole = cs[k].threads != 1;
      for (int i = done; i < std::min(g_frames, done + kTurn); ++i) {
        const double c0 = cpu_ms(whole);
        const auto t0 = std::chrono::steady_clock::now();
        r.render(scene);
        m.total.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        m.cpu.push_back(cpu_ms(whole) - c0);
        const RenderStats& st = r.stats();
        m.vert.push_back(st.ms_vertex), m.setup.push_back(st.ms_setup), m.raster.push_back(st.ms_raster),
            m.shade.push_back(st.ms_shade);
      }
    }
  std::vector<Result> out(cs.size());
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const Samples& m = smp[k];
    Result& o = out[k];
    o.med = median(m.total);
    o.cpu = median(m.cpu);
    o.min = *std::min_element(m.total.begin(), m.total.end());
    o.max = *std::max_element(m.total.begin(), m.total.end());
    o.vertex = median(m.vert), o.setup = median(m.setup), o.raster = median(m.raster), o.shade = median(m.shade);
    o.triangles = r.stats().triangles_in;
    o.shaded = r.stats().pixels_shaded;
  }
#ifdef SHADELAB_HAVE_OSMESA
  if (g_gl)
    for (std::size_t k = 0; k < cs.size(); ++k)
      if (cs[k].threads == 2) measure_gl(scene, cs[k], r.render(scene), out[k]);
  struct rusage self {};
  getrusage(RUSAGE_SELF, &self);  // this process alone: the llvmpipe processes are its children
  if (g_gl)
    for (Result& o : out) o.shadelab_peak_mib = static_cast<double>(self.ru_maxrss) / 1024.0;
#endif
  return out;
}

// Renders every config of one group (same mesh) in a child process; returns
// the results and the child's peak RSS in MiB.
std::vector<Result> run_group(int segments, const std::vector<Config>& configs, double& peak_mib) {
  int fds[2];
  if (pipe(fds) != 0) std::abort();
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const Scene scene = bench::issue5_scene(segments, segments);
    // Consecutive configs that differ only in the thread count are measured together (interleaved).
    for (std::size_t i = 0; i < configs.size();) {
      std::size_t j = i + 1;
      while (j < configs.size() && configs[j].width == configs[i].width && configs[j].height == configs[i].height &&
             configs[j].shading == configs[i].shading)
        ++j;
      const std::vector<Result> rs = measure(scene, std::vector<Config>(configs.begin() + static_cast<std::ptrdiff_t>(i),
                                                                       configs.begin() + static_cast<std::ptrdiff_t>(j)));
      for (const Result& r : rs)
        if (write(fds[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) _exit(1);
      i = j;
    }
    _exit(0);
  }
  close(fds[1]);
  std::vector<Result> out(configs.size());
  std::size_t got = 0;
  char* dst = reinterpret_cast<char*>(out.data());
  const std::size_t want = out.size() * sizeof(Result);
  while (got < want) {
    const ssize_t n = read(fds[0], dst + got, want - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fds[0]);
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  if (got != want || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "benchmark child failed\n");
    std::exit(1);
  }
  peak_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: KiB
  return out;
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

double load1() {
  double l[3] = {0, 0, 0};
  return getloadavg(l, 3) > 0 ? l[0] : -1;
}

void print_header() {
  std::printf("shadelab bench_table\n");
  std::printf("  machine : %s, %ld hardware threads, load average %.2f at start\n", cpu_model().c_str(),
              sysconf(_SC_NPROCESSORS_ONLN), load1());
  std::printf("  build   : %s, compiler %s, flags -ffp-contract=off (no fast-math)\n", SHADELAB_BUILD_TYPE, __VERSION__);
  std::printf("  ISA     : %s\n", build_info::isa_summary().c_str());
  std::printf("  frames  : median/min/max of %d frames after %d warm-up frames, Renderer::render() wall time;\n"
              "            the 1- and 2-thread rows of a mode take turns of %d frames (+1 uncounted)\n",
              g_frames, g_warmup, kTurn);
#ifdef SHADELAB_HAVE_OSMESA
  if (g_gl) {
    std::printf("  llvmpipe: OSMesa, LP_NUM_THREADS=2, the same frame counts, glFinish per frame; gouraud = fixed\n"
                "            function, phong = GLSL per-fragment (bench/gl_reference.h)\n\n");
    return;
  }
#endif
  std::printf("  %s\n\n", g_gl ? bench::kGlReferenceMissing : "llvmpipe: skipped (--no-gl)");
}

void table() {
  std::printf("== issue 5 table: UV sphere at 1920x1080 ==\n");
  std::printf("%-10s %-8s %3s %9s %9s %9s %9s  %7s %7s %7s %7s  %8s %9s\n", "triangles", "mode", "thr", "median", "min",
              "max", "cpu", "vertex", "setup", "raster", "shade", "speedup", "peak RSS");
  for (int seg : {224, 708}) {
    std::vector<Config> configs;
    for (Shading mode : {Shading::gouraud, Shading::phong})
      for (int t : {1, 2}) configs.push_back({seg, 1920, 1080, mode, t});
    double peak = 0;
    const std::vector<Result> res = run_group(seg, configs, peak);
    for (std::size_t i = 0; i < configs.size(); ++i) {
      const Config& c = configs[i];
      const Result& r = res[i];
      char speedup[32] = "";
      if (c.threads == 2) std::snprintf(speedup, sizeof speedup, "%.2fx", res[i - 1].med / r.med);
      std::printf("%-10llu %-8s %3d %7.2fms %7.2fms %7.2fms %7.2fms  %7.2f %7.2f %7.2f %7.2f  %8s %7.0fMB\n",
                  static_cast<unsigned long long>(r.triangles), shading_name(c.shading), c.threads, r.med, r.min,
                  r.max, r.cpu, r.vertex, r.setup, r.raster, r.shade, speedup,
                  r.shadelab_peak_mib > 0 ? r.shadelab_peak_mib : peak);
      if (r.gl)
        std::printf("%-10s %-8s %3s %7.2fms %7.2fms %7.2fms  ratio shadelab/llvmpipe %.3f;  images: %.3f %% of "
                    "pixels within 2/255 (max %.0f/255), %llu covered in one only\n",
                    "  llvmpipe", shading_name(c.shading), "2", r.gl_med, r.gl_min, r.gl_max, r.med / r.gl_med,
                    100.0 * r.gl_within_2, r.gl_max_abs, static_cast<unsigned long long>(r.gl_mismatch));
    }
  }
  std::printf("(cpu: median CPU time per frame summed over threads; per-stage columns: medians in ms of wall time,\n"
              " raster/shade split the tile phase by busy time)\n");
  std::printf("(peak RSS: the child process that generated the mesh and rendered these rows; llvmpipe runs in\n"
              " a process of its own, not counted)\n\n");
}

void chart_row(const char* label, double ms, double max_ms) {
  const int width = max_ms > 0 ? static_cast<int>(50.0 * ms / max_ms + 0.5) : 0;
  std::printf("  %-12s %8.2f ms |%s\n", label, ms, std::string(static_cast<std::size_t>(width), '#').c_str());
}

void scaling() {
  std::printf("== time vs triangle count: 1920x1080, 2 threads ==\n");
  std::printf("%-10s %-8s %9s %9s %9s %11s %12s\n", "triangles", "mode", "median", "min", "max", "ns/triangle",
              "shaded px");
  const int segs[] = {23, 40, 71, 126, 224, 398, 708};  // 2 s (s-1) triangles: 1k .. 1M
  std::vector<std::pair<std::string, double>> chart;
  for (int seg : segs) {
    std::vector<Config> configs = {{seg, 1920, 1080, Shading::gouraud, 2}, {seg, 1920, 1080, Shading::phong, 2}};
    double peak = 0;
    const auto res = run_group(seg, configs, peak);
    for (std::size_t i = 0; i < configs.size(); ++i) {
      const Result& r = res[i];
      std::printf("%-10llu %-8s %7.2fms %7.2fms %7.2fms %11.1f %12llu\n", static_cast<unsigned long long>(r.triangles),
                  shading_name(configs[i].shading), r.med, r.min, r.max, 1e6 * r.med / static_cast<double>(r.triangles),
                  static_cast<unsigned long long>(r.shaded));
      if (configs[i].shading == Shading::phong) chart.emplace_back(std::to_string(r.triangles) + " tri", r.med);
    }
  }
  double mx = 0;
  for (auto& c : chart) mx = std::max(mx, c.second);
  std::printf("phong, median:\n");
  for (auto& c : chart) chart_row(c.first.c_str(), c.second, mx);
  std::printf("\n");

  std::printf("== time vs resolution: 99,904 triangles, phong, 2 threads ==\n");
  std::printf("%-11s %10s %9s %9s %9s %11s %12s\n", "size", "pixels", "median", "min", "max", "ns/pixel", "shaded px");
  const int sizes[][2] = {{256, 256}, {512, 512}, {1024, 768}, {1920, 1080}, {2560, 1440}, {3840, 2160}};
  std::vector<Config> configs;
  for (auto& s : sizes) configs.push_back({224, s[0], s[1], Shading::phong, 2});
  double peak = 0;
  const auto res = run_group(224, configs, peak);
  chart.clear();
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const Result& r = res[i];
    const double px = static_cast<double>(configs[i].width) * configs[i].height;
    const std::string label = std::to_string(configs[i].width) + "x" + std::to_string(configs[i].height);
    std::printf("%-11s %10.0f %7.2fms %7.2fms %7.2fms %11.2f %12llu\n", label.c_str(), px, r.med, r.min, r.max,
                1e6 * r.med / px, static_cast<unsigned long long>(r.shaded));
    chart.emplace_back(label, r.med);
  }
  mx = 0;
  for (auto& c : chart) mx = std::max(mx, c.second);
  std::printf("phong, median:\n");
  for (auto& c : chart) chart_row(c.first.c_str(), c.second, mx);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool do_scaling = true, do_table = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) g_frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--warmup") && i + 1 < argc) g_warmup = std::max(0, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--no-scaling")) do_scaling = false;
    else if (!std::strcmp(argv[i], "--only-scaling")) do_table = false;
    else if (!std::strcmp(argv[i], "--no-gl")) g_gl = false;
    else {
      std::fprintf(stderr, "usage: bench_table [--frames N] [--warmup N] [--no-scaling] [--only-scaling] [--no-gl]\n");
      return 2;
    }
  }
  print_header();
  if (do_table) table();
  if (do_scaling) scaling();
  std::printf("load average at end: %.2f\n", load1());
  return 0;
}
