// `shadelab gen SHAPE [params] -o FILE.obj`: writes a procedural mesh with
// exact normals, the reference models for the shading comparisons.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/lod.h"
#include "shadelab/obj_loader.h"
#include "shadelab/obj_writer.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

// Every shape's parameters; each subcommand binds only the ones it uses.
struct GenOptions {
  std::string output;
  std::string center = "0,0,0";
  bool no_normals = false;
  bool uvs = false;  // --uvs: texture coordinates (vt)
  int checker = 0;   // --checker N: uvs, an MTL and an N x N checker PNG
  float radius = 1.0f;
  int segments = 64, rings = 32;  // sphere
  int level = 4;                  // icosphere
  float major = 1.0f, minor = 0.25f;
  int major_segments = 64, minor_segments = 32;  // torus
  float size = 2.0f;  // cube, plane: edge length, so both span [-1, 1] like the unit sphere
  int subdiv = 1;
  std::string diagonal = "forward";
  // lod
  std::string model, normals = "carried";
  long long triangles = 0;
  double ratio = 0;
};

std::string fmt(float v) {  // shortest exact text, so the header reproduces the file
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The OBJ loader refuses coordinates beyond this (obj_loader.cpp kMaxCoordinate),
// so gen does not write a file shadelab cannot read back.
constexpr float kMaxCoordinate = 1e15f;

void check_output_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj") throw UsageError("-o " + path + ": gen writes Wavefront OBJ; the file name must end in .obj");
}

void write(const std::string& shape, const GenOptions& o, const Mesh& mesh, std::string params) {
  for (const glm::vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(p[k]) <= kMaxCoordinate))
        throw UsageError(shape + ": these parameters put vertices at " + fmt(p[k]) +
                         ", beyond the +-1e15 the OBJ loader accepts");
  if (o.checker > 0) params += " --checker " + std::to_string(o.checker);
  else if (o.uvs) params += " --uvs";
  // The header records how to make the file again.
  const std::string header = "shadelab gen " + shape + params + " --center " + o.center +
                             (o.no_normals ? " --no-normals" : "") + "\ncounter-clockwise faces seen from outside" +
                             (o.no_normals ? "; no normals (a loader computes smooth ones)" : "; exact unit normals");
  std::string written = o.output;
  if (o.checker > 0) {
    const std::vector<std::string> files = write_checker_obj(o.output, mesh, header, !o.no_normals, o.checker);
    written = files[0] + " + " + std::filesystem::path(files[1]).filename().string() + " + " +
              std::filesystem::path(files[2]).filename().string();
  } else {
    write_obj(o.output, mesh, header, !o.no_normals);
  }
  std::cerr << "shadelab: " << shape << ": " << mesh.triangle_count() << " triangles, " << mesh.vertex_count()
            << " vertices -> " << written << "\n";
}

CLI::App* add_shape(CLI::App& gen, const std::string& name, const std::string& description, GenOptions& o) {
  CLI::App* sub = gen.add_subcommand(name, description);
  add_output_flag(*sub, o.output, "Output OBJ file (replaced atomically)");
  sub->add_option("--center", o.center, "Center X,Y,Z")->capture_default_str();
  sub->add_flag("--no-normals", o.no_normals,
                "Omit the vn lines, so the loader computes smooth (area-weighted) normals instead");
  sub->footer(kExitCodesHelp);
  return sub;
}

// --uvs and --checker, on the shapes that have texture coordinates.
void add_texture_flags(CLI::App& sub, GenOptions& o) {
  sub.add_flag("--uvs", o.uvs, "Write texture coordinates (vt): the surface's (u, v) in [0, 1]");
  sub.add_option("--checker", o.checker,
                 "Write texture coordinates, an MTL (STEM.mtl, map_Kd) and a checker texture of N x N squares "
                 "(STEM_checker.png) beside the OBJ")
      ->check(CLI::Range(1, 256));
}

}  // namespace

void add_gen_command(CLI::App& app, int& exit_code) {
  CLI::App* gen = app.add_subcommand(
      "gen", "Write a procedural mesh (exact unit normals, counter-clockwise faces) as an OBJ file");
  gen->require_subcommand(1);
  gen->footer(kExitCodesHelp);
  auto o = std::make_shared<GenOptions>();

  // Runs one shape's generator under the exit-code mapping.
  auto run = [o, &exit_code](const std::string& shape, auto make) {
    return [o, &exit_code, shape, make] {
      exit_code = guarded([&] {
        check_output_name(o->output);
        const glm::vec3 center = parse_vec3(o->center, "--center");
        std::string params;
        const Mesh mesh = make(center, params);
        write(shape, *o, mesh, params);
        return static_cast<int>(kExitOk);
      });
    };
  };

  CLI::App* sphere = add_shape(*gen, "sphere", "UV sphere: 2 * segments * (rings - 1) triangles", *o);
  sphere->add_option("--segments", o->segments, "Segments around the Y axis (>= 3)")->capture_default_str();
  sphere->add_option("--rings", o->rings, "Rings from pole to pole (>= 2)")->capture_default_str();
  sphere->add_option("--radius", o->radius, "Radius")->capture_default_str();
  sphere->callback(run("sphere", [o](glm::vec3 c, std::string& p) {
    p = " --segments " + std::to_string(o->segments) + " --rings " + std::to_string(o->rings) + " --radius " +
        fmt(o->radius);
    return make_uv_sphere(c, o->radius, o->segments, o->rings);
  }));

  CLI::App* ico = add_shape(*gen, "icosphere", "Subdivided icosahedron: 20 * 4^level triangles", *o);
  ico->add_option("--level", o->level, "Subdivision level (0 = icosahedron)")->capture_default_str();
  ico->add_option("--radius", o->radius, "Radius")->capture_default_str();
  ico->callback(run("icosphere", [o](glm::vec3 c, std::string& p) {
    p = " --level " + std::to_string(o->level) + " --radius " + fmt(o->radius);
    return make_icosphere(c, o->radius, o->level);
  }));

  CLI::App* torus = add_shape(*gen, "torus", "Torus around +Y: 2 * major-segments * minor-segments triangles", *o);
  torus->add_option("--major", o->major, "Major radius R (center to tube center)")->capture_default_str();
  torus->add_option("--minor", o->minor, "Minor radius r (tube), < R")->capture_default_str();
  torus->add_option("--major-segments", o->major_segments, "Segments around +Y (>= 3)")->capture_default_str();
  torus->add_option("--minor-segments", o->minor_segments, "Segments around the tube (>= 3)")->capture_default_str();
  add_texture_flags(*torus, *o);
  torus->callback(run("torus", [o](glm::vec3 c, std::string& p) {
    p = " --major " + fmt(o->major) + " --minor " + fmt(o->minor) + " --major-segments " +
        std::to_string(o->major_segments) + " --minor-segments " + std::to_string(o->minor_segments);
    return make_torus(c, o->major, o->minor, o->major_segments, o->minor_segments, o->uvs || o->checker > 0);
  }));

  CLI::App* cube = add_shape(*gen, "cube", "Axis-aligned cube, flat faces: 12 * subdiv^2 triangles", *o);
  cube->add_option("--size", o->size, "Edge length")->capture_default_str();
  cube->add_option("--subdiv", o->subdiv, "Quads per face edge (>= 1)")->capture_default_str();
  cube->callback(run("cube", [o](glm::vec3 c, std::string& p) {
    p = " --size " + fmt(o->size) + " --subdiv " + std::to_string(o->subdiv);
    return make_cube(c, o->size, o->subdiv);
  }));

  CLI::App* plane = add_shape(*gen, "plane", "Square in the XZ plane facing +Y: 2 * subdiv^2 triangles", *o);
  plane->add_option("--size", o->size, "Edge length")->capture_default_str();
  plane->add_option("--subdiv", o->subdiv, "Quads per edge (>= 1)")->capture_default_str();
  plane->add_option("--diagonal", o->diagonal,
                    "Quad split: forward joins (x0,z0)-(x1,z1), backward joins (x1,z0)-(x0,z1)")
      ->check(CLI::IsMember({"forward", "backward"}))
      ->capture_default_str();
  add_texture_flags(*plane, *o);
  plane->callback(run("plane", [o](glm::vec3 c, std::string& p) {
    p = " --size " + fmt(o->size) + " --subdiv " + std::to_string(o->subdiv) + " --diagonal " + o->diagonal;
    return make_plane(c, o->size, o->subdiv, o->diagonal == "backward" ? Diagonal::backward : Diagonal::forward,
                      o->uvs || o->checker > 0);
  }));

  // gen lod: one level of detail of an OBJ model (src/gen/lod.cpp).
  CLI::App* lod = gen->add_subcommand("lod", "One level of detail of an OBJ model, simplified with meshoptimizer");
  lod->add_option("model", o->model, "OBJ model to simplify")->required();
  add_output_flag(*lod, o->output, "Output OBJ file (replaced atomically)");
  auto* tri = lod->add_option("--triangles", o->triangles, "At most this many triangles");
  auto* ratio = lod->add_option("--ratio", o->ratio, "At most this fraction of the model's triangles, in (0, 1)");
  tri->excludes(ratio);
  lod->add_option("--normals", o->normals,
                  "carried (the original's, creases kept) | recomputed (area-weighted smooth) | creased (area-weighted, split above 60 degrees)")
      ->check(CLI::IsMember({"carried", "recomputed", "creased"}))
      ->capture_default_str();
  lod->footer(kExitCodesHelp);
  lod->callback([o, &exit_code] {
    exit_code = guarded([&] {
      check_output_name(o->output);
      if ((o->triangles > 0) == (o->ratio > 0)) throw UsageError("gen lod: give --triangles N (N >= 1) or --ratio R (0 < R < 1)");
      if (o->ratio > 0 && !(o->ratio < 1)) throw UsageError("gen lod: --ratio must be in (0, 1), got " + std::to_string(o->ratio));
      std::error_code ec;
      if (std::filesystem::exists(o->output, ec) && std::filesystem::equivalent(o->output, o->model, ec))
        throw UsageError("output " + o->output + " is the input file " + o->model);
      ObjLoadOptions load_options;
      load_options.textures = false;  // a level of detail is written without materials
      const ObjLoadResult in = load_obj(o->model, load_options);
      for (const std::string& w : in.warnings) warn(w);
      const std::size_t n = in.mesh.triangle_count();
      const std::size_t budget = o->ratio > 0 ? std::max<std::size_t>(1, std::size_t(std::floor(double(n) * o->ratio)))
                                              : std::size_t(o->triangles);
      if (budget >= n)
        throw UsageError("gen lod: " + o->model + " has " + std::to_string(n) + " triangles; a level of detail needs fewer than that (asked " +
                         std::to_string(budget) + ")");
      LodOptions opt;
      opt.normals = o->normals == "recomputed" ? LodNormals::recomputed
                    : o->normals == "creased"  ? LodNormals::creased
                                               : LodNormals::carried;
      const LodLevel level = simplify_mesh(in.mesh, budget, opt);
      if (level.mesh.triangle_count() >= n)
        throw UsageError("gen lod: " + o->model + " cannot get smaller than its " + std::to_string(n) + " triangles");
      if (level.mesh.triangle_count() > budget)
        warn("gen lod: meshoptimizer stopped at " + std::to_string(level.mesh.triangle_count()) + " triangles, above the budget of " +
             std::to_string(budget));
      const std::string header = "shadelab gen lod " + std::filesystem::path(o->model).filename().string() + " --triangles " +
                                 std::to_string(budget) + " --normals " + o->normals + "\nmeshoptimizer " +
                                 (level.sloppy ? "simplifySloppy" : "simplify") + (level.border_locked ? ", border locked" : "") +
                                 ", relative error " + fmt(level.relative_error) + "; materials are not written";
      write_obj(o->output, level.mesh, header, true);
      std::cerr << "shadelab: lod: " << n << " -> " << level.mesh.triangle_count() << " triangles, " << level.mesh.vertex_count()
                << " vertices -> " << o->output << "\n";
      return static_cast<int>(kExitOk);
    });
  });
}

}  // namespace shadelab::cli
