#!/usr/bin/env python3
"""Dense look at the first-PCG coarse space under round-off: T_m's Ritz pairs against Rayleigh-Ritz.

For a small problem (an experiment's first run, built densely as
dense_spectrum.py builds it), runs the prior PCG solve with M_BD on b' in
float64, with every product A p perturbed by a relative `noise` (independent
normal draws; 0 first), keeping the Lanczos vectors V and their products A V.
From each prior it forms Z two ways and prints the A-DEF2 iterations on b:

  T       the eigenpairs of the Lanczos tridiagonal T_m below eps_tol, with
          the estimate |sqrt(beta_m) / alpha_m * y_m| <= theta (the suite's
          resolved-pair rule without az_from_krylov);
  RR      Rayleigh-Ritz of (A, M_BD^-1) on span(V): G = V^T M_BD^-1 V,
          H = V^T A V, G's eigenvalues below 1e-10 of its largest dropped,
          every pair below eps_tol (solver/ritz.hpp, lanczos_rayleigh_ritz);
  RR 0.3  the same, keeping the pairs with ||M A u - theta u|| <= 0.3 theta.

usage: lanczos_roundoff.py EXPERIMENT.yaml [--tolerance 1e-6] [--eps-tol 0.2]
Run from the repository root with PYTHONPATH=build/python and Debian's
python3 (numpy, scipy), as dense_spectrum.py.
"""
import argparse
import sys

import numpy as np

import mapmaker
from dense_spectrum import PRIOR_REALISATION, assemble, pcg_iterations

NOISE = [0, 1e-15, 1e-15, 1e-14, 1e-14, 1e-13]


def prior_pcg(a, m_bd_inv, b_prior, tolerance, noise, rng):
    """PCG with M_BD on b', A p perturbed by `noise`: (V, A V, T_m)."""
    r = b_prior.copy()
    z = m_bd_inv @ r
    p, rz = z.copy(), r @ z
    v, av, alphas, betas = [], [], [], []
    ap_prev, beta = None, 0.0
    for _ in range(5000):
        v.append(z / np.sqrt(rz))
        ap = a @ p
        ap *= 1 + noise * rng.standard_normal(len(ap))
        alpha = rz / (p @ ap)
        alphas.append(alpha)
        av.append((ap - (beta * ap_prev if ap_prev is not None else 0)) / np.sqrt(rz))  # A z = A p - beta A p_prev
        r -= alpha * ap
        if np.linalg.norm(r) / np.linalg.norm(b_prior) < tolerance:
            break
        z = m_bd_inv @ r
        rz, rz_old = r @ z, rz
        beta = rz / rz_old
        betas.append(beta)
        ap_prev, p = ap, z + beta * p
    k = len(alphas)
    t = np.zeros((k, k))
    for i in range(k):
        t[i, i] = 1 / alphas[i] + (betas[i - 1] / alphas[i - 1] if i > 0 else 0)
        if i + 1 < k:
            t[i, i + 1] = t[i + 1, i] = -np.sqrt(betas[i]) / alphas[i]
    next_entry = np.sqrt(betas[k - 1]) / alphas[k - 1] if len(betas) >= k else 0.0
    return np.array(v).T, np.array(av).T, t, next_entry


def tridiagonal_space(v, t, next_entry, eps_tol):
    theta, y = np.linalg.eigh(t)
    resolved = np.abs(next_entry * y[-1, :]) <= np.abs(theta)
    return v @ y[:, (theta < eps_tol) & resolved]


def rayleigh_ritz_space(v, av, m_bd, m_bd_inv, eps_tol, bound=np.inf):
    g = v.T @ m_bd @ v
    h = v.T @ av
    lam, u = np.linalg.eigh(0.5 * (g + g.T))
    keep = lam > 1e-10 * lam.max()
    basis = u[:, keep] / np.sqrt(lam[keep])
    theta, y = np.linalg.eigh(basis.T @ (0.5 * (h + h.T)) @ basis)
    coefficients = basis @ y
    vectors = v @ coefficients
    residuals = np.linalg.norm(m_bd_inv @ (av @ coefficients) - vectors * theta, axis=0) / np.linalg.norm(vectors, axis=0)
    return vectors[:, (theta < eps_tol) & (residuals <= bound * theta)]


def orthonormal(z):
    u, s, _ = np.linalg.svd(z / np.linalg.norm(z, axis=0), full_matrices=False)
    return u[:, s**2 > 1e-6 * s[0] ** 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("experiment")
    ap.add_argument("--tolerance", type=float, default=1e-6)
    ap.add_argument("--eps-tol", type=float, default=0.2)
    args = ap.parse_args()
    share = mapmaker.simulate(args.experiment)
    prior = mapmaker.simulate(args.experiment,
                              overrides=["sky.enabled=false", f"noise.realisation={PRIOR_REALISATION}"])
    a, m_bd, b, b_prior = assemble(share, prior["tod"])
    m_bd_inv = np.linalg.inv(m_bd)
    print(f"unknowns {len(b)}; M_BD {pcg_iterations(a, m_bd_inv, b, None, args.tolerance)} iterations", flush=True)
    rng = np.random.default_rng(0)
    for noise in NOISE:
        v, av, t, next_entry = prior_pcg(a, m_bd_inv, b_prior, args.tolerance, noise, rng)
        cells = []
        for name, z in [("T", tridiagonal_space(v, t, next_entry, args.eps_tol)),
                        ("RR", rayleigh_ritz_space(v, av, m_bd, m_bd_inv, args.eps_tol)),
                        ("RR 0.3", rayleigh_ritz_space(v, av, m_bd, m_bd_inv, args.eps_tol, 0.3))]:
            z = orthonormal(z)
            cells.append(f"{name}: dim {z.shape[1]}, {pcg_iterations(a, m_bd_inv, b, z, args.tolerance)} iterations")
        print(f"A p perturbed by {noise:g}: prior {v.shape[1]} iterations; " + "; ".join(cells), flush=True)


if __name__ == "__main__":
    sys.exit(main())
