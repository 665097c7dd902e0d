// `shadelab compare`: the same scene in several modes (and tessellations,
// models, or the lecture's build-up of terms), as one labelled contact sheet,
// with error heatmaps against the analytic reference when there is one.
// The scene comes through the scene-request path `shadelab render` uses
// (same flags, same limits, same resolve_scene); only the default size is
// smaller (panels).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "cli/limit_flags.h"
#include "cli/scene_flags.h"
#include "cli/scene_request.h"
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
  std::string output, modes = "flat,gouraud,phong", levels, title;
  SceneFlags scene;   // the scene flag group (shared with render and budget)
  LimitFlags limits;  // --max-* as render
  ThreadsFlag threads;
  std::optional<double> heatmap_scale;
  int ssaa = 1;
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

// A tessellation is held to --max-triangles as a loaded model is.
void check_tessellation(const Mesh& mesh, int level, const Limits& limits) {
  if (mesh.triangle_count() > limits.max_triangles)
    throw LimitError("--levels " + std::to_string(level) + ": the tessellation has " + std::to_string(mesh.triangle_count()) +
                     " triangles, over the limit of " + std::to_string(limits.max_triangles) + " (raise it with --max-triangles)");
}

std::string triangles_text(std::size_t n) { return std::to_string(n) + (n == 1 ? " triangle" : " triangles"); }

int run(const Args& a) {
  SceneRequest req = build_scene_request(a.scene, a.limits, a.threads, a.models.empty() ? "" : a.models.front(),
                                         glm::ivec2(240, 180));
  const std::vector<Shading> modes = parse_modes(a.modes, "--modes");
  const std::vector<int> levels = parse_levels(a.levels.empty() ? "16" : a.levels);
  if (a.models.empty() && !req.shape && !req.spec.model) throw UsageError("give a MODEL (or several) or --shape; see shadelab compare --help");
  if (!a.levels.empty() && !req.shape) throw UsageError("--levels tessellates the analytic --shape; it needs --shape");
  if (a.ssaa < 1 || a.ssaa > 8) throw UsageError("--ssaa must be in [1, 8]");
  if (a.heatmap_scale && !(*a.heatmap_scale > 0 && std::isfinite(*a.heatmap_scale)))
    throw UsageError("--heatmap-scale must be a finite number > 0");
  check_output_file(a.output, "-o", {".svg", ".png"});
  refuse_overwriting_inputs(a.output, a.scene, req);
  for (const std::string& m : a.models) refuse_overwriting_input(a.output, m);
  const std::optional<AnalyticShape>& shape = req.shape;

  // What each row shows: a model, or the shape at one level.
  struct Subject {
    std::string label;  // row caption prefix
    ResolvedScene resolved;
  };
  std::vector<Subject> subjects;
  if (shape) {
    const ResolvedScene rs = resolve_request(req);
    for (int level : levels) {
      Subject s{"L" + std::to_string(level), rs};
      std::vector<Material> materials = s.resolved.scene.mesh.materials;
      s.resolved.scene.mesh = tessellate(*shape, level);
      s.resolved.scene.mesh.materials = materials;
      check_tessellation(s.resolved.scene.mesh, level, req.limits);
      subjects.push_back(std::move(s));
    }
  } else {
    for (const std::string& m : a.models.empty() ? std::vector<std::string>{*req.spec.model} : a.models)
      subjects.push_back({std::filesystem::path(m).filename().string(), resolve_request(req, m)});
  }

  Renders R{Renderer(req.base), a.ssaa};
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
  CLI::App* cmd =
      add_command(app, "compare",
                  "Render one scene in several modes (tessellations, models, terms) as a "
                  "labelled contact sheet, with error heatmaps against the analytic shape",
                  "Rows: one per MODEL, or per --levels of --shape (then each mode's error heatmap below it and the\n"
                  "exact ray-cast render at the end). --terms-sequence: per mode, the lecture's build-up: unlit mask,\n"
                  "ambient, + diffuse, + specular. Scene flags as for `shadelab render` (default size 240x180).\n"
                  "Output: .svg (PNG panels embedded as base64, captions as SVG text) or .png (bitmap-font captions).\n");
  cmd->add_option("model", a->models, "OBJ file(s), one row each");
  add_output_flag(*cmd, a->output, "contact sheet: .svg or .png");
  add_modes_flag(*cmd, a->modes);
  add_levels_flag(*cmd, a->levels, "with --shape: tessellation levels, one row each (default 16)");
  cmd->add_flag("--terms-sequence", a->terms_sequence, "rows of the build-up: mask, ambient, + diffuse, + specular");
  cmd->add_option("--ssaa", a->ssaa, "super-sample N x N per pixel for the panels (heatmaps stay at 1 sample)")->capture_default_str();
  cmd->add_option("--heatmap-scale", a->heatmap_scale, "error shown as white (default: the largest error on the sheet)");
  cmd->add_flag("--no-heatmaps", a->no_heatmaps, "with --shape: leave out the error heatmaps");
  cmd->add_option("--title", a->title, "sheet title (default: what is compared)");
  add_scene_flags(*cmd, a->scene, {"panel size WxH (default 240x180)", "rows of an analytic surface, tessellated at --levels"});
  add_threads_flag(*cmd, a->threads);
  add_limit_flags(*cmd, a->limits, LimitSet::renders);
  on_run(*cmd, exit_code, [a] { return run(*a); });
}

}  // namespace shadelab::cli
