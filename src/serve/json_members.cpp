#include "serve/json_members.h"

#include <algorithm>
#include <cctype>

namespace shadelab::serve {
namespace {

struct Scanner {
  const std::string& s;
  std::size_t i = 0;

  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  }
  bool string() {  // at '"'; leaves i after the closing quote
    if (i >= s.size() || s[i] != '"') return false;
    for (++i; i < s.size(); ++i) {
      if (s[i] == '\\') ++i;
      else if (s[i] == '"') return ++i, true;
    }
    return false;
  }
  bool value(int depth) {
    if (depth > 64 || i >= s.size()) return false;
    if (s[i] == '"') return string();
    if (s[i] == '{' || s[i] == '[') {
      const char close = s[i] == '{' ? '}' : ']';
      ++i;
      ws();
      if (i < s.size() && s[i] == close) return ++i, true;
      for (;;) {
        if (close == '}') {
          if (!string()) return false;
          ws();
          if (i >= s.size() || s[i] != ':') return false;
          ++i;
          ws();
        }
        if (!value(depth + 1)) return false;
        ws();
        if (i >= s.size()) return false;
        if (s[i] == close) return ++i, true;
        if (s[i] != ',') return false;
        ++i;
        ws();
      }
    }
    const std::size_t start = i;  // number or literal
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '-' || s[i] == '+' || s[i] == '.'))
      ++i;
    return i > start;
  }
};

struct Member {
  std::size_t begin, end;  // key start .. value end
  std::size_t comma;       // the ',' after it, or npos
  std::string key;
};

}  // namespace

std::optional<StrippedJson> strip_members(const std::string& text, const std::vector<std::string>& keys) {
  Scanner sc{text};
  std::vector<Member> members;
  sc.ws();
  if (sc.i >= text.size() || text[sc.i] != '{') return std::nullopt;
  ++sc.i;
  sc.ws();
  if (sc.i < text.size() && text[sc.i] == '}') {
    ++sc.i;
  } else {
    for (;;) {
      Member m{sc.i, 0, std::string::npos, {}};
      if (!sc.string()) return std::nullopt;
      m.key = text.substr(m.begin + 1, sc.i - m.begin - 2);
      sc.ws();
      if (sc.i >= text.size() || text[sc.i] != ':') return std::nullopt;
      ++sc.i;
      sc.ws();
      if (!sc.value(1)) return std::nullopt;
      m.end = sc.i;
      sc.ws();
      if (sc.i >= text.size()) return std::nullopt;
      if (text[sc.i] == ',') {
        m.comma = sc.i++;
        members.push_back(m);
        sc.ws();
        continue;
      }
      if (text[sc.i] != '}') return std::nullopt;
      ++sc.i;
      members.push_back(m);
      break;
    }
  }
  sc.ws();
  if (sc.i != text.size()) return std::nullopt;

  StrippedJson out{text, {}};
  auto blank = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k)
      if (out.text[k] != '\n') out.text[k] = ' ';
  };
  // Blank the removed members and every separating comma, then put back
  // the commas between the members that stay.
  std::vector<const Member*> kept;
  for (const Member& m : members) {
    if (m.comma != std::string::npos) out.text[m.comma] = ' ';
    if (std::find(keys.begin(), keys.end(), m.key) != keys.end()) {
      blank(m.begin, m.end);
      out.found.push_back(m.key);
    } else {
      kept.push_back(&m);
    }
  }
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) out.text[kept[k]->comma] = ',';
  return out;
}

}  // namespace shadelab::serve
