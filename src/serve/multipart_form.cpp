#include "serve/multipart_form.h"

#include <cstdio>
#include <random>

namespace shadelab::serve {
namespace {

constexpr std::size_t kBoundarySize = 33;  // "shadelab-" and 24 hex digits

// Everything before a part's data: its delimiter line and headers.
std::string part_head(const FormPart& p, const std::string& boundary) {
  std::string head = "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + p.name + "\"";
  if (!p.filename.empty()) head += "; filename=\"" + p.filename + "\"";
  return head + "\r\nContent-Type: " + p.content_type + "\r\n\r\n";
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> ranges_after_first(const std::vector<FormPart>& parts) {
  const std::string boundary(kBoundarySize, 'x');
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t at = 0;
  for (std::size_t k = 1; k < parts.size(); ++k) {
    at += 2 + part_head(parts[k], boundary).size();  // the CRLF ending the part before, then this head
    out.emplace_back(at, at + parts[k].data.size());
    at += parts[k].data.size();
  }
  return out;
}

MultipartForm multipart_form(const std::vector<FormPart>& parts) {
  std::random_device random;
  std::string boundary;
  auto in_a_part = [&] {
    for (const FormPart& p : parts)
      if (p.data.find(boundary) != std::string_view::npos) return true;
    return false;
  };
  do {
    char buf[kBoundarySize + 1];
    std::snprintf(buf, sizeof buf, "shadelab-%08x%08x%08x", static_cast<unsigned>(random()), static_cast<unsigned>(random()),
                  static_cast<unsigned>(random()));
    boundary = buf;
  } while (in_a_part());
  std::size_t total = 64;
  for (const FormPart& p : parts) total += p.data.size() + 256;
  MultipartForm out{"multipart/form-data; boundary=" + boundary, {}};
  out.body.reserve(total);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (k) out.body += "\r\n";
    out.body += part_head(parts[k], boundary);
    out.body += parts[k].data;
  }
  out.body += "\r\n--" + boundary + "--\r\n";
  return out;
}

}  // namespace shadelab::serve
