// The page's HTML, CSS and JavaScript, compiled into the binary
// (src/serve/page/*, turned into a C++ source by cmake/embed_page.cmake):
// the server reads no file to serve them and needs no network.
#pragma once
#include <string_view>
#include <vector>

namespace shadelab::serve {

struct PageAsset {
  std::string_view path;          // "/index.html", "/app.js", ...
  std::string_view content_type;
  std::string_view bytes;
};

const std::vector<PageAsset>& page_assets();

}  // namespace shadelab::serve
