#include "experiments/io/fits_maps.hpp"

#include <healpix_cxx/error_handling.h>
#include <healpix_cxx/fitshandle.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "experiments/io/fault_injection.hpp"
#include "experiments/io/output_files.hpp"

namespace mm::exp {

void write_healpix_fits(const std::string& path, const FitsColumns& columns) {
  const bool named = !columns.names.empty();
  if (named ? columns.names.size() != columns.maps.size() || columns.column_units.size() != columns.maps.size()
            : columns.maps.size() != 1 && columns.maps.size() != 3)
    throw std::invalid_argument("write_healpix_fits: 1 or 3 maps, or a name and unit for each, got " +
                                std::to_string(columns.maps.size()) + " maps");
  std::vector<Healpix_Map<double>> maps;
  for (const auto* c : columns.maps) {
    arr<double> a(c->size());
    for (std::size_t i = 0; i < c->size(); ++i) a[i] = std::isfinite((*c)[i]) ? (*c)[i] : Healpix_undef;
    maps.emplace_back(a, RING);
  }
  // Written beside path and renamed over it: a reader, or a kill, sees the
  // previous map or the new one, never a part of it.
  const std::string tmp = temporary_path(path);
  std::error_code ignored;
  std::filesystem::remove(tmp, ignored);  // CFITSIO does not overwrite
  if (const int injected = fault_point("write", tmp); injected != 0) fail_output("write the FITS map", path, injected);
  // HEALPix reports CFITSIO's errors (a full disk, a folder without write
  // permission) as PlanckError, which is no std::exception. A failed close
  // has already freed CFITSIO's handle while fitshandle still holds it, and
  // its destructor would close it again (a double free: SIGABRT): such a
  // handle is abandoned, reachable, never destroyed.
  static std::vector<fitshandle*> abandoned;
  auto* out = new fitshandle;
  bool closing = false;
  errno = 0;
  try {
    out->create(tmp);
    if (named) {
      arr<std::string> names(columns.names.size());
      for (std::size_t k = 0; k < columns.names.size(); ++k) names[k] = columns.names[k];
      prepare_Healpix_fitsmap(*out, maps[0], PLANCK_FLOAT64, names);
      for (std::size_t k = 0; k < maps.size(); ++k) out->write_column(static_cast<int>(k) + 1, maps[k].Map());
    } else if (maps.size() == 1) {
      write_Healpix_map_to_fits(*out, maps[0], PLANCK_FLOAT64);
    } else {
      write_Healpix_map_to_fits(*out, maps[0], maps[1], maps[2], PLANCK_FLOAT64);
    }
    out->set_key("COORDSYS", columns.coordinates, "pixelisation coordinate system");
    for (std::size_t k = 0; k < maps.size(); ++k) {
      const std::string& unit = named ? columns.column_units[k] : columns.units;
      if (!unit.empty()) out->set_key("TUNIT" + std::to_string(k + 1), unit, "physical unit");
    }
    closing = true;
    out->close();  // flushes: a full disk shows here, as an exception, not in a destructor
    delete out;
  } catch (const PlanckError& e) {
    const int err = errno;
    bool closed = false;  // a write failed before the close: close it once (its descriptor)
    if (!closing) try {
        out->close();
        closed = true;
      } catch (const PlanckError&) {
      }
    if (closed) delete out;
    else abandoned.push_back(out);
    std::filesystem::remove(tmp, ignored);  // no partial map left behind
    throw OutputError(path + ": cannot write the FITS map: " + (err != 0 ? std::string(std::strerror(err)) + " (" : "") +
                      "HEALPix: " + e.what() + (err != 0 ? ")" : ""));
  }
  if (const int injected = fault_point("rename", path); injected != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = injected != 0 ? injected : errno;
    std::filesystem::remove(tmp, ignored);
    fail_output("replace the FITS map", path, err);
  }
}

std::vector<std::vector<double>> full_sky_maps(const PixelDomain& domain, const std::vector<double>& x, int nside) {
  return full_sky_columns(domain, x, static_cast<std::size_t>(domain.n_stokes()), nside);
}

std::vector<std::vector<double>> full_sky_columns(const PixelDomain& domain, std::span<const double> x,
                                                  std::size_t ns, int nside) {
  const auto npix = static_cast<std::size_t>(12) * static_cast<std::size_t>(nside) * static_cast<std::size_t>(nside);
  // Weighted sums over the processes (weights 1 / holders), and a coverage map
  // to tell solved pixels from the rest.
  std::vector<double> sum(npix * (ns + 1), 0.0);
  const auto pix = domain.sky_pixels();
  for (std::size_t p = 0; p < pix.size(); ++p) {
    const auto s = static_cast<std::size_t>(pix[p]);
    for (std::size_t k = 0; k < ns; ++k) sum[k * npix + s] += domain.weight(p) * x[p * ns + k];
    sum[ns * npix + s] += domain.weight(p);
  }
  domain.comm().allreduce_sum(sum);
  std::vector<std::vector<double>> maps(ns, std::vector<double>(npix, std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t s = 0; s < npix; ++s)
    if (sum[ns * npix + s] > 0)
      for (std::size_t k = 0; k < ns; ++k) maps[k][s] = sum[k * npix + s];
  return maps;
}

}  // namespace mm::exp
