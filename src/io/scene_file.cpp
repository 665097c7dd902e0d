// Scene files (JSON), the CLI's compact value forms, and the defaults that
// turn a partial description into a complete scene. The format is documented
// in docs/scene-format.md; keep the two in step.
#include "core/strict_parse.h"
#include "shadelab/scene_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/suggest.h"
#include "shadelab/error.h"
#include "shadelab/generators.h"
#include "shadelab/illumination.h"
#include "shadelab/obj_loader.h"

namespace shadelab {
namespace {

using nlohmann::json;

constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;  // a scene file is a few hundred bytes
constexpr int kMaxNesting = 64;                        // scenes nest 4 levels; more is not a scene
constexpr float kMaxShininess = 1e4f;
constexpr int kMaxAreaSamples = 64;

// ---------------------------------------------------------------------------
// Formatting for messages.

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string vec(glm::vec3 v) {
  // Appended piece by piece: "(" + std::string&& trips a GCC 12 -Wrestrict false positive.
  std::string out = "(";
  out.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z)).append(")");
  return out;
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// " ; did you mean 'x'?" or a list of what is allowed.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = closest_match(word, candidates);
  if (!best.empty()) return "; did you mean '" + best + "'?";
  return " (expected one of: " + join(candidates) + ")";
}

// ---------------------------------------------------------------------------
// Value rules shared by the JSON reader, the CLI parsers and resolve_scene.
// Each returns "" when the value is fine, else what is wrong with it.

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string color_problem(glm::vec3 c) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(c[k]) || c[k] < 0.0f) return "must be finite and >= 0 in every channel, got " + vec(c);
  return "";
}

std::string nonzero_problem(glm::vec3 v) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k])) return "must be finite, got " + vec(v);
  if (glm::dot(v, v) == 0.0f) return "must not be the zero vector";
  return "";
}

std::string attenuation_problem(glm::vec3 a) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(a[k]) || a[k] < 0.0f) return "(kc, kl, kq) must be finite and >= 0, got " + vec(a);
  if (a == glm::vec3(0.0f)) return "(kc, kl, kq) must not all be 0 (that divides by zero)";
  return "";
}

std::string cutoff_problem(float deg) {
  if ((deg > 0.0f && deg <= 90.0f) || deg == 180.0f) return "";
  return "must be in (0, 90] degrees, or exactly 180 for no cone, got " + num(deg);
}

std::string exponent_problem(float e) {
  if (std::isfinite(e) && e >= 0.0f) return "";
  return "must be finite and >= 0, got " + num(e);
}

std::string samples_problem(int n) {
  if (n >= 1 && n <= kMaxAreaSamples) return "";
  return "must be in [1, " + std::to_string(kMaxAreaSamples) + "], got " + std::to_string(n);
}

std::string shininess_problem(float m) {
  if (m >= 0.0f && m <= kMaxShininess) return "";
  return "must be in [0, " + num(kMaxShininess) + "], got " + num(m);
}

std::string fov_problem(float deg) {
  if (deg > 0.0f && deg < 180.0f) return "";
  return "must be in (0, 180) degrees, got " + num(deg);
}

std::string positive_problem(float v) {
  if (std::isfinite(v) && v > 0.0f) return "";
  return "must be finite and > 0, got " + num(v);
}

// The whole light, for lights that did not come through the JSON reader
// (which checks field by field, to point at the line).
std::string light_problem(const Light& light) {
  struct Check {
    std::string operator()(const DirectionalLight& l) const {
      if (auto p = nonzero_problem(l.direction); !p.empty()) return "direction " + p;
      if (auto p = color_problem(l.color); !p.empty()) return "color " + p;
      return "";
    }
    std::string operator()(const PointLight& l) const {
      if (!finite(l.position)) return "position must be finite";
      if (auto p = color_problem(l.color); !p.empty()) return "color " + p;
      if (auto p = attenuation_problem(l.attenuation); !p.empty()) return "attenuation " + p;
      return "";
    }
    std::string operator()(const SpotLight& l) const {
      if (!finite(l.position)) return "position must be finite";
      if (auto p = nonzero_problem(l.axis); !p.empty()) return "axis " + p;
      if (auto p = color_problem(l.color); !p.empty()) return "color " + p;
      if (auto p = cutoff_problem(l.cutoff_deg); !p.empty()) return "cutoff " + p;
      if (auto p = exponent_problem(l.exponent); !p.empty()) return "exponent " + p;
      if (auto p = attenuation_problem(l.attenuation); !p.empty()) return "attenuation " + p;
      return "";
    }
    std::string operator()(const AreaLight& l) const {
      if (!finite(l.center)) return "center must be finite";
      if (auto p = nonzero_problem(glm::cross(l.u, l.v)); !p.empty())
        return "edges u and v must be finite, non-zero and not parallel, got u " + vec(l.u) + ", v " + vec(l.v);
      if (auto p = color_problem(l.color); !p.empty()) return "color " + p;
      if (auto p = samples_problem(l.samples_u); !p.empty()) return "samples (u) " + p;
      if (auto p = samples_problem(l.samples_v); !p.empty()) return "samples (v) " + p;
      return "";
    }
  };
  return std::visit(Check{}, light);
}

const char* light_type(const Light& light) {
  static const char* const kNames[] = {"directional", "point", "spot", "area"};
  return kNames[light.index()];
}

// ---------------------------------------------------------------------------
// Where each value sits in the file. nlohmann::json keeps no source positions,
// so this walks the (already validated) text once and records the line of
// every object key and array element under a path like "lights/0/color".
// Keys written with escapes are kept raw, so they just get no line.

class LineMap {
 public:
  explicit LineMap(const std::string& text) : t_(text) {
    if (t_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;  // a UTF-8 BOM, as nlohmann allows
    value("", 0);
  }
  long line(const std::string& path) const {
    const auto it = lines_.find(path);
    return it == lines_.end() ? 0 : it->second;
  }
  // The first problem the walk found ("" if none), and its line.
  const std::string& problem() const { return problem_; }
  long problem_line() const { return problem_line_; }

 private:
  void space() {
    for (; pos_ < t_.size(); ++pos_) {
      const char c = t_[pos_];
      if (c == '\n')
        ++line_;
      else if (c != ' ' && c != '\t' && c != '\r')
        break;
    }
  }
  std::string string() {  // at the opening quote
    std::string out;
    for (++pos_; pos_ < t_.size() && t_[pos_] != '"'; ++pos_) {
      if (t_[pos_] == '\\' && pos_ + 1 < t_.size()) out += t_[pos_++];
      out += t_[pos_];
    }
    ++pos_;
    return out;
  }
  void report(const std::string& what) {
    if (problem_.empty()) {
      problem_ = what;
      problem_line_ = line_;
    }
  }
  void value(const std::string& path, int depth) {
    space();
    if (pos_ >= t_.size()) return;
    const char c = t_[pos_];
    if ((c == '{' || c == '[') && depth >= kMaxNesting) {
      report("values are nested more than " + std::to_string(kMaxNesting) + " levels deep");
      pos_ = t_.size();
      return;
    }
    if (c == '{') {
      ++pos_;
      std::set<std::string> seen;
      while (true) {
        space();
        if (pos_ >= t_.size()) return;
        if (t_[pos_] == '}') {
          ++pos_;
          return;
        }
        if (t_[pos_] == ',') {
          ++pos_;
          continue;
        }
        if (t_[pos_] != '"') return;  // not JSON after all; nlohmann said it was, so unreachable
        const long key_line = line_;
        const std::string key = string();
        const std::string child = path + "/" + key;
        // nlohmann silently keeps the last of two equal keys; a scene that
        // says a thing twice is a mistake, so say so.
        if (!seen.insert(key).second) {
          line_ = key_line;  // report at the repeated key
          report("duplicate key '" + key + "'" + (path.empty() ? "" : " in " + path.substr(1)));
        }
        lines_.emplace(child, key_line);
        space();
        if (pos_ < t_.size() && t_[pos_] == ':') ++pos_;
        value(child, depth + 1);
      }
    }
    if (c == '[') {
      ++pos_;
      for (std::size_t i = 0;;) {
        space();
        if (pos_ >= t_.size()) return;
        if (t_[pos_] == ']') {
          ++pos_;
          return;
        }
        if (t_[pos_] == ',') {
          ++pos_;
          continue;
        }
        const std::string child = path + "/" + std::to_string(i++);
        lines_.emplace(child, line_);
        value(child, depth + 1);
      }
    }
    if (c == '"') {
      string();
      return;
    }
    const std::size_t start = pos_;
    while (pos_ < t_.size() && !std::strchr(",]}: \t\r\n", t_[pos_])) ++pos_;
    if (pos_ == start) ++pos_;  // always make progress
  }

  const std::string& t_;
  std::size_t pos_ = 0;
  long line_ = 1;
  std::map<std::string, long> lines_;
  std::string problem_;
  long problem_line_ = 0;
};

// ---------------------------------------------------------------------------
// The JSON reader: every value is read through a Node, which knows its name
// for messages ("lights[0].color") and its place in the LineMap.

struct Node {
  const json* j;
  std::string name;  // "" for the document itself
  std::string path;  // LineMap path
};

class Reader {
 public:
  Reader(const std::string& file, const LineMap& lines) : file_(file), lines_(lines) {}

  [[noreturn]] void fail(const Node& n, const std::string& what) const {
    throw InputError(file_, lines_.line(n.path), n.name.empty() ? what : n.name + " " + what);
  }
  void check(const Node& n, const std::string& problem) const {
    if (!problem.empty()) fail(n, problem);
  }

  // `n` must be an object whose keys are all in `allowed`.
  void keys(const Node& n, const std::vector<std::string>& allowed) const {
    if (!n.j->is_object()) fail(n, std::string("must be an object {...}, got ") + n.j->type_name());
    for (const auto& item : n.j->items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
      const std::string where = n.name.empty() ? "at the top level" : "in " + n.name;
      throw InputError(file_, lines_.line(n.path + "/" + item.key()),
                       "unknown key '" + item.key() + "' " + where + suggestion(item.key(), allowed));
    }
  }
  std::optional<Node> get(const Node& obj, const std::string& key) const {
    const auto it = obj.j->find(key);
    if (it == obj.j->end()) return std::nullopt;
    return Node{&*it, obj.name.empty() ? key : obj.name + "." + key, obj.path + "/" + key};
  }
  Node need(const Node& obj, const std::string& key, const std::string& why) const {
    auto n = get(obj, key);
    if (!n) fail(obj, "needs \"" + key + "\"" + why);
    return *n;
  }
  Node element(const Node& arr, std::size_t i) const {
    return Node{&(*arr.j)[i], arr.name + "[" + std::to_string(i) + "]", arr.path + "/" + std::to_string(i)};
  }

  float number(const Node& n) const {
    if (!n.j->is_number()) fail(n, std::string("must be a number, got ") + n.j->type_name());
    const double v = n.j->get<double>();
    if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
      fail(n, "is out of range, got " + num(v));
    return static_cast<float>(v);
  }
  int integer(const Node& n) const {
    if (!n.j->is_number()) fail(n, std::string("must be an integer, got ") + n.j->type_name());
    const double v = n.j->get<double>();  // exact for every int; 800.0 counts as 800
    if (v != std::floor(v)) fail(n, "must be an integer, got " + num(v));
    if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()))
      fail(n, "is out of range, got " + num(v));
    return static_cast<int>(v);
  }
  glm::vec3 vec3(const Node& n) const {
    if (!n.j->is_array() || n.j->size() != 3)
      fail(n, "must be an array of 3 numbers [x, y, z], got " + describe(n));
    glm::vec3 v;
    for (std::size_t k = 0; k < 3; ++k) v[static_cast<int>(k)] = number(element(n, k));
    return v;
  }
  // [r, g, b], or one number for grey.
  glm::vec3 color(const Node& n) const {
    if (!n.j->is_number() && !(n.j->is_array() && n.j->size() == 3))
      fail(n, "must be a color [r, g, b] or one number (grey), got " + describe(n));
    const glm::vec3 c = n.j->is_number() ? glm::vec3(number(n)) : vec3(n);
    check(n, color_problem(c));
    return c;
  }
  glm::vec3 nonzero(const Node& n) const {
    const glm::vec3 v = vec3(n);
    check(n, nonzero_problem(v));
    return v;
  }
  std::string string(const Node& n) const {
    if (!n.j->is_string()) fail(n, std::string("must be a string, got ") + n.j->type_name());
    return n.j->get<std::string>();
  }
  bool boolean(const Node& n) const {
    if (!n.j->is_boolean()) fail(n, std::string("must be true or false, got ") + n.j->type_name());
    return n.j->get<bool>();
  }

 private:
  static std::string describe(const Node& n) {
    if (n.j->is_array()) return "an array of " + std::to_string(n.j->size());
    return std::string("a ") + n.j->type_name();
  }
  const std::string& file_;
  const LineMap& lines_;
};

std::vector<std::string> shading_names() {
  std::vector<std::string> out;
  for (Shading s : {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong}) out.push_back(shading_name(s));
  return out;
}

std::vector<std::string> lighting_names() {
  std::vector<std::string> out;
  for (const auto& m : illumination_models()) out.push_back(m.name);
  return out;
}

const std::vector<std::string> kTermNames = {"ambient", "diffuse", "specular"};

bool set_term(Terms& t, const std::string& name) {
  if (name == "ambient") t.ambient = true;
  else if (name == "diffuse") t.diffuse = true;
  else if (name == "specular") t.specular = true;
  else return false;
  return true;
}

void read_camera(const Reader& r, const Node& n, SceneSpec& s) {
  r.keys(n, {"eye", "target", "up", "fov", "near", "far"});
  if (auto v = r.get(n, "eye")) s.eye = r.vec3(*v);
  if (auto v = r.get(n, "target")) s.target = r.vec3(*v);
  if (auto v = r.get(n, "up")) s.up = r.nonzero(*v);
  if (auto v = r.get(n, "fov")) {
    s.fov_y_deg = r.number(*v);
    r.check(*v, fov_problem(*s.fov_y_deg));
  }
  if (auto v = r.get(n, "near")) {
    s.near = r.number(*v);
    r.check(*v, positive_problem(*s.near));
  }
  if (auto v = r.get(n, "far")) {
    s.far = r.number(*v);
    r.check(*v, positive_problem(*s.far));
    if (s.near && !(*s.far > *s.near)) r.fail(*v, "must be greater than near (" + num(*s.near) + "), got " + num(*s.far));
  }
  if (s.eye && s.target && *s.eye == *s.target) r.fail(n, "eye and target must differ, both are " + vec(*s.eye));
  // Said here too (resolve_scene checks the final camera, without a line).
  if (s.eye && s.target && s.up) {
    const glm::vec3 view = *s.target - *s.eye;
    if (!(glm::length(glm::cross(*s.up, view)) > 1e-6f * glm::length(*s.up) * glm::length(view)))
      r.fail(*r.get(n, "up"), "must not be parallel to the view direction " + vec(view) + ", got " + vec(*s.up));
  }
}

void read_image(const Reader& r, const Node& n, SceneSpec& s) {
  r.keys(n, {"width", "height", "background"});
  // The configurable bound is Limits::max_image_side (--max-size, default
  // 16384), checked in resolve_scene; beyond the renderer's own maximum
  // (kMaxImageSide in src/pipeline/viewport.h) no flag helps, so that is
  // said here, with the line.
  constexpr int kRendererMaxSide = 32768;
  for (const char* key : {"width", "height"})
    if (auto v = r.get(n, key)) {
      const int side = r.integer(*v);
      if (side < 1) r.fail(*v, "must be at least 1, got " + std::to_string(side));
      if (side > kRendererMaxSide)
        r.fail(*v, "must be at most " + std::to_string(kRendererMaxSide) + " (the renderer's limit), got " +
                       std::to_string(side));
      (key[0] == 'w' ? s.width : s.height) = side;
    }
  if (auto v = r.get(n, "background")) s.background = r.color(*v);
}

void read_shading(const Reader& r, const Node& n, SceneSpec& s) {
  r.keys(n, {"mode", "lighting", "terms", "cull_back_faces", "two_sided"});
  if (auto v = r.get(n, "mode")) {
    const std::string name = r.string(*v);
    Shading mode;
    if (!parse_shading(name, mode)) r.fail(*v, "'" + name + "' is not a shading mode" + suggestion(name, shading_names()));
    s.shading = mode;
  }
  if (auto v = r.get(n, "lighting")) {
    const std::string name = r.string(*v);
    if (!has_illumination_model(name))
      r.fail(*v, "'" + name + "' is not an illumination model" + suggestion(name, lighting_names()));
    s.lighting = name;
  }
  if (auto v = r.get(n, "terms")) {
    if (!v->j->is_array()) r.fail(*v, "must be an array of term names like [\"ambient\", \"diffuse\"]");
    Terms t{false, false, false};  // [] means no terms: a black silhouette
    std::set<std::string> seen;
    for (std::size_t i = 0; i < v->j->size(); ++i) {
      const Node e = r.element(*v, i);
      const std::string name = r.string(e);
      if (!set_term(t, name)) r.fail(e, "'" + name + "' is not a term" + suggestion(name, kTermNames));
      if (!seen.insert(name).second) r.fail(e, "'" + name + "' is listed twice");
    }
    s.terms = t;
  }
  if (auto v = r.get(n, "cull_back_faces")) s.cull_back_faces = r.boolean(*v);
  if (auto v = r.get(n, "two_sided")) {
    const std::string name = r.string(*v);
    TwoSided t;
    if (!parse_two_sided(name, t)) r.fail(*v, "'" + name + "' is not a two-sided mode (on, off, auto)");
    s.two_sided = t;
  }
}

void read_material(const Reader& r, const Node& n, MaterialOverride& m) {
  r.keys(n, {"ka", "kd", "ks", "shininess", "params"});
  if (auto v = r.get(n, "ka")) m.has_ka = true, m.ka = r.color(*v);
  if (auto v = r.get(n, "kd")) m.has_kd = true, m.kd = r.color(*v);
  if (auto v = r.get(n, "ks")) m.has_ks = true, m.ks = r.color(*v);
  if (auto v = r.get(n, "shininess")) {
    m.has_shininess = true;
    m.shininess = r.number(*v);
    r.check(*v, shininess_problem(m.shininess));
  }
  if (auto v = r.get(n, "params")) {  // the illumination model's own: checked against it in resolve_scene
    if (!v->j->is_object()) r.fail(*v, std::string("must be an object {\"NAME\": value}, got ") + v->j->type_name());
    for (const auto& item : v->j->items()) set_material_param(m.params, {item.key(), r.number(*r.get(*v, item.key())), true});
  }
}

glm::vec3 read_attenuation(const Reader& r, const Node& n) {
  const glm::vec3 a = r.vec3(n);
  r.check(n, attenuation_problem(a));
  return a;
}

Light read_light(const Reader& r, const Node& n) {
  if (!n.j->is_object()) r.fail(n, std::string("must be an object {\"type\": ...}, got ") + n.j->type_name());
  const std::vector<std::string> types = {"directional", "point", "spot", "area"};
  const Node type_node = r.need(n, "type", " (one of: directional, point, spot, area)");
  const std::string type = r.string(type_node);
  auto color = [&](glm::vec3& c) {
    if (auto v = r.get(n, "color")) c = r.color(*v);
  };
  if (type == "directional") {
    r.keys(n, {"type", "direction", "color"});
    DirectionalLight l;
    l.direction = r.nonzero(r.need(n, "direction", " (pointing toward the light)"));
    color(l.color);
    return l;
  }
  if (type == "point") {
    r.keys(n, {"type", "position", "color", "attenuation"});
    PointLight l;
    l.position = r.vec3(r.need(n, "position", ""));
    color(l.color);
    if (auto v = r.get(n, "attenuation")) l.attenuation = read_attenuation(r, *v);
    return l;
  }
  if (type == "spot") {
    r.keys(n, {"type", "position", "axis", "color", "cutoff", "exponent", "attenuation"});
    SpotLight l;
    l.position = r.vec3(r.need(n, "position", ""));
    l.axis = r.nonzero(r.need(n, "axis", " (the direction the cone points to)"));
    color(l.color);
    if (auto v = r.get(n, "cutoff")) {
      l.cutoff_deg = r.number(*v);
      r.check(*v, cutoff_problem(l.cutoff_deg));
    }
    if (auto v = r.get(n, "exponent")) {
      l.exponent = r.number(*v);
      r.check(*v, exponent_problem(l.exponent));
    }
    if (auto v = r.get(n, "attenuation")) l.attenuation = read_attenuation(r, *v);
    return l;
  }
  if (type == "area") {
    r.keys(n, {"type", "center", "u", "v", "color", "samples"});
    AreaLight l;
    l.center = r.vec3(r.need(n, "center", ""));
    const Node u = r.need(n, "u", " (an edge vector)"), v = r.need(n, "v", " (an edge vector)");
    l.u = r.nonzero(u);
    l.v = r.nonzero(v);
    if (glm::dot(glm::cross(l.u, l.v), glm::cross(l.u, l.v)) == 0.0f) r.fail(v, "must not be parallel to u");
    color(l.color);
    if (auto s = r.get(n, "samples")) {
      if (!s->j->is_array() || s->j->size() != 2) r.fail(*s, "must be an array of 2 integers [nu, nv]");
      l.samples_u = r.integer(r.element(*s, 0));
      l.samples_v = r.integer(r.element(*s, 1));
      r.check(r.element(*s, 0), samples_problem(l.samples_u));
      r.check(r.element(*s, 1), samples_problem(l.samples_v));
    }
    return l;
  }
  r.fail(type_node, "'" + type + "' is not a light type" + suggestion(type, types));
}

glm::mat4 read_transform(const Reader& r, const Node& n) {
  r.keys(n, {"translate", "rotate_deg", "scale"});
  glm::vec3 t(0.0f), rot(0.0f), scale(1.0f);
  if (auto v = r.get(n, "translate")) t = r.vec3(*v);
  if (auto v = r.get(n, "rotate_deg")) rot = r.vec3(*v);
  if (auto v = r.get(n, "scale")) {
    if (!v->j->is_number() && !v->j->is_array()) r.fail(*v, "must be a number or [sx, sy, sz]");
    scale = v->j->is_number() ? glm::vec3(r.number(*v)) : r.vec3(*v);
    // Negative factors would mirror the mesh and turn its faces inside out.
    if (!(scale.x > 0.0f && scale.y > 0.0f && scale.z > 0.0f)) r.fail(*v, "must be > 0, got " + vec(scale));
  }
  // Scale, then rotate about X, then Y, then Z, then translate.
  glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
  m = glm::rotate(m, glm::radians(rot.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rot.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rot.x), glm::vec3(1, 0, 0));
  return glm::scale(m, scale);
}

SceneSpec read_scene(const Reader& r, const Node& root, const std::string& file) {
  SceneSpec s;
  r.keys(root, {"comment", "model", "crease_angle", "mtl", "textures", "camera", "image", "shading", "ambient", "material", "lights", "transform"});
  if (auto v = r.get(root, "comment")) r.string(*v);
  if (auto v = r.get(root, "model")) {
    const std::string model = r.string(*v);
    if (model.empty()) r.fail(*v, "must not be empty");
    std::filesystem::path p(model);
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;  // relative to the scene file
    s.model = p.string();
  }
  if (auto v = r.get(root, "crease_angle")) {
    s.crease_angle_deg = r.number(*v);
    if (!(*s.crease_angle_deg >= 0.0f && *s.crease_angle_deg <= 180.0f)) r.fail(*v, "must be in [0, 180] degrees");
  }
  if (auto v = r.get(root, "mtl")) {
    const std::string name = r.string(*v);
    MtlMapping mapping;
    if (!parse_mtl_mapping(name, mapping)) r.fail(*v, "'" + name + "' is not an MTL mapping (policy, raw)");
    s.mtl = mapping;
  }
  if (auto v = r.get(root, "textures")) s.textures = r.boolean(*v);
  if (auto v = r.get(root, "camera")) read_camera(r, *v, s);
  if (auto v = r.get(root, "image")) read_image(r, *v, s);
  if (auto v = r.get(root, "shading")) read_shading(r, *v, s);
  if (auto v = r.get(root, "ambient")) s.ambient = r.color(*v);
  if (auto v = r.get(root, "material")) read_material(r, *v, s.material);
  if (auto v = r.get(root, "lights")) {
    if (!v->j->is_array()) r.fail(*v, std::string("must be an array of lights, got ") + v->j->type_name());
    s.lights.emplace();
    for (std::size_t i = 0; i < v->j->size(); ++i) s.lights->push_back(read_light(r, r.element(*v, i)));
  }
  if (auto v = r.get(root, "transform")) s.model_transform = read_transform(r, *v);
  return s;
}

long line_of_offset(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

// ---------------------------------------------------------------------------
// Compact CLI forms.

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  while (true) {
    const std::size_t at = s.find(sep);
    parts.push_back(s.substr(0, at));
    if (at == std::string_view::npos) return parts;
    s.remove_prefix(at + 1);
  }
}

// One finite float, in the C locale's syntax whatever the locale.
float parse_float(std::string_view text, const std::string& what) { return parse_float_strict(text, what); }

glm::vec3 parse_vec3_view(std::string_view text, const std::string& what) {
  const auto parts = split(text, ',');
  if (parts.size() != 3)
    throw UsageError(what + ": expected X,Y,Z (three numbers separated by commas), got '" + std::string(text) + "'");
  return {parse_float(parts[0], what), parse_float(parts[1], what), parse_float(parts[2], what)};
}

// R,G,B or one number for grey.
glm::vec3 parse_color(std::string_view text, const std::string& what) {
  const auto parts = split(text, ',');
  glm::vec3 c;
  if (parts.size() == 1)
    c = glm::vec3(parse_float(parts[0], what));
  else if (parts.size() == 3)
    c = parse_vec3_view(text, what);
  else
    throw UsageError(what + ": expected R,G,B or one number, got '" + std::string(text) + "'");
  if (auto p = color_problem(c); !p.empty()) throw UsageError(what + " " + p);
  return c;
}

int parse_int(std::string_view text, const std::string& what) {
  const std::string_view s = trim(text);
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range) throw UsageError(what + ": " + std::string(s) + " is out of range");
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw UsageError(what + ": '" + std::string(s) + "' is not an integer");
  return v;
}

// ---------------------------------------------------------------------------
// Framing.

struct Sphere {
  glm::vec3 center{0.0f};
  float radius = 1.0f;
};

Sphere bounding_sphere(const Bounds& b) {
  Sphere s;
  s.center = 0.5f * (b.min + b.max);
  s.radius = b.radius > 0.0f ? b.radius : 0.5f * glm::length(b.max - b.min);
  if (!(s.radius > 0.0f && std::isfinite(s.radius))) s.radius = 1.0f;  // a single point: pretend it is a unit ball
  return s;
}

// Near and far planes for an eye `distance` from the center of a sphere of
// `radius`: the whole sphere lies between them, with a far/near ratio of at
// most about 1000 so the 24-bit depth buffer keeps its precision.
void near_far(float distance, float radius, float& near, float& far) {
  far = distance + 2.0f * radius;
  near = std::max(distance - 1.5f * radius, far * 1e-3f);
}

Bounds transform_bounds(const Bounds& b, const glm::mat4& m) {
  if (b.empty) return b;
  Bounds out;
  out.empty = false;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
    const glm::vec3 p = glm::vec3(m * glm::vec4(corner, 1.0f));
    out.min = i == 0 ? p : glm::min(out.min, p);
    out.max = i == 0 ? p : glm::max(out.max, p);
  }
  return out;
}

// --mtl raw: once per kind, where the file's literal values (not ones the
// user gave) make the equation blow out.
void raw_mtl_warnings(const Mesh& mesh, const SceneSpec& spec, std::vector<std::string>& warnings) {
  const glm::vec3 ia = spec.ambient.value_or(glm::vec3(1.0f));
  const MaterialOverride& o = spec.material;
  std::string white, flat_highlight;
  for (const Material& m : mesh.materials) {
    if (m.name == "default") continue;  // not from the file
    const glm::vec3 a = m.ka * ia;
    if (!o.has_ka && white.empty() && a.x >= 1.0f && a.y >= 1.0f && a.z >= 1.0f)
      white = "material '" + m.name + "': Ka = " + vec(m.ka) + " with I_a = " + vec(ia) +
              ": the ambient term alone is white (--mtl policy maps MTL values the way viewers show them)";
    if (!o.has_shininess && !o.has_ks && flat_highlight.empty() && m.shininess < 1.0f && m.ks != glm::vec3(0.0f))
      flat_highlight = "material '" + m.name + "': Ns = " + num(m.shininess) + " with Ks = " + vec(m.ks) +
                       ": (h.n)^" + num(m.shininess) + " is about 1, so k_s is added at every lit point";
  }
  for (std::string* w : {&white, &flat_highlight})
    if (!w->empty()) warnings.push_back(*w);
}

bool parallel(glm::vec3 a, glm::vec3 b) {
  const float la = glm::length(a), lb = glm::length(b);
  return !(glm::length(glm::cross(a, b)) > 1e-6f * la * lb);
}

}  // namespace

// ---------------------------------------------------------------------------

SceneSpec parse_scene_json(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw InputError(path, 0, "cannot open the scene file: " + (ec ? ec.message() : std::string("no such file")));
  if (fs::is_directory(st)) throw InputError(path, 0, "is a directory, not a scene file");
  if (!fs::is_regular_file(st)) throw InputError(path, 0, "is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, "cannot read the scene file: " + ec.message());
  if (size > kMaxSceneBytes)
    throw InputError(path, 0, "the scene file is " + std::to_string(size) + " bytes; the limit is 16 MiB");

  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, std::string("cannot open the scene file: ") + std::strerror(errno));
  std::string text(static_cast<std::size_t>(size) + 1, '\0');  // one more, to notice a file that grew
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError(path, 0, "cannot read the scene file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_scene_json_text(text, path);
}

SceneSpec parse_scene_json_text(const std::string& text, const std::string& path) {
  if (text.size() > kMaxSceneBytes)
    throw InputError(path, 0, "the scene text is " + std::to_string(text.size()) + " bytes; the limit is 16 MiB");
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based: the character that could not be read is text[e.byte - 1].
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
    const std::size_t column = at - (line_start == std::string::npos || at == 0 ? 0 : line_start + 1) + 1;
    std::string reason = e.what();
    if (const auto p = reason.find("parse error"); p != std::string::npos)
      if (const auto colon = reason.find(": ", p); colon != std::string::npos) reason = reason.substr(colon + 2);
    throw InputError(path, line_of_offset(text, at), "invalid JSON (column " + std::to_string(column) + "): " + reason);
  } catch (const json::exception& e) {
    // A number too large for a double ("1e999"); nlohmann names it but not its place.
    std::string reason = e.what();
    long line = 0;
    if (const auto q = reason.find('\''); q != std::string::npos) {
      const auto q2 = reason.find('\'', q + 1);
      if (q2 != std::string::npos)
        if (const auto at = text.find(reason.substr(q + 1, q2 - q - 1)); at != std::string::npos)
          line = line_of_offset(text, at);
      reason = "number " + reason.substr(q, q2 == std::string::npos ? std::string::npos : q2 - q + 1) +
               " is out of range";
    }
    throw InputError(path, line, reason);
  }
  const LineMap lines(text);
  if (!lines.problem().empty()) throw InputError(path, lines.problem_line(), lines.problem());
  const Reader reader(path, lines);
  return read_scene(reader, Node{&root, "", ""}, path);
}

void merge_spec(SceneSpec& base, const SceneSpec& over) {
  auto take = [](auto& b, const auto& o) {
    if (o) b = o;
  };
  take(base.model, over.model);
  take(base.eye, over.eye);
  take(base.target, over.target);
  take(base.up, over.up);
  take(base.fov_y_deg, over.fov_y_deg);
  take(base.near, over.near);
  take(base.far, over.far);
  take(base.lights, over.lights);
  take(base.ambient, over.ambient);
  take(base.background, over.background);
  take(base.model_transform, over.model_transform);
  take(base.width, over.width);
  take(base.height, over.height);
  take(base.shading, over.shading);
  take(base.lighting, over.lighting);
  take(base.terms, over.terms);
  take(base.cull_back_faces, over.cull_back_faces);
  take(base.two_sided, over.two_sided);
  take(base.crease_angle_deg, over.crease_angle_deg);
  take(base.mtl, over.mtl);
  take(base.textures, over.textures);
  const MaterialOverride& m = over.material;
  if (m.has_ka) base.material.has_ka = true, base.material.ka = m.ka;
  if (m.has_kd) base.material.has_kd = true, base.material.kd = m.kd;
  if (m.has_ks) base.material.has_ks = true, base.material.ks = m.ks;
  if (m.has_shininess) base.material.has_shininess = true, base.material.shininess = m.shininess;
  for (const MaterialParam& p : m.params) set_material_param(base.material.params, p);
}

glm::vec3 parse_vec3(const std::string& text, const std::string& what) { return parse_vec3_view(text, what); }

bool parse_mtl_mapping(const std::string& name, MtlMapping& out) {
  if (name == "policy") return out = MtlMapping::policy, true;
  if (name == "raw") return out = MtlMapping::raw, true;
  return false;
}

glm::ivec2 parse_size(const std::string& text) {
  const std::string what = "--size";
  const auto parts = split(text, 'x');
  if (parts.size() != 2) throw UsageError(what + ": expected WIDTHxHEIGHT like 800x600, got '" + text + "'");
  const glm::ivec2 size(parse_int(parts[0], what + " width"), parse_int(parts[1], what + " height"));
  if (size.x < 1 || size.y < 1) throw UsageError(what + ": width and height must be at least 1, got '" + text + "'");
  return size;
}

Terms parse_terms(const std::string& text) {
  const std::string what = "--terms";
  if (trim(text) == "none") return Terms{false, false, false};
  Terms t{false, false, false};
  std::set<std::string> seen;
  for (std::string_view part : split(text, ',')) {
    const std::string name(trim(part));
    if (name.empty())
      throw UsageError(what + ": expected a comma-separated list of ambient, diffuse, specular (or none), got '" +
                       text + "'");
    if (!set_term(t, name)) throw UsageError(what + ": unknown term '" + name + "'" + suggestion(name, kTermNames));
    if (!seen.insert(name).second) throw UsageError(what + ": '" + name + "' is listed twice");
  }
  return t;
}

Light parse_light(const std::string& text) {
  const auto parts = split(text, ':');
  const std::string type(trim(parts[0]));
  const std::string what = "--light '" + text + "'";
  auto expect = [&](std::size_t lo, std::size_t hi, const char* form) {
    if (parts.size() < lo || parts.size() > hi) throw UsageError(what + ": expected " + form);
  };
  Light light;
  if (type == "point") {
    constexpr const char* kForm = "point:X,Y,Z:R,G,B[:KC,KL,KQ]";
    expect(3, 4, kForm);
    PointLight l;
    l.position = parse_vec3_view(parts[1], what + " position");
    l.color = parse_color(parts[2], what + " color");
    if (parts.size() == 4) l.attenuation = parse_vec3_view(parts[3], what + " attenuation");
    light = l;
  } else if (type == "dir" || type == "directional") {
    expect(3, 3, "dir:X,Y,Z:R,G,B (X,Y,Z points toward the light)");
    DirectionalLight l;
    l.direction = parse_vec3_view(parts[1], what + " direction");
    l.color = parse_color(parts[2], what + " color");
    light = l;
  } else if (type == "spot") {
    expect(5, 6, "spot:X,Y,Z:AX,AY,AZ:R,G,B:CUTOFF_DEG[:EXPONENT]");
    SpotLight l;
    l.position = parse_vec3_view(parts[1], what + " position");
    l.axis = parse_vec3_view(parts[2], what + " axis");
    l.color = parse_color(parts[3], what + " color");
    l.cutoff_deg = parse_float(parts[4], what + " cutoff");
    if (parts.size() == 6) l.exponent = parse_float(parts[5], what + " exponent");
    light = l;
  } else if (type == "area") {
    expect(5, 6, "area:CX,CY,CZ:UX,UY,UZ:VX,VY,VZ:R,G,B[:NU,NV]");
    AreaLight l;
    l.center = parse_vec3_view(parts[1], what + " center");
    l.u = parse_vec3_view(parts[2], what + " u");
    l.v = parse_vec3_view(parts[3], what + " v");
    l.color = parse_color(parts[4], what + " color");
    if (parts.size() == 6) {
      const auto n = split(parts[5], ',');
      if (n.size() != 2) throw UsageError(what + ": samples must be NU,NV, got '" + std::string(parts[5]) + "'");
      l.samples_u = parse_int(n[0], what + " samples");
      l.samples_v = parse_int(n[1], what + " samples");
    }
    light = l;
  } else {
    const std::string best = closest_match(type, {"point", "dir", "spot", "area"});
    throw UsageError(what + ": unknown light type '" + type + "'" +
                     (best.empty() ? "." : "; did you mean '" + best + "'?") +
                     " The forms are point:X,Y,Z:R,G,B[:KC,KL,KQ], dir:X,Y,Z:R,G,B, "
                     "spot:X,Y,Z:AX,AY,AZ:R,G,B:CUTOFF_DEG[:EXPONENT] and area:CX,CY,CZ:UX,UY,UZ:VX,VY,VZ:R,G,B[:NU,NV]");
  }
  if (auto p = light_problem(light); !p.empty()) throw UsageError(what + ": " + p);
  return light;
}

Mesh default_model() {
  Mesh mesh = make_uv_sphere(glm::vec3(0.0f), 1.0f, 64, 32);
  Material m;
  m.name = "default";
  mesh.materials.push_back(m);
  return mesh;
}

std::vector<Light> default_lights(const Camera& camera, const Bounds& bounds) {
  Sphere s;
  if (bounds.empty) {
    s.center = camera.target;
    s.radius = std::max(0.5f * glm::distance(camera.eye, camera.target), 1e-3f);
  } else {
    s = bounding_sphere(bounds);
  }
  // The camera's own frame: right, up, and back toward the viewer.
  glm::vec3 back = camera.eye - camera.target;
  back = glm::dot(back, back) > 0.0f ? glm::normalize(back) : glm::vec3(0, 0, 1);
  glm::vec3 right = glm::cross(camera.up, back);
  if (!(glm::dot(right, right) > 1e-12f)) right = glm::cross(glm::vec3(0, 1, 0), back);
  if (!(glm::dot(right, right) > 1e-12f)) right = glm::vec3(1, 0, 0);
  right = glm::normalize(right);
  const glm::vec3 up = glm::cross(back, right);

  // Key: white point light above, right of and in front of the model, at four
  // bounding radii, so the highlight sits in the upper right of the object.
  PointLight key;
  key.position = s.center + 4.0f * s.radius * glm::normalize(1.0f * right + 1.2f * up + 1.5f * back);
  key.color = glm::vec3(1.0f);
  // Fill: dim, cool directional light from the lower left, so the side away
  // from the key does not fall to the ambient floor.
  DirectionalLight fill;
  fill.direction = glm::normalize(-1.0f * right - 0.25f * up + 0.8f * back);
  fill.color = glm::vec3(0.25f, 0.3f, 0.4f);
  return {key, fill};
}

Camera frame_bounds(const Bounds& bounds, float fov_y_deg, float aspect) {
  if (bounds.empty) throw UsageError("cannot frame the camera on an empty model (no vertices)");
  if (auto p = fov_problem(fov_y_deg); !p.empty()) throw UsageError("the field of view " + p);
  if (!(std::isfinite(aspect) && aspect > 0.0f)) throw UsageError("the aspect ratio must be > 0, got " + num(aspect));
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(bounds.min[k]) || !std::isfinite(bounds.max[k]))
      throw UsageError("cannot frame the camera on a model with non-finite bounds");
  const Sphere s = bounding_sphere(bounds);

  // The bounding sphere fits a cone of half-angle a when the eye is
  // radius / sin(a) away; use the narrower of the vertical and horizontal
  // half-angles, and 10% more distance as a margin.
  const double half_v = glm::radians(static_cast<double>(fov_y_deg)) / 2.0;
  const double half_h = std::atan(aspect * std::tan(half_v));
  const float distance = static_cast<float>(1.1 * s.radius / std::sin(std::min(half_v, half_h)));

  Camera c;
  c.target = s.center;
  c.eye = s.center + distance * glm::normalize(glm::vec3(0.0f, 0.25f, 1.0f));  // from +Z, a little above
  c.up = glm::vec3(0.0f, 1.0f, 0.0f);
  c.fov_y_deg = fov_y_deg;
  near_far(distance, s.radius, c.near, c.far);
  if (!std::isfinite(c.far)) throw UsageError("the model is too large to frame in float precision");
  return c;
}

Camera frame_mesh(const Mesh& mesh, const glm::mat4& model, float fov_y_deg, float aspect) {
  const Bounds bounds = transform_bounds(mesh_bounds(mesh), model);
  Camera c = frame_bounds(bounds, fov_y_deg, aspect);  // checks the inputs; the fallback
  const Sphere sphere = bounding_sphere(bounds);
  // The camera's frame: d toward the eye, r right, u up.
  const glm::dvec3 d = glm::normalize(glm::dvec3(kFramingView));
  const glm::dvec3 r = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), d));
  const glm::dvec3 u = glm::cross(d, r);
  const double tan_v = std::tan(glm::radians(static_cast<double>(fov_y_deg)) / 2.0) * kFramingFill;
  const double tan_h = tan_v * aspect;
  std::vector<glm::dvec3> world(mesh.positions.size());
  for (std::size_t i = 0; i < world.size(); ++i) world[i] = glm::dvec3(model * glm::vec4(mesh.positions[i], 1.0f));
  glm::dvec3 target(sphere.center);
  double distance = 0.0;
  // For a fixed target, the nearest eye on the view line that holds every
  // vertex p inside the narrowed frustum is max_p (s_p + |x_p| / tan) (s: p's
  // offset toward the eye, x: across). Then move the target to the center
  // of the projected extent and fit again.
  for (int pass = 0; pass < 4; ++pass) {
    double far_s = -1e300;
    distance = 0.0;
    for (const glm::dvec3& p : world) {
      const glm::dvec3 q = p - target;
      const double s = glm::dot(q, d);
      far_s = std::max(far_s, s);
      distance = std::max(distance, std::max(s + std::abs(glm::dot(q, r)) / tan_h, s + std::abs(glm::dot(q, u)) / tan_v));
    }
    distance = std::max(distance, far_s + 0.05 * sphere.radius);  // nothing at the eye
    if (pass == 3) break;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const glm::dvec3& p : world) {
      const glm::dvec3 q = p - target;
      const double depth = distance - glm::dot(q, d);
      const double x = glm::dot(q, r) / depth, y = glm::dot(q, u) / depth;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    // Off center by under 1 % of the frame: keep the box center (a sphere's
    // tessellation would otherwise move it by a hair).
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    if (std::abs(cx) < 0.01 * tan_h && std::abs(cy) < 0.01 * tan_v) break;
    target += distance * (cx * r + cy * u);
  }
  if (!(std::isfinite(distance) && distance > 0.0)) return c;
  c.target = glm::vec3(target);
  c.eye = glm::vec3(target + distance * d);
  c.up = glm::vec3(0.0f, 1.0f, 0.0f);
  near_far(glm::distance(c.eye, sphere.center), sphere.radius, c.near, c.far);
  if (!std::isfinite(c.far)) throw UsageError("the model is too large to frame in float precision");
  return c;
}

namespace {

// The model comes from `given` when set (an in-memory mesh), else from
// spec.model, else it is the built-in one.
ResolvedScene resolve(const SceneSpec& spec, const RenderSettings& base_settings, const Limits& limits,
                      std::optional<Mesh> given) {
  ResolvedScene out;

  // Settings first: they are cheap to check, the model may not be.
  RenderSettings& st = out.settings;
  st = base_settings;
  if (spec.width) st.width = *spec.width;
  if (spec.height) st.height = *spec.height;
  if (spec.shading) st.shading = *spec.shading;
  if (spec.lighting) st.lighting = *spec.lighting;
  if (spec.terms) st.terms = *spec.terms;
  if (spec.cull_back_faces) st.cull_back_faces = *spec.cull_back_faces;
  st.two_sided = spec.two_sided.value_or(TwoSided::automatic);
  st.textures = spec.textures.value_or(true);
  for (int side : {st.width, st.height})
    if (side < 1 || side > limits.max_image_side)
      throw UsageError("the image size " + std::to_string(st.width) + "x" + std::to_string(st.height) +
                       " is out of range: each side must be in [1, " + std::to_string(limits.max_image_side) +
                       "] (raise the limit with --max-size)");
  if (!has_illumination_model(st.lighting))
    throw UsageError("unknown illumination model '" + st.lighting + "'" + suggestion(st.lighting, lighting_names()));

  // Model.
  Scene& sc = out.scene;
  if (given) {
    if (given->triangle_count() > limits.max_triangles)
      throw UsageError("the mesh has " + std::to_string(given->triangle_count()) + " triangles; the limit is " +
                       std::to_string(limits.max_triangles) + " (raise it with --max-triangles)");
    sc.mesh = std::move(*given);
  } else if (spec.model) {
    ObjLoadOptions options;
    options.limits = limits;
    if (spec.crease_angle_deg) options.crease_angle_deg = *spec.crease_angle_deg;
    options.mtl = spec.mtl.value_or(MtlMapping::policy);
    options.textures = st.textures;  // --no-textures: the files are not read at all
    ObjLoadResult loaded = load_obj(*spec.model, options);
    sc.mesh = std::move(loaded.mesh);
    out.warnings.insert(out.warnings.end(), loaded.warnings.begin(), loaded.warnings.end());
    if (options.mtl == MtlMapping::raw) raw_mtl_warnings(sc.mesh, spec, out.warnings);
  } else {
    sc.mesh = default_model();
  }
  if (sc.mesh.materials.empty()) sc.mesh.materials.push_back(Material{});
  for (Material& m : sc.mesh.materials) spec.material.apply(m);
  for (const Material& m : sc.mesh.materials) {
    const std::string which = "material '" + m.name + "' ";
    for (auto [name, value] : {std::pair{"ka", m.ka}, std::pair{"kd", m.kd}, std::pair{"ks", m.ks}})
      if (auto p = color_problem(value); !p.empty()) throw UsageError(which + name + " " + p);
    if (auto p = shininess_problem(m.shininess); !p.empty()) throw UsageError(which + "shininess " + p);
    try {
      model_param_values(*find_illumination_model(st.lighting), m.params);
    } catch (const std::invalid_argument& e) {
      throw UsageError("material '" + m.name + "': " + e.what());
    }
  }

  // The frame's color, depth and coverage, plus the mesh arrays, against the memory budget.
  const double pixels = static_cast<double>(st.width) * st.height;
  const double bytes = pixels * (sizeof(glm::vec3) + sizeof(float) + 1) +
                       static_cast<double>(sc.mesh.vertex_count()) * (2 * sizeof(glm::vec3) + 4) +
                       static_cast<double>(sc.mesh.triangle_count()) * sizeof(glm::uvec3);
  if (bytes > static_cast<double>(limits.max_memory_bytes))
    throw UsageError("this render needs about " + std::to_string(static_cast<long long>(bytes / (1 << 20))) +
                     " MiB; the limit is " + std::to_string(limits.max_memory_bytes >> 20) +
                     " MiB (raise it with --max-memory-mb)");

  sc.model = spec.model_transform.value_or(glm::mat4(1.0f));
  // Without a transform the mesh's own tight radius frames it best.
  const Bounds bounds = spec.model_transform ? transform_bounds(mesh_bounds(sc.mesh), sc.model) : mesh_bounds(sc.mesh);

  // Camera: each field from the spec if given, else from framing the bounds.
  const float fov = spec.fov_y_deg.value_or(Camera{}.fov_y_deg);
  if (auto p = fov_problem(fov); !p.empty()) throw UsageError("the field of view " + p);
  const float aspect = static_cast<float>(st.width) / static_cast<float>(st.height);
  Camera framed;
  Sphere sphere;
  if (bounds.empty) {
    out.warnings.push_back("the model has no vertices; the image will show only the background");
    sphere.center = framed.target;
  } else {
    framed = frame_mesh(sc.mesh, sc.model, fov, aspect);
    sphere = bounding_sphere(bounds);
  }
  Camera& cam = sc.camera;
  cam.fov_y_deg = fov;
  cam.target = spec.target.value_or(framed.target);
  // Given only a target, keep the framed offset from it.
  cam.eye = spec.eye.value_or(cam.target + (framed.eye - framed.target));
  if (!finite(cam.eye) || !finite(cam.target))
    throw UsageError("the camera eye and target must be finite");
  if (cam.eye == cam.target) throw UsageError("the camera eye and target must differ, both are " + vec(cam.eye));
  const glm::vec3 view = cam.target - cam.eye;
  if (spec.up) {
    cam.up = *spec.up;
    if (auto p = nonzero_problem(cam.up); !p.empty()) throw UsageError("the camera up vector " + p);
    if (parallel(cam.up, view))
      throw UsageError("the camera up vector " + vec(cam.up) + " is parallel to the view direction " + vec(view));
  } else {
    cam.up = framed.up;
    if (parallel(cam.up, view)) cam.up = glm::vec3(0.0f, 0.0f, -1.0f);  // looking straight down or up
  }
  if (spec.near && spec.far) {
    cam.near = *spec.near;
    cam.far = *spec.far;
  } else {
    // Planes that hold the model as seen from the actual eye.
    float near = framed.near, far = framed.far;
    if (!bounds.empty && (spec.eye || spec.target)) near_far(glm::distance(cam.eye, sphere.center), sphere.radius, near, far);
    cam.near = spec.near.value_or(near);
    cam.far = spec.far.value_or(far);
  }
  if (auto p = positive_problem(cam.near); !p.empty()) throw UsageError("the camera near distance " + p);
  if (!(std::isfinite(cam.far) && cam.far > cam.near))
    throw UsageError("the camera far distance must be greater than near, got near " + num(cam.near) + ", far " +
                     num(cam.far));

  // Lights and the rest.
  sc.lights = spec.lights ? *spec.lights : default_lights(cam, bounds);
  for (std::size_t i = 0; i < sc.lights.size(); ++i)
    if (auto p = light_problem(sc.lights[i]); !p.empty())
      throw UsageError("light " + std::to_string(i) + " (" + light_type(sc.lights[i]) + "): " + p);
  sc.ambient = spec.ambient.value_or(glm::vec3(1.0f));
  sc.background = spec.background.value_or(glm::vec3(0.0f));
  if (auto p = color_problem(sc.ambient); !p.empty()) throw UsageError("the ambient intensity " + p);
  if (auto p = color_problem(sc.background); !p.empty()) throw UsageError("the background " + p);
  return out;
}

}  // namespace

ResolvedScene resolve_scene(const SceneSpec& spec, const RenderSettings& base_settings, const Limits& limits) {
  return resolve(spec, base_settings, limits, std::nullopt);
}

ResolvedScene resolve_scene(const SceneSpec& spec, const RenderSettings& base_settings, const Limits& limits,
                            Mesh mesh) {
  return resolve(spec, base_settings, limits, std::move(mesh));
}

void frame_spec_for_shape(const AnalyticShape& s, SceneSpec& spec) {
  const float extent = s.kind == AnalyticShape::Kind::plane ? 0.5f * s.size
                       : s.kind == AnalyticShape::Kind::torus ? s.radius + s.minor_radius
                                                              : s.radius;
  Bounds b;
  b.empty = false;
  const float height = s.kind == AnalyticShape::Kind::sphere ? extent : s.kind == AnalyticShape::Kind::torus ? s.minor_radius : 0.0f;
  b.min = s.center - glm::vec3(extent, height, extent);
  b.max = s.center + glm::vec3(extent, height, extent);
  const float aspect = spec.width && spec.height ? float(*spec.width) / float(*spec.height) : 800.0f / 600.0f;
  const Camera framed = frame_bounds(b, spec.fov_y_deg.value_or(45.0f), aspect);
  const bool own_eye = spec.eye.has_value();
  if (!spec.eye) spec.eye = framed.eye;
  if (!spec.target) spec.target = framed.target;
  // Near and far must bracket the shape as seen from the eye actually used,
  // not from the framed one (a given --eye may be much closer).
  float near = framed.near, far = framed.far;
  if (own_eye) {
    const float d = glm::length(*spec.eye - s.center), r = glm::length(b.max - b.min) * 0.5f;
    near = std::max(d - 1.5f * r, 1e-3f * (d + r));
    far = d + 2.0f * r;
  }
  if (!spec.near) spec.near = near;
  if (!spec.far) spec.far = std::max(far, *spec.near * 1.01f);  // a given --near beyond the shape still gets near < far
  if (!spec.lights) {
    Camera c = framed;
    c.eye = *spec.eye, c.target = *spec.target;
    spec.lights = default_lights(c, b);
  }
}

}  // namespace shadelab
