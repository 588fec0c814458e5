#include "experiments/io/npy_file.hpp"

#include <bit>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "experiments/io/input_file.hpp"

namespace mm::exp {

// The data are read and written as the machine's own bytes.
static_assert(std::endian::native == std::endian::little, "the .npy reader assumes a little-endian machine");

namespace {

constexpr char kMagic[] = "\x93NUMPY";  // 6 bytes, then major and minor version
constexpr std::size_t kMagicSize = 6;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw NpyError(path + ": " + what); }

// The value text after 'key': in the header dict, up to its end (a quoted
// string, True/False, or a parenthesised tuple). Empty if the key is absent.
std::string dict_value(const std::string& dict, const std::string& key) {
  for (const char q : {'\'', '"'}) {
    const std::string k = std::string(1, q) + key + std::string(1, q);
    auto at = dict.find(k);
    if (at == std::string::npos) continue;
    at = dict.find(':', at + k.size());
    if (at == std::string::npos) return "";
    ++at;
    while (at < dict.size() && dict[at] == ' ') ++at;
    if (at >= dict.size()) return "";
    const char c = dict[at];
    std::size_t end = std::string::npos;
    if (c == '\'' || c == '"') end = dict.find(c, at + 1);
    else if (c == '(') end = dict.find(')', at);
    else {
      end = dict.find_first_of(",}", at);
      if (end == std::string::npos) return "";
      std::string v = dict.substr(at, end - at);
      while (!v.empty() && v.back() == ' ') v.pop_back();
      return v;
    }
    if (end == std::string::npos) return "";
    return dict.substr(at, end - at + 1);
  }
  return "";
}

std::vector<std::size_t> parse_shape(const std::string& path, const std::string& text) {
  // "(n,)", "(n, m)", "()"
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') fail(path, "header shape " + text + " is not a tuple");
  std::vector<std::size_t> shape;
  std::size_t i = 1;
  while (i + 1 < text.size()) {
    while (i + 1 < text.size() && (text[i] == ' ' || text[i] == ',')) ++i;
    if (i + 1 >= text.size()) break;
    if (!std::isdigit(static_cast<unsigned char>(text[i])))
      fail(path, "header shape " + text + " is not a tuple of sizes");
    std::size_t v = 0;
    while (i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      const auto d = static_cast<std::size_t>(text[i++] - '0');
      if (v > (SIZE_MAX - d) / 10) fail(path, "header shape " + text + " has a size beyond 2^64: a damaged file?");
      v = 10 * v + d;
    }
    shape.push_back(v);
  }
  return shape;
}

NpyType parse_descr(const std::string& path, const std::string& quoted) {
  const std::string d = quoted.size() >= 2 ? quoted.substr(1, quoted.size() - 2) : quoted;
  if (d == "<f8") return NpyType::f8;
  if (d == "<i8") return NpyType::i8;
  if (d == "<i4") return NpyType::i4;
  if (!d.empty() && d[0] == '>')
    fail(path, "dtype '" + d + "' is big-endian; only little-endian '<f8', '<i8', '<i4' are read (numpy: a.astype('<f8'))");
  fail(path, "unsupported dtype '" + d + "'; expected '<f8', '<i8' or '<i4'");
}

template <class T>
void write_any(const std::string& path, std::span<const T> values, const std::vector<std::size_t>& shape,
               NpyType type) {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  if (n != values.size())
    throw NpyError(path + ": " + std::to_string(values.size()) + " values for a shape of " + std::to_string(n));
  NpyHeader h;
  h.shape = shape;
  std::string dict = "{'descr': '" + to_descr(type) + "', 'fortran_order': False, 'shape': " + h.shape_text() + ", }";
  // magic (6) + version (2) + length (2) + dict + padding + '\n', a multiple of 64
  // so that the data are aligned (NumPy's own rule since 1.x).
  const std::size_t unpadded = kMagicSize + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw NpyError(path + ": cannot be written");
  const auto len = static_cast<uint16_t>(dict.size());
  const char version[2] = {1, 0};
  const char len_le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  out.write(kMagic, kMagicSize);
  out.write(version, 2);
  out.write(len_le, 2);
  out.write(dict.data(), static_cast<std::streamsize>(dict.size()));
  out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(T)));
  if (!out) throw NpyError(path + ": write failed");
}

// Raw bytes of rows [b, e).
// Reads rows [b, e) of the array straight into dst, which has room for them:
// no staging buffer, so an import holds each array once (docs/performance.md).
// Returns the number of items read.
std::size_t read_rows_into(const std::string& path, const NpyHeader& h, std::size_t b, std::size_t e, void* dst) {
  const std::size_t rows = h.shape.empty() ? 1 : h.shape[0];
  if (b > e || e > rows)
    throw NpyError(path + ": rows [" + std::to_string(b) + ", " + std::to_string(e) + ") outside the " +
                   std::to_string(rows) + " of shape " + h.shape_text());
  const std::size_t row_bytes = h.row_size() * item_size(h.type);
  const std::size_t bytes = (e - b) * row_bytes;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_offset + b * row_bytes));
  if (bytes > 0) in.read(static_cast<char*>(dst), static_cast<std::streamsize>(bytes));
  if (!in) throw NpyError(path + ": read failed");
  return (e - b) * h.row_size();
}

// The number of items in rows [b, e) (checked again by read_rows_into).
std::size_t items_in(const NpyHeader& h, std::size_t b, std::size_t e) { return e > b ? (e - b) * h.row_size() : 0; }

}  // namespace

std::string to_descr(NpyType t) {
  switch (t) {
    case NpyType::f8: return "<f8";
    case NpyType::i8: return "<i8";
    case NpyType::i4: return "<i4";
  }
  return "?";
}

std::size_t item_size(NpyType t) { return t == NpyType::i4 ? 4 : 8; }

std::size_t NpyHeader::size() const {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

std::size_t NpyHeader::row_size() const {
  std::size_t n = 1;
  for (std::size_t i = 1; i < shape.size(); ++i) n *= shape[i];
  return n;
}

std::string NpyHeader::shape_text() const {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

NpyHeader read_npy_header(const std::string& path) {
  if (const std::string why = input_file_problem(path); !why.empty()) fail(path, why);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  // A read that fails for the device (EIO) is said as such, not as a file
  // that is no .npy (issue 31): errno is set by the read that failed.
  auto read_or_fail = [&](char* dst, std::size_t bytes, const char* what) {
    errno = 0;
    in.read(dst, static_cast<std::streamsize>(bytes));
    if (!in && errno != 0 && errno != EINTR) fail(path, std::string("cannot be read (") + what + "): " + std::strerror(errno));
    return static_cast<bool>(in);
  };
  char pre[kMagicSize + 2];
  if (!read_or_fail(pre, sizeof pre, "its magic") || std::memcmp(pre, kMagic, kMagicSize) != 0)
    fail(path, "not a .npy file (no \\x93NUMPY magic)");
  const int major = static_cast<unsigned char>(pre[kMagicSize]);
  std::size_t header_len = 0, len_bytes = 0;
  if (major == 1) len_bytes = 2;
  else if (major == 2 || major == 3) len_bytes = 4;
  else fail(path, "unsupported .npy format version " + std::to_string(major) + ".x (expected 1, 2 or 3)");
  unsigned char len[4] = {0, 0, 0, 0};
  if (!read_or_fail(reinterpret_cast<char*>(len), len_bytes, "its header length")) fail(path, "truncated header");
  for (std::size_t i = len_bytes; i-- > 0;) header_len = (header_len << 8) | len[i];
  // numpy writes a few hundred bytes; a length past kMaxHeader is a damaged
  // file, refused before a buffer of that size is asked for (a 4 GiB length
  // was a bare std::bad_alloc).
  constexpr std::size_t kMaxHeader = std::size_t{1} << 20;
  if (header_len > kMaxHeader)
    fail(path, "header length " + std::to_string(header_len) + " bytes: more than any .npy header (at most " +
                   std::to_string(kMaxHeader) + " here): a damaged file?");
  std::string dict(header_len, '\0');
  if (!read_or_fail(dict.data(), header_len, "its header")) fail(path, "truncated header");

  NpyHeader h;
  const std::string descr = dict_value(dict, "descr"), fortran = dict_value(dict, "fortran_order"),
                    shape = dict_value(dict, "shape");
  if (descr.empty() || fortran.empty() || shape.empty())
    fail(path, "header lacks 'descr', 'fortran_order' or 'shape': " + dict);
  h.type = parse_descr(path, descr);
  if (fortran == "True") fail(path, "fortran_order is True; only C order is read (numpy: np.ascontiguousarray)");
  if (fortran != "False") fail(path, "fortran_order is " + fortran + ", expected True or False");
  h.shape = parse_shape(path, shape);
  h.data_offset = kMagicSize + 2 + len_bytes + header_len;
  // The bytes the shape needs, without wrapping: a shape whose product passes
  // 2⁶⁴ would otherwise seem to fit a small file.
  std::size_t want = item_size(h.type);
  bool wraps = false;
  for (const std::size_t d : h.shape) wraps = wraps || __builtin_mul_overflow(want, d, &want);
  if (wraps || __builtin_add_overflow(want, h.data_offset, &want))
    fail(path, "header shape " + h.shape_text() + " needs more than 2^64 bytes: a damaged file?");
  const auto have = static_cast<std::size_t>(std::filesystem::file_size(path));
  if (have < want)
    fail(path, "holds " + std::to_string(have) + " bytes, the " + to_descr(h.type) + " array of shape " +
                   h.shape_text() + " needs " + std::to_string(want));
  return h;
}

std::vector<double> read_npy_f8(const std::string& path, const NpyHeader& h, std::size_t row_begin,
                                std::size_t row_end) {
  if (h.type != NpyType::f8) fail(path, "dtype '" + to_descr(h.type) + "', expected '<f8'");
  std::vector<double> v(items_in(h, row_begin, row_end));
  read_rows_into(path, h, row_begin, row_end, v.data());
  return v;
}

std::vector<int64_t> read_npy_int(const std::string& path, const NpyHeader& h, std::size_t row_begin,
                                  std::size_t row_end) {
  if (h.type == NpyType::f8) fail(path, "dtype '<f8', expected '<i8' or '<i4'");
  std::vector<int64_t> v(items_in(h, row_begin, row_end));
  if (h.type == NpyType::i8) {
    read_rows_into(path, h, row_begin, row_end, v.data());
  } else {
    std::vector<int32_t> narrow(v.size());
    read_rows_into(path, h, row_begin, row_end, narrow.data());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = narrow[i];
  }
  return v;
}

void write_npy(const std::string& path, std::span<const double> values, const std::vector<std::size_t>& shape) {
  write_any(path, values, shape, NpyType::f8);
}
void write_npy(const std::string& path, std::span<const int64_t> values, const std::vector<std::size_t>& shape) {
  write_any(path, values, shape, NpyType::i8);
}
void write_npy(const std::string& path, std::span<const int32_t> values, const std::vector<std::size_t>& shape) {
  write_any(path, values, shape, NpyType::i4);
}

}  // namespace mm::exp
