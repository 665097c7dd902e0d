// Image files: quantization, PNG and PFM round trips, exact PFM bytes,
// strict PFM parsing and the atomic write.
#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>  // declarations only: the test links Debian's libstb

#include "shadelab/error.h"
#include "shadelab/image_io.h"

namespace {

using shadelab::Image;
using shadelab::InputError;
using shadelab::OutputError;

// A fresh directory per test, removed (with its files) afterwards.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/shadelab_io_XXXXXX";
    const char* made = ::mkdtemp(tmpl);
    if (!made) throw std::runtime_error("mkdtemp failed");
    path_ = made;
  }
  ~TempDir() {
    for (const auto& name : entries()) ::unlink((path_ + "/" + name).c_str());
    ::rmdir(path_.c_str());
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(path_.c_str())) {
      while (dirent* e = ::readdir(d))
        if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) names.push_back(e->d_name);
      ::closedir(d);
    }
    return names;
  }

 private:
  std::string path_;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::uint32_t float_bits(float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  return u;
}

std::string le32(float v) {
  const std::uint32_t u = float_bits(v);
  return {static_cast<char>(u & 0xFF), static_cast<char>((u >> 8) & 0xFF), static_cast<char>((u >> 16) & 0xFF),
          static_cast<char>(u >> 24)};
}

std::string be32(float v) {
  std::string s = le32(v);
  return {s[3], s[2], s[1], s[0]};
}

TEST(ImageIoToByte, RoundsClampsAndMapsNanToZero) {
  using shadelab::to_byte;
  EXPECT_EQ(to_byte(0.0f), 0);
  EXPECT_EQ(to_byte(1.0f), 255);
  EXPECT_EQ(to_byte(-0.5f), 0);
  EXPECT_EQ(to_byte(7.0f), 255);
  EXPECT_EQ(to_byte(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(to_byte(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(to_byte(-std::numeric_limits<float>::infinity()), 0);
  // Either side of the half-step boundaries.
  EXPECT_EQ(to_byte(0.49f / 255.0f), 0);
  EXPECT_EQ(to_byte(0.51f / 255.0f), 1);
  EXPECT_EQ(to_byte(127.49f / 255.0f), 127);
  EXPECT_EQ(to_byte(127.51f / 255.0f), 128);
  EXPECT_EQ(to_byte(254.49f / 255.0f), 254);
  EXPECT_EQ(to_byte(254.51f / 255.0f), 255);
  for (int k = 0; k <= 255; ++k) EXPECT_EQ(to_byte(k / 255.0f), k) << k;
}

TEST(ImageIoPng, RoundTripUsesTheQuantizationRule) {
  TempDir dir;
  const std::vector<glm::vec3> rgb = {
      {0.0f, 0.5f, 1.0f},         {0.49f / 255, 0.51f / 255, 0.2f},
      {-1.0f, 2.0f, std::nanf("")}, {0.25f, 0.75f, 254.51f / 255},
      {0.1f, 0.2f, 0.3f},         {1.0f, 1.0f, 0.0f},
  };
  const std::string path = dir.file("rt.png");
  shadelab::write_color(path, 3, 2, rgb);
  const Image img = shadelab::read_image(path);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_FALSE(img.has_alpha);
  ASSERT_EQ(img.rgb.size(), rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(img.rgb[i][c], shadelab::to_byte(rgb[i][c]) / 255.0f) << i << "," << c;
  EXPECT_EQ(img.rgb[1].r, 0.0f);
  EXPECT_FLOAT_EQ(img.rgb[1].g, 1.0f / 255);
  EXPECT_EQ(img.rgb[2].b, 0.0f);  // NaN
  EXPECT_EQ(img.rgb[2].g, 1.0f);  // > 1
}

TEST(ImageIoPng, AlphaChannelBecomesCoverage) {
  TempDir dir;
  const unsigned char rgba[] = {10, 20, 30, 255, 40, 50, 60, 0, 70, 80, 90, 1, 0, 0, 0, 0};
  const std::string path = dir.file("alpha.png");
  ASSERT_NE(stbi_write_png(path.c_str(), 2, 2, 4, rgba, 8), 0);
  const Image img = shadelab::read_image(path);
  ASSERT_TRUE(img.has_alpha);
  ASSERT_EQ(img.alpha_mask.size(), 4u);
  EXPECT_EQ(img.alpha_mask, (std::vector<std::uint8_t>{1, 0, 1, 0}));
  EXPECT_FLOAT_EQ(img.rgb[2].g, 80.0f / 255);
}

TEST(ImageIoPng, CoveragePngIsGrey0Or255) {
  TempDir dir;
  shadelab::Frame f;
  f.resize(2, 1);
  f.coverage = {1, 0};
  const std::string path = dir.file("cov.png");
  shadelab::write_coverage_png(path, f);
  const Image img = shadelab::read_image(path);
  ASSERT_EQ(img.rgb.size(), 2u);
  EXPECT_EQ(img.rgb[0], glm::vec3(1.0f));
  EXPECT_EQ(img.rgb[1], glm::vec3(0.0f));
}

TEST(ImageIoPfm, ByteLayoutIsLittleEndianBottomRowFirst) {
  TempDir dir;
  // Every channel a distinct float, so a swapped row or channel shows.
  const std::vector<glm::vec3> rgb = {{1.0f, 2.0f, 3.0f}, {4.0f, 5.0f, 6.0f},     // row 0 (top)
                                      {7.0f, 8.0f, 9.0f}, {-0.5f, 0.25f, 1e-3f}};  // row 1 (bottom)
  const std::string path = dir.file("c.pfm");
  shadelab::write_color(path, 2, 2, rgb);
  const std::string bytes = read_bytes(path);
  const std::string header = "PF\n2 2\n-1.0\n";
  ASSERT_EQ(bytes.size(), header.size() + 2 * 2 * 3 * 4);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  std::string expected;
  for (int idx : {2, 3, 0, 1})  // bottom row first
    for (int c = 0; c < 3; ++c) expected += le32(rgb[idx][c]);
  EXPECT_EQ(bytes.substr(header.size()), expected);
  // Spot check one value by hand: 7.0f = 0x40E00000, little-endian 00 00 E0 40.
  EXPECT_EQ(bytes.substr(header.size(), 4), std::string("\x00\x00\xE0\x40", 4));
}

TEST(ImageIoPfm, DepthIsOneChannelPf) {
  TempDir dir;
  shadelab::Frame f;
  f.resize(2, 2);
  f.depth = {0.1f, 0.2f, 0.3f, 1.0f};
  const std::string path = dir.file("d.pfm");
  shadelab::write_depth_pfm(path, f);
  const std::string bytes = read_bytes(path);
  const std::string header = "Pf\n2 2\n-1.0\n";
  ASSERT_EQ(bytes.size(), header.size() + 4 * 4);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  EXPECT_EQ(bytes.substr(header.size()), le32(0.3f) + le32(1.0f) + le32(0.1f) + le32(0.2f));
  const Image back = shadelab::read_image(path);
  ASSERT_EQ(back.rgb.size(), 4u);
  EXPECT_EQ(back.rgb[3], glm::vec3(1.0f));
  EXPECT_EQ(back.rgb[1], glm::vec3(0.2f));
}

TEST(ImageIoPfm, RoundTripKeepsExactValuesNanAndInf) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<glm::vec3> rgb = {{-3.5f, 1e-30f, 123456.0f}, {nan, inf, -inf}, {0.1f, 0.2f, 0.3f}};
  const std::string path = dir.file("rt.pfm");
  shadelab::write_color(path, 1, 3, rgb);
  const Image img = shadelab::read_image(path);
  ASSERT_EQ(img.width, 1);
  ASSERT_EQ(img.height, 3);
  EXPECT_EQ(img.rgb[0], rgb[0]);
  EXPECT_TRUE(std::isnan(img.rgb[1].r));
  EXPECT_EQ(img.rgb[1].g, inf);
  EXPECT_EQ(img.rgb[1].b, -inf);
  EXPECT_EQ(img.rgb[2], rgb[2]);
}

TEST(ImageIoPfm, ReadsBigEndianAndGreyPf) {
  TempDir dir;
  // Big endian (positive scale), 2x1, stored bottom-to-top (one row: no flip).
  const std::string be = dir.file("be.pfm");
  write_bytes(be, "PF\n2 1\n1.0\n" + be32(0.5f) + be32(1.5f) + be32(-2.0f) + be32(3.0f) + be32(4.0f) + be32(5.0f));
  const Image a = shadelab::read_image(be);
  ASSERT_EQ(a.rgb.size(), 2u);
  EXPECT_EQ(a.rgb[0], glm::vec3(0.5f, 1.5f, -2.0f));
  EXPECT_EQ(a.rgb[1], glm::vec3(3.0f, 4.0f, 5.0f));

  // Grey little endian, 1x2: the first stored value is the bottom row.
  const std::string grey = dir.file("g.pfm");
  write_bytes(grey, "Pf\n1 2\n-2.5\n" + le32(0.25f) + le32(0.75f));
  const Image g = shadelab::read_image(grey);
  ASSERT_EQ(g.height, 2);
  EXPECT_EQ(g.rgb[0], glm::vec3(0.75f));  // top
  EXPECT_EQ(g.rgb[1], glm::vec3(0.25f));  // bottom
  EXPECT_FALSE(g.has_alpha);
}

TEST(ImageIoPfm, MalformedFilesAreInputErrors) {
  TempDir dir;
  const std::string px = le32(1.0f) + le32(2.0f) + le32(3.0f);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated", "PF\n2 1\n-1.0\n" + px},
      {"extra", "PF\n1 1\n-1.0\n" + px + "x"},
      {"zero_width", "PF\n0 1\n-1.0\n"},
      {"zero_height", "PF\n1 0\n-1.0\n"},
      {"negative", "PF\n-1 1\n-1.0\n" + px},
      {"huge", "PF\n100000 100000\n-1.0\n" + px},
      {"overflow", "PF\n99999999999999999999999 1\n-1.0\n" + px},
      {"scale_zero", "PF\n1 1\n0.0\n" + px},
      {"scale_text", "PF\n1 1\nabc\n" + px},
      {"scale_inf", "PF\n1 1\ninf\n" + px},
      {"magic", "P6\n1 1\n255\n" + px},
      {"garbage", "\x01\x02garbage not an image"},
      {"empty", ""},
      {"header_only", "PF\n1 1\n-1.0"},
      {"missing_height", "PF\n1\n"},
  };
  for (const auto& [name, content] : cases) {
    const std::string path = dir.file(name + ".pfm");
    write_bytes(path, content);
    try {
      shadelab::read_image(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), path) << name;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << name;
    }
  }
}

TEST(ImageIoRead, RejectsDirectoriesMissingFilesAndUnknownTypes) {
  TempDir dir;
  const std::string sub = dir.file("sub.png");
  ASSERT_EQ(::mkdir(sub.c_str(), 0755), 0);
  try {
    shadelab::read_image(sub);
    ADD_FAILURE() << "directory accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  ::rmdir(sub.c_str());
  EXPECT_THROW(shadelab::read_image(dir.file("missing.png")), InputError);
  write_bytes(dir.file("x.bmp"), "BM");
  EXPECT_THROW(shadelab::read_image(dir.file("x.bmp")), InputError);
  write_bytes(dir.file("notpng.png"), "this is not a png");
  EXPECT_THROW(shadelab::read_image(dir.file("notpng.png")), InputError);
}

TEST(ImageIoWrite, UnknownExtensionNamesPathAndSupportedTypes) {
  TempDir dir;
  const std::string path = dir.file("out.jpg");
  try {
    shadelab::write_color(path, 1, 1, {glm::vec3(0.0f)});
    ADD_FAILURE() << "jpg accepted";
  } catch (const OutputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(".png"), std::string::npos) << what;
    EXPECT_NE(what.find(".pfm"), std::string::npos) << what;
    EXPECT_NE(what.find(".hdr"), std::string::npos) << what;
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIoWrite, HdrHasRadianceHeader) {
  TempDir dir;
  const std::string path = dir.file("o.hdr");
  shadelab::write_color(path, 2, 1, {glm::vec3(0.5f, 1.0f, 2.0f), glm::vec3(-1.0f, std::nanf(""), 0.0f)});
  const std::string bytes = read_bytes(path);
  EXPECT_EQ(bytes.rfind("#?RADIANCE", 0), 0u);
  EXPECT_NE(bytes.find("-Y 1 +X 2"), std::string::npos);
}

TEST(ImageIoAtomic, SuccessLeavesOnlyTheTarget) {
  TempDir dir;
  const std::string path = dir.file("a.bin");
  shadelab::write_file_atomic(path, "first", 5);
  shadelab::write_file_atomic(path, "second!", 7);  // replaces
  EXPECT_EQ(read_bytes(path), "second!");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.bin"});
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  // Created with 0666 & ~umask, not mkstemp's 0600.
  const mode_t mask = ::umask(022);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666u & ~mask);
}

TEST(ImageIoAtomic, FailedWriteRemovesTheTemporaryFile) {
  TempDir dir;
  const std::string path = dir.file("big.bin");
  // A file size limit makes write() fail after the temporary file exists,
  // which works even as root (permission bits would not).
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGXFSZ, &ignore, &old);
  rlimit saved{};
  ::getrlimit(RLIMIT_FSIZE, &saved);
  rlimit small = saved;
  small.rlim_cur = 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::vector<char> data(8192, 'x');
  bool threw = false;
  std::string what;
  try {
    shadelab::write_file_atomic(path, data.data(), data.size());
  } catch (const OutputError& e) {
    threw = true;
    what = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::sigaction(SIGXFSZ, &old, nullptr);
  EXPECT_TRUE(threw);
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find('('), std::string::npos) << what;  // carries strerror
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIoAtomic, MissingDirectoryAndDirectoryTargetFail) {
  TempDir dir;
  EXPECT_THROW(shadelab::write_file_atomic(dir.file("nope/x.bin"), "x", 1), OutputError);
  EXPECT_THROW(shadelab::write_file_atomic(dir.path(), "x", 1), OutputError);
  EXPECT_THROW(shadelab::write_file_atomic(dir.path() + "/", "x", 1), OutputError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIoAtomic, UnwritableDirectoryLeavesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions (covered by the size-limit test)";
  TempDir dir;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0555), 0);
  EXPECT_THROW(shadelab::write_file_atomic(dir.file("x.bin"), "x", 1), OutputError);
  ::chmod(dir.path().c_str(), 0755);
  EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
