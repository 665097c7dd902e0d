#include "cli/cli_common.h"

#include <exception>
#include <iostream>

#include "core/suggest.h"
#include "shadelab/error.h"
#include "shadelab/render.h"

namespace shadelab::cli {

const char* const kExitCodesHelp =
    "Exit codes: 0 success, 1 render/compare failure, 2 usage error, 3 input error, 4 output error.";

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const LimitError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const OutputError& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    std::cerr << "shadelab: error: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "shadelab: error: " << e.what() << "\n";
    return kExitFailure;
  }
}

void warn(const std::string& message) { std::cerr << "shadelab: warning: " << message << "\n"; }

void check_threads_flag(int threads) {
  if (threads < 0 || threads > kMaxThreads)
    throw UsageError("--threads: must be in [0, " + std::to_string(kMaxThreads) + "], got " + std::to_string(threads) +
                     " (0 = all cores)");
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  return closest_match(word, candidates);
}

}  // namespace shadelab::cli
