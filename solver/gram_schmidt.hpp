#pragma once
// Orthogonalisation of a new Krylov vector against the basis built so far,
// in the pixel domain's (weighted, global) inner product: classical
// Gram–Schmidt applied twice (CGS2). One pass loses orthogonality once Ritz
// vectors converge, and spurious copies of them would enter Z_D; two passes
// keep the basis orthogonal to working precision (Giraud, Langou, Rozložník,
// "The loss of orthogonality in the Gram–Schmidt processes", 2005).
//
// Why classical and not modified Gram–Schmidt: MGS takes one coefficient at a
// time, so it needs 2 (j + 1) global reductions at step j and reads and writes
// t once per basis vector. CGS2 takes all coefficients of a pass in one
// reduction, and each sweep handles four basis vectors at once, so t moves a
// quarter as often. Besides the A-products the orthogonalisation is what the
// Arnoldi set-up spends its time on: at the paper's size (K = 32, 1.5e5
// unknowns) a run of 250 steps, A-products included, took 53 s against 64 s
// with MGS2 (docs/performance.md, "Arnoldi orthogonalisation").
#include <span>
#include <vector>

#include "solver/pixel_domain.hpp"

namespace mm {

struct GramSchmidtResult {
  double norm_before = 0;  // ‖t‖ as given
  double norm_after = 0;   // ‖t‖ once orthogonalised
};

// Makes t orthogonal to basis[0 … count) (each orthonormal, of domain.size()
// values) and adds the projection coefficients of both passes to h[0 … count).
// element_weights: each value's pixel weight (PixelDomain::weight), or empty
// where every weight is 1.
GramSchmidtResult orthogonalise_twice(const std::vector<std::vector<double>>& basis, std::size_t count,
                                      std::span<double> t, std::span<double> h, const PixelDomain& domain,
                                      std::span<const double> element_weights);

// The weight of each value of a pixel vector (n_pixels × n_stokes), or an
// empty vector where the domain is unweighted.
std::vector<double> element_weights(const PixelDomain& domain);

}  // namespace mm
