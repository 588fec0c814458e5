#include "sim/scan.hpp"

#include <stdexcept>
#include <string>

namespace mm::sim {

SampleBlocks::SampleBlocks(const SampleSink& sink) : sink_(sink) {
  pixels_.reserve(kSamples);
  psi_.reserve(kSamples);
}

void SampleBlocks::flush() {
  if (pixels_.empty()) return;
  sink_(pixels_, psi_);
  handed_ += pixels_.size();
  pixels_.clear();
  psi_.clear();
}

std::size_t SampleBlocks::finish() {
  flush();
  return handed_;
}

SampleSink append_to(Scan& scan) {
  return [&scan](std::span<const int64_t> pixels, std::span<const double> psi) {
    scan.pixels.insert(scan.pixels.end(), pixels.begin(), pixels.end());
    scan.psi_rad.insert(scan.psi_rad.end(), psi.begin(), psi.end());
  };
}

Scan slice_intervals(const Scan& scan, std::size_t first, std::size_t last) {
  if (first > last || last > scan.n_intervals())
    throw std::invalid_argument("slice_intervals: [" + std::to_string(first) + ", " + std::to_string(last) +
                                ") is not a range of the " + std::to_string(scan.n_intervals()) + " intervals");
  Scan out;
  out.nside = scan.nside;
  out.first_interval = scan.first_interval + first;
  const std::size_t b = scan.interval_begin[first], e = scan.interval_begin[last];
  out.pixels.assign(scan.pixels.begin() + static_cast<long>(b), scan.pixels.begin() + static_cast<long>(e));
  out.psi_rad.assign(scan.psi_rad.begin() + static_cast<long>(b), scan.psi_rad.begin() + static_cast<long>(e));
  for (std::size_t j = first; j <= last; ++j) out.interval_begin.push_back(scan.interval_begin[j] - b);
  return out;
}

std::vector<std::size_t> split_intervals(const std::vector<std::size_t>& interval_begin, int parts) {
  if (parts < 1) throw std::invalid_argument("split_intervals: parts must be >= 1");
  const std::size_t k = interval_begin.size() - 1;
  const double total = static_cast<double>(interval_begin.back());
  std::vector<std::size_t> bounds{0};
  std::size_t j = 0;
  for (int r = 1; r < parts; ++r) {
    // The first interval boundary at or past the r-th share of the samples.
    const double target = total * r / parts;
    while (j < k && static_cast<double>(interval_begin[j]) < target) ++j;
    // Take the nearer of the boundaries around the target.
    if (j > bounds.back() && j > 0 &&
        target - static_cast<double>(interval_begin[j - 1]) < static_cast<double>(interval_begin[j]) - target)
      --j;
    bounds.push_back(std::max(j, bounds.back()));
  }
  bounds.push_back(k);
  return bounds;
}

}  // namespace mm::sim
