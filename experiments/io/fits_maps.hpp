#pragma once
// HEALPix FITS output of full-sky maps (RING ordering, 64-bit floats): the
// inputs of figure 2 and the solved maps with their products. Unobserved
// pixels (NaN) are written as HEALPix's UNSEEN value, so healpy's read_map and
// HEALPix tools mask them. The file is written chunk by chunk in pixel order
// (HealpixFitsWriter), so a solved map goes out without a full-sky copy of it
// (issue 32: writing the maps adds a few MiB to a run's peak, not columns ×
// 12 nside² doubles).
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "solver/pixel_domain.hpp"

namespace mm::exp {

// The names and units of a map file's columns.
struct FitsHeader {
  int nside = 0;
  // TTYPEn and TUNITn of each column. Empty names: HEALPix's own for 1 or 3
  // maps (TEMPERATURE, Q_POLARISATION, U_POLARISATION), each with `units`.
  std::vector<std::string> names{}, column_units{};
  std::string units{};                // TUNITn of every column when column_units is empty, e.g. "K_CMB"
  std::string coordinates = "C";      // COORDSYS: C (celestial), G, E
  std::size_t columns = 0;            // with empty names: 1 or 3
};

// One full-sky FITS table written in pixel order, a chunk at a time, to a
// temporary beside `path`, renamed over it by commit(): a reader, or a kill,
// sees the previous file or the new one whole. Each failure is an
// OutputError naming the path and the OS reason; the temporary is removed.
class HealpixFitsWriter {
 public:
  HealpixFitsWriter(const std::string& path, const FitsHeader& header);
  ~HealpixFitsWriter();  // without commit(): the temporary is removed
  HealpixFitsWriter(const HealpixFitsWriter&) = delete;
  HealpixFitsWriter& operator=(const HealpixFitsWriter&) = delete;

  std::size_t columns() const;
  // The pixels [first, first + count), after those written so far: values
  // (columns × count), column after column; NaN is written as UNSEEN.
  void write(std::size_t first, std::size_t count, std::span<const double> values);
  // Closes the file (all 12 nside² pixels written) and renames it over path.
  void commit();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Full-sky maps held whole (the inputs figure), written through the writer.
struct FitsColumns {
  std::vector<const std::vector<double>*> maps;  // 1 (I) or 3 (I, Q, U), each 12 nside² values; any
                                                 // number with names
  std::string units;                             // TUNITn of every column, e.g. "K_CMB"
  std::string coordinates = "C";                 // COORDSYS: C (celestial), G, E
  std::vector<std::string> names{}, column_units{};  // as FitsHeader's
};
void write_healpix_fits(const std::string& path, const FitsColumns& columns);

// Values per solved pixel of this process (PixelDomain's pixels, in its
// order): `width` columns, values (n_pixels × width).
struct PixelColumns {
  std::span<const double> values;
  std::size_t width = 1;
};

// Writes the full-sky columns of `sources` (their widths adding up to the
// header's columns), each pixel's value summed over the processes that hold
// it (weighted 1 / holders), NaN where none does. Collective: every process
// takes part in one reduction per chunk of pixels; only `writer` writes.
// first_column: where given (on the writer), filled with the first column's
// full-sky map as it goes (the map plots' I).
void write_solved_pixels_fits(const std::string& path, const FitsHeader& header, const PixelDomain& domain,
                              std::span<const PixelColumns> sources, bool writer,
                              std::vector<double>* first_column = nullptr);

// `width` values per solved pixel of this process (values: n_pixels × width)
// as `width` full-sky maps, NaN outside the solved pixels, summed over the
// processes (each pixel once): the same maps on every process.
std::vector<std::vector<double>> full_sky_columns(const PixelDomain& domain, std::span<const double> values,
                                                  std::size_t width, int nside);

}  // namespace mm::exp
