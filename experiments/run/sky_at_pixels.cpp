#include "experiments/run/sky_at_pixels.hpp"

#include <algorithm>

#include "solver/check.hpp"

namespace mm::exp {

namespace {

void read_maps(const sim::SkyMaps& maps, std::span<const int64_t> pixels, std::size_t n_stokes, double* out) {
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const auto s = static_cast<std::size_t>(pixels[k]);
    MM_ASSERT(s < maps.i.size(), "pixel outside the sky maps");
    out[k * n_stokes] = maps.i[s];
    if (n_stokes == 3) {
      out[k * 3 + 1] = maps.q[s];
      out[k * 3 + 2] = maps.u[s];
    }
  }
}

}  // namespace

std::vector<double> sky_at_pixels(const sim::SkyMaps& maps, SkyHolders holders, std::span<const int64_t> pixels,
                                  int n_stokes, const Communicator& comm) {
  const auto ns = static_cast<std::size_t>(n_stokes);
  std::vector<double> out(pixels.size() * ns);
  if (holders == SkyHolders::every_process || comm.size() == 1) {
    read_maps(maps, pixels, ns, out.data());
    return out;
  }
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  const bool first = comm.rank() == 0;
  std::vector<int64_t> asked;
  std::vector<double> answer;
  for (int q = 0; q < comm.size(); ++q) {
    const bool mine = comm.rank() == q;
    int64_t count = mine ? static_cast<int64_t>(pixels.size()) : 0;
    comm.broadcast(std::span<int64_t>(&count, 1), q);
    const auto n = static_cast<std::size_t>(count);
    if (q == 0) {  // process 0 reads its own
      if (first) read_maps(maps, pixels, ns, out.data());
      continue;
    }
    for (std::size_t b = 0; b < n; b += kChunk) {
      const std::size_t m = std::min(kChunk, n - b);
      asked.resize(m);
      answer.resize(m * ns);
      if (mine) std::copy_n(pixels.begin() + static_cast<std::ptrdiff_t>(b), m, asked.begin());
      comm.broadcast(std::span<int64_t>(asked), q);
      if (first) read_maps(maps, asked, ns, answer.data());
      comm.broadcast(std::span<double>(answer), 0);
      if (mine) std::copy(answer.begin(), answer.end(), out.begin() + static_cast<std::ptrdiff_t>(b * ns));
    }
  }
  return out;
}

}  // namespace mm::exp
