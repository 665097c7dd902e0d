// The study registry follows src/lab/studies/: one file, one registered
// study, each with a page in docs/stability/, names unique; the list never
// names a study by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "shadelab/lab/studies.h"

namespace fs = std::filesystem;

TEST(StudyRegistry, EachFileInLabStudiesRegistersOneStudyWithADocPage) {
  const fs::path source = SHADELAB_SOURCE_DIR;
  const fs::path dir = source / "src" / "lab" / "studies";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "SKIPPED: no source tree at " << source;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".cpp";
  const std::vector<shadelab::StudyInfo> list = shadelab::study_list();
  EXPECT_EQ(list.size(), files) << "every file in src/lab/studies/ registers exactly one study";
  std::set<std::string> names;
  for (const shadelab::StudyInfo& s : list) {
    EXPECT_TRUE(names.insert(s.name).second) << "study " << s.name << " is listed twice";
    EXPECT_FALSE(s.summary.empty()) << s.name;
    EXPECT_TRUE(fs::is_regular_file(source / "docs" / "stability" / (s.name + ".md"))) << "no docs/stability/" << s.name << ".md";
  }
}

// study_list() is in the teaching order each file's registration line gives
// (SHADELAB_REGISTER_STUDY(order, "name", ...)), read here from the files.
TEST(StudyRegistry, ListFollowsTheOrderTheFilesRegister) {
  const fs::path dir = fs::path(SHADELAB_SOURCE_DIR) / "src" / "lab" / "studies";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "SKIPPED: no source tree at " << SHADELAB_SOURCE_DIR;
  std::map<int, std::string> by_order;
  const std::regex line(R"re(SHADELAB_REGISTER_STUDY\(\s*([0-9]+)\s*,\s*"([^"]+)")re");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".cpp") continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, line)) << e.path() << " has no SHADELAB_REGISTER_STUDY(order, \"name\", ...) line";
    EXPECT_TRUE(by_order.emplace(std::stoi(m[1].str()), m[2].str()).second) << e.path() << ": order " << m[1] << " is taken";
  }
  std::vector<std::string> expected, got;
  for (const auto& [order, name] : by_order) expected.push_back(name);
  for (const shadelab::StudyInfo& s : shadelab::study_list()) got.push_back(s.name);
  EXPECT_EQ(got, expected);
}
