// A plugin as a build against another shadelab version would make it: its
// version string and its registration both say "0.0.0-other". The loader
// must refuse it without reading the entry.
#include "shadelab/illumination_model.h"

namespace {

struct OtherVersion {
  static constexpr const char* name = "other-version";
  static constexpr const char* summary = "must never be registered";
  static shadelab::Reflectance reflect(shadelab::vec3, shadelab::vec3, shadelab::vec3, const shadelab::ModelMaterial& m,
                                       const shadelab::ModelParams&) {
    return {m.kd, m.ks};
  }
};

const bool registered = (shadelab::detail::add_illumination_model(
                             "0.0.0-other", {OtherVersion::name, OtherVersion::summary, nullptr, 0, true,
                                             &shadelab::shade_batch<OtherVersion>, &shadelab::shade_batch_split<OtherVersion>}),
                         true);

}  // namespace

extern "C" [[gnu::visibility("default")]] const char shadelab_plugin_abi[] = "0.0.0-other";
