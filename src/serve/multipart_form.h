// A multipart/form-data body (RFC 7578): several files in one HTTP answer,
// each part's bytes as they are (no base64). POST /api/panels answers with
// one: any client can read it (a browser's Response.formData(), Python's
// email parser), and because the boundary has a fixed length, where each
// part's data lies is known before the first part is written, so the first
// part can list it and the page slices the panels out without scanning.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shadelab::serve {

struct FormPart {
  std::string name, filename, content_type;  // filename empty: a plain field
  std::string_view data;
};

struct MultipartForm {
  std::string content_type;  // "multipart/form-data; boundary=..."
  std::string body;
};

// [begin, end) of each part's data after the first, in bytes from the end
// of the first part's data: they do not depend on what the first part holds.
std::vector<std::pair<std::size_t, std::size_t>> ranges_after_first(const std::vector<FormPart>& parts);

// The boundary is random and found in no part.
MultipartForm multipart_form(const std::vector<FormPart>& parts);

}  // namespace shadelab::serve
