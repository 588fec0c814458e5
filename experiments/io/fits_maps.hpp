#pragma once
// HEALPix FITS output of full-sky maps (RING ordering, 64-bit floats): the
// inputs of figure 2 and the solved maps. Unobserved pixels (NaN) are written
// as HEALPix's UNSEEN value, so healpy's read_map and HEALPix tools mask them.
#include <span>
#include <string>
#include <vector>

#include "solver/pixel_domain.hpp"

namespace mm::exp {

struct FitsColumns {
  std::vector<const std::vector<double>*> maps;  // 1 (I) or 3 (I, Q, U), each 12 nside² values; any
                                                 // number with names
  std::string units;                             // TUNITn of every column, e.g. "K_CMB"
  std::string coordinates = "C";                 // COORDSYS: C (celestial), G, E
  // TTYPEn and TUNITn of each column (then `units` is unused); empty: HEALPix's
  // own names for 1 or 3 maps.
  std::vector<std::string> names{}, column_units{};
};

// Replaces path through a temporary beside it (output_files.hpp); throws
// OutputError naming the path and the reason if it cannot be written.
void write_healpix_fits(const std::string& path, const FitsColumns& columns);

// The solution x (this process's pixels) as full-sky maps, NaN outside the
// solved pixels, summed over the processes (each pixel once): the same maps on
// every process.  x: (n_pixels × n_stokes).
std::vector<std::vector<double>> full_sky_maps(const PixelDomain& domain, const std::vector<double>& x, int nside);
// The same for `width` values per pixel (values: n_pixels × width): width maps.
std::vector<std::vector<double>> full_sky_columns(const PixelDomain& domain, std::span<const double> values,
                                                  std::size_t width, int nside);

}  // namespace mm::exp
