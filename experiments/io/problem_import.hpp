#pragma once
// Reading a problem exported by `mapmaker export` (or written by another code
// in the same format, docs/data_format.md) instead of simulating it.
//
// read_manifest runs when the experiment is parsed (so `mapmaker check` sees
// a bad manifest): it checks every manifest key and every array's .npy header
// against the manifest and against each other, and throws a SpecError naming
// the manifest and the key (arrays.tod.shape: …). read_input_share runs when
// the run starts: each process reads only its intervals' sample ranges.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "experiments/run/problem.hpp"
#include "experiments/spec/spec.hpp"
#include "sim/cmb_sky.hpp"

namespace mm::exp {

// dir: the export directory (holding manifest.yaml). Every field of the result is filled.
InputSpec read_manifest(const std::string& dir);

// The samples of intervals [first, last) of the whole, as read from the files.
struct ImportedShare {
  std::vector<double> tod;   // (n_samples)
  TimeDomain td;             // its pointing built as the files were read; points into tod: keep the share alive
  std::vector<double> hits;  // (12 nside²) this share's samples per sky pixel, with count_hits; else empty
  std::size_t total_samples = 0, total_intervals = 0;
};

// This process's share (intervals balanced by samples, as for a simulation).
// Throws DataError on intervals that do not tile [0, n_samples), a pixel
// outside the map, a weight that is not finite, an I weight other than 1, a
// Q, U pair longer than 1, or N⁻¹ lags beyond an interval's length that are
// not zero.
// The result must not be moved (td points into it): hence the pointer.
// count_hits: also count the share's samples per sky pixel (a hit map) as the
// pixels are read, which are not kept.
std::unique_ptr<ImportedShare> read_input_share(const InputSpec& in, int rank, int size, bool count_hits = false);

// What the map error and the map plots need of the input sky (zeros when the
// export has none), read in blocks: the whole (12 nside² × n_stokes) array is
// never held (issue 17; docs/performance.md, "Memory").
struct InputSkyAtPixels {
  std::vector<double> at_pixels;  // (n_pixels × n_stokes) the sky at each solved pixel, the solution's layout
  std::vector<double> i;          // (12 nside²) the whole I map when asked for, else empty
};
// sky_pixels: (n_pixels) HEALPix indices, ascending (PixelDomain::sky_pixels).
// Throws DataError on a value that is not finite anywhere in the sky.
InputSkyAtPixels read_input_sky(const InputSpec& in, std::span<const int64_t> sky_pixels, bool whole_i);

}  // namespace mm::exp
