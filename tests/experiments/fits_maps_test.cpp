#include "experiments/io/fits_maps.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace mm::exp {
namespace {

// CFITSIO's errors reach HEALPix as PlanckError, which is no std::exception
// and used to end the program through std::terminate (SIGABRT).
TEST(FitsMaps, AWriteThatFailsThrowsAStdErrorNamingTheFile) {
  const std::vector<double> map(12 * 4 * 4, 1.0);
  const std::string path = "/proc/mapmaker_cannot_write_here.fits";  // not writable, even by root
  try {
    write_healpix_fits(path, {{&map}, "K_CMB"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot write the FITS map"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace mm::exp
