// The study registry follows src/lab/studies/: one file, one registered
// study, each with a page in docs/stability/, names unique; the list never
// names a study by hand.
#include <gtest/gtest.h>

#include <filesystem>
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
