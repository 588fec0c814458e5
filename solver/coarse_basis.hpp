#pragma once
// A dense coarse space made orthonormal before use, its (nearly) dependent
// directions dropped.
//
// A posteriori spaces can hold nearly dependent columns: PCG's Lanczos
// vectors lose orthogonality as Ritz pairs converge, so the Ritz values of
// lanczos_ritz come with copies ("ghosts") whose vectors nearly coincide;
// on 1e3-pixel problems with a 1300-iteration prior, 536 of 2979 unknowns.
// E = Zᵀ A Z is then nearly singular without being singular, E⁻¹ carries the
// rounding of A Z amplified by its condition number, and the deflation guard
// (deflation_guard.hpp) could not restore Zᵀ r = 0 (measured: 1e-4 left after
// a restoration). With Z orthonormal, κ(E) is only A's own on range(Z).
//
//   G = Zᵀ W Z = V Λ Vᵀ,  kept: λ > kDependent · λ_max,  Z ← Z V_k Λ_k^{-1/2}
//
// (and A Z ← A Z V_k Λ_k^{-1/2} when it is given), so range(Z) loses only
// directions along which its columns differ by less than √kDependent = 1e-3
// of their length. Cost: one Gram (n r²), one r × r eigen-decomposition, one
// GEMM (n r k) for Z and one for A Z; a Z_S (sparse) is left as it is.
#include <cstddef>
#include <vector>

#include "solver/coarse_space.hpp"
#include "solver/pixel_domain.hpp"

namespace mm {

inline constexpr double kDependent = 1e-6;

// z: dense; az: its A Z (n × dim Z column-major) or null. Returns the number
// of directions dropped. Collective (one reduction of dim Z² values).
std::size_t orthonormalise(CoarseSpace& z, std::vector<double>* az, const PixelDomain& domain);

// e = Zᵀ W (A Z) for dense n × r column-major Z and A Z, W the pixel-domain
// weights: this process's part. One GEMM; with weights, over row blocks of
// W Z so that no weighted copy of Z is held.
void dense_gram_local(std::span<const double> z, std::span<const double> az, std::size_t n, std::size_t r,
                      const PixelDomain& domain, std::span<double> e);

}  // namespace mm
