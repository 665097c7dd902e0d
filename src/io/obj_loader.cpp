// Wavefront OBJ/MTL loading on top of tinyobjloader 2.0.0rc10 (Debian).
//
// tinyobjloader parses; everything around it is ours:
//   1. read the file ourselves (regular files only, size limit) and pre-scan
//      the bytes: NUL bytes, line lengths, corners per face, triangle count,
//      `mtllib` lines. All limits are checked here, before anything big exists.
//   2. tinyobj::LoadObj parses from that buffer (no copy, no triangulation);
//      MTL files go through SafeMtlReader, which only reads regular files
//      inside the OBJ's folder.
//   3. validate what tinyobj kept as-is: it stores out-of-range indices and
//      non-finite numbers unchanged. Line numbers for errors are recovered by
//      re-scanning the buffer, only on the error path.
//   4. fan-triangulate, compute or repair normals, and unify corners into mesh
//      vertices that each carry one (position, normal, texture coordinate,
//      material); MTL texture maps are loaded once per file.
#include "shadelab/obj_loader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <istream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <streambuf>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <tiny_obj_loader.h>

#include "io/mtl_policy.h"
#include "shadelab/error.h"
#include "shadelab/texture_file.h"

namespace shadelab {

namespace {

namespace fs = std::filesystem;

// Coordinates beyond this are almost certainly garbage. Refusing them keeps
// cross products and squared lengths (< 1e31) far from float overflow, so
// the renderer can stay in float.
constexpr double kMaxCoordinate = 1e15;
// Material coefficients: > 1 is physically odd but used for emphasis; beyond
// this it is a typo or garbage.
constexpr float kMaxCoefficient = 1e3f;
constexpr float kMaxShininess = 1e4f;
// Peak memory per triangle while loading, on top of the file buffer
// (tinyobj's faces and corners, then the output mesh), with a small margin
// over the peak RSS recorded in docs/performance.md.
constexpr std::uint64_t kBytesPerTriangle = 192;
constexpr std::size_t kMaxTinyobjWarnings = 10;
constexpr std::uint32_t kNone = 0xffffffffu;

// ---------------------------------------------------------------------------
// Small helpers

std::string with_commas(std::uint64_t n) {
  const std::string digits = std::to_string(n);
  std::string s;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) s += ',';
    s += digits[i];
  }
  return s;
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";  // not "-nan", which is what 0 * inf prints as
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string vec_str(float a, float b, float c) { return num(a) + " " + num(b) + " " + num(c); }

bool is_blank(char c) { return c == ' ' || c == '\t'; }

const char* skip_blanks(const char* s, const char* e) {
  while (s < e && is_blank(*s)) ++s;
  return s;
}

// Calls fn(begin, end, line_number) for every line, splitting exactly like
// tinyobj's safeGetline: "\n", "\r\n" and a lone "\r" all end a line. Keeping
// the same rule is what makes our line numbers match tinyobj's.
// memchr does the scanning (it is vectorized); '\r' is only searched for when
// the buffer has one at all.
template <class Fn>
void for_each_line(const char* b, const char* e, Fn&& fn) {
  const bool has_cr = std::memchr(b, '\r', static_cast<std::size_t>(e - b)) != nullptr;
  long line = 1;
  const char* p = b;
  while (p < e) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
    if (!nl) nl = e;
    const char* end = nl;
    if (has_cr) {
      if (const void* cr = std::memchr(p, '\r', static_cast<std::size_t>(nl - p))) end = static_cast<const char*>(cr);
    }
    if (!fn(p, end, line)) return;
    if (end == nl) {
      p = nl == e ? e : nl + 1;
    } else {  // '\r', possibly followed by '\n'
      p = end + 1;
      if (p < e && *p == '\n') ++p;
    }
    ++line;
  }
}

// Deduplicated warnings, in the order they first occurred.
class Warnings {
 public:
  void add(std::string w) {
    if (seen_.insert(w).second) list_.push_back(std::move(w));
  }
  std::vector<std::string> take() { return std::move(list_); }

 private:
  std::vector<std::string> list_;
  std::set<std::string> seen_;
};

std::string at(const std::string& path, long line) {
  return line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
}

// ---------------------------------------------------------------------------
// Reading files

// The whole file in memory. Large buffers are 2 MiB aligned and marked for
// transparent huge pages: filling a fresh 40 MB buffer otherwise costs ~10k
// page faults, which in a VM is a noticeable part of the load time.
struct Buffer {
  struct Free {
    void operator()(char* p) const { std::free(p); }
  };
  std::unique_ptr<char, Free> data;
  std::size_t size = 0;
  const char* begin() const { return data.get(); }
  const char* end() const { return data.get() + size; }

  bool allocate(std::size_t n) {
    constexpr std::size_t kHuge = 2u << 20;
    if (n >= 2 * kHuge) {
      data.reset(static_cast<char*>(std::aligned_alloc(kHuge, (n + kHuge - 1) / kHuge * kHuge)));
      if (data) ::madvise(data.get(), n, MADV_HUGEPAGE);  // a hint; failure is harmless
    } else {
      data.reset(static_cast<char*>(std::malloc(n)));
    }
    return data != nullptr;
  }
};

const char* file_kind(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// Reads a whole regular file. Returns "" on success, else why not (without
// the path). Directories, devices, FIFOs and sockets are refused from stat()
// before open(), so nothing can block or stream forever; open() uses
// O_NONBLOCK and fstat() re-checks in case the file was swapped in between.
std::string read_regular_file(const std::string& path, std::uint64_t max_bytes, Buffer& out) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return std::string("cannot open: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return std::string("is ") + file_kind(st.st_mode) + ", not a regular file";
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return std::string("cannot open: ") + std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0) return std::string("cannot stat: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return std::string("is ") + file_kind(st.st_mode) + ", not a regular file";
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size == 0) return "is empty";
  if (size > max_bytes) {
    return "is " + with_commas(size) + " bytes, over the limit of " + with_commas(max_bytes) +
           " bytes (raise it with --max-file-mb)";
  }
  if (!out.allocate(size)) return "is " + with_commas(size) + " bytes, more than this machine can allocate";
  std::size_t got = 0;
  while (got < size) {
    const ssize_t r = ::read(fd, out.data.get() + got, size - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return std::string("read failed: ") + std::strerror(errno);
    if (r == 0) break;  // shrank while we read; use what is there
    got += static_cast<std::size_t>(r);
  }
  out.size = got;
  // A UTF-8 byte order mark (Windows editors write one) would hide the first
  // line from tinyobj ("\xEF\xBB\xBFv 0 0 0" is not a 'v' line), and its
  // vertex would silently be missing. Line 1 stays line 1.
  if (got >= 3 && std::memcmp(out.data.get(), "\xEF\xBB\xBF", 3) == 0) {
    std::memmove(out.data.get(), out.data.get() + 3, got - 3);
    out.size = got -= 3;
  }
  if (got == 0) return "is empty";
  return "";
}

// A read-only view of a Buffer as a streambuf, so tinyobj can parse it in
// place (std::istringstream would copy the whole file).
class BufferStreambuf : public std::streambuf {
 public:
  explicit BufferStreambuf(const Buffer& b) {
    char* p = const_cast<char*>(b.begin());  // never written: we only supply get operations
    setg(p, p, p + b.size);
  }
};

// The checks tinyobj does not make on raw text: a NUL byte (tinyobj would
// stop reading that line there) and overlong lines. Each returns "" or the
// problem, with *line set.
std::string check_binary(const Buffer& b, const char* format, long* line) {
  const void* nul = std::memchr(b.begin(), 0, b.size);
  if (!nul) return "";
  const char* at_nul = static_cast<const char*>(nul);
  for_each_line(b.begin(), b.end(), [&](const char*, const char* e, long l) {
    *line = l;
    return e < at_nul;
  });
  return std::string("binary file, not an ") + format + " (NUL byte at offset " +
         with_commas(static_cast<std::uint64_t>(at_nul - b.begin())) + ")";
}

std::string line_too_long(std::uint64_t length, std::uint64_t max_line) {
  return "line is " + with_commas(length) + " bytes long, over the limit of " + with_commas(max_line) +
         " bytes (raise it with --max-line)";
}

std::string check_text(const Buffer& b, std::uint64_t max_line, const char* format, long* line) {
  std::string problem = check_binary(b, format, line);
  if (!problem.empty()) return problem;
  for_each_line(b.begin(), b.end(), [&](const char* s, const char* e, long l) {
    if (static_cast<std::uint64_t>(e - s) <= max_line) return true;
    *line = l;
    problem = line_too_long(static_cast<std::uint64_t>(e - s), max_line);
    return false;
  });
  return problem;
}

// ---------------------------------------------------------------------------
// OBJ pre-scan

// What tinyobj will see as a face: first non-blank character 'f', then a blank.
bool is_face_line(const char* s, const char* e) { return e - s >= 2 && s[0] == 'f' && is_blank(s[1]); }

// Corners of a face line (after "f"): runs of non-blank characters, which is
// how tinyobj steps from one v/vt/vn triple to the next.
std::uint64_t count_corners(const char* p, const char* e) {
  std::uint64_t n = 0;
  for (;;) {
    p = skip_blanks(p, e);
    if (p == e) return n;
    ++n;
    while (p < e && !is_blank(*p)) ++p;
  }
}

// The indices of one face line (after "f"). tinyobj reads each with atoi, so
// "99999999999" becomes -1 (silently the last vertex) and "2x" becomes 2;
// only a 0 makes it fail. Each corner must be v, v/vt, v//vn or v/vt/vn,
// every index an optionally signed decimal that fits in an int. Returns ""
// or the problem.
std::string check_face_indices(const char* p, const char* e) {
  std::uint64_t corner = 0;
  for (;;) {
    p = skip_blanks(p, e);
    if (p == e) return "";
    ++corner;
    const char* t = p;
    while (p < e && !is_blank(*p)) ++p;
    const std::string_view token(t, static_cast<std::size_t>(p - t));
    int part = 0;
    for (std::size_t i = 0; i <= token.size(); ++part) {
      const std::size_t j = std::min(token.find('/', i), token.size());
      const std::string_view digits = token.substr(i, j - i);
      i = j + 1;
      if (part >= 3) return "face corner " + std::to_string(corner) + " '" + std::string(token) + "' has more than 3 indices";
      if (digits.empty()) {
        if (part == 0) return "face corner " + std::to_string(corner) + " '" + std::string(token) + "' has no position index";
        continue;  // v//vn, or a trailing '/'
      }
      std::size_t k = digits[0] == '-' || digits[0] == '+' ? 1 : 0;
      std::uint64_t value = 0;
      if (k == digits.size()) value = 1ull << 40;  // a lone sign: reported as malformed below
      for (; k < digits.size(); ++k) {
        if (digits[k] < '0' || digits[k] > '9') {
          value = 1ull << 40;
          break;
        }
        if (value <= 0x7fffffffu) value = value * 10 + static_cast<std::uint64_t>(digits[k] - '0');
      }
      if (value == 1ull << 40)
        return "face has a zero or malformed index: corner " + std::to_string(corner) + " index '" + std::string(digits) +
               "' is not a number";
      if (value > 0x7fffffffu)
        return "face corner " + std::to_string(corner) + " index " + std::string(digits) +
               " is out of range (indices are at most 2,147,483,647)";
    }
  }
}

// The common case of count_corners and check_face_indices in one pass:
// corners of plain decimal indices (v, v/vt, v//vn, v/vt/vn, optionally
// signed, each fitting in an int, at most 10 digits). Returns false for
// anything else, including valid indices written with more digits (leading
// zeros); the two functions above then decide and describe.
bool scan_plain_face(const char* p, const char* e, std::uint64_t& corners) {
  std::uint64_t n = 0;
  for (;;) {
    while (p < e && is_blank(*p)) ++p;
    if (p == e) {
      corners = n;
      return true;
    }
    ++n;
    for (int part = 0;; ++part) {  // one index per part, parts separated by '/'
      if (part >= 3) return false;
      const bool sign = p < e && (*p == '-' || *p == '+');
      p += sign ? 1 : 0;
      const char* digits = p;
      std::uint64_t value = 0;
      while (p < e && static_cast<unsigned char>(*p - '0') <= 9) {
        value = value * 10 + static_cast<std::uint64_t>(*p - '0');
        if (++p - digits > 10) return false;
      }
      // No digits: fine only for an empty vt or vn part (v//vn, a trailing '/').
      if (p == digits && (part == 0 || sign)) return false;
      if (value > 0x7fffffffu) return false;
      if (p == e || is_blank(*p)) break;
      if (*p != '/') return false;
      ++p;
    }
  }
}

// The files of one `mtllib` line.
struct MtllibLine {
  long line = 0;
  std::vector<std::string> names;  // ours: Windows backslashes turned into '/'
};

struct ObjScan {
  std::uint64_t faces = 0;        // with >= 3 corners; tinyobj keeps these, in file order
  std::uint64_t short_faces = 0;  // fewer than 3 corners: tinyobj drops them
  std::uint64_t max_corners = 0;
  // tinyobj stores a face's corner count in an unsigned char, which wraps
  // above 255. Only if the file has such faces, the true count of every face
  // (with >= 3 corners, in file order).
  std::vector<std::uint32_t> face_corners;
  std::uint64_t triangles = 0;    // after fan triangulation, before skipping repeats
  std::uint64_t lines_and_points = 0;
  std::vector<MtllibLine> mtllib;
  // tinyobj's name of each mtllib file (its split eats backslashes as escape
  // characters) -> (index into mtllib, our name).
  std::map<std::string, std::pair<std::size_t, std::string>> mtllib_names;
};

// Splits an mtllib argument like tinyobj's SplitString(' ', '\\') and makes
// our own version of each name in step, so the two always pair up. A
// backslash before a space escapes it (tinyobj's extension for names with
// spaces); any other backslash is a Windows path separator.
void add_mtllib_line(std::string_view arg, long line, ObjScan& scan) {
  const std::size_t index = scan.mtllib.size();
  scan.mtllib.push_back({line, {}});
  std::string tiny, ours;
  bool escaping = false;
  auto flush = [&] {
    scan.mtllib_names.emplace(tiny, std::make_pair(index, ours));
    if (!ours.empty()) scan.mtllib[index].names.push_back(ours);
    tiny.clear();
    ours.clear();
  };
  for (char ch : arg) {
    if (escaping) {
      escaping = false;
      tiny += ch;
      if (ch == ' ') {
        ours += ' ';
      } else {
        ours += '/';
        if (ch != '\\') ours += ch;
      }
    } else if (ch == '\\') {
      escaping = true;
    } else if (ch == ' ') {
      if (!tiny.empty()) flush();
    } else {
      tiny += ch;
      ours += ch;
    }
  }
  if (escaping) ours += '/';  // a trailing backslash: tinyobj drops it
  flush();
}

ObjScan prescan_obj(const std::string& path, const Buffer& b, const Limits& limits) {
  long line = 0;
  const std::string problem = check_binary(b, "OBJ", &line);
  if (!problem.empty()) throw InputError(path, line, problem);

  ObjScan scan;
  for_each_line(b.begin(), b.end(), [&](const char* s, const char* e, long l) {
    if (static_cast<std::uint64_t>(e - s) > limits.max_line_bytes) {
      throw InputError(path, l, line_too_long(static_cast<std::uint64_t>(e - s), limits.max_line_bytes));
    }
    s = skip_blanks(s, e);
    if (is_face_line(s, e)) {
      std::uint64_t n = 0;
      const bool plain = scan_plain_face(s + 2, e, n);
      if (!plain) n = count_corners(s + 2, e);
      if (n > limits.max_polygon_corners) {
        throw InputError(path, l,
                         "face has " + with_commas(n) + " corners, over the limit of " +
                             with_commas(limits.max_polygon_corners) + " (raise it with --max-corners)");
      }
      if (!plain)
        if (const std::string problem = check_face_indices(s + 2, e); !problem.empty())
          throw InputError(path, l, problem);
      if (n < 3) {
        ++scan.short_faces;
      } else {
        ++scan.faces;
        scan.triangles += n - 2;
        scan.max_corners = std::max(scan.max_corners, n);
      }
    } else if (e - s >= 2 && (s[0] == 'l' || s[0] == 'p') && is_blank(s[1])) {
      ++scan.lines_and_points;
    } else if (e - s >= 7 && std::memcmp(s, "mtllib", 6) == 0 && is_blank(s[6])) {
      add_mtllib_line(std::string_view(s + 7, static_cast<std::size_t>(e - s - 7)), l, scan);
    }
    return true;
  });
  if (scan.max_corners > 255) {
    scan.face_corners.reserve(scan.faces);
    for_each_line(b.begin(), b.end(), [&](const char* s, const char* e, long) {
      s = skip_blanks(s, e);
      if (is_face_line(s, e)) {
        const std::uint64_t n = count_corners(s + 2, e);
        if (n >= 3) scan.face_corners.push_back(static_cast<std::uint32_t>(n));
      }
      return true;
    });
  }
  return scan;
}

void check_budget(const std::string& path, const ObjScan& scan, std::uint64_t file_bytes, const Limits& limits) {
  if (scan.triangles > 0xffffffffu / 3) {  // mesh indices are 32-bit
    throw InputError(path, 0, "needs " + with_commas(scan.triangles) + " triangles; at most " +
                                  with_commas(0xffffffffu / 3) + " can be indexed");
  }
  if (scan.triangles > limits.max_triangles) {
    throw InputError(path, 0,
                     "needs " + with_commas(scan.triangles) + " triangles after triangulation, over the limit of " +
                         with_commas(limits.max_triangles) + " (raise it with --max-triangles)");
  }
  const std::uint64_t bytes = file_bytes + scan.triangles * kBytesPerTriangle;
  if (bytes > limits.max_memory_bytes) {
    const std::uint64_t mib = 1ull << 20;
    throw InputError(path, 0,
                     "loading " + with_commas(scan.triangles) + " triangles needs about " +
                         with_commas((bytes + mib - 1) / mib) + " MiB, over the limit of " +
                         with_commas(limits.max_memory_bytes / mib) + " MiB (raise it with --max-memory-mb)");
  }
}

// Error path only: the line of the n-th (0-based) element of a kind.
enum class Element { position, normal, texcoord, face };

long find_element_line(const Buffer& b, Element kind, std::uint64_t n) {
  long found = 0;
  std::uint64_t seen = 0;
  for_each_line(b.begin(), b.end(), [&](const char* s, const char* e, long l) {
    s = skip_blanks(s, e);
    bool match = false;
    switch (kind) {
      case Element::position: match = e - s >= 2 && s[0] == 'v' && is_blank(s[1]); break;
      case Element::normal: match = e - s >= 3 && s[0] == 'v' && s[1] == 'n' && is_blank(s[2]); break;
      case Element::texcoord: match = e - s >= 3 && s[0] == 'v' && s[1] == 't' && is_blank(s[2]); break;
      case Element::face: match = is_face_line(s, e) && count_corners(s + 2, e) >= 3; break;
    }
    if (match && seen++ == n) {
      found = l;
      return false;
    }
    return true;
  });
  return found;
}

// ---------------------------------------------------------------------------
// MTL files

// What our own scan of an MTL says about one material's Ka/Kd/Ks/Ns lines.
// tinyobj gives 0 for a number it cannot parse, 0 for missing g/b, and
// Ns 1 when there is no Ns at all; this is how we tell those apart.
struct FieldScan {
  enum State { missing, ok, single, broken } state = missing;
  long line = 0;
  std::string problem;  // for broken
};

struct MaterialScan {
  FieldScan ka, kd, ks, ns, pr, illum;
};

// The number syntax tinyobj's parser understands ("1", "-.5", "2.5E-3");
// it has no nan/inf/hex.
bool is_decimal(std::string_view t) {
  std::size_t i = 0, digits = 0;
  const std::size_t n = t.size();
  auto digit = [&](std::size_t k) { return k < n && t[k] >= '0' && t[k] <= '9'; };
  if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
  while (digit(i)) ++i, ++digits;
  if (i < n && t[i] == '.') {
    ++i;
    while (digit(i)) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
    if (!digit(i)) return false;
    while (digit(i)) ++i;
  }
  return i == n;
}

// Up to `max_values` blank-separated numbers after the key; an inline
// comment ends the list (tinyobj would parse "#" as a 0).
FieldScan scan_field(const char* p, const char* e, long line, int max_values) {
  FieldScan f;
  f.line = line;
  int count = 0;
  for (;;) {
    p = skip_blanks(p, e);
    if (p == e || *p == '#' || count == max_values) break;
    const char* t = p;
    while (p < e && !is_blank(*p)) ++p;
    const std::string_view tok(t, static_cast<std::size_t>(p - t));
    if (!is_decimal(tok)) {
      f.state = FieldScan::broken;
      f.problem = "'" + std::string(tok) + "' is not a number";
      return f;
    }
    ++count;
  }
  if (count == 3 || (max_values == 1 && count == 1)) {
    f.state = FieldScan::ok;
  } else if (count == 1) {
    f.state = FieldScan::single;  // the MTL spec: "Kd r" means g = b = r
  } else {
    f.state = FieldScan::broken;
    f.problem = "expected 1 or 3 numbers, found " + std::to_string(count);
  }
  return f;
}

// One entry per `newmtl`, in order, which is the order tinyobj::LoadMtl
// emits materials in. Line handling mirrors LoadMtl's.
std::vector<MaterialScan> scan_mtl(const Buffer& b) {
  std::vector<MaterialScan> out;
  for_each_line(b.begin(), b.end(), [&](const char* s, const char* e, long l) {
    while (e > s && is_blank(e[-1])) --e;
    s = skip_blanks(s, e);
    const std::ptrdiff_t n = e - s;
    if (n >= 7 && std::memcmp(s, "newmtl", 6) == 0 && is_blank(s[6])) {
      out.emplace_back();
    } else if (!out.empty() && n >= 6 && std::memcmp(s, "illum", 5) == 0 && is_blank(s[5])) {
      out.back().illum = scan_field(s + 6, e, l, 1);
    } else if (!out.empty() && n >= 3 && is_blank(s[2])) {
      MaterialScan& m = out.back();
      if (s[0] == 'K' && s[1] == 'a') m.ka = scan_field(s + 3, e, l, 3);
      if (s[0] == 'K' && s[1] == 'd') m.kd = scan_field(s + 3, e, l, 3);
      if (s[0] == 'K' && s[1] == 's') m.ks = scan_field(s + 3, e, l, 3);
      if (s[0] == 'N' && s[1] == 's') m.ns = scan_field(s + 3, e, l, 1);
      if (s[0] == 'P' && s[1] == 'r') m.pr = scan_field(s + 3, e, l, 1);
    }
    return true;
  });
  return out;
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

// tinyobj's material -> ours, with every value checked. Fields the MTL does
// not set: a missing Ka/Kd/Ks keeps tinyobj's value, 0 (that term is absent,
// e.g. no Ks = no highlight; Kd is 0.6 if only map_Kd is given), but a missing
// Ns gets shadelab's default shininess: tinyobj's 1 is not a value anyone
// wrote, and would spread the highlight over the whole lit side.
Material convert_material(const tinyobj::material_t& tm, const MaterialScan& scan, const std::string& mtl_path,
                          MtlMapping mapping, Warnings& warnings) {
  const Material defaults;
  MtlValues m;
  const std::string name = trim(tm.name);
  const std::string who = "material '" + name + "': ";

  auto color = [&](const char* key, const tinyobj::real_t* v, const FieldScan& f, glm::vec3 def) -> glm::vec3 {
    if (f.state == FieldScan::missing) {
      return glm::vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
    }
    const std::string where = at(mtl_path, f.line) + who + key + " ";
    const std::string fallback = "; using the default " + vec_str(def.x, def.y, def.z);
    if (f.state == FieldScan::broken) {
      warnings.add(where + f.problem + fallback);
      return def;
    }
    glm::vec3 c{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    if (f.state == FieldScan::single) c = glm::vec3(static_cast<float>(v[0]));
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(c[i]) || c[i] < 0.0f) {
        warnings.add(where + vec_str(c.x, c.y, c.z) + " has a negative or non-finite component" + fallback);
        return def;
      }
    }
    if (c.x > kMaxCoefficient || c.y > kMaxCoefficient || c.z > kMaxCoefficient) {
      warnings.add(where + vec_str(c.x, c.y, c.z) + " is implausibly large; clamped to " + num(kMaxCoefficient));
      c = glm::min(c, glm::vec3(kMaxCoefficient));
    }
    return c;
  };
  m.ka = color("Ka", tm.ambient, scan.ka, defaults.ka);
  m.kd = color("Kd", tm.diffuse, scan.kd, defaults.kd);
  m.ks = color("Ks", tm.specular, scan.ks, defaults.ks);

  // Ke: tinyobj gives 0 when absent or unparsable, which is what "no
  // emission" means anyway; only the value's range is ours to check.
  {
    const glm::vec3 ke(static_cast<float>(tm.emission[0]), static_cast<float>(tm.emission[1]),
                       static_cast<float>(tm.emission[2]));
    const bool bad = !(std::isfinite(ke.x) && std::isfinite(ke.y) && std::isfinite(ke.z)) || ke.x < 0.0f ||
                     ke.y < 0.0f || ke.z < 0.0f;
    if (bad) warnings.add(at(mtl_path, 0) + who + "Ke " + vec_str(ke.x, ke.y, ke.z) + " has a negative or non-finite component; ignored");
    m.ke = bad ? glm::vec3(0.0f) : glm::min(ke, glm::vec3(kMaxCoefficient));
  }
  if (scan.illum.state == FieldScan::ok) m.illum = tm.illum;

  const FieldScan& ns = scan.ns;
  m.has_ns = ns.state != FieldScan::missing;
  float& shininess = m.ns;
  if (ns.state == FieldScan::missing) {
    shininess = defaults.shininess;
  } else {
    const std::string where = at(mtl_path, ns.line) + who + "Ns ";
    const float s = static_cast<float>(tm.shininess);
    if (ns.state == FieldScan::broken || !std::isfinite(s)) {
      warnings.add(where + (ns.state == FieldScan::broken ? ns.problem : num(s) + " is not finite") +
                   "; using the default " + num(defaults.shininess));
      shininess = defaults.shininess;
    } else if (s < 0.0f) {
      warnings.add(where + num(s) + " is negative; using 0");
      shininess = 0.0f;
    } else if (s > kMaxShininess) {
      warnings.add(where + num(s) + " is implausibly large; clamped to " + num(kMaxShininess));
      shininess = kMaxShininess;
    } else {
      shininess = s;
    }
  }
  Material out = map_mtl(m, mapping);
  out.name = name;
  // The PBR extension's Pr is the illumination model's "roughness" where the
  // model has one (cook-torrance); its range is checked against the model.
  if (scan.pr.state == FieldScan::broken)
    warnings.add(at(mtl_path, scan.pr.line) + who + "Pr " + scan.pr.problem + "; ignored");
  else if (scan.pr.state != FieldScan::missing)
    out.params.push_back({"roughness", static_cast<float>(tm.roughness), false});
  return out;
}

// Resolves `mtllib` names inside the OBJ's folder and reads only regular
// files there; anything else is a warning and the default material.
//
// tinyobj calls this with one file name at a time and stops at the first
// that loads, but an OBJ's `mtllib a.mtl b.mtl` means both. So a call loads
// every file of that name's line, each file once per OBJ.
class SafeMtlReader : public tinyobj::MaterialReader {
 public:
  SafeMtlReader(const std::string& obj_path, const ObjLoadOptions& options, const ObjScan& scan, Warnings& warnings,
                std::vector<Material>& materials)
      : obj_path_(obj_path),
        limits_(options.limits),
        mapping_(options.mtl),
        scan_(scan),
        warnings_(warnings),
        materials_(materials),
        textures_wanted_(options.textures) {
    obj_dir_ = fs::path(obj_path).parent_path();
    if (obj_dir_.empty()) obj_dir_ = ".";
  }

  bool operator()(const std::string& mat_id, std::vector<tinyobj::material_t>* tiny_materials,
                  std::map<std::string, int>* mat_map, std::string* /*warn*/, std::string* /*err*/) override {
    const auto it = scan_.mtllib_names.find(mat_id);
    if (it == scan_.mtllib_names.end()) return false;  // not from an mtllib line we saw; cannot happen
    bool any = false;
    const MtllibLine& line = scan_.mtllib[it->second.first];
    for (const std::string& name : line.names) {
      auto [done, added] = loaded_.emplace(name, false);
      if (added) done->second = load(name, line.line, *tiny_materials, *mat_map);
      any |= done->second;
    }
    return any;
  }

 private:
  bool load(const std::string& name, long line, std::vector<tinyobj::material_t>& tiny_materials,
            std::map<std::string, int>& mat_map) {
    const std::string where = at(obj_path_, line) + "mtllib '" + name + "': ";
    const std::string fallback = "; falling back to the default material";

    if (name[0] == '/' || (name.size() >= 2 && std::isalpha(static_cast<unsigned char>(name[0])) && name[1] == ':')) {
      warnings_.add(where + "absolute paths are not followed, only files next to the OBJ" + fallback);
      return false;
    }
    // Normalize lexically; a ".." that climbs above the OBJ's folder is refused.
    std::vector<std::string> parts;
    for (std::size_t i = 0; i <= name.size();) {
      const std::size_t j = std::min(name.find('/', i), name.size());
      const std::string part = name.substr(i, j - i);
      i = j + 1;
      if (part.empty() || part == ".") continue;
      if (part == "..") {
        if (parts.empty()) {
          warnings_.add(where + "leaves the OBJ's folder ('..'); not read" + fallback);
          return false;
        }
        parts.pop_back();
      } else {
        parts.push_back(part);
      }
    }
    fs::path full = obj_dir_;
    for (const auto& p : parts) full /= p;
    const std::string mtl_path = full.string();

    // Symlinks may point anywhere: compare the resolved file with the
    // resolved folder.
    std::error_code ec;
    const fs::path real_dir = fs::canonical(obj_dir_, ec);
    if (ec) {
      warnings_.add(where + "cannot resolve the OBJ's folder: " + ec.message() + fallback);
      return false;
    }
    const fs::path real_file = fs::canonical(full, ec);
    if (ec) {
      warnings_.add(where + mtl_path + ": " + ec.message() + fallback);
      return false;
    }
    const auto mismatch = std::mismatch(real_dir.begin(), real_dir.end(), real_file.begin(), real_file.end());
    if (mismatch.first != real_dir.end()) {
      warnings_.add(where + "resolves to " + real_file.string() + ", outside the OBJ's folder; not read" + fallback);
      return false;
    }

    Buffer buf;
    const std::string problem = read_regular_file(real_file.string(), limits_.max_file_bytes, buf);
    if (!problem.empty()) {
      warnings_.add(where + mtl_path + ": " + problem + fallback);
      return false;
    }
    long bad_line = 0;
    const std::string text_problem = check_text(buf, limits_.max_line_bytes, "MTL", &bad_line);
    if (!text_problem.empty()) {
      warnings_.add(at(mtl_path, bad_line) + text_problem + fallback);
      return false;
    }

    std::vector<tinyobj::material_t> local;
    std::map<std::string, int> local_map;
    std::string mtl_warn, mtl_err;  // only d-versus-Tr notes, which we do not use
    BufferStreambuf sb(buf);
    std::istream in(&sb);
    tinyobj::LoadMtl(&local_map, &local, &in, &mtl_warn, &mtl_err);
    const std::vector<MaterialScan> scans = scan_mtl(buf);
    if (scans.empty()) {  // LoadMtl then returns one unnamed material, which nothing can select
      warnings_.add(at(mtl_path, 0) + "defines no materials (no newmtl line)" + fallback);
      return false;
    }
    if (scans.size() != local.size()) {  // cannot happen if our scan mirrors LoadMtl
      warnings_.add(at(mtl_path, 0) + "could not match its materials to their lines" + fallback);
      return false;
    }
    for (std::size_t i = 0; i < local.size(); ++i) {
      Material m = convert_material(local[i], scans[i], mtl_path, mapping_, warnings_);
      if (textures_wanted_) load_texture_maps(local[i], m, full.parent_path(), real_dir, mtl_path);
      // tinyobj keeps blanks after "newmtl " ("newmtl  Lights" is named
      // " Lights"), while usemtl names are trimmed; register the trimmed name.
      // As in tinyobj, the first material of a name wins.
      mat_map.emplace(m.name, static_cast<int>(tiny_materials.size()));
      tiny_materials.push_back(std::move(local[i]));
      materials_.push_back(std::move(m));
    }
    return true;
  }

  // Each map_Kd / map_Ks is resolved next to the MTL with the rules
  // of mtllib (no absolute paths, nothing outside the model's folder, also
  // through symlinks, regular files only) and loaded into the material; one
  // that cannot be read is a warning naming the file, and the material keeps
  // its colors (Kd, Ks, opaque). A file that several materials name is read
  // once, and the memory limit counts all of a model's textures together.
  void load_texture_maps(const tinyobj::material_t& tm, Material& material, const fs::path& mtl_dir,
                         const fs::path& real_dir, const std::string& mtl_path) {
    const struct {
      const char* key;
      const std::string* name;
      std::shared_ptr<const Texture>* slot;
      const char* fallback;
    } maps[] = {{"map_Kd", &tm.diffuse_texname, &material.map_kd, "; using Kd"},
                {"map_Ks", &tm.specular_texname, &material.map_ks, "; using Ks"}};
    // A cut-out needs the fragment's alpha in the rasterizer's depth test,
    // which interpolates nothing (docs/pipeline.md): the file is not read,
    // rather than read and never used.
    if (!tm.alpha_texname.empty())
      warnings_.add(at(mtl_path, 0) + "material '" + material.name + "': map_d '" + tm.alpha_texname +
                    "': cut-outs are not supported, the file is not read; the material is opaque");
    for (const auto& map : maps) {
      if (map.name->empty()) continue;
      const std::string where = at(mtl_path, 0) + "material '" + material.name + "': " + map.key + " '" + *map.name + "': ";
      std::string file = *map.name;
      for (char& c : file) c = c == '\\' ? '/' : c;
      if (file[0] == '/' || (file.size() >= 2 && file[1] == ':')) {
        warnings_.add(where + "absolute paths are not followed, only files next to the MTL" + map.fallback);
        continue;
      }
      std::error_code ec;
      const fs::path real = fs::canonical(mtl_dir / file, ec);
      if (ec) {
        warnings_.add(where + (mtl_dir / file).string() + ": " + ec.message() + map.fallback);
        continue;
      }
      if (std::mismatch(real_dir.begin(), real_dir.end(), real.begin(), real.end()).first != real_dir.end()) {
        warnings_.add(where + "resolves to " + real.string() + ", outside the model's folder; not read" + map.fallback);
        continue;
      }
      if (!fs::is_regular_file(real, ec)) {
        warnings_.add(where + real.string() + ": not a regular file" + map.fallback);
        continue;
      }
      auto [entry, added] = textures_.try_emplace(real.string());
      if (added) {
        try {
          Texture t = load_texture_file(real.string(), limits_, texture_bytes_in_use_);
          texture_bytes_in_use_ += texture_bytes(t.levels[0].width, t.levels[0].height);
          entry->second.texture = std::make_shared<const Texture>(std::move(t));
        } catch (const InputError& e) {
          entry->second.problem = e.what();
        }
      }
      if (entry->second.texture) {
        *map.slot = entry->second.texture;
      } else {
        warnings_.add(where + "cannot be used: " + entry->second.problem + map.fallback);
      }
    }
  }

  // A texture file's outcome, by its resolved path: loaded, or why not.
  struct TextureEntry {
    std::shared_ptr<const Texture> texture;
    std::string problem;
  };

  std::string obj_path_;
  fs::path obj_dir_;
  const Limits& limits_;
  MtlMapping mapping_;
  const ObjScan& scan_;
  Warnings& warnings_;
  std::vector<Material>& materials_;  // ours, in step with tinyobj's list
  std::map<std::string, bool> loaded_;  // our file name -> did it load
  bool textures_wanted_;
  std::map<std::string, TextureEntry> textures_;
  std::uint64_t texture_bytes_in_use_ = 0;
};

// ---------------------------------------------------------------------------
// tinyobj's messages

// tinyobj fails only for an index it cannot parse (or 0): "Failed parse `f'
// line(e.g. zero value for face index. line 7.)".
[[noreturn]] void throw_parse_error(const std::string& path, const std::string& err) {
  long line = 0;
  const std::size_t p = err.rfind("line ");
  if (p != std::string::npos) line = std::atol(err.c_str() + p + 5);
  std::string what = "element";
  if (err.find("`f'") != std::string::npos) what = "face";
  if (err.find("`l'") != std::string::npos) what = "line element (l)";
  if (err.find("`p'") != std::string::npos) what = "point element (p)";
  if (err.find("`vw'") != std::string::npos) {
    throw InputError(path, line, "invalid vertex weight (vw) line");
  }
  if (line > 0) {
    throw InputError(path, line,
                     what + " has a zero or malformed index (OBJ indices start at 1; negative ones count back "
                            "from the last element)");
  }
  throw InputError(path, 0, "tinyobjloader: " + trim(err));
}

// tinyobj writes one warning per occurrence; keep the informative ones,
// once each with a count, and at most kMaxTinyobjWarnings of them.
void summarize_tinyobj_warnings(const std::string& path, const std::string& warn, Warnings& warnings) {
  std::vector<std::pair<std::string, std::size_t>> counted;
  std::map<std::string, std::size_t> index;
  std::size_t start = 0;
  while (start < warn.size()) {
    std::size_t end = warn.find('\n', start);
    if (end == std::string::npos) end = warn.size();
    std::string w = warn.substr(start, end - start);
    start = end + 1;
    w = trim(w);
    while (!w.empty() && w[0] == '.') w = trim(w.substr(1));  // "Degenerated face found\n." leaves dots
    if (w.empty()) continue;
    // Ours already: short faces are counted, MTL failures reported, indices
    // out of range are errors, and empty group names are harmless.
    if (w.starts_with("Degenerated face") || w.starts_with("Failed to load material file") ||
        w.find("indices out of bounds") != std::string::npos || w.starts_with("Empty group name")) {
      continue;
    }
    const std::string prefix = "material [ '", suffix = "' ] not found in .mtl";
    if (w.starts_with(prefix) && w.ends_with(suffix)) {
      const std::string name = w.substr(prefix.size(), w.size() - prefix.size() - suffix.size());
      w = "usemtl '" + name + "': no such material in the loaded MTL files; its faces use the default material";
    } else {
      w = "tinyobjloader: " + w;
    }
    const auto [it, added] = index.emplace(w, counted.size());
    if (added) counted.emplace_back(w, 0);
    ++counted[it->second].second;
  }
  for (std::size_t i = 0; i < counted.size() && i < kMaxTinyobjWarnings; ++i) {
    const auto& [w, n] = counted[i];
    warnings.add(path + ": " + w + (n > 1 ? " (" + with_commas(n) + " times)" : ""));
  }
  if (counted.size() > kMaxTinyobjWarnings) {
    warnings.add(path + ": ... and " + std::to_string(counted.size() - kMaxTinyobjWarnings) +
                 " more kinds of tinyobjloader warnings");
  }
}

// ---------------------------------------------------------------------------
// Geometry

// tinyobj's flat x,y,z arrays, read as vectors without copying.
struct Xyz {
  const std::vector<tinyobj::real_t>& v;
  glm::vec3 operator[](std::size_t i) const { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }
  std::size_t size() const { return v.size() / 3; }
};

// In double, so no product can overflow (see mesh.cpp).
glm::dvec3 face_cross(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::dvec3 e1 = glm::dvec3(b) - glm::dvec3(a);
  const glm::dvec3 e2 = glm::dvec3(c) - glm::dvec3(a);
  return {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
}

// Unit float vector, or false for a zero or non-finite input.
bool unit(const glm::dvec3& v, glm::vec3& out) {
  const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  out = glm::vec3(v / len);
  return true;
}

// Positions, normals and texture coordinates must be finite and within
// +-kMaxCoordinate (texture coordinates have 2 components in tinyobj's array).
void check_values(const std::string& path, const Buffer& buf, const std::vector<tinyobj::real_t>& values,
                  Element kind) {
  const std::size_t n = kind == Element::texcoord ? 2 : 3;
  for (std::size_t i = 0; i + n - 1 < values.size(); i += n) {
    bool ok = true;
    for (std::size_t k = 0; k < n; ++k) ok = ok && std::isfinite(values[i + k]) && std::abs(values[i + k]) <= kMaxCoordinate;
    if (ok) continue;
    bool finite = true;
    std::string text;
    for (std::size_t k = 0; k < n; ++k) {
      finite = finite && std::isfinite(values[i + k]);
      text += (k ? ", " : "") + num(values[i + k]);
    }
    const char* what = kind == Element::position ? "position" : kind == Element::normal ? "normal" : "texture coordinate (vt)";
    throw InputError(path, find_element_line(buf, kind, i / n),
                     std::string(what) + " (" + text + ") " +
                         (finite ? "has a coordinate beyond +-" + num(kMaxCoordinate) : "is not finite"));
  }
}

// The error for a corner whose index is out of range (tinyobj keeps those).
[[noreturn]] void throw_index_error(const std::string& path, long line, std::uint32_t k, const tinyobj::index_t& c,
                                    std::size_t nv, std::size_t nn, std::size_t nt) {
  struct {
    int idx;
    std::size_t count;
    const char *what, *tag;
  } const refs[3] = {{c.vertex_index, nv, "position", "v"},
                     {c.normal_index, nn, "normal", "vn"},
                     {c.texcoord_index, nt, "texture coordinate", "vt"}};
  for (int i = 0; i < 3; ++i) {
    const auto& r = refs[i];
    if ((r.idx >= 0 && static_cast<std::size_t>(r.idx) < r.count) || (i > 0 && r.idx == -1)) continue;
    const std::string where = "face corner " + std::to_string(k + 1) + " refers to ";
    throw InputError(path, line,
                     r.idx >= 0 ? where + r.what + " " + std::to_string(r.idx + 1) + ", but the file has only " +
                                      with_commas(r.count) + " ('" + r.tag + "' lines)"
                                : where + "a " + r.what + " before the first '" + r.tag +
                                      "' line (a negative index reaching too far back)");
  }
  throw InputError(path, line, "face corner " + std::to_string(k + 1) + " has an invalid index");
}

// Calls fn(corners, corner_count, material_id, face_number) for tinyobj's
// faces in file order, with the true corner counts, and checks that they are
// exactly the faces the pre-scan counted.
template <class Fn>
void for_each_face(const std::vector<tinyobj::shape_t>& shapes, const ObjScan& scan, const std::string& path,
                   Fn&& fn) {
  const bool wide = !scan.face_corners.empty();
  const auto mismatch = [&] {
    return InputError(path, 0, "internal error: tinyobjloader's faces do not match the file's 'f' lines");
  };
  std::uint64_t face = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    const tinyobj::mesh_t& m = shape.mesh;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f, ++face) {
      std::uint32_t n = m.num_face_vertices[f];
      if (wide) {
        if (face >= scan.face_corners.size() || (scan.face_corners[face] & 0xffu) != n) throw mismatch();
        n = scan.face_corners[face];
      }
      if (n < 3 || offset + n > m.indices.size()) throw mismatch();
      fn(m.indices.data() + offset, n, f < m.material_ids.size() ? m.material_ids[f] : -1, face);
      offset += n;
    }
    if (offset != m.indices.size()) throw mismatch();
  }
  if (face != scan.faces) throw mismatch();
}

// Mesh vertices, one per distinct (OBJ position, normal key, texture
// coordinate, material); a corner's normal key is its vn index, its crease
// group, or 0 for plain smooth normals, and its texture coordinate its vt
// index (kNone for none: (0, 0)). Texture coordinates are only part of the
// key when the mesh has them, so a file without vt splits exactly as before.
// Each OBJ position heads a chain of the vertices made from it, so a lookup
// walks a handful of entries instead of hashing.
class VertexBuilder {
 public:
  // `uvs`: tinyobj's u,v array, or null when the mesh gets no texture coordinates.
  VertexBuilder(Mesh& mesh, const Xyz& pos, const std::vector<tinyobj::real_t>* uvs)
      : mesh_(mesh), pos_(pos), uvs_(uvs), head_(pos.size(), kNone) {
    mesh.positions.reserve(pos.size());
    mesh.normals.reserve(pos.size());
    if (uvs_) mesh.uvs.reserve(pos.size());
    mesh.vertex_material.reserve(pos.size());
    key_.reserve(pos.size());
    next_.reserve(pos.size());
  }
  std::uint32_t get(std::uint32_t p, std::uint32_t key, int vt, std::uint32_t material, const glm::vec3& normal) {
    const std::uint32_t t = uv_key(vt);
    for (std::uint32_t v = head_[p]; v != kNone; v = next_[v]) {
      if (key_[v] == key && mesh_.vertex_material[v] == material && (!uvs_ || uv_key_[v] == t)) return v;
    }
    return add(p, key, vt, material, normal);
  }
  // With key kNone, a vertex no lookup will ever share.
  std::uint32_t add(std::uint32_t p, std::uint32_t key, int vt, std::uint32_t material, const glm::vec3& normal) {
    const auto v = static_cast<std::uint32_t>(mesh_.positions.size());
    mesh_.positions.push_back(pos_[p]);
    mesh_.normals.push_back(normal);
    if (uvs_) {
      const std::uint32_t t = uv_key(vt);
      mesh_.uvs.push_back(t == kNone ? glm::vec2(0.0f) : glm::vec2((*uvs_)[2 * t], (*uvs_)[2 * t + 1]));
      uv_key_.push_back(t);
    }
    mesh_.vertex_material.push_back(material);
    key_.push_back(key);
    next_.push_back(head_[p]);
    head_[p] = v;
    return v;
  }
  // The vertices made from position p: for (v = first(p); v != kNone; v = next(v)).
  std::uint32_t first(std::uint32_t p) const { return head_[p]; }
  std::uint32_t next(std::uint32_t v) const { return next_[v]; }

 private:
  static std::uint32_t uv_key(int vt) { return vt >= 0 ? static_cast<std::uint32_t>(vt) : kNone; }

  Mesh& mesh_;
  const Xyz& pos_;
  const std::vector<tinyobj::real_t>* uvs_;
  std::vector<std::uint32_t> head_, next_, key_, uv_key_;
};

// Crease-aware smooth normals: at each position, the faces that use it are
// grouped greedily (a face joins the first group whose first face is within
// the crease angle) and each group gets its own area-weighted normal. Fills
// corner_group (3 per triangle) and group_normal. O(corners x groups per
// position); the groups per position are few for any sensible angle.
void crease_normals(const Xyz& pos, const std::vector<glm::uvec3>& tris, float crease_deg,
                    std::vector<std::uint32_t>& corner_group, std::vector<glm::vec3>& group_normal) {
  const double cos_limit = std::cos(double(crease_deg) * std::numbers::pi / 180.0);
  const std::size_t nt = tris.size();
  std::vector<glm::dvec3> area(nt);
  std::vector<glm::vec3> dir(nt, glm::vec3(0.0f));  // zero for degenerate faces
  for (std::size_t t = 0; t < nt; ++t) {
    area[t] = face_cross(pos[tris[t].x], pos[tris[t].y], pos[tris[t].z]);
    unit(area[t], dir[t]);
  }
  // Corners grouped by position (a counting sort, so each position's corners
  // stay in triangle order).
  std::vector<std::uint32_t> first(pos.size() + 1, 0);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) ++first[t[k] + 1];
  for (std::size_t p = 0; p < pos.size(); ++p) first[p + 1] += first[p];
  std::vector<std::uint32_t> corners(nt * 3);
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) corners[fill[tris[t][k]]++] = static_cast<std::uint32_t>(t * 3 + k);
  }

  corner_group.assign(nt * 3, 0);
  std::vector<glm::dvec3> sum;
  std::vector<glm::vec3> seed;  // the group's first non-degenerate face direction
  for (std::size_t p = 0; p < pos.size(); ++p) {
    const std::size_t g0 = sum.size();
    for (std::uint32_t i = first[p]; i < first[p + 1]; ++i) {
      const std::uint32_t c = corners[i];
      const glm::vec3 d = dir[c / 3];
      const bool degenerate = d == glm::vec3(0.0f);
      std::size_t g = sum.size();
      for (std::size_t h = g0; h < sum.size(); ++h) {
        if (degenerate) {  // no direction to compare: join the first group
          g = h;
          break;
        }
        if (seed[h] == glm::vec3(0.0f)) seed[h] = d;  // a group opened by a degenerate face
        if (double(glm::dot(seed[h], d)) >= cos_limit) {
          g = h;
          break;
        }
      }
      if (g == sum.size()) {
        sum.emplace_back(0.0);
        seed.push_back(d);
      }
      sum[g] += area[c / 3];
      corner_group[c] = static_cast<std::uint32_t>(g);
    }
  }
  group_normal.resize(sum.size());
  for (std::size_t g = 0; g < sum.size(); ++g) {
    if (!unit(sum[g], group_normal[g])) {
      group_normal[g] = seed[g] != glm::vec3(0.0f) ? seed[g] : glm::vec3(0.0f, 0.0f, 1.0f);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------

ObjLoadResult load_obj(const std::string& path, const ObjLoadOptions& options) {
  const Limits& limits = options.limits;
  Buffer buf;
  if (const std::string problem = read_regular_file(path, limits.max_file_bytes, buf); !problem.empty()) {
    throw InputError(path, 0, problem);
  }
  const ObjScan scan = prescan_obj(path, buf, limits);
  check_budget(path, scan, buf.size, limits);

  ObjLoadResult result;
  Warnings warnings;
  std::vector<Material> materials;  // ours, in step with tinyobj's
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  {
    std::vector<tinyobj::material_t> tiny_materials;
    std::string warn, err;
    SafeMtlReader reader(path, options, scan, warnings, materials);
    BufferStreambuf sb(buf);
    std::istream in(&sb);
    if (!tinyobj::LoadObj(&attrib, &shapes, &tiny_materials, &warn, &err, &in, &reader, /*triangulate=*/false,
                          /*default_vcols_fallback=*/false)) {
      throw_parse_error(path, err);
    }
    summarize_tinyobj_warnings(path, warn, warnings);
  }

  check_values(path, buf, attrib.vertices, Element::position);
  check_values(path, buf, attrib.normals, Element::normal);
  check_values(path, buf, attrib.texcoords, Element::texcoord);
  const Xyz pos{attrib.vertices};
  const std::size_t nv = pos.size();
  const std::size_t nn = attrib.normals.size() / 3;
  const std::size_t nt = attrib.texcoords.size() / 2;

  // Every index of every corner, before anything is built. tinyobj has
  // already made them 0-based (relative ones too) but not range-checked them.
  std::uint64_t corners = 0, corners_with_normal = 0, corners_with_uv = 0;
  std::vector<std::uint64_t> corners_without_uv(materials.size() + 1, 0);  // by material id (+1: the default)
  const auto in_range = [](int idx, std::size_t count) { return idx >= 0 && static_cast<std::size_t>(idx) < count; };
  for_each_face(shapes, scan, path, [&](const tinyobj::index_t* c, std::uint32_t n, int id, std::uint64_t face) {
    for (std::uint32_t k = 0; k < n; ++k) {
      if (!in_range(c[k].vertex_index, nv) || !(in_range(c[k].normal_index, nn) || c[k].normal_index == -1) ||
          !(in_range(c[k].texcoord_index, nt) || c[k].texcoord_index == -1)) {
        throw_index_error(path, find_element_line(buf, Element::face, face), k, c[k], nv, nn, nt);
      }
      corners_with_normal += c[k].normal_index >= 0;
      corners_with_uv += c[k].texcoord_index >= 0;
      if (c[k].texcoord_index < 0) ++corners_without_uv[id >= 0 && static_cast<std::size_t>(id) < materials.size() ? id : materials.size()];
    }
    corners += n;
  });
  if (corners_with_uv == 0) attrib.texcoords = {};

  // Fan triangulation (c0, ck, ck+1) of every face; exact for the convex
  // faces OBJ exporters write (concave ones would need ear clipping).
  // Triangles that use a position twice are dropped.
  const auto default_material = static_cast<std::uint32_t>(materials.size());
  bool default_used = false;
  std::uint64_t repeated = 0;
  auto fan = [&](auto&& emit) {
    for_each_face(shapes, scan, path, [&](const tinyobj::index_t* c, std::uint32_t n, int id, std::uint64_t) {
      std::uint32_t mat = default_material;
      if (id >= 0 && static_cast<std::size_t>(id) < materials.size()) mat = static_cast<std::uint32_t>(id);
      for (std::uint32_t k = 1; k + 1 < n; ++k) {
        const tinyobj::index_t &a = c[0], &b = c[k], &d = c[k + 1];
        if (a.vertex_index == b.vertex_index || b.vertex_index == d.vertex_index || a.vertex_index == d.vertex_index) {
          ++repeated;
          continue;
        }
        default_used |= mat == default_material;
        emit(a, b, d, mat);
      }
    });
  };

  Mesh& mesh = result.mesh;
  mesh.triangles.reserve(scan.triangles);
  VertexBuilder vertices(mesh, pos, corners_with_uv > 0 ? &attrib.texcoords : nullptr);
  result.normals_from_file = corners_with_normal == corners;
  const bool crease = options.crease_angle_deg > 0.0f && options.crease_angle_deg < 180.0f;
  if (result.normals_from_file) {
    // Normalize the file's normals in place; a zero-length one becomes NaN,
    // and its corners get their triangle's face normal instead.
    std::vector<tinyobj::real_t>& vn = attrib.normals;
    for (std::size_t i = 0; i < nn; ++i) {
      glm::vec3 u;
      if (!unit(glm::dvec3(vn[3 * i], vn[3 * i + 1], vn[3 * i + 2]), u)) u = glm::vec3(std::nanf(""));
      vn[3 * i] = u.x, vn[3 * i + 1] = u.y, vn[3 * i + 2] = u.z;
    }
    std::uint64_t repaired = 0;
    int first_bad = std::numeric_limits<int>::max();
    fan([&](const tinyobj::index_t& a, const tinyobj::index_t& b, const tinyobj::index_t& d, std::uint32_t mat) {
      const tinyobj::index_t* cs[3] = {&a, &b, &d};
      glm::uvec3 tri;
      for (int j = 0; j < 3; ++j) {
        const int n = cs[j]->normal_index;
        const auto p = static_cast<std::uint32_t>(cs[j]->vertex_index);
        const glm::vec3 u(vn[3 * n], vn[3 * n + 1], vn[3 * n + 2]);
        if (std::isnan(u.x)) {
          glm::vec3 face_normal;
          if (!unit(face_cross(pos[a.vertex_index], pos[b.vertex_index], pos[d.vertex_index]), face_normal)) {
            face_normal = glm::vec3(0.0f, 0.0f, 1.0f);
          }
          tri[j] = vertices.add(p, kNone, cs[j]->texcoord_index, mat, face_normal);
          ++repaired;
          first_bad = std::min(first_bad, n);
        } else {
          tri[j] = vertices.get(p, static_cast<std::uint32_t>(n), cs[j]->texcoord_index, mat, u);
        }
      }
      mesh.triangles.push_back(tri);
    });
    if (repaired > 0) {
      warnings.add(at(path, find_element_line(buf, Element::normal, static_cast<std::uint64_t>(first_bad))) +
                   "normal (vn) has zero length; it and any others like it are used by " + with_commas(repaired) +
                   " face corners, which got their triangle's face normal instead");
    }
  } else if (!crease) {
    // Smooth normals per OBJ position (compute_smooth_normals, mesh.h: the
    // area-weighted rule the tests check), shared by all the mesh vertices
    // of a position, whatever their material.
    Mesh by_position;
    by_position.positions.resize(nv);
    for (std::size_t p = 0; p < nv; ++p) by_position.positions[p] = pos[p];
    by_position.triangles.reserve(scan.triangles);
    fan([&](const tinyobj::index_t& a, const tinyobj::index_t& b, const tinyobj::index_t& d, std::uint32_t mat) {
      const glm::uvec3 p(a.vertex_index, b.vertex_index, d.vertex_index);
      const int vt[3] = {a.texcoord_index, b.texcoord_index, d.texcoord_index};
      by_position.triangles.push_back(p);
      glm::uvec3 tri;
      for (int j = 0; j < 3; ++j) tri[j] = vertices.get(p[j], 0, vt[j], mat, glm::vec3(0.0f));
      mesh.triangles.push_back(tri);
    });
    compute_smooth_normals(by_position);
    for (std::uint32_t p = 0; p < nv; ++p)
      for (std::uint32_t v = vertices.first(p); v != kNone; v = vertices.next(v)) mesh.normals[v] = by_position.normals[p];
  } else {
    std::vector<glm::uvec3> tris;
    std::vector<std::uint32_t> mats;
    std::vector<glm::ivec3> vts;  // the corners' vt indices, only when the mesh has texture coordinates
    tris.reserve(scan.triangles);
    mats.reserve(scan.triangles);
    if (corners_with_uv > 0) vts.reserve(scan.triangles);
    fan([&](const tinyobj::index_t& a, const tinyobj::index_t& b, const tinyobj::index_t& d, std::uint32_t mat) {
      tris.emplace_back(a.vertex_index, b.vertex_index, d.vertex_index);
      mats.push_back(mat);
      if (corners_with_uv > 0) vts.emplace_back(a.texcoord_index, b.texcoord_index, d.texcoord_index);
    });
    std::vector<std::uint32_t> group;
    std::vector<glm::vec3> group_normal;
    crease_normals(pos, tris, options.crease_angle_deg, group, group_normal);
    for (std::size_t t = 0; t < tris.size(); ++t) {
      glm::uvec3 tri;
      for (int j = 0; j < 3; ++j) {
        const std::uint32_t g = group[3 * t + j];
        tri[j] = vertices.get(tris[t][j], g, vts.empty() ? -1 : vts[t][j], mats[t], group_normal[g]);
      }
      mesh.triangles.push_back(tri);
    }
  }
  if (!result.normals_from_file && corners_with_normal > 0) {
    warnings.add(path + ": only " + with_commas(corners_with_normal) + " of " + with_commas(corners) +
                 " face corners have a normal (vn); computed smooth normals for all");
  }

  result.faces_skipped = scan.short_faces + repeated;
  if (result.faces_skipped > 0) {
    std::string w = path + ": skipped";
    if (scan.short_faces) w += " " + with_commas(scan.short_faces) + " faces with fewer than 3 corners";
    if (scan.short_faces && repeated) w += " and";
    if (repeated) w += " " + with_commas(repeated) + " triangles that use a position twice";
    warnings.add(w);
  }
  if (scan.lines_and_points > 0) {
    warnings.add(path + ": ignored " + with_commas(scan.lines_and_points) +
                 " line (l) and point (p) elements; only faces are loaded");
  }
  if (mesh.triangles.empty()) {
    throw InputError(path, 0,
                     scan.faces == 0 && scan.short_faces == 0
                         ? "contains no faces ('f' lines); nothing to render"
                         : "has no usable triangles (every face has fewer than 3 corners or repeats a position)");
  }

  if (default_used) {
    Material d;
    d.name = "default";
    materials.push_back(d);
  }
  // A texture needs texture coordinates: without any vt it cannot be
  // placed, so it is not applied (and says so once per map).
  if (mesh.uvs.empty()) {
    for (Material& m : materials) {
      for (auto [key, slot, fallback] : {std::tuple{"map_Kd", &m.map_kd, "Kd"}, std::tuple{"map_Ks", &m.map_ks, "Ks"}}) {
        if (!*slot) continue;
        warnings.add(path + ": material '" + m.name + "': " + key + " '" + (*slot)->name +
                     "' is not applied: the model has no texture coordinates (vt lines); using " + fallback);
        slot->reset();
      }
    }
  } else {
    // Corners without vt are common where a material has no texture; only
    // a textured material's are worth a word.
    for (std::size_t i = 0; i < materials.size(); ++i) {
      const Material& m = materials[i];
      if ((m.map_kd || m.map_ks) && corners_without_uv[i] > 0)
        warnings.add(path + ": material '" + m.name + "' has a texture map, but " + with_commas(corners_without_uv[i]) +
                     " of its face corners have no texture coordinate (vt); they use (0, 0)");
    }
  }
  mesh.materials = std::move(materials);
  result.warnings = warnings.take();
  return result;
}

}  // namespace shadelab
