#include "sim/cmb_sky.hpp"

#include <healpix_cxx/alm.h>
#include <healpix_cxx/alm_healpix_tools.h>
#include <healpix_cxx/alm_powspec_tools.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/planck_rng.h>
#include <healpix_cxx/powspec.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace mm::sim {

PowerSpectra read_camb_spectra(const std::string& path, int lmax) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open C_ell table");
  PowerSpectra s;
  s.tt.assign(static_cast<std::size_t>(lmax) + 1, 0.0);
  s.ee = s.bb = s.te = s.tt;
  std::string line;
  int max_seen = 0, lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double l, tt, ee, bb, te;
    if (!(ls >> l >> tt >> ee >> bb >> te))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 5 columns L TT EE BB TE");
    if (!std::isfinite(l) || l < 0 || l > 1e9)
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": L = " + std::to_string(l) +
                               " is not a multipole");
    const int ell = static_cast<int>(l);
    if (ell < 2 || ell > lmax) continue;  // no monopole or dipole in the sky
    // A power spectrum: D_ℓ TT, EE, BB finite and >= 0 (a negative one makes
    // a sky of NaN, found only after the synthesis).
    for (const auto& [name, d] : {std::pair{"TT", tt}, std::pair{"EE", ee}, std::pair{"BB", bb}})
      if (!(d >= 0) || !std::isfinite(d))
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": D_ell " + name + " = " +
                                 std::to_string(d) + " at L = " + std::to_string(ell) + ": must be finite and >= 0");
    if (!std::isfinite(te))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": D_ell TE is not finite at L = " +
                               std::to_string(ell));
    const double to_cl = 2 * std::numbers::pi / (ell * (ell + 1.0)) * 1e-12;  // D_ℓ μK² → C_ℓ K²
    const auto e = static_cast<std::size_t>(ell);
    s.tt[e] = tt * to_cl;
    s.ee[e] = ee * to_cl;
    s.bb[e] = bb * to_cl;
    s.te[e] = te * to_cl;
    max_seen = std::max(max_seen, ell);
  }
  if (max_seen < lmax)
    throw std::runtime_error(path + ": table stops at L = " + std::to_string(max_seen) + ", lmax " +
                             std::to_string(lmax) + " asked");
  return s;
}

namespace {
std::vector<double> to_vector(const Healpix_Map<double>& m) {
  return std::vector<double>(m.Map().begin(), m.Map().end());
}
Healpix_Map<double> to_map(const std::vector<double>& v) {
  arr<double> a(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) a[i] = v[i];
  return Healpix_Map<double>(a, RING);
}
}  // namespace

SkyMaps simulate_cmb(const SkyParams& params) { return simulate_cmb(params, params.nside); }

SkyMaps simulate_cmb(const SkyParams& params, int map_nside) {
  if (map_nside > params.nside)
    throw std::invalid_argument("simulate_cmb: map nside " + std::to_string(map_nside) + " finer than the sky's " +
                                std::to_string(params.nside));
  const int lmax = params.lmax > 0 ? params.lmax : 2 * params.nside;
  PowerSpectra cl = read_camb_spectra(params.cl_file, lmax);
  arr<double> tt(cl.tt.size()), ee(cl.tt.size()), bb(cl.tt.size()), te(cl.tt.size());
  for (std::size_t l = 0; l < cl.tt.size(); ++l) {
    tt[l] = cl.tt[l];
    ee[l] = cl.ee[l];
    bb[l] = cl.bb[l];
    te[l] = cl.te[l];
  }
  PowSpec ps(4, lmax);
  ps.Set(tt, ee, bb, te);

  // planck_rng takes 32-bit seeds: split the 64-bit seed.
  planck_rng rng(static_cast<unsigned>(params.seed & 0xffffffffu), static_cast<unsigned>(params.seed >> 32) + 1u);
  auto t = std::make_unique<Alm<xcomplex<double>>>(lmax, lmax);
  auto g = std::make_unique<Alm<xcomplex<double>>>(lmax, lmax);
  auto c = std::make_unique<Alm<xcomplex<double>>>(lmax, lmax);
  create_alm_pol(ps, *t, *g, *c, rng);
  smoothWithGauss(*t, *g, *c, params.fwhm_arcmin / 60.0 * std::numbers::pi / 180.0);
  // A full-resolution map at map_nside, then dropped (SetNside(1) frees its pixels).
  auto take = [&](Healpix_Map<double>& m) {
    std::vector<double> v;
    if (map_nside == params.nside) {
      v = to_vector(m);
    } else {
      Healpix_Map<double> out(map_nside, RING, SET_NSIDE);
      out.Import_degrade(m);
      v = to_vector(out);
    }
    m.SetNside(1, RING);
    return v;
  };
  // alm2map_pol is alm2map of T and alm2map_spin (spin 2) of E, B, bit for
  // bit: done apart, each a_lm and map goes as soon as it has been used.
  SkyMaps sky{map_nside, {}, {}, {}};
  {
    Healpix_Map<double> mi(params.nside, RING, SET_NSIDE);
    alm2map(*t, mi);
    t.reset();
    sky.i = take(mi);
  }
  Healpix_Map<double> mq(params.nside, RING, SET_NSIDE), mu(params.nside, RING, SET_NSIDE);
  alm2map_spin(*g, *c, mq, mu, 2);
  g.reset();
  c.reset();
  sky.q = take(mq);
  sky.u = take(mu);
  return sky;
}

SkyMaps degrade(const SkyMaps& sky, int nside) {
  if (nside == sky.nside) return sky;
  if (nside > sky.nside)
    throw std::invalid_argument("degrade: map nside " + std::to_string(nside) + " finer than the sky's " +
                                std::to_string(sky.nside));
  auto one = [&](const std::vector<double>& v) {
    Healpix_Map<double> out(nside, RING, SET_NSIDE);
    out.Import_degrade(to_map(v));
    return to_vector(out);
  };
  return SkyMaps{nside, one(sky.i), one(sky.q), one(sky.u)};
}

}  // namespace mm::sim
