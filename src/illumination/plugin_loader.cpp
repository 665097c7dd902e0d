// `shadelab --plugin PATH`: a shared object whose static initializers
// register illumination models. Its registrations are staged while it loads;
// they are committed only if it was built against this shadelab version
// (the shadelab_plugin_abi string its registration line defines) and takes
// no name already registered. Otherwise it is unloaded and refused.
#include <dlfcn.h>

#include <cstring>
#include <mutex>
#include <set>

#include "illumination/registry_detail.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"

namespace shadelab {

void load_illumination_plugin(const char* path) {
  // One plugin at a time: its registrations are staged in a global while its
  // initializers run.
  static std::mutex loading;
  std::lock_guard<std::mutex> lock(loading);
  if (void* loaded = dlopen(path, RTLD_NOW | RTLD_NOLOAD)) {  // its initializers would not run again
    dlclose(loaded);
    throw InputError(path, 0, "this plugin is already loaded");
  }
  std::vector<StagedModel> staged;
  begin_staging(staged);
  void* handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  end_staging();
  if (!handle) {
    const char* why = dlerror();
    std::string msg = std::string("cannot load plugin: ") + (why ? why : "unknown error");
    if (msg.find("undefined symbol") != std::string::npos)
      msg += " (a plugin uses shadelab's symbols from the program that loads it: link the program with "
             "ENABLE_EXPORTS / -rdynamic, as the shadelab CLI is)";
    throw InputError(path, 0, msg);
  }
  auto refuse = [&](const std::string& why) {
    staged.clear();  // the entries point into the plugin: drop them before unloading it
    dlclose(handle);
    throw InputError(path, 0, why);
  };
  const char* abi = static_cast<const char*>(dlsym(handle, "shadelab_plugin_abi"));
  if (!abi) refuse("not a shadelab plugin (no shadelab_plugin_abi: register a model with SHADELAB_REGISTER_ILLUMINATION_MODEL)");
  if (std::strcmp(abi, SHADELAB_VERSION) != 0)
    refuse(std::string("built against shadelab ") + abi + ", but this is shadelab " + SHADELAB_VERSION +
           ": rebuild the plugin against this version");
  for (const StagedModel& s : staged)
    if (s.abi != SHADELAB_VERSION)
      refuse("registers a model built against shadelab " + s.abi + ", but this is shadelab " + SHADELAB_VERSION);
  if (staged.empty()) refuse("registers no illumination model");
  std::set<std::string> names;
  for (const StagedModel& s : staged) {
    if (has_illumination_model(s.model.info.name) || !names.insert(s.model.info.name).second)
      refuse("registers the illumination model '" + s.model.info.name + "', but that name is already taken");
  }
  commit_staged(staged, path);  // the plugin stays loaded: its kernels are in use
}

}  // namespace shadelab
