#include "experiments/io/file_digest.hpp"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace mm::exp {

namespace {

// FNV-1a: not cryptographic, enough to tell a truncated or rewritten file
// from the one recorded; a few GB/s, so a map costs milliseconds.
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull, kFnvPrime = 0x100000001b3ull;

void fnv_add(std::uint64_t& h, const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= kFnvPrime;
  }
}

std::string digest_text(std::uint64_t bytes, std::uint64_t h) {
  char out[48];
  std::snprintf(out, sizeof out, "%llu:%016llx", static_cast<unsigned long long>(bytes), static_cast<unsigned long long>(h));
  return out;
}

}  // namespace

std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  std::uint64_t h = kFnvOffset, bytes = 0;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    fnv_add(h, buf.data(), n);
    bytes += n;
  }
  if (in.bad()) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  return digest_text(bytes, h);
}

std::string text_digest(const std::string& text) {
  std::uint64_t h = kFnvOffset;
  fnv_add(h, text.data(), text.size());
  return digest_text(text.size(), h);
}

}  // namespace mm::exp
