// The illumination-model contract: everything a model needs, in-tree or not.
//
// The renderer evaluates the lecture's equation
//     I = k_a I_a + sum_j f_j I_j ( diffuse_j + specular_j ),  clamped to [0,1],
// where f_j is light j's attenuation and cone factor. A model supplies only
// the bracket: how much of light j the point reflects, split into a diffuse
// part and a specular part. Ambient, the sum over lights, f_j and the clamp
// stay in the renderer. A model is one type:
//
//   struct MyModel {
//     static constexpr const char* name = "my-model";        // --lighting my-model
//     static constexpr const char* summary = "one line for `shadelab models`";
//     static constexpr ModelParam params[] = {                // optional; at most kMaxModelParams
//         {"roughness", 0.5f, 0.0f, 1.0f, "what it means", /*min_open=*/true}};
//     static constexpr bool has_specular = true;              // optional; false skips the specular part
//     static Reflectance reflect(vec3 n, vec3 l, vec3 e, const ModelMaterial& mat, const ModelParams& p);
//   };
//   SHADELAB_REGISTER_ILLUMINATION_MODEL(MyModel);
//
// reflect() gets unit vectors n (surface normal), l (toward light j), e
// (toward the eye), the material's k_d, k_s (per channel) and m, and its own
// parameter values p[i] in the order of `params` (validated against the
// declared range, defaults filled in). It returns the reflected fractions of
// I_j per channel, k_d and k_s already applied: a Fresnel term can depend on
// k_s per channel. It must return 0 where n.l <= 0 (no light from behind).
// Keep it branch-free (use ?:) and allocation-free: it is inlined into SIMD
// loops over batches of points, compiled for every instruction set in the
// translation unit that registers the model. A term switched off (--terms or
// a zero k_d / k_s) is masked by the renderer, whatever the model returns.
//
// Compile models with -ffp-contract=off (shadelab::core's interface sets it)
// so that every instruction-set variant gives the same bits.
#pragma once
#include <glm/vec3.hpp>

#include "shadelab/model_math.h"
#include "shadelab/version.h"

namespace shadelab {

inline constexpr int kMaxModelParams = 4;

// A parameter a model declares beyond k_a, k_d, k_s and m.
struct ModelParam {
  const char* name;  // as given to --param NAME=VALUE and in a material's "params"
  float default_value;
  float min_value, max_value;  // the valid range
  const char* summary;         // one line
  bool min_open = false, max_open = false;  // true: the bound itself is excluded, e.g. (0, 1]
};

// The model's parameter values, in the order the model declares them.
struct ModelParams {
  float value[kMaxModelParams] = {};
  float operator[](int i) const { return value[i]; }
};

// The lecture's material constants as a model sees them.
struct ModelMaterial {
  vec3 kd;  // k_d per channel
  vec3 ks;  // k_s per channel
  float m;  // shininess
};

// What light j contributes per unit of I_j, per channel.
struct Reflectance {
  vec3 diffuse;   // e.g. k_d max(n.l, 0)
  vec3 specular;  // e.g. k_s max(h.n, 0)^m
};

// ---- registration ------------------------------------------------------------

struct ShadeEnv;
struct ShadeMaterial;
struct ShadeBatch;
struct ShadeSpecular;
using ShadeFn = void (*)(const ShadeEnv&, const ShadeMaterial&, ShadeBatch&, int count);
using ShadeSplitFn = void (*)(const ShadeEnv&, const ShadeMaterial&, ShadeBatch&, ShadeSpecular&, int count);
template <class Model>
void shade_batch(const ShadeEnv&, const ShadeMaterial&, ShadeBatch&, int count);
template <class Model>
void shade_batch_split(const ShadeEnv&, const ShadeMaterial&, ShadeBatch&, ShadeSpecular&, int count);

namespace detail {
struct ModelEntry {
  const char* name;
  const char* summary;
  const ModelParam* params;
  int param_count;
  bool has_specular;
  ShadeFn shade;             // shade_batch<Model>
  ShadeSplitFn shade_split;  // shade_batch_split<Model>
};
// `abi` is the SHADELAB_VERSION the caller was compiled against: an entry
// from another version is refused before it is read.
void add_illumination_model(const char* abi, const ModelEntry& entry);

template <class Model>
constexpr int model_param_count() {
  if constexpr (requires { Model::params; }) return static_cast<int>(sizeof(Model::params) / sizeof(ModelParam));
  return 0;
}
template <class Model>
constexpr const ModelParam* model_params() {
  if constexpr (requires { Model::params; }) return Model::params;
  return nullptr;
}
}  // namespace detail

template <class Model>
constexpr bool model_has_specular() {
  if constexpr (requires { Model::has_specular; }) return Model::has_specular;
  return true;
}

// Adds Model to the registry (a second model of the same name is an error).
template <class Model>
void register_illumination_model() {
  static_assert(detail::model_param_count<Model>() <= kMaxModelParams, "too many parameters");
  detail::add_illumination_model(SHADELAB_VERSION,
                                 {Model::name, Model::summary, detail::model_params<Model>(),
                                  detail::model_param_count<Model>(), model_has_specular<Model>(),
                                  &shade_batch<Model>, &shade_batch_split<Model>});
}

// Loads a shared object that registers models (`shadelab --plugin PATH`).
// Throws InputError if it cannot be loaded, is not a shadelab plugin, was
// built against another shadelab version, or registers a name already taken.
// The host program must export shadelab's symbols (see docs/illumination.md).
void load_illumination_plugin(const char* path);

}  // namespace shadelab

#define SHADELAB_DETAIL_CAT2(a, b) a##b
#define SHADELAB_DETAIL_CAT(a, b) SHADELAB_DETAIL_CAT2(a, b)

// One line per model, at namespace scope in the model's own .cpp file.
// In-tree (src/illumination/models/*.cpp, compiled with SHADELAB_BUILTIN_MODEL
// set to the file's stem) it defines the function the library's generated
// list calls, so no static-library link can drop the model. Elsewhere it
// registers the model when the program or plugin is loaded, and marks a
// plugin with the shadelab version it was built against.
#if defined(SHADELAB_BUILTIN_MODEL)
#define SHADELAB_REGISTER_ILLUMINATION_MODEL(Model)                                          \
  extern "C" void SHADELAB_DETAIL_CAT(shadelab_builtin_model_, SHADELAB_BUILTIN_MODEL)() {   \
    ::shadelab::register_illumination_model<Model>();                                        \
  }                                                                                          \
  static_assert(true)
#else
#define SHADELAB_REGISTER_ILLUMINATION_MODEL(Model)                                                   \
  extern "C" [[gnu::weak, gnu::visibility("default")]] const char shadelab_plugin_abi[] = SHADELAB_VERSION; \
  namespace {                                                                                         \
  [[maybe_unused]] const bool SHADELAB_DETAIL_CAT(shadelab_registered_, __LINE__) =                   \
      (::shadelab::register_illumination_model<Model>(), true);                                       \
  }                                                                                                   \
  static_assert(true)
#endif

#include "shadelab/shade_kernel.h"  // the batch kernel each registered model instantiates
