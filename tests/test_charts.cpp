// The chart writer: well-formed SVG, axes, ticks, legend, log-scale
// positions, skipped NaN points, the Pareto front, the PNG output, and the
// bitmap font the PNGs use.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

#include "report/bitmap_font.h"
#include "shadelab/error.h"
#include "shadelab/report/svg_chart.h"

using namespace shadelab;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A small XML well-formedness check: one root, balanced tags, quoted
// attributes, no duplicate attribute, only the five predefined entities or
// character references, no raw '<' or '&' in text.
::testing::AssertionResult well_formed(const std::string& xml) {
  std::vector<std::string> stack;
  std::size_t i = 0, roots = 0;
  if (xml.rfind("<?xml", 0) == 0) i = xml.find("?>") + 2;
  auto check_entities = [&](std::string_view text) -> bool {
    for (std::size_t k = 0; k < text.size(); ++k) {
      if (text[k] == '<') return false;
      if (text[k] != '&') continue;
      const std::size_t semi = text.find(';', k);
      if (semi == std::string::npos) return false;
      const std::string_view ent = text.substr(k + 1, semi - k - 1);
      if (!(ent == "amp" || ent == "lt" || ent == "gt" || ent == "quot" || ent == "apos" || (!ent.empty() && ent[0] == '#')))
        return false;
    }
    return true;
  };
  while (i < xml.size()) {
    const std::size_t lt = xml.find('<', i);
    if (lt == std::string::npos) {
      if (!check_entities(std::string_view(xml).substr(i))) return ::testing::AssertionFailure() << "bad trailing text";
      break;
    }
    if (!check_entities(std::string_view(xml).substr(i, lt - i)))
      return ::testing::AssertionFailure() << "bad text before offset " << lt;
    const std::size_t gt = xml.find('>', lt);
    if (gt == std::string::npos) return ::testing::AssertionFailure() << "unterminated tag at " << lt;
    std::string tag = xml.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (tag.rfind("!--", 0) == 0) continue;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name)
        return ::testing::AssertionFailure() << "</" << name << "> closes " << (stack.empty() ? "nothing" : stack.back());
      stack.pop_back();
      continue;
    }
    const bool self = !tag.empty() && tag.back() == '/';
    if (self) tag.pop_back();
    const std::size_t sp = tag.find_first_of(" \n\t");
    const std::string name = tag.substr(0, sp);
    if (name.empty()) return ::testing::AssertionFailure() << "empty tag name";
    // Attributes: name="value" pairs.
    static const std::regex attr(R"re(\s+([A-Za-z_:][-A-Za-z0-9_:.]*)="([^"<]*)")re");
    std::string rest = sp == std::string::npos ? "" : tag.substr(sp);
    std::map<std::string, int> seen;
    std::string leftover = rest;
    for (std::sregex_iterator it(rest.begin(), rest.end(), attr), end; it != end; ++it) {
      if (seen[(*it)[1]]++) return ::testing::AssertionFailure() << "duplicate attribute " << (*it)[1] << " in <" << name << ">";
      if (!check_entities((*it)[2].str())) return ::testing::AssertionFailure() << "bad attribute value in <" << name << ">";
    }
    leftover = std::regex_replace(rest, attr, "");
    if (leftover.find_first_not_of(" \n\t") != std::string::npos)
      return ::testing::AssertionFailure() << "unparsed attribute text '" << leftover << "' in <" << name << ">";
    if (stack.empty()) ++roots;
    if (!self) stack.push_back(name);
  }
  if (!stack.empty()) return ::testing::AssertionFailure() << "unclosed <" << stack.back() << ">";
  if (roots != 1) return ::testing::AssertionFailure() << roots << " root elements";
  return ::testing::AssertionSuccess();
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

// The value of attribute `attr` of the first element that has `marker` in it.
double attr_of(const std::string& svg, const std::string& marker, const std::string& attr) {
  const std::size_t at = svg.find(marker);
  if (at == std::string::npos) return kNaN;
  const std::size_t start = svg.rfind('<', at), end = svg.find('>', at);
  const std::string el = svg.substr(start, end - start);
  const std::size_t a = el.find(" " + attr + "=\"");
  if (a == std::string::npos) return kNaN;
  return std::stod(el.substr(a + attr.size() + 3));
}

Chart sample_chart() {
  Chart c;
  c.title = "Error against time <sphere & torus>";
  c.subtitle = "a subtitle";
  c.x_label = "frame time, ms";
  c.y_label = "RMSE";
  ChartSeries g{"Gouraud", "#1f77b4", "triangle", true, false, false, {{1, 0.1, ""}, {10, 0.01, ""}, {100, 0.001, ""}}};
  ChartSeries p{"Phong", "#d62728", "circle", true, false, false, {{2, 0.01, ""}, {20, 0.0001, ""}}};
  c.series = {g, p};
  std::vector<ChartPoint> all = g.points;
  all.insert(all.end(), p.points.begin(), p.points.end());
  c.pareto = pareto_front(all);
  c.guides = {{true, 0.001, "equal error"}};
  c.callouts = {{50, 0.001, "Gouraud: 50 ms", "#1f77b4"}};
  c.notes = {"At RMSE 0.001, Phong is cheaper."};
  return c;
}

}  // namespace

TEST(ChartSvg, IsWellFormedXmlWithEscapedText) {
  const std::string svg = chart_to_svg(sample_chart());
  EXPECT_TRUE(well_formed(svg));
  EXPECT_NE(svg.find("Error against time &lt;sphere &amp; torus&gt;"), std::string::npos);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  // The checker itself catches the usual mistakes.
  EXPECT_FALSE(well_formed("<svg><g></svg>"));
  EXPECT_FALSE(well_formed("<svg><text>a & b</text></svg>"));
  EXPECT_FALSE(well_formed("<svg x=1></svg>"));
  EXPECT_FALSE(well_formed("<svg/><svg/>"));
}

TEST(ChartSvg, HasAxesTicksLabelsLegendAndTitle) {
  const std::string svg = chart_to_svg(sample_chart());
  for (const char* g : {"class=\"axes\"", "class=\"grid\"", "class=\"legend\"", "class=\"title\"", "class=\"pareto\"", "class=\"notes\""})
    EXPECT_NE(svg.find(g), std::string::npos) << g;
  EXPECT_NE(svg.find(">frame time, ms</text>"), std::string::npos);
  EXPECT_NE(svg.find(">RMSE</text>"), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90"), std::string::npos) << "the y label is vertical";
  for (const char* name : {"Gouraud", "Phong"}) EXPECT_NE(svg.find(std::string("class=\"legend-label\"")), std::string::npos) << name;
  EXPECT_NE(svg.find(">Gouraud</text>"), std::string::npos);
  EXPECT_NE(svg.find(">Phong</text>"), std::string::npos);
  EXPECT_NE(svg.find(">Gouraud: 50 ms</text>"), std::string::npos);
  // Decade tick labels on both log axes.
  for (const char* t : {">1</text>", ">10</text>", ">100</text>", ">0.001</text>", ">0.01</text>", ">0.1</text>"})
    EXPECT_NE(svg.find(t), std::string::npos) << t;
  EXPECT_GE(count(svg, "class=\"tick-x\""), 3u);
  EXPECT_GE(count(svg, "class=\"tick-y\""), 3u);
  EXPECT_EQ(count(svg, "class=\"point\""), 5u);
}

TEST(ChartSvg, LogScalePlacesDecadesEvenly) {
  const Chart c = sample_chart();
  const ChartLayout L = layout_chart(c);
  // Evenly spaced decades: 1, 10, 100 are the same distance apart.
  const double x1 = L.x.to_pixel(1), x10 = L.x.to_pixel(10), x100 = L.x.to_pixel(100);
  EXPECT_NEAR(x10 - x1, x100 - x10, 1e-9);
  EXPECT_NEAR(L.x.to_pixel(std::sqrt(10.0)), 0.5 * (x1 + x10), 1e-9);
  // Data from 1 to 100 with symmetric padding: 10 is the middle of the plot.
  EXPECT_NEAR(x10, 0.5 * (L.plot_left + L.plot_right), 1e-9);
  // y grows upward: smaller errors are lower on the picture.
  EXPECT_GT(L.y.to_pixel(0.001), L.y.to_pixel(0.1));
  const std::string svg = chart_to_svg(c);
  // The Phong marker at (2, 0.01) is drawn where the axes put it.
  EXPECT_NEAR(attr_of(svg, "data-x=\"2\" data-y=\"0.01\"", "cx"), L.x.to_pixel(2), 0.01);
  EXPECT_NEAR(attr_of(svg, "data-x=\"2\" data-y=\"0.01\"", "cy"), L.y.to_pixel(0.01), 0.01);
  EXPECT_NEAR(L.x.to_pixel(2) - x1, (x10 - x1) * std::log10(2.0), 1e-9);
  // A linear axis maps linearly.
  ChartAxis lin;
  lin.log = false, lin.lo = 0, lin.hi = 10, lin.px_lo = 100, lin.px_hi = 200;
  EXPECT_DOUBLE_EQ(lin.to_pixel(2.5), 125);
  ChartAxis lg;
  lg.lo = 1e-4, lg.hi = 1, lg.px_lo = 0, lg.px_hi = 400;
  EXPECT_NEAR(lg.to_pixel(1e-2), 200, 1e-9);
}

TEST(ChartSvg, SkipsNanInfAndNonPositivePointsOnLogAxes) {
  Chart c;
  c.title = "t";
  ChartSeries s;
  s.name = "Phong";
  s.points = {{1, 0.1, ""}, {kNaN, 0.1, ""}, {2, kNaN, ""}, {3, 0.0, ""}, {-1, 0.1, ""},
              {4, std::numeric_limits<double>::infinity(), ""}, {10, 0.01, ""}};
  c.series = {s};
  c.pareto = pareto_front(s.points);
  const std::string svg = chart_to_svg(c);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_EQ(count(svg, "class=\"point\""), 2u);
  for (const char* bad : {"nan", "NaN", "inf"}) EXPECT_EQ(svg.find(bad), std::string::npos) << bad;
  EXPECT_EQ(c.pareto.size(), 2u);
  // All points invalid: still a valid picture with axes and no points.
  c.series[0].points = {{kNaN, kNaN, ""}};
  c.pareto.clear();
  const std::string empty = chart_to_svg(c);
  EXPECT_TRUE(well_formed(empty));
  EXPECT_EQ(count(empty, "class=\"point\""), 0u);
  EXPECT_EQ(empty.find("nan"), std::string::npos);
}

TEST(ChartPareto, KeepsOnlyPointsNothingBeatsOnBothAxes) {
  const std::vector<ChartPoint> pts = {{1, 0.5, "a"}, {2, 0.1, "b"}, {3, 0.2, "c"}, {4, 0.05, "d"}, {4, 0.04, "e"}, {kNaN, 0.001, "x"}};
  const auto f = pareto_front(pts);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].label, "a");
  EXPECT_EQ(f[1].label, "b");  // c is slower and worse than b
  EXPECT_EQ(f[2].label, "e");  // (4, 0.04) beats (4, 0.05) at the same time; NaN is ignored
}

TEST(ChartAxisTicks, DecadesOnWideRangesAndOneTwoFiveOnNarrow) {
  ChartAxis a;
  a.lo = 5e-4, a.hi = 20;
  EXPECT_EQ(a.major_ticks(), (std::vector<double>{1e-3, 1e-2, 1e-1, 1, 10}));
  EXPECT_FALSE(a.minor_ticks().empty());
  a.lo = 0.3, a.hi = 4;
  const auto t = a.major_ticks();
  EXPECT_EQ(t.front(), 0.5);
  EXPECT_EQ(t.back(), 2.0);
  a.log = false, a.lo = 0, a.hi = 1;
  EXPECT_EQ(a.major_ticks().size(), 6u);  // 0, 0.2, ..., 1
  EXPECT_EQ(format_tick(0.001), "0.001");
  EXPECT_EQ(format_tick(1e-5), "1e-05");
  EXPECT_EQ(format_tick(20), "20");
  EXPECT_EQ(format_tick(1e5), "100k");
  EXPECT_EQ(format_tick(1e6), "1M");
  EXPECT_EQ(xml_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&apos;");
}

TEST(ChartPng, RastersTheSameLayoutAndWritesByExtension) {
  const Chart c = sample_chart();
  const ChartLayout L = layout_chart(c);
  const Image im = chart_to_image(c);
  EXPECT_EQ(im.width, L.width);
  EXPECT_EQ(im.height, L.height);
  std::size_t ink = 0, red = 0;
  for (const glm::vec3& v : im.rgb) {
    ink += v.r < 0.5f && v.g < 0.5f && v.b < 0.5f;
    red += v.r > 0.7f && v.g < 0.3f && v.b < 0.3f;
  }
  EXPECT_GT(ink, 1000u) << "axes, ticks and text";
  EXPECT_GT(red, 50u) << "the Phong curve";
  const fs::path dir = fs::temp_directory_path() / ("shadelab_charts_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_chart((dir / "c.svg").string(), c);
  write_chart((dir / "c.PNG").string(), c);
  EXPECT_GT(fs::file_size(dir / "c.svg"), 1000u);
  const Image back = read_image((dir / "c.PNG").string());
  EXPECT_EQ(back.width, L.width);
  EXPECT_THROW(write_chart((dir / "c.pdf").string(), c), UsageError);
  fs::remove_all(dir);
}

TEST(ChartFont, EveryPrintableAsciiCharacterHasAGlyph) {
  for (char ch = '!'; ch <= '~'; ++ch) {
    const font::Glyph* g = font::glyph(ch);
    ASSERT_NE(g, nullptr) << ch;
    int bits = 0;
    for (auto row : *g) bits += row != 0;
    EXPECT_GT(bits, 0) << "glyph '" << ch << "' is blank";
  }
  ASSERT_NE(font::glyph(' '), nullptr);
  EXPECT_EQ(font::glyph('\n'), nullptr);
  EXPECT_EQ(font::glyph(static_cast<char>(0xE9)), nullptr);
  // Distinct shapes for characters that are easy to confuse.
  EXPECT_NE(*font::glyph('g'), *font::glyph('9'));
  EXPECT_NE(*font::glyph('O'), *font::glyph('0'));
  EXPECT_NE(*font::glyph('l'), *font::glyph('1'));
  // The heatmap legend's glyphs are the ones it always had.
  EXPECT_EQ(*font::glyph('0'), (font::Glyph{0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}));
  EXPECT_EQ(*font::glyph('e'), (font::Glyph{0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}));
  // Scaled drawing covers scale^2 pixels per font pixel.
  std::vector<glm::vec3> px(40 * 20, glm::vec3(0.0f));
  font::draw_text(px, 40, 20, 0, 0, "|", glm::vec3(1.0f), 2);
  int lit = 0;
  for (const auto& v : px) lit += v.r > 0;
  EXPECT_EQ(lit, 7 * 4);
  EXPECT_EQ(font::text_width("ab", 3), 3 * (2 * font::kAdvance - 1));
}
