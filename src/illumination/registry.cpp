// The registry of illumination models. Built-in models register through the
// list CMake generates from src/illumination/models/*.cpp (one call per
// file, so linking this file pulls every model in); a program's own models
// and plugins register through the same add_illumination_model.
#include <cstring>
#include <deque>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>

#include "illumination/registry_detail.h"
#include "shadelab/illumination.h"

namespace shadelab {
namespace detail {
void register_builtin_illumination_models();  // generated: builtin_models.cpp
}

namespace {

struct Registry {
  std::deque<IlluminationModel> models;  // stable addresses for find_illumination_model
  Registry();
};

Registry* g_building = nullptr;               // set while the built-ins register
std::vector<StagedModel>* g_staging = nullptr;  // set while a plugin loads
const char* g_origin = "program";

Registry::Registry() {
  g_building = this;
  g_origin = "built-in";
  detail::register_builtin_illumination_models();
  g_origin = "program";
  g_building = nullptr;
}

Registry& registry() {
  static Registry r;
  return r;
}

// Readers (every render looks its model up) share it; a registration after
// start-up (a program's own model, a plugin loaded while other threads
// render, e.g. from Python) takes it alone. The deque keeps the addresses
// find_illumination_model handed out valid across additions.
std::shared_mutex& registry_mutex() {
  static std::shared_mutex m;
  return m;
}

IlluminationModel to_model(const detail::ModelEntry& e, const std::string& origin) {
  IlluminationModel m;
  m.info.name = e.name;
  m.info.summary = e.summary;
  m.info.origin = origin;
  for (int i = 0; i < e.param_count; ++i) {
    const ModelParam& p = e.params[i];
    m.info.params.push_back({p.name, p.summary, p.default_value, p.min_value, p.max_value, p.min_open, p.max_open});
  }
  m.shade = e.shade;
  m.shade_split = e.shade_split;
  m.has_specular = e.has_specular;
  return m;
}

}  // namespace

void detail::add_illumination_model(const char* abi, const ModelEntry& entry) {
  if (g_staging) {  // a plugin: checked and committed by load_illumination_plugin
    StagedModel s;
    s.abi = abi;
    if (s.abi == SHADELAB_VERSION) s.model = to_model(entry, "");  // another version's entry is not read
    g_staging->push_back(std::move(s));
    return;
  }
  if (std::strcmp(abi, SHADELAB_VERSION) != 0)
    throw std::logic_error(std::string("an illumination model built against shadelab ") + abi + " registers in shadelab " +
                           SHADELAB_VERSION);
  Registry& r = g_building ? *g_building : registry();
  std::unique_lock<std::shared_mutex> lock(registry_mutex(), std::defer_lock);
  if (!g_building) lock.lock();  // the built-ins register inside registry()'s one-time construction
  for (const IlluminationModel& m : r.models)
    if (m.info.name == entry.name)
      throw std::logic_error(std::string("two illumination models are named '") + entry.name + "'");
  r.models.push_back(to_model(entry, g_origin));
}

void begin_staging(std::vector<StagedModel>& out) {
  registry();  // built-ins first, outside the plugin's staging
  g_staging = &out;
}
void end_staging() { g_staging = nullptr; }

void commit_staged(std::vector<StagedModel>& staged, const std::string& origin) {
  Registry& r = registry();
  std::unique_lock<std::shared_mutex> lock(registry_mutex());
  for (StagedModel& s : staged) {
    s.model.info.origin = origin;
    r.models.push_back(std::move(s.model));
  }
}

std::vector<IlluminationInfo> illumination_models() {
  Registry& r = registry();
  std::shared_lock<std::shared_mutex> lock(registry_mutex());
  std::vector<IlluminationInfo> out;
  for (const IlluminationModel& m : r.models) out.push_back(m.info);
  return out;
}

const IlluminationModel* find_illumination_model(std::string_view name) {
  Registry& r = registry();
  std::shared_lock<std::shared_mutex> lock(registry_mutex());
  for (const IlluminationModel& m : r.models)
    if (m.info.name == name) return &m;
  return nullptr;
}

bool has_illumination_model(const std::string& name) { return find_illumination_model(name) != nullptr; }

}  // namespace shadelab
