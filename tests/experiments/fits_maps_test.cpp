#include "experiments/io/fits_maps.hpp"

#include <gtest/gtest.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "solver/communicator.hpp"

namespace mm::exp {
namespace {

// CFITSIO's errors reach HEALPix as PlanckError, which is no std::exception
// and used to end the program through std::terminate (SIGABRT).
TEST(FitsMaps, AWriteThatFailsThrowsAStdErrorNamingTheFile) {
  const std::vector<double> map(12 * 4 * 4, 1.0);
  const std::string path = "/proc/mapmaker_cannot_write_here.fits";  // not writable, even by root
  try {
    write_healpix_fits(path, {.maps = {&map}, .units = "K_CMB"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot write the FITS map"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mapmaker_fits_" + std::to_string(::getpid()) + "_" + name)).string();
}

// The solved pixels' columns written a chunk at a time are what full-sky
// columns held whole give, pixel for pixel, with UNSEEN where no pixel is
// solved: at nside 32 (one chunk, cut short) and 128 (twelve).
TEST(FitsMaps, StreamedColumnsOfSolvedPixelsAreTheFullSkyMaps) {
  const SerialCommunicator comm;
  for (const int nside : {32, 128}) {
    const std::size_t npix = 12u * static_cast<std::size_t>(nside * nside);
    std::vector<int64_t> pixels;
    for (std::size_t p = 5; p < npix; p += 7) pixels.push_back(static_cast<int64_t>(p));
    const PixelDomain domain(pixels, 3, comm);
    std::vector<double> x(pixels.size() * 3), hits(pixels.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sin(0.1 * static_cast<double>(k));
    for (std::size_t k = 0; k < hits.size(); ++k) hits[k] = static_cast<double>(k % 9 + 1);
    const std::vector<PixelColumns> sources{{x, 3}, {hits, 1}};
    const FitsHeader header{.nside = nside, .names = {"I_STOKES", "Q_STOKES", "U_STOKES", "HITS"},
                            .column_units = {"K_CMB", "K_CMB", "K_CMB", ""}, .columns = 4};
    const std::string path = scratch(std::to_string(nside) + ".fits");
    std::vector<double> first;
    write_solved_pixels_fits(path, header, domain, sources, true, &first);
    auto whole = full_sky_columns(domain, x, 3, nside);
    whole.push_back(full_sky_columns(domain, hits, 1, nside)[0]);
    for (int c = 0; c < 4; ++c) {
      Healpix_Map<double> m;
      read_Healpix_map_from_fits(path, m, c + 1);
      ASSERT_EQ(m.Nside(), nside);
      ASSERT_EQ(m.Scheme(), RING);
      const auto& want = whole[static_cast<std::size_t>(c)];
      for (std::size_t p = 0; p < npix; ++p) {
        const double got = m[static_cast<int>(p)];
        if (std::isnan(want[p])) ASSERT_EQ(got, Healpix_undef) << "column " << c << " pixel " << p;
        else ASSERT_EQ(got, want[p]) << "column " << c << " pixel " << p;
      }
    }
    ASSERT_EQ(first.size(), npix);
    for (std::size_t p = 0; p < npix; ++p)
      ASSERT_TRUE(first[p] == whole[0][p] || (std::isnan(first[p]) && std::isnan(whole[0][p]))) << p;
    std::filesystem::remove(path);
  }
}

// A process that does not write takes part in the reductions and leaves no file.
TEST(FitsMaps, AProcessThatDoesNotWriteLeavesNoFile) {
  const SerialCommunicator comm;
  const PixelDomain domain({1, 2, 3}, 1, comm);
  const std::vector<double> x{1, 2, 3};
  const std::vector<PixelColumns> sources{{x, 1}};
  const std::string path = scratch("none.fits");
  write_solved_pixels_fits(path, {.nside = 4, .units = "K_CMB", .columns = 1}, domain, sources, false);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace mm::exp
