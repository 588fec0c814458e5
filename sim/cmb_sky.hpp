#pragma once
// Gaussian CMB skies (I, Q, U) from a C_ℓ table, smoothed by a Gaussian beam:
// the equivalent of HEALPix's synfast, through HEALPix C++.
#include <cstdint>
#include <string>
#include <vector>

namespace mm::sim {

// C_ℓ in K² for ℓ = 0 … lmax (TT, EE, BB, TE); C_0 = C_1 = 0.
struct PowerSpectra {
  std::vector<double> tt, ee, bb, te;
  int lmax() const { return static_cast<int>(tt.size()) - 1; }
};

// Reads a CAMB table "L TT EE BB TE" of D_ℓ = ℓ(ℓ+1) C_ℓ / 2π in μK² (the format
// of data/FFP10_wdipole_lensedCls.dat) up to lmax; drops the monopole and dipole.
PowerSpectra read_camb_spectra(const std::string& path, int lmax);

struct SkyParams {
  std::string cl_file;        // CAMB D_ℓ table
  int nside = 512;            // resolution of the simulated sky
  int lmax = 0;               // 0: 2·nside
  double fwhm_arcmin = 10.0;  // Gaussian beam FWHM
  uint64_t seed = 1;
};

// Maps in RING ordering, K_CMB.
struct SkyMaps {
  int nside = 0;
  std::vector<double> i, q, u;
};

SkyMaps simulate_cmb(const SkyParams& params);
// The same sky at map_nside ≤ params.nside, each map degraded as soon as it
// is synthesised (I from the T a_lm, then Q and U from E and B), so that at
// most two full-resolution maps and the a_lm they come from are held at once
// (the quickstart's sky, nside 512 to 256: a 124 MiB resident peak, process
// included, where synthesising all three maps and then degrading them
// peaked at 162). Bit for bit degrade(simulate_cmb(params), map_nside).
SkyMaps simulate_cmb(const SkyParams& params, int map_nside);
// Averages the sky down to a coarser nside (each coarse pixel the mean of its
// sub-pixels); the same nside returns a copy.
SkyMaps degrade(const SkyMaps& sky, int nside);

}  // namespace mm::sim
