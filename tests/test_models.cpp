// The committed models/ files are exactly what `shadelab gen` makes today.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "scratch.h"

namespace fs = std::filesystem;

using shadelab::testing::read_file;

TEST(Models, CommittedFilesMatchTheGenerator) {
  const fs::path models = fs::path(SHADELAB_SOURCE_DIR) / "models";
  const fs::path tmp = fs::temp_directory_path() / ("shadelab_models_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    if (entry.path().extension() != ".obj") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);  // "# shadelab gen KIND FLAGS..."
    ASSERT_EQ(first.rfind("# shadelab gen ", 0), 0u) << entry.path();
    const fs::path out = tmp / entry.path().filename();
    const std::string cmd = std::string(SHADELAB_CLI) + " " + first.substr(11) + " -o " + out.string() + " 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_EQ(read_file(out), read_file(entry.path())) << entry.path() << " differs from: " << cmd;
    ++checked;
  }
  fs::remove_all(tmp);
  EXPECT_GE(checked, 5);
}
