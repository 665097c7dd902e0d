// File helpers shared by the tests: a fresh folder of its own for each test,
// and whole-file reads.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace shadelab::testing {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A fixture with an empty folder named after the process and the test,
// removed when the test ends; p("x.png") is a path inside it.
class ScratchDirTest : public ::testing::Test {
 protected:
  std::filesystem::path dir;
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() /
          ("shadelab-" + std::to_string(::getpid()) + "-" + t->test_suite_name() + "-" + t->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string p(const std::string& name) const { return (dir / name).string(); }
};

}  // namespace shadelab::testing
