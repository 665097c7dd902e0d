// Every illumination model, one line each. To add a model: write its header
// (see blinn_phong.h) and add a line to kModels.
#include "illumination/registry.h"

#include "illumination/blinn_phong.h"
#include "illumination/lambert.h"
#include "illumination/phong.h"
#include "shadelab/illumination.h"

namespace shadelab {
namespace {

template <class Model>
constexpr IlluminationEntry entry() {
  return {Model::name, Model::summary, &shade_batch<Model>};
}

constexpr IlluminationEntry kModels[] = {
    entry<BlinnPhong>(),       // default: the lecture's h.n form
    entry<PhongReflection>(),  // classic r.e
    entry<Lambert>(),          // ambient + diffuse
};

}  // namespace

const IlluminationEntry* find_illumination(std::string_view name) {
  for (const auto& m : kModels)
    if (name == m.name) return &m;
  return nullptr;
}

std::vector<IlluminationInfo> illumination_models() {
  std::vector<IlluminationInfo> out;
  for (const auto& m : kModels) out.push_back({m.name, m.summary});
  return out;
}

bool has_illumination_model(const std::string& name) { return find_illumination(name) != nullptr; }

}  // namespace shadelab
