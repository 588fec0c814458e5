#pragma once
// Other ways the overlap-save product could lay out its transforms, timed
// against the one it uses (one r2c + c2r pair per block): several blocks in
// one batched plan, and two real blocks packed as the real and imaginary parts
// of one complex transform (valid because the Toeplitz spectrum is real).
#include <vector>

#include "bench/kernels.hpp"

namespace mm::bench {

// Rows "FFT layout" in ns per sample of one block of length L, the used
// layout's figure as their floor. batches: the howmany values to try.
std::vector<Row> fft_layout_rows(std::size_t L, const std::vector<int>& batches, const Settings& s);

}  // namespace mm::bench
