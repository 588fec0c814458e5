// CMB sky: the C_ℓ table is read in the right units, the simulated sky has the
// input spectrum times the beam within cosmic variance, and degrading averages.
#include "sim/cmb_sky.hpp"

#include <gtest/gtest.h>
#include <healpix_cxx/alm.h>
#include <healpix_cxx/alm_healpix_tools.h>
#include <healpix_cxx/alm_powspec_tools.h>
#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/powspec.h>

#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mm::sim {
namespace {

const std::string kClFile = std::string(MAPMAKER_SOURCE_ROOT) + "/data/FFP10_wdipole_lensedCls.dat";

// The row "L TT EE BB TE" of the table for multipole ell, read independently of
// read_camb_spectra.
std::array<double, 4> table_row(int ell) {
  std::ifstream in(kClFile);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double l = 0;
    std::array<double, 4> d{};
    ls >> l >> d[0] >> d[1] >> d[2] >> d[3];
    if (static_cast<int>(l) == ell) return d;
  }
  throw std::runtime_error("no row L = " + std::to_string(ell) + " in " + kClFile);
}

Healpix_Map<double> to_healpix(const std::vector<double>& v) {
  arr<double> a(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) a[i] = v[i];
  return Healpix_Map<double>(a, RING);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

TEST(CmbSky, ReadCambSpectraConvertsDellInMicroK2ToCellInK2) {
  const int lmax = 300;
  const PowerSpectra cl = read_camb_spectra(kClFile, lmax);
  ASSERT_EQ(cl.lmax(), lmax);
  ASSERT_EQ(cl.ee.size(), cl.tt.size());
  ASSERT_EQ(cl.bb.size(), cl.tt.size());
  ASSERT_EQ(cl.te.size(), cl.tt.size());
  for (int ell : {2, 220, lmax}) {
    const auto d = table_row(ell);  // D_ℓ = ℓ(ℓ+1) C_ℓ / 2π, μK²
    const double to_cl = 2 * std::numbers::pi / (ell * (ell + 1.0)) * 1e-12;
    const auto l = static_cast<std::size_t>(ell);
    EXPECT_NEAR(cl.tt[l], d[0] * to_cl, 1e-14 * std::abs(d[0] * to_cl)) << "TT, ell " << ell;
    EXPECT_NEAR(cl.ee[l], d[1] * to_cl, 1e-14 * std::abs(d[1] * to_cl)) << "EE, ell " << ell;
    EXPECT_NEAR(cl.bb[l], d[2] * to_cl, 1e-14 * std::abs(d[2] * to_cl)) << "BB, ell " << ell;
    EXPECT_NEAR(cl.te[l], d[3] * to_cl, 1e-14 * std::abs(d[3] * to_cl)) << "TE, ell " << ell;
  }
  // The first acoustic peak: D_220 ≈ 5.7e3 μK², so C_220 = 2π/(220·221) · 5.7e3e-12 ≈ 7.4e-13 K².
  EXPECT_GT(cl.tt[220], 7.0e-13);
  EXPECT_LT(cl.tt[220], 8.0e-13);
  // The table has an L = 1 row (the dipole); the sky has no monopole or dipole.
  EXPECT_NE(table_row(1)[0], 0.0);
  for (std::size_t l : {std::size_t{0}, std::size_t{1}}) {
    EXPECT_EQ(cl.tt[l], 0.0);
    EXPECT_EQ(cl.ee[l], 0.0);
    EXPECT_EQ(cl.bb[l], 0.0);
    EXPECT_EQ(cl.te[l], 0.0);
  }
}

TEST(CmbSky, ReadCambSpectraRejectsAMissingFileAndAnLmaxBeyondTheTable) {
  EXPECT_THROW(read_camb_spectra(kClFile + ".missing", 10), std::runtime_error);
  EXPECT_THROW(read_camb_spectra(kClFile, 100000), std::runtime_error);
}

// The power spectrum of a simulated sky against C_ℓ b_ℓ², in bins of ℓ. On the full
// sky each Ĉ_ℓ is a mean of 2ℓ+1 squared Gaussians: Var Ĉ_ℓ = 2 C_ℓ² / (2ℓ+1), and
// Var Ĉ^TE_ℓ = (C^TT C^EE + (C^TE)²) / (2ℓ+1). The (2ℓ+1)-weighted bin mean of
// Ĉ_ℓ / C_ℓ then has relative standard deviation √(2 / Σ(2ℓ+1)); each bin must lie
// within 5σ. alm2map applies no pixel window, so none is divided out (ℓ ≤ nside).
struct BinnedSpectrum {
  std::vector<double> modes, tt, ee, bb, te_z;  // per bin: Σ(2ℓ+1), bin means of Ĉ/C, TE deviation in σ
};

BinnedSpectrum measure_binned(int nside, int lmax, double fwhm_arcmin, uint64_t seed, double beam_fwhm_arcmin) {
  const SkyMaps sky =
      simulate_cmb({.cl_file = kClFile, .nside = nside, .lmax = lmax, .fwhm_arcmin = fwhm_arcmin, .seed = seed});
  const std::size_t npix = 12 * static_cast<std::size_t>(nside) * static_cast<std::size_t>(nside);
  EXPECT_EQ(sky.nside, nside);
  EXPECT_EQ(sky.i.size(), npix);
  EXPECT_EQ(sky.q.size(), npix);
  EXPECT_EQ(sky.u.size(), npix);

  Alm<xcomplex<double>> t(lmax, lmax), g(lmax, lmax), c(lmax, lmax);
  map2alm_pol_iter(to_healpix(sky.i), to_healpix(sky.q), to_healpix(sky.u), t, g, c, 3);
  PowSpec measured(6, lmax);
  extract_powspec(t, g, c, measured);
  // No monopole or dipole in the sky (only the analysis' round-off).
  const PowerSpectra cl = read_camb_spectra(kClFile, lmax);
  EXPECT_LT(measured.tt(0), 1e-8 * cl.tt[2]);
  EXPECT_LT(measured.tt(1), 1e-8 * cl.tt[2]);

  // b_ℓ² = exp(−ℓ(ℓ+1) σ²), σ = FWHM / √(8 ln 2).
  const double sigma_rad = beam_fwhm_arcmin / 60.0 * std::numbers::pi / 180.0 / std::sqrt(8 * std::numbers::ln2);
  auto beam2 = [&](int l) { return std::exp(-l * (l + 1.0) * sigma_rad * sigma_rad); };
  BinnedSpectrum out;
  for (int lo = 2; lo + 10 <= 102; lo += 10) {  // ℓ = 2–11, …, 92–101
    double modes = 0, tt = 0, ee = 0, bb = 0, te_dev = 0, te_var = 0;
    for (int l = lo; l < lo + 10; ++l) {
      const auto e = static_cast<std::size_t>(l);
      const double w = 2 * l + 1.0, b2 = beam2(l);
      modes += w;
      tt += w * measured.tt(l) / (cl.tt[e] * b2);
      ee += w * measured.gg(l) / (cl.ee[e] * b2);
      bb += w * measured.cc(l) / (cl.bb[e] * b2);
      te_dev += w * (measured.tg(l) - cl.te[e] * b2);
      te_var += w * (cl.tt[e] * cl.ee[e] + cl.te[e] * cl.te[e]) * b2 * b2;
    }
    out.modes.push_back(modes);
    out.tt.push_back(tt / modes);
    out.ee.push_back(ee / modes);
    out.bb.push_back(bb / modes);
    out.te_z.push_back(te_dev / std::sqrt(te_var));
  }
  return out;
}

// Each bin within 5σ, and the χ² of all bins and spectra (4 × 10 degrees of
// freedom: mean 40, standard deviation √80) within 5 standard deviations.
void expect_within_cosmic_variance(const BinnedSpectrum& s) {
  double chi2 = 0;
  for (std::size_t b = 0; b < s.modes.size(); ++b) {
    const double sigma = std::sqrt(2 / s.modes[b]);
    const int lo = 2 + 10 * static_cast<int>(b);
    EXPECT_NEAR(s.tt[b], 1.0, 5 * sigma) << "TT, ell " << lo << "-" << lo + 9;
    EXPECT_NEAR(s.ee[b], 1.0, 5 * sigma) << "EE, ell " << lo << "-" << lo + 9;
    EXPECT_NEAR(s.bb[b], 1.0, 5 * sigma) << "BB (lensing), ell " << lo << "-" << lo + 9;
    EXPECT_NEAR(s.te_z[b], 0.0, 5.0) << "TE, ell " << lo << "-" << lo + 9;
    for (double r : {s.tt[b], s.ee[b], s.bb[b]}) chi2 += (r - 1) * (r - 1) / (sigma * sigma);
    chi2 += s.te_z[b] * s.te_z[b];
  }
  const double dof = 4.0 * static_cast<double>(s.modes.size());
  EXPECT_LT(chi2, dof + 5 * std::sqrt(2 * dof));
}

TEST(CmbSky, SimulatedSpectrumMatchesBeamedInputWithinCosmicVariance) {
  // The paper's 10' beam (b_ℓ² ≥ 0.98 for ℓ ≤ 101) at nside 64, lmax 128.
  expect_within_cosmic_variance(measure_binned(64, 128, 10.0, 20140101, 10.0));
}

TEST(CmbSky, SimulatedSpectrumCarriesTheGaussianBeamOfTheGivenFwhm) {
  // A 60' beam takes b_ℓ² down to 0.6 at ℓ ≈ 96: the spectrum follows it, and the
  // same bins reject the unsmoothed C_ℓ, and the 10' beam, by far more than 5σ.
  const BinnedSpectrum s = measure_binned(64, 128, 60.0, 7, 60.0);
  expect_within_cosmic_variance(s);
  const BinnedSpectrum wrong = measure_binned(64, 128, 60.0, 7, 10.0);
  const std::size_t top = wrong.modes.size() - 1;
  const double sigma = std::sqrt(2 / wrong.modes[top]);
  EXPECT_LT(wrong.tt[top], 1 - 5 * sigma);
  EXPECT_LT(wrong.ee[top], 1 - 5 * sigma);
}

TEST(CmbSky, SkyIsDeterminedByAllSixtyFourBitsOfTheSeed) {
  const SkyParams p{.cl_file = kClFile, .nside = 16, .lmax = 32, .fwhm_arcmin = 10.0, .seed = 5};
  SkyParams high = p;
  high.seed = p.seed + (uint64_t{1} << 32);  // same low 32 bits
  SkyParams other = p;
  other.seed = 6;
  const SkyMaps a = simulate_cmb(p), b = simulate_cmb(p);
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.u, b.u);
  EXPECT_NE(simulate_cmb(high).i, a.i);
  EXPECT_NE(simulate_cmb(other).i, a.i);
}

// A smooth synthetic sky with a non-zero mean, so that "mean preserved" is a
// relative statement.
SkyMaps synthetic_sky(int nside) {
  const Healpix_Base hp(nside, RING, SET_NSIDE);
  SkyMaps s;
  s.nside = nside;
  for (int p = 0; p < hp.Npix(); ++p) {
    const pointing a = hp.pix2ang(p);
    s.i.push_back(2.0 + std::cos(a.theta) * std::sin(3 * a.phi));
    s.q.push_back(-0.5 + std::sin(2 * a.theta) * std::cos(a.phi));
    s.u.push_back(0.25 + std::cos(5 * a.theta));
  }
  return s;
}

TEST(CmbSky, DegradeAveragesSubPixelsAndKeepsTheMean) {
  const int fine = 32, coarse = 8;
  const SkyMaps sky = synthetic_sky(fine);
  const SkyMaps low = degrade(sky, coarse);
  ASSERT_EQ(low.nside, coarse);
  const std::size_t n_coarse = 12 * coarse * coarse;
  ASSERT_EQ(low.i.size(), n_coarse);
  ASSERT_EQ(low.q.size(), n_coarse);
  ASSERT_EQ(low.u.size(), n_coarse);
  EXPECT_NEAR(mean(low.i), mean(sky.i), 1e-12 * std::abs(mean(sky.i)));
  EXPECT_NEAR(mean(low.q), mean(sky.q), 1e-12 * std::abs(mean(sky.q)));
  EXPECT_NEAR(mean(low.u), mean(sky.u), 1e-12 * std::abs(mean(sky.u)));

  // Each coarse pixel is the mean of its (fine/coarse)² NEST children.
  const Healpix_Base hf(fine, RING, SET_NSIDE), hc(coarse, RING, SET_NSIDE);
  const int children = (fine / coarse) * (fine / coarse);
  std::vector<double> sum_i(n_coarse, 0.0), sum_u(n_coarse, 0.0);
  for (int p = 0; p < hf.Npix(); ++p) {
    const auto parent = static_cast<std::size_t>(hc.nest2ring(hf.ring2nest(p) / children));
    sum_i[parent] += sky.i[static_cast<std::size_t>(p)];
    sum_u[parent] += sky.u[static_cast<std::size_t>(p)];
  }
  for (std::size_t p = 0; p < n_coarse; ++p) {
    EXPECT_NEAR(low.i[p], sum_i[p] / children, 1e-14) << "pixel " << p;
    EXPECT_NEAR(low.u[p], sum_u[p] / children, 1e-14) << "pixel " << p;
  }
}

TEST(CmbSky, DegradeToTheSameNsideReturnsTheSameMapAndRefusesAFinerOne) {
  const SkyMaps sky = synthetic_sky(8);
  const SkyMaps same = degrade(sky, 8);
  EXPECT_EQ(same.nside, 8);
  EXPECT_EQ(same.i, sky.i);
  EXPECT_EQ(same.q, sky.q);
  EXPECT_EQ(same.u, sky.u);
  EXPECT_THROW(degrade(sky, 16), std::invalid_argument);
}

// Each map degraded as soon as it is synthesised (T, then E and B apart) is
// the sky synthesised whole and then degraded, bit for bit; at the sky's own
// nside it is the sky itself.
TEST(CmbSky, SynthesisAtACoarserMapNsideIsTheDegradedSkyBitForBit) {
  const SkyParams p{.cl_file = kClFile, .nside = 32, .lmax = 64, .fwhm_arcmin = 30.0, .seed = 11};
  const SkyMaps whole = simulate_cmb(p);
  for (const int nside : {32, 16, 4}) {
    const SkyMaps want = degrade(whole, nside), got = simulate_cmb(p, nside);
    EXPECT_EQ(got.nside, nside);
    EXPECT_EQ(got.i, want.i) << "nside " << nside;
    EXPECT_EQ(got.q, want.q) << "nside " << nside;
    EXPECT_EQ(got.u, want.u) << "nside " << nside;
  }
  EXPECT_THROW(simulate_cmb(p, 64), std::invalid_argument);
}

TEST(CmbSky, DegradedCmbKeepsTheMeanRelativeToItsRms) {
  // A CMB sky has no monopole: compare the means on the scale of the map's rms.
  const SkyMaps sky = simulate_cmb({.cl_file = kClFile, .nside = 64, .lmax = 128, .fwhm_arcmin = 10.0, .seed = 3});
  const SkyMaps low = degrade(sky, 16);
  double rms = 0;
  for (double x : sky.i) rms += x * x;
  rms = std::sqrt(rms / static_cast<double>(sky.i.size()));
  EXPECT_GT(rms, 1e-5);  // tens of μK
  EXPECT_NEAR(mean(low.i), mean(sky.i), 1e-12 * rms);
  EXPECT_NEAR(mean(low.q), mean(sky.q), 1e-12 * rms);
}

}  // namespace
}  // namespace mm::sim
