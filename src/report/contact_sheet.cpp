// Contact sheets (SVG embedding PNG panels, or one PNG with bitmap-font
// captions), base64, box filter. PNG encoding is io's (image_io.h).
#include "shadelab/report/contact_sheet.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "report/bitmap_font.h"
#include "report/image_grid.h"
#include "shadelab/error.h"
#include "shadelab/report/svg_chart.h"

namespace shadelab {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::vector<std::string> lines_of(const std::string& caption) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : caption) {
    if (c == '\n') lines.push_back(cur), cur.clear();
    else cur += c;
  }
  if (!cur.empty() || lines.empty()) lines.push_back(cur);
  if (caption.empty()) lines.clear();
  return lines;
}

std::string hex_color(glm::vec3 c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", to_byte(c.r), to_byte(c.g), to_byte(c.b));
  return buf;
}

bool ends_with_ci(const std::string& s, const char* ext) {
  const std::size_t n = std::char_traits<char>::length(ext);
  if (s.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != ext[i]) return false;
  return true;
}

// Geometry shared by both outputs. Text sizes are in pixels of the bitmap
// font: a line of scale s is 7s tall; SVG uses a font size of about 9.5s.
struct SheetLayout {
  int width = 0, height = 0;
  int margin = 14, gap = 12;
  int title_scale = 2, note_scale = 1;
  std::vector<int> row_scale;  // caption scale per row: 2 where every caption of the row fits its column
  int title_h = 0;
  std::vector<int> col_x, col_w;
  std::vector<int> row_y, row_img_h, row_cap_h;
  int notes_y = 0;
  std::vector<std::string> notes;  // wrapped
  int line_h(int scale) const { return font::kGlyphHeight * scale + 3 * scale + 1; }
};

SheetLayout layout_sheet(const ContactSheet& sheet) {
  SheetLayout L;
  std::size_t cols = 0;
  for (const auto& row : sheet.rows) cols = std::max(cols, row.size());
  L.col_w.assign(cols, 0);
  for (const auto& row : sheet.rows)
    for (std::size_t j = 0; j < row.size(); ++j) L.col_w[j] = std::max(L.col_w[j], row[j].image.width);
  for (int& w : L.col_w) w = std::max(w, 24);
  // Captions at scale 2 where every line of the row fits its column, else scale 1.
  for (const auto& row : sheet.rows) {
    int scale = 2;
    for (std::size_t j = 0; j < row.size(); ++j)
      for (const std::string& line : lines_of(row[j].caption))
        if (font::text_width(line, 2) > L.col_w[j]) scale = 1;
    L.row_scale.push_back(scale);
  }

  int x = L.margin;
  for (std::size_t j = 0; j < cols; ++j) L.col_x.push_back(x), x += L.col_w[j] + L.gap;
  const int grid_w = cols ? x - L.gap + L.margin : 2 * L.margin;
  if (!sheet.title.empty() && font::text_width(sheet.title, 2) > grid_w - 2 * L.margin) L.title_scale = 1;
  L.title_h = sheet.title.empty() ? 0 : L.line_h(L.title_scale) + 6;
  int y = L.margin + L.title_h;
  for (const auto& row : sheet.rows) {
    int h = 0;
    std::size_t lines = 0;
    for (const SheetPanel& p : row) h = std::max(h, p.image.height), lines = std::max(lines, lines_of(p.caption).size());
    L.row_y.push_back(y);
    L.row_img_h.push_back(h);
    const int cap = lines ? 4 + int(lines) * L.line_h(L.row_scale[L.row_y.size() - 1]) : 0;
    L.row_cap_h.push_back(cap);
    y += h + cap + L.gap;
  }
  int width = std::max(grid_w, 2 * L.margin + font::text_width(sheet.title, L.title_scale));
  // Notes wrap at the sheet's width.
  const std::size_t max_chars = std::max<std::size_t>(20, std::size_t((width - 2 * L.margin) / (font::kAdvance * L.note_scale)));
  for (const std::string& n : sheet.notes) {
    std::string cur;
    std::istringstream words(n);
    std::string w;
    while (words >> w) {
      if (!cur.empty() && cur.size() + 1 + w.size() > max_chars) L.notes.push_back(cur), cur.clear();
      cur += (cur.empty() ? "" : " ") + w;
    }
    L.notes.push_back(cur);
  }
  L.notes_y = y;
  y += int(L.notes.size()) * L.line_h(L.note_scale);
  for (const std::string& n : L.notes) width = std::max(width, 2 * L.margin + font::text_width(n, L.note_scale));
  L.width = width;
  L.height = y - L.gap + L.margin;
  return L;
}

}  // namespace

std::string base64_encode(const std::uint8_t* data, std::size_t size) {
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (std::uint32_t(data[i + 1]) << 8) | data[i + 2];
    out += kAlphabet[(v >> 18) & 63], out += kAlphabet[(v >> 12) & 63], out += kAlphabet[(v >> 6) & 63], out += kAlphabet[v & 63];
  }
  if (i < size) {
    const bool two = i + 1 < size;
    const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (two ? std::uint32_t(data[i + 1]) << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63], out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64_encode(const std::vector<std::uint8_t>& data) { return base64_encode(data.data(), data.size()); }

std::vector<std::uint8_t> base64_decode(std::string_view text) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0, pad = 0, count = 0;
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    int v;
    if (c == '=') {
      ++pad;
      ++count;
      continue;
    }
    if (pad) throw std::invalid_argument("base64: data after padding");
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else throw std::invalid_argument(std::string("base64: invalid character '") + c + "'");
    ++count;
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>(acc >> bits));
      acc &= (1u << bits) - 1;
    }
  }
  if (count % 4 != 0 || pad > 2) throw std::invalid_argument("base64: length is not a multiple of 4");
  return out;
}

Image image_of(const Frame& f) {
  Image im;
  im.width = f.width, im.height = f.height, im.rgb = f.color;
  return im;
}

Image box_downsample(const Frame& f, int factor) {
  if (factor <= 1) return image_of(f);
  if (f.width % factor || f.height % factor) throw UsageError("box_downsample: the frame is not a multiple of the factor");
  Image im;
  im.width = f.width / factor, im.height = f.height / factor;
  im.rgb.assign(std::size_t(im.width) * std::size_t(im.height), glm::vec3(0.0f));
  const float w = 1.0f / float(factor * factor);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      glm::vec3 s(0.0f);
      for (int j = 0; j < factor; ++j)
        for (int i = 0; i < factor; ++i) s += f.color[f.index(x * factor + i, y * factor + j)];
      im.rgb[std::size_t(y) * std::size_t(im.width) + std::size_t(x)] = s * w;
    }
  return im;
}

std::string sheet_to_svg(const ContactSheet& sheet) {
  const SheetLayout L = layout_sheet(sheet);
  const std::string ink = hex_color(sheet.ink);
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" << L.width
    << "\" height=\"" << L.height << "\" viewBox=\"0 0 " << L.width << " " << L.height
    << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  o << "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" << L.width << "\" height=\"" << L.height << "\" fill=\""
    << hex_color(sheet.background) << "\"/>\n";
  const double title_size = 9.5 * L.title_scale;
  if (!sheet.title.empty())
    o << "<text class=\"title\" x=\"" << L.margin << "\" y=\"" << L.margin + font::kGlyphHeight * L.title_scale << "\" font-size=\""
      << title_size << "\" font-weight=\"bold\" fill=\"" << ink << "\">" << xml_escape(sheet.title) << "</text>\n";
  for (std::size_t r = 0; r < sheet.rows.size(); ++r)
    for (std::size_t j = 0; j < sheet.rows[r].size(); ++j) {
      const SheetPanel& p = sheet.rows[r][j];
      const int x = L.col_x[j], y = L.row_y[r];
      o << "<g class=\"panel\">\n";
      if (p.image.width > 0)
        o << "<image x=\"" << x << "\" y=\"" << y << "\" width=\"" << p.image.width << "\" height=\"" << p.image.height
          << "\" xlink:href=\"data:image/png;base64," << base64_encode(encode_png(p.image)) << "\"/>\n";
      int ty = y + L.row_img_h[r] + 4;
      const int cs = L.row_scale[r];
      for (const std::string& line : lines_of(p.caption)) {
        ty += L.line_h(cs);
        o << "<text class=\"caption\" x=\"" << x << "\" y=\"" << ty - 3 * cs << "\" font-size=\"" << 6.2 * cs + 0.8
          << "\" fill=\"" << ink << "\">" << xml_escape(line) << "</text>\n";
      }
      o << "</g>\n";
    }
  for (std::size_t i = 0; i < L.notes.size(); ++i)
    o << "<text class=\"note\" x=\"" << L.margin << "\" y=\"" << L.notes_y + int(i + 1) * L.line_h(L.note_scale) - 3
      << "\" font-size=\"10\" fill=\"" << ink << "\">" << xml_escape(L.notes[i]) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

Image sheet_to_image(const ContactSheet& sheet) {
  const SheetLayout L = layout_sheet(sheet);
  Image out;
  out.width = L.width, out.height = L.height;
  out.rgb.assign(std::size_t(L.width) * std::size_t(L.height), sheet.background);
  if (!sheet.title.empty())
    font::draw_text(out.rgb, out.width, out.height, L.margin, L.margin, sheet.title, sheet.ink, L.title_scale);
  for (std::size_t r = 0; r < sheet.rows.size(); ++r)
    for (std::size_t j = 0; j < sheet.rows[r].size(); ++j) {
      const SheetPanel& p = sheet.rows[r][j];
      const int x0 = L.col_x[j], y0 = L.row_y[r];
      report::blit(out, p.image, x0, y0);
      int ty = y0 + L.row_img_h[r] + 4;
      const int cs = L.row_scale[r];
      for (const std::string& line : lines_of(p.caption)) {
        font::draw_text(out.rgb, out.width, out.height, x0, ty + 2 * cs, line, sheet.ink, cs);
        ty += L.line_h(cs);
      }
    }
  for (std::size_t i = 0; i < L.notes.size(); ++i)
    font::draw_text(out.rgb, out.width, out.height, L.margin, L.notes_y + int(i) * L.line_h(L.note_scale) + 2, L.notes[i],
                    sheet.ink, L.note_scale);
  return out;
}

void write_sheet(const std::string& path, const ContactSheet& sheet) {
  if (ends_with_ci(path, ".svg")) {
    const std::string svg = sheet_to_svg(sheet);
    write_file_atomic(path, svg.data(), svg.size());
  } else if (ends_with_ci(path, ".png")) {
    std::vector<std::pair<std::string, std::string>> text;
    if (!sheet.title.empty()) text.emplace_back("Title", sheet.title);
    for (const auto& row : sheet.rows)
      for (const SheetPanel& p : row)
        if (!p.caption.empty()) text.emplace_back("Caption", p.caption);
    text.emplace_back("Software", "shadelab");
    const std::vector<std::uint8_t> png = encode_png(sheet_to_image(sheet), text);
    write_file_atomic(path, png.data(), png.size());
  } else {
    throw UsageError("sheet " + path + ": the extension must be .svg or .png");
  }
}

}  // namespace shadelab
