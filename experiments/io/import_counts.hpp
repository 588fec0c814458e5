#pragma once
// What an import's memory depends on that its manifest does not say: how many
// distinct pixels its samples see (the size of every pixel-domain vector) and
// whether its Q, U weights take few enough distinct pairs for P to table them
// (5 B a sample instead of 20), and how many runs of one pixel P will index.
// Without them `check` can only bound the pixels by min(samples, 12 nside²),
// count the weights dense and the runs at 2 B a sample: for the case-1
// export, 267 MiB against a measured 43. (A run takes the same figures from
// the problem it assembles instead.)
#include <cstddef>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

struct ImportCounts {
  std::size_t observed_pixels = 0;  // distinct pixel indices in [0, 12 nside²)
  bool weights_tabled = true;       // at most Pointing::kMaxWeightPairs (cos 2ψ, sin 2ψ) pairs
  // Maximal runs of one pixel index over the samples, which P indexes where
  // they are long enough (solver/pixel_runs.hpp); 0: not counted, and the
  // estimate takes their bound of 2 B a sample.
  std::size_t pixel_runs = 0;
};

// Reads the pixels (counting the distinct ones and the runs) and, for I Q U,
// the weights until their pairs overflow the table, in blocks of 65,536 rows:
// 8 to 32 B a sample read, a bitmap of 12 nside² bytes held. Indices outside
// the sky are skipped here; the run's own checks name them. Throws NpyError for an unreadable array.
ImportCounts count_import(const InputSpec& in);

}  // namespace mm::exp
