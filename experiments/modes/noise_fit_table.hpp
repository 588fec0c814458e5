#pragma once
// The noise model fitted to an export's data (`mapmaker fit-noise`), as a
// table of PSD parameters per stationary interval, and that table read back
// (input.noise_fit) so that N⁻¹ is built from the data rather than assumed
// (docs/experiments.md, "Noise from the data").
//
// Each interval is fitted by sim::fit_noise (a Whittle fit of σ², f_knee and
// α to the tapered first-difference periodogram, with Fisher errors) to the
// TOD, or to its residual d − P m against a first map m where the sky would
// otherwise dominate the periodogram. Flagged samples (pixel −1: a glitch or
// a cut is not noise) and, with a map, samples of a pixel it does not hold
// are filled by linear interpolation between their neighbours, so the
// interval stays contiguous. The filled samples lack the white noise, which
// the fit's σ² and f_knee are corrected for (by their share of the interval).
#include <cstddef>
#include <string>
#include <vector>

#include "experiments/spec/spec.hpp"
#include "sim/noise.hpp"

namespace mm::exp {

struct NoiseFitRequest {
  std::string dir;       // the export (holding manifest.yaml)
  std::string out;       // the table to write (TSV)
  std::string map;       // "" : fit the TOD itself; else a HEALPix FITS map (I or I, Q, U) to subtract
  double fmax_hz = 0;    // highest frequency fitted; 0: Nyquist
};

// Fits every interval of the export, logging progress, and writes the table.
// Returns the number of intervals fitted. Throws DataError (a bad map, an
// interval too short to fit) or SpecError (a bad export) naming the cause.
std::size_t write_noise_fit(const NoiseFitRequest& request);

// The table's columns, in order.
const std::vector<std::string>& noise_fit_columns();

// Reads a table written by write_noise_fit into in.noise_fit (the path),
// in.noise_fit_text and in.noise_models: one row per interval of the export
// `in` describes, in order, with the export's [begin, end). Throws SpecError
// naming `key` (the experiment's key that gave the path, in `file`) on a
// file that cannot be read, a bad cell, or rows that do not match the
// export's intervals.
void read_noise_fit(InputSpec& in, const std::string& path, const std::string& file, const std::string& key);

}  // namespace mm::exp
