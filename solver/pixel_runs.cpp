#include "solver/pixel_runs.hpp"

#include <algorithm>

#include "solver/check.hpp"

namespace mm {

std::size_t PixelRuns::count(std::span<const int32_t> pix) {
  std::size_t runs = pix.empty() ? 0 : 1;
  for (std::size_t t = 1; t < pix.size(); ++t) runs += pix[t] != pix[t - 1];
  return runs;
}

PixelRuns PixelRuns::of(std::span<const int32_t> pix) {
  PixelRuns r;
  const std::size_t runs = count(pix);
  if (!held(runs, pix.size())) return r;
  r.start_.reserve(runs + 1);
  r.pixel_.reserve(runs);
  for (std::size_t t = 0; t < pix.size(); ++t) {
    if (t > 0 && pix[t] == pix[t - 1]) continue;
    r.start_.push_back(static_cast<uint32_t>(t));
    r.pixel_.push_back(pix[t]);
  }
  r.start_.push_back(static_cast<uint32_t>(pix.size()));
  return r;
}

std::size_t PixelRuns::run_of(std::size_t t) const {
  MM_ASSERT(!empty() && t < start_.back(), "sample outside the runs");
  // The last start ≤ t.
  return static_cast<std::size_t>(std::upper_bound(start_.begin(), start_.end() - 1, t) - start_.begin()) - 1;
}

}  // namespace mm
