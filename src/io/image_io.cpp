// Image files: PNG / PFM / Radiance HDR writers, PNG / PFM readers, and the
// atomic file write every output goes through.
#include "shadelab/image_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string_view>

#include "shadelab/error.h"

// stb is compiled into this file with internal linkage (the *_STATIC macros):
// Debian's libstb.so exports the same names, and a private copy keeps the
// decoder version and its settings (PNG only, no stdio, our size cap) ours.
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#define STBI_MAX_DIMENSIONS (1 << 16)
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

// (No STBI_WRITE_NO_STDIO: this stb version compiles the HDR writer only
// with stdio enabled.)
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace shadelab {
namespace {

constexpr std::uint64_t kMaxReadBytes = 1ull << 30;  // 1 GiB, as Limits::max_file_bytes
constexpr std::uint64_t kMaxPixels = 1ull << 28;     // 16384 x 16384, as Limits::max_image_side

std::string errno_text(int err) { return std::strerror(err); }

// Lower-case extension including the dot ("" if none), of the file name only.
std::string extension_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_buffer(const std::string& path, int width, int height, std::size_t size) {
  if (width <= 0 || height <= 0 ||
      static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) > kMaxPixels)
    throw OutputError(path + ": cannot write a " + std::to_string(width) + "x" + std::to_string(height) + " image");
  if (size != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw OutputError(path + ": image buffer has " + std::to_string(size) + " pixels, expected " +
                      std::to_string(width) + "x" + std::to_string(height));
}

// stb writers hand us the encoded file in pieces; collect them in memory so the
// file itself is written once, atomically.
void append_to_vector(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0xFFFFFFFFu) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return crc;
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

std::uint32_t get_u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) | b[at + 3];
}

void write_png(const std::string& path, int width, int height, int channels, const std::vector<unsigned char>& pixels) {
  std::vector<unsigned char> encoded;
  if (!stbi_write_png_to_func(append_to_vector, &encoded, width, height, channels, pixels.data(), width * channels))
    throw OutputError(path + ": PNG encoding failed");
  write_file_atomic(path, encoded.data(), encoded.size());
}

// PFM is little-endian here (scale -1.0) on every host: bytes are assembled
// explicitly instead of dumping host floats.
void put_f32_le(std::string& out, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xFFu));
}

// PFM rows go bottom-to-top: the first stored row is the bottom image row.
template <typename PutPixel>
void write_pfm(const std::string& path, const char* magic, int width, int height, int channels, PutPixel put_pixel) {
  std::string out = std::string(magic) + "\n" + std::to_string(width) + " " + std::to_string(height) + "\n-1.0\n";
  const std::size_t header = out.size();
  out.reserve(header + static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels * 4);
  for (int y = height - 1; y >= 0; --y)
    for (int x = 0; x < width; ++x) put_pixel(out, static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x);
  write_file_atomic(path, out.data(), out.size());
}

void write_hdr(const std::string& path, int width, int height, const std::vector<glm::vec3>& rgb) {
  // RGBE cannot hold negatives or NaN; stb would encode garbage for them.
  std::vector<float> flat(rgb.size() * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = rgb[i][c];
      flat[i * 3 + c] = v > 0.0f ? std::min(v, std::numeric_limits<float>::max()) : 0.0f;
    }
  std::vector<unsigned char> encoded;
  if (!stbi_write_hdr_to_func(append_to_vector, &encoded, width, height, 3, flat.data()))
    throw OutputError(path + ": HDR encoding failed");
  write_file_atomic(path, encoded.data(), encoded.size());
}

// ---- reading ---------------------------------------------------------------

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

// The file's bytes, or only its first `prefix` bytes when given.
std::vector<unsigned char> read_whole_file(const std::string& path, std::size_t prefix = 0) {
  // O_NONBLOCK so that opening a FIFO cannot hang before fstat rejects it.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) throw InputError(path, 0, errno_text(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw InputError(path, 0, errno_text(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(path, 0, "not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxReadBytes)
    throw InputError(path, 0, "file is " + std::to_string(st.st_size) + " bytes, over the 1 GiB limit");

  std::vector<unsigned char> data(static_cast<std::size_t>(st.st_size));
  if (prefix) data.resize(std::min(data.size(), prefix));
  std::size_t got = 0;
  for (;;) {
    if (got == data.size()) {
      if (prefix) break;
      // The file may have grown since fstat; keep reading, up to the cap.
      if (data.size() > kMaxReadBytes) throw InputError(path, 0, "file is over the 1 GiB limit");
      data.resize(data.size() + 65536);
    }
    const ssize_t n = ::read(fd.get(), data.data() + got, data.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, errno_text(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  data.resize(got);
  return data;
}

// The declared size and sample layout of a PNG, from its header: `bytes` may
// be only the start of the file.
ImageInfo png_info(const std::string& path, const unsigned char* bytes, std::size_t size) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(path, 0, "file too large for the PNG decoder");
  const int len = static_cast<int>(size);
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, len, &w, &h, &comp))
    throw InputError(path, 0, std::string("not a readable PNG (") + stbi_failure_reason() + ")");
  if (w <= 0 || h <= 0 || static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > kMaxPixels)
    throw InputError(path, 0, "PNG is " + std::to_string(w) + "x" + std::to_string(h) + ", over the " +
                                  std::to_string(kMaxPixels) + " pixel limit");
  ImageInfo info;
  info.width = w, info.height = h, info.channels = comp;
  info.bytes_per_sample = stbi_is_16_bit_from_memory(bytes, len) != 0 ? 2 : 1;  // 16-bit PNGs keep their precision
  return info;
}

PackedImage read_png(const std::string& path, const std::vector<unsigned char>& file) {
  // The declared size is checked before decoding, so a tiny file cannot ask
  // for a huge allocation; the caller may check it against a memory limit
  // first (read_image_info).
  PackedImage img;
  img.info = png_info(path, file.data(), file.size());
  const auto* bytes = file.data();
  const int len = static_cast<int>(file.size());
  int w = 0, h = 0, comp = 0;
  // stb's buffer is only touched as data arrives: a 121-byte PNG whose header
  // claims 16000x16000 fails here without filling gigabytes.
  const bool wide = img.info.bytes_per_sample == 2;
  void* raw = wide ? static_cast<void*>(stbi_load_16_from_memory(bytes, len, &w, &h, &comp, 0))
                   : static_cast<void*>(stbi_load_from_memory(bytes, len, &w, &h, &comp, 0));
  if (!raw) throw InputError(path, 0, std::string("PNG decoding failed (") + stbi_failure_reason() + ")");
  img.samples = std::shared_ptr<const void>(raw, [](const void* p) { stbi_image_free(const_cast<void*>(p)); });
  img.info.width = w, img.info.height = h, img.info.channels = comp;
  return img;
}

// Strict PFM header tokenizer: tokens separated by whitespace, each short.
class PfmHeader {
 public:
  PfmHeader(const std::string& path, const std::vector<unsigned char>& file) : path_(path), file_(file) {}

  std::string token(const char* what) {
    while (pos_ < file_.size() && is_space(file_[pos_])) ++pos_;
    std::string t;
    while (pos_ < file_.size() && !is_space(file_[pos_])) {
      if (t.size() >= 32) fail(std::string("PFM header: ") + what + " is too long");
      t.push_back(static_cast<char>(file_[pos_++]));
    }
    if (t.empty()) fail(std::string("PFM header: missing ") + what);
    return t;
  }

  std::uint64_t size_value(const char* what) {
    const std::string t = token(what);
    std::uint64_t v = 0;
    for (char c : t) {
      if (c < '0' || c > '9') fail(std::string("PFM header: ") + what + " '" + t + "' is not a positive integer");
      v = v * 10 + static_cast<std::uint64_t>(c - '0');
      if (v > (1ull << 40)) fail(std::string("PFM header: ") + what + " " + t + " is too large");
    }
    if (v == 0) fail(std::string("PFM header: ") + what + " is 0");
    return v;
  }

  double scale_value() {
    const std::string t = token("scale");
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v))
      fail("PFM header: scale '" + t + "' is not a number");
    if (v == 0.0) fail("PFM header: scale is 0");
    return v;
  }

  // Exactly one whitespace byte separates the header from the samples.
  std::size_t payload_offset() {
    if (pos_ >= file_.size() || !is_space(file_[pos_])) fail("PFM header: no whitespace after the scale");
    return pos_ + 1;
  }

  [[noreturn]] void fail(const std::string& why) const { throw InputError(path_, 0, why); }

 private:
  static bool is_space(unsigned char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
  const std::string& path_;
  const std::vector<unsigned char>& file_;
  std::size_t pos_ = 0;
};

// The PFM header of `file` (which may be only its start): size and channels;
// *payload the offset of the samples.
ImageInfo pfm_info(const std::string& path, const std::vector<unsigned char>& file, bool* little, std::size_t* payload) {
  PfmHeader header(path, file);
  const std::string magic = header.token("magic");
  if (magic != "PF" && magic != "Pf") header.fail("not a PFM file (expected 'PF' or 'Pf')");
  const std::uint64_t w = header.size_value("width");
  const std::uint64_t h = header.size_value("height");
  if (w > kMaxPixels || h > kMaxPixels || w * h > kMaxPixels)  // each <= 2^40 from the parser: no overflow
    header.fail("PFM is " + std::to_string(w) + "x" + std::to_string(h) + ", over the " + std::to_string(kMaxPixels) +
                " pixel limit");
  *little = header.scale_value() < 0.0;  // the sign of the scale is the byte order
  *payload = header.payload_offset();
  ImageInfo info;
  info.width = static_cast<int>(w), info.height = static_cast<int>(h);
  info.channels = magic == "PF" ? 3 : 1;
  info.bytes_per_sample = 4;
  return info;
}

PackedImage read_pfm(const std::string& path, const std::vector<unsigned char>& file) {
  bool little = true;
  std::size_t offset = 0;
  PackedImage img;
  img.info = pfm_info(path, file, &little, &offset);
  const std::uint64_t expected = img.info.decoded_bytes();
  const std::uint64_t actual = file.size() - offset;
  if (actual != expected)
    throw InputError(path, 0, "PFM payload is " + std::to_string(actual) + " bytes, expected " + std::to_string(expected));
  const std::size_t w = static_cast<std::size_t>(img.info.width), h = static_cast<std::size_t>(img.info.height);
  const std::size_t channels = static_cast<std::size_t>(img.info.channels);
  std::shared_ptr<float[]> out(new float[w * h * channels]);
  const unsigned char* p = file.data() + offset;
  const auto next = [&]() {
    std::uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits |= static_cast<std::uint32_t>(p[little ? i : 3 - i]) << (8 * i);
    p += 4;
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;  // NaN / Inf are kept: the diff scores them as maximal error
  };
  for (std::size_t y = h; y-- > 0;)  // stored bottom row first
    for (std::size_t k = 0; k < w * channels; ++k) out[y * w * channels + k] = next();
  img.samples = std::shared_ptr<const void>(out, out.get());
  return img;
}

// ---- atomic write ------------------------------------------------------------

[[noreturn]] void fail_write(const std::string& path, const std::string& what, int err) {
  throw OutputError(path + ": " + what + " (" + errno_text(err) + ")");
}

// Creates ".name.XXXXXX" next to the target. Not mkstemp: that creates the
// file 0600, and restoring the usual 0666 & ~umask would need umask(), which
// is process-wide and racy. open(O_EXCL, 0666) lets the kernel apply it.
int create_temp(const std::string& path, const std::string& dir, const std::string& base, std::string& temp) {
  static thread_local std::mt19937_64 rng{std::random_device{}() ^ static_cast<std::uint64_t>(::getpid())};
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string suffix(6, 'x');
    for (char& c : suffix) c = kAlphabet[rng() % (sizeof kAlphabet - 1)];
    temp = dir + "/." + base + "." + suffix;
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) fail_write(path, "cannot create a temporary file in '" + dir + "'", errno);
  }
  fail_write(path, "cannot create a temporary file in '" + dir + "'", EEXIST);
}

}  // namespace

std::uint8_t to_byte(float v) {
  // Written so that NaN fails the first test and maps to 0.
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.0f));
}

std::vector<std::uint8_t> encode_png(int width, int height, const std::vector<glm::vec3>& rgb) {
  check_buffer("PNG", width, height, rgb.size());
  std::vector<unsigned char> bytes(rgb.size() * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i)
    for (int c = 0; c < 3; ++c) bytes[i * 3 + c] = to_byte(rgb[i][c]);
  std::vector<std::uint8_t> encoded;
  if (!stbi_write_png_to_func(append_to_vector, &encoded, width, height, 3, bytes.data(), width * 3))
    throw OutputError("PNG encoding failed");
  return encoded;
}

std::vector<std::uint8_t> encode_png(const Image& image, const std::vector<std::pair<std::string, std::string>>& text_chunks) {
  std::vector<std::uint8_t> png = encode_png(image.width, image.height, image.rgb);
  if (text_chunks.empty()) return png;
  std::vector<std::uint8_t> chunks;
  for (const auto& [key, value] : text_chunks) {
    std::vector<std::uint8_t> body = {'t', 'E', 'X', 't'};
    const std::string k = key.substr(0, 79);
    body.insert(body.end(), k.begin(), k.end());
    body.push_back(0);
    for (char c : value) body.push_back(static_cast<std::uint8_t>(c));
    put_u32(chunks, static_cast<std::uint32_t>(body.size() - 4));
    chunks.insert(chunks.end(), body.begin(), body.end());
    put_u32(chunks, crc32(body.data(), body.size()) ^ 0xFFFFFFFFu);
  }
  constexpr std::size_t kAfterIhdr = 8 + 4 + 4 + 13 + 4;
  png.insert(png.begin() + kAfterIhdr, chunks.begin(), chunks.end());
  return png;
}

std::vector<std::pair<std::string, std::string>> png_text_chunks(const std::vector<std::uint8_t>& png) {
  std::vector<std::pair<std::string, std::string>> out;
  static constexpr std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (png.size() < 8 || !std::equal(kSig, kSig + 8, png.begin())) return out;
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const std::uint32_t len = get_u32(png, at);
    if (at + 12 + len > png.size()) break;
    const std::string type(png.begin() + std::ptrdiff_t(at + 4), png.begin() + std::ptrdiff_t(at + 8));
    if (type == "tEXt") {
      const auto b = png.begin() + std::ptrdiff_t(at + 8), e = b + len;
      const auto nul = std::find(b, e, std::uint8_t(0));
      out.emplace_back(std::string(b, nul), nul == e ? std::string() : std::string(nul + 1, e));
    }
    if (type == "IEND") break;
    at += 12 + len;
  }
  return out;
}

void write_color(const std::string& path, int width, int height, const std::vector<glm::vec3>& rgb) {
  const std::string ext = extension_of(path);
  if (ext != ".png" && ext != ".pfm" && ext != ".hdr")
    throw OutputError(path + ": unsupported image type '" + ext + "' (supported: .png, .pfm, .hdr)");
  check_buffer(path, width, height, rgb.size());
  if (ext == ".png") {
    const std::vector<std::uint8_t> encoded = encode_png(width, height, rgb);
    write_file_atomic(path, encoded.data(), encoded.size());
  } else if (ext == ".pfm") {
    write_pfm(path, "PF", width, height, 3, [&](std::string& out, std::size_t i) {
      put_f32_le(out, rgb[i].r);
      put_f32_le(out, rgb[i].g);
      put_f32_le(out, rgb[i].b);
    });
  } else {
    write_hdr(path, width, height, rgb);
  }
}

void write_depth_pfm(const std::string& path, const Frame& frame) {
  check_buffer(path, frame.width, frame.height, frame.depth.size());
  write_pfm(path, "Pf", frame.width, frame.height, 1,
            [&](std::string& out, std::size_t i) { put_f32_le(out, frame.depth[i]); });
}

void write_png_rgba_coverage(const std::string& path, const Frame& frame) {
  check_buffer(path, frame.width, frame.height, frame.color.size());
  std::vector<unsigned char> bytes(frame.color.size() * 4);
  for (std::size_t i = 0; i < frame.color.size(); ++i) {
    for (int c = 0; c < 3; ++c) bytes[i * 4 + c] = to_byte(frame.color[i][c]);
    bytes[i * 4 + 3] = frame.coverage[i] ? 255 : 0;
  }
  write_png(path, frame.width, frame.height, 4, bytes);
}

void write_coverage_png(const std::string& path, const Frame& frame) {
  check_buffer(path, frame.width, frame.height, frame.coverage.size());
  std::vector<unsigned char> bytes(frame.coverage.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = frame.coverage[i] ? 255 : 0;
  write_png(path, frame.width, frame.height, 1, bytes);
}

void write_primitive_npy(const std::string& path, const Frame& frame) {
  check_buffer(path, frame.width, frame.height, frame.primitive.size());
  std::string header = "{'descr': '<u4', 'fortran_order': False, 'shape': (" + std::to_string(frame.height) + ", " +
                       std::to_string(frame.width) + "), }";
  // magic (6) + version (2) + header length (2) + header, padded with
  // spaces and a newline to a multiple of 64 bytes (the format's alignment)
  const std::size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
  header.append(total - 10 - header.size() - 1, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xFFu));
  out.push_back(static_cast<char>(header.size() >> 8));
  out += header;
  out.reserve(out.size() + frame.primitive.size() * 4);
  for (std::uint32_t id : frame.primitive)
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((id >> (8 * i)) & 0xFFu));
  write_file_atomic(path, out.data(), out.size());
}

void write_normal_pfm(const std::string& path, const Frame& frame) {
  check_buffer(path, frame.width, frame.height, frame.normal.size());
  write_pfm(path, "PF", frame.width, frame.height, 3, [&](std::string& out, std::size_t i) {
    for (int c = 0; c < 3; ++c) put_f32_le(out, frame.normal[i][c]);
  });
}

PackedImage read_packed_image(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext != ".png" && ext != ".pfm")
    throw InputError(path, 0, "unsupported image type '" + ext + "' (supported: .png, .pfm)");
  const std::vector<unsigned char> file = read_whole_file(path);
  return ext == ".png" ? read_png(path, file) : read_pfm(path, file);
}

ImageInfo read_image_info(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext != ".png" && ext != ".pfm")
    throw InputError(path, 0, "unsupported image type '" + ext + "' (supported: .png, .pfm)");
  // Headers are short: the PNG IHDR ends at byte 33, a PFM header within a
  // hundred bytes or its tokens are too long anyway.
  const std::vector<unsigned char> head = read_whole_file(path, 4096);
  if (ext == ".png") return png_info(path, head.data(), head.size());
  bool little = true;
  std::size_t offset = 0;
  return pfm_info(path, head, &little, &offset);
}

Image unpack_image(const PackedImage& packed) {
  Image img;
  img.width = packed.info.width;
  img.height = packed.info.height;
  const std::size_t n = static_cast<std::size_t>(packed.info.pixels());
  img.rgb.resize(n);
  img.has_alpha = packed.has_alpha();
  if (img.has_alpha) img.alpha_mask.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    img.rgb[i] = packed.rgb(i);
    if (img.has_alpha) img.alpha_mask[i] = packed.covered(i) ? 1 : 0;
  }
  return img;
}

Image read_image(const std::string& path) { return unpack_image(read_packed_image(path)); }

void write_file_atomic(const std::string& path, const void* bytes, std::size_t size) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  struct stat st {};
  if (base.empty() || (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)))
    throw OutputError(path + ": is a directory");

  // Writes everything to fd, then fsyncs (before the rename: otherwise a
  // crash can leave the new name pointing at an empty file on some file
  // systems). Returns 0 or the errno of what failed, with *what set.
  const auto fill = [&](int fd, const char** what) -> int {
    const auto* p = static_cast<const unsigned char*>(bytes);
    std::size_t left = size;
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        *what = "cannot write";
        return errno;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0 && errno != EINVAL) {
      *what = "cannot sync";
      return errno;
    }
    return 0;
  };
  const auto move_into_place = [&](const std::string& temp) {
    if (::rename(temp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      ::unlink(temp.c_str());
      fail_write(path, "cannot replace the file", err);
    }
  };

  // First choice: an unnamed O_TMPFILE in the target's folder that only gets
  // a name once it is complete, so a kill at any point while writing,
  // SIGKILL included, leaves no file at all. A new target is that name
  // (linkat is atomic: nothing else is ever visible). An existing target
  // can only be replaced by rename, so the file is linked under a temporary
  // name first: a SIGKILL after that linkat and before the rename has taken
  // effect (replacing a large file, the rename itself takes milliseconds)
  // leaves that temporary name, holding the complete new file, beside the
  // untouched old one; no interface closes that window (linkat cannot
  // replace). Falls back to a named temporary file where the kernel or the
  // file system has no O_TMPFILE, or /proc is missing for linkat.
  {
    Fd fd(::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666));
    if (fd.get() >= 0) {
      const char* what = nullptr;
      if (const int err = fill(fd.get(), &what)) fail_write(path, what, err);  // ~Fd closes: the data vanishes
      const std::string proc = "/proc/self/fd/" + std::to_string(fd.get());
      if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) == 0) return;
      static thread_local std::mt19937_64 rng{std::random_device{}() ^ static_cast<std::uint64_t>(::getpid())};
      static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
      for (int attempt = 0; attempt < 100; ++attempt) {
        std::string temp = dir + "/." + base + ".";
        for (int i = 0; i < 6; ++i) temp += kAlphabet[rng() % (sizeof kAlphabet - 1)];
        if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, temp.c_str(), AT_SYMLINK_FOLLOW) == 0) {
          move_into_place(temp);
          return;
        }
        if (errno != EEXIST) break;  // no /proc, or links not allowed here: use the named way
      }
    } else if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL) {
      fail_write(path, "cannot create a temporary file in '" + dir + "'", errno);
    }
  }

  std::string temp;
  Fd fd(create_temp(path, dir, base, temp));
  const char* what = nullptr;
  if (const int err = fill(fd.get(), &what)) {
    ::close(fd.release());
    ::unlink(temp.c_str());
    fail_write(path, what, err);
  }
  if (::close(fd.release()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    fail_write(path, "cannot write", err);
  }
  move_into_place(temp);
}

}  // namespace shadelab
