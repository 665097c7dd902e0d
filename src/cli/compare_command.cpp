// `shadelab compare`: the same scene in several modes (and tessellations,
// models, or the lecture's build-up of terms), as one labelled contact sheet,
// with error heatmaps against the analytic reference when there is one.
// Scene flags mean what they mean for `shadelab render` (same parsers, same
// resolve_scene); only the default size is smaller (panels).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>

#include "cli/cli_common.h"
#include "cli/scene_flags.h"
#include "core/strict_parse.h"
#include "shadelab/analytic.h"
#include "shadelab/report/contact_sheet.h"
#include "shadelab/lab/convergence.h"
#include "shadelab/diff.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

struct Args {
  std::vector<std::string> models;
  std::string output, scene_file, shape, modes = "flat,gouraud,phong", levels, title;
  SceneFlags scene;  // camera, lights, material, size, lighting (shared with render)
  std::optional<double> heatmap_scale;
  int threads = 0, ssaa = 1;
  bool terms_sequence = false, no_heatmaps = false;
};

struct Renders {
  Renderer renderer;
  int ssaa = 1;
  // The panel image (super-sampled when ssaa > 1).
  Image panel(const Scene& scene, RenderSettings rs) {
    rs.width *= ssaa, rs.height *= ssaa;
    renderer.set_settings(rs);
    return box_downsample(renderer.render(scene), ssaa);
  }
  Image exact_panel(const AnalyticShape& shape, const Scene& scene, RenderSettings rs) const {
    rs.width *= ssaa, rs.height *= ssaa;
    Frame f;
    render_analytic(shape, scene, rs, f);
    return box_downsample(f, ssaa);
  }
};

std::string triangles_text(std::size_t n) { return std::to_string(n) + (n == 1 ? " triangle" : " triangles"); }

int run(const Args& a) {
  if (a.models.empty() && a.shape.empty()) throw UsageError("give a MODEL (or several) or --shape; see shadelab compare --help");
  if (!a.models.empty() && !a.shape.empty()) throw UsageError("give either MODEL files or --shape, not both");
  if (!a.levels.empty() && a.shape.empty()) throw UsageError("--levels tessellates the analytic --shape; it needs --shape");
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (ext != ".svg" && ext != ".png") throw UsageError("-o: the contact sheet is .svg or .png, got '" + a.output + "'");
  if (a.ssaa < 1 || a.ssaa > 8) throw UsageError("--ssaa must be in [1, 8]");
  if (a.heatmap_scale && !(*a.heatmap_scale > 0 && std::isfinite(*a.heatmap_scale)))
    throw UsageError("--heatmap-scale must be a finite number > 0");
  check_threads_flag(a.threads);
  for (const std::string& m : a.models) {
    std::error_code ec;
    if (std::filesystem::exists(a.output, ec) && std::filesystem::equivalent(a.output, m, ec))
      throw UsageError("output " + a.output + " is the input file " + m);
  }

  const std::vector<Shading> modes = parse_modes(a.modes, "--modes");
  std::vector<int> levels;
  if (!a.shape.empty()) {
    for (float v : parse_float_list(a.levels.empty() ? "16" : a.levels, "--levels")) {
      if (v < 3 || v > 4096 || v != std::floor(v)) throw UsageError("--levels: each level is an integer in [3, 4096]");
      levels.push_back(static_cast<int>(v));
    }
  }

  SceneSpec base_spec;
  if (!a.scene_file.empty()) base_spec = parse_scene_json(a.scene_file);
  SceneSpec from_flags;
  apply_scene_flags(a.scene, from_flags);
  merge_spec(base_spec, from_flags);
  if (!base_spec.width && a.scene.size.empty()) base_spec.width = 240, base_spec.height = 180;
  RenderSettings base;
  base.threads = a.threads;

  std::optional<AnalyticShape> shape;
  if (!a.shape.empty()) {
    if (base_spec.model) throw UsageError("the scene file names a model; --shape renders an analytic surface instead");
    shape = parse_shape(a.shape);
    frame_spec_for_shape(*shape, base_spec);
  }

  // What each row shows: a model, or the shape at one level.
  struct Subject {
    std::string label;  // row caption prefix
    ResolvedScene resolved;
  };
  std::vector<Subject> subjects;
  if (shape) {
    const ResolvedScene rs = resolve_scene(base_spec, base, Limits{});
    for (const auto& w : rs.warnings) warn(w);
    for (int level : levels) {
      Subject s{"L" + std::to_string(level), rs};
      std::vector<Material> materials = s.resolved.scene.mesh.materials;
      s.resolved.scene.mesh = tessellate(*shape, level);
      s.resolved.scene.mesh.materials = materials;
      subjects.push_back(std::move(s));
    }
  } else {
    for (const std::string& m : a.models) {
      SceneSpec spec = base_spec;
      spec.model = m;
      Subject s{std::filesystem::path(m).filename().string(), resolve_scene(spec, base, Limits{})};
      for (const auto& w : s.resolved.warnings) warn(w);
      subjects.push_back(std::move(s));
    }
  }

  Renders R{Renderer(base), a.ssaa};
  ContactSheet sheet;
  const RenderSettings& s0 = subjects.front().resolved.settings;
  std::string mode_list;
  for (Shading m : modes) mode_list += (mode_list.empty() ? "" : ", ") + std::string(shading_title(m));
  sheet.title = !a.title.empty() ? a.title
                                 : (shape ? shape_to_string(*shape) : subjects.size() == 1 ? subjects.front().label : std::string("models")) +
                                       ": " + (a.terms_sequence ? "ambient, + diffuse, + specular" : mode_list) + " (" +
                                       std::to_string(s0.width) + "x" + std::to_string(s0.height) + ", " + s0.lighting +
                                       (a.ssaa > 1 ? ", " + std::to_string(a.ssaa) + "x" + std::to_string(a.ssaa) + " SSAA" : "") + ")";

  struct PendingHeat {
    std::size_t row, col;
    DiffResult diff;
    std::string caption;
  };
  std::vector<PendingHeat> heats;
  double max_err = 0;

  try {
    for (const Subject& sub : subjects) {
      const Scene& scene = sub.resolved.scene;
      const RenderSettings& rs0 = sub.resolved.settings;
      const std::string tris = triangles_text(scene.mesh.triangle_count());
      if (a.terms_sequence) {
        struct Step {
          const char* name;
          Terms terms;
          bool mask;
        };
        const Step steps[] = {{"unlit mask", {}, true},
                              {"ambient", {true, false, false}, false},
                              {"+ diffuse", {true, true, false}, false},
                              {"+ specular", {true, true, true}, false}};
        for (Shading m : modes) {
          std::vector<SheetPanel> row;
          for (const Step& st : steps) {
            RenderSettings rs = rs0;
            rs.shading = st.mask ? Shading::mask : m;
            rs.terms = st.terms;
            const std::string which = subjects.size() > 1 || shape ? sub.label + ", " : "";
            row.push_back({R.panel(scene, rs), std::string(st.name) + "\n" + shading_title(m) + ", " + which + tris});
          }
          sheet.rows.push_back(std::move(row));
        }
        if (shape && &sub == &subjects.back()) {
          std::vector<SheetPanel> row;
          for (const Step& st : steps) {
            RenderSettings rs = rs0;
            rs.shading = st.mask ? Shading::mask : Shading::phong;
            rs.terms = st.terms;
            row.push_back({R.exact_panel(*shape, scene, rs), std::string(st.name) + "\nexact (ray cast)"});
          }
          sheet.rows.push_back(std::move(row));
        }
        continue;
      }

      std::vector<SheetPanel> row;
      Frame truth;
      Image truth_img;
      Coverage truth_cov;
      if (shape) {
        render_analytic(*shape, scene, rs0, truth);
        truth_img = image_of(truth);
        truth_cov.assign(truth.coverage.begin(), truth.coverage.end());
      }
      const std::size_t row_index = sheet.rows.size();
      for (Shading m : modes) {
        RenderSettings rs = rs0;
        rs.shading = m;
        row.push_back({R.panel(scene, rs), std::string(shading_title(m)) + "\n" + (shape ? sub.label + ": " : "") + tris});
        if (shape && !a.no_heatmaps) {
          // Reference comparison at one sample per pixel, whatever --ssaa says.
          R.renderer.set_settings(rs);
          const Frame& f = R.renderer.render(scene);
          DiffResult d = diff_images(image_of(f), truth_img, Coverage(f.coverage.begin(), f.coverage.end()), truth_cov);
          char cap[160];
          std::snprintf(cap, sizeof cap, "|%s - exact|\nRMSE %.4f, max %.3f", shading_title(m), d.rmse, d.max_abs);
          if (std::isfinite(d.max_abs)) max_err = std::max(max_err, d.max_abs);
          heats.push_back({row_index + 1, row.size() - 1, std::move(d), cap});
        }
      }
      if (shape) row.push_back({R.exact_panel(*shape, scene, rs0), "exact (ray cast)\n" + shape_to_string(*shape)});
      sheet.rows.push_back(std::move(row));
      if (shape && !a.no_heatmaps) sheet.rows.emplace_back();
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  if (!heats.empty()) {
    const double scale = a.heatmap_scale ? *a.heatmap_scale : (max_err > 0 ? max_err : 1.0 / 255.0);
    for (PendingHeat& h : heats) {
      auto& row = sheet.rows[h.row];
      if (row.size() <= h.col) row.resize(h.col + 1);
      row[h.col] = SheetPanel{render_heatmap(h.diff, scale), h.caption};
    }
    char note[240];
    std::snprintf(note, sizeof note,
                  "Heatmaps: per pixel, the largest channel error against the ray-cast shape, measured at 1 sample per pixel; "
                  "one scale for all, black 0 to white %.3g; magenta: covered by only one of the two.",
                  scale);
    sheet.notes.push_back(note);
  }
  write_sheet(a.output, sheet);
  if (isatty(STDERR_FILENO)) std::cerr << "wrote " << a.output << "\n";
  return kExitOk;
}

}  // namespace

void add_compare_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("compare", "Render one scene in several modes (tessellations, models, terms) as a "
                                                "labelled contact sheet, with error heatmaps against the analytic shape");
  cmd->footer(std::string("Rows: one per MODEL, or per --levels of --shape (then each mode's error heatmap below it and the\n"
                          "exact ray-cast render at the end). --terms-sequence: per mode, the lecture's build-up: unlit mask,\n"
                          "ambient, + diffuse, + specular. Scene flags as for `shadelab render` (default size 240x180).\n"
                          "Output: .svg (PNG panels embedded as base64, captions as SVG text) or .png (bitmap-font captions).\n") +
              kExitCodesHelp);
  cmd->add_option("model", a->models, "OBJ file(s), one row each");
  cmd->add_option("-o,--output", a->output, "contact sheet: .svg or .png")->required();
  cmd->add_option("--shape", a->shape, "analytic shape: sphere:CX,CY,CZ,R | torus:CX,CY,CZ,R,r | plane:CX,CY,CZ,SIZE");
  cmd->add_option("--modes", a->modes, "comma-separated: flat,gouraud,phong")->capture_default_str();
  cmd->add_option("--levels", a->levels, "with --shape: tessellation levels, one row each (default 16)");
  cmd->add_flag("--terms-sequence", a->terms_sequence, "rows of the build-up: mask, ambient, + diffuse, + specular");
  cmd->add_option("--ssaa", a->ssaa, "super-sample N x N per pixel for the panels (heatmaps stay at 1 sample)")->capture_default_str();
  cmd->add_option("--heatmap-scale", a->heatmap_scale, "error shown as white (default: the largest error on the sheet)");
  cmd->add_flag("--no-heatmaps", a->no_heatmaps, "with --shape: leave out the error heatmaps");
  cmd->add_option("--title", a->title, "sheet title (default: what is compared)");
  cmd->add_option("--scene", a->scene_file, "scene JSON file (flags override it)");
  add_scene_flags(*cmd, a->scene, "panel size WxH (default 240x180)");
  cmd->add_option("--threads", a->threads, "worker threads (default: all)");
  cmd->callback([a, &exit_code] { exit_code = guarded([&] { return run(*a); }); });
}

}  // namespace shadelab::cli
