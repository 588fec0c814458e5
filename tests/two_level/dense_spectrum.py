#!/usr/bin/env python3
"""Dense look at a small problem: the spectrum of M_BD^-1 A and what deflation can gain.

Builds A = P^T N^-1 P, M_BD and b densely (numpy) from `mapmaker.simulate` of
an experiment's first run, and its prior b' (the noise-only previous system of
the a posteriori coarse spaces, realisation 2^40 as `mapmaker run` uses), then
prints:

  * the eigenvalues of M_BD^-1 A (the pencil A v = lambda M_BD v) with their
    multiplicities, and how many lie below eps_tol;
  * PCG iterations to the tolerance (A-DEF2 from the deflated start, float64,
    dense) with M_BD and with Z made of
      - the exact eigenvectors below eps_tol (the best a coarse space can be),
      - for each eigenvalue below eps_tol, the direction of M_BD^-1 b' in its
        eigenspace (the most a Krylov space built from b' can hold),
      - the same from b itself.
Where eigenvalues repeat, b' and b pick different directions of an eigenspace,
and the second count shows what any a posteriori space from b' can gain
(docs/two_level.md, "Repeated eigenvalues").

For problems of a few thousand unknowns (dense A: unknowns^2 doubles).
usage: dense_spectrum.py EXPERIMENT.yaml [--eps-tol 0.2] [--tolerance 1e-6]
Run from the repository root with the built module on PYTHONPATH (build/python)
and Debian's python3 (numpy, scipy).
"""
import argparse
import sys

import numpy as np
import scipy.linalg
import scipy.sparse

import mapmaker

PRIOR_REALISATION = 1 << 40


def pointing(share, unknowns_of):
    n, ns = share["weights"].shape
    rows = np.repeat(np.arange(n), ns)
    cols = (unknowns_of[:, None] * ns + np.arange(ns)).ravel()
    return scipy.sparse.csr_matrix((share["weights"].ravel(), (rows, cols)), shape=(n, unknowns_of.max() * ns + ns))


def toeplitz_apply(row, x):
    """The band Toeplitz block with first row `row` times x (columns), by a linear convolution."""
    lam, length = len(row) - 1, x.shape[0]
    kernel = np.concatenate([row[::-1], row[1:]])
    m = 1 << int(np.ceil(np.log2(length + 2 * lam + 1)))
    kf = np.fft.rfft(kernel, m)
    xf = np.fft.rfft(x, m, axis=0)
    y = np.fft.irfft(xf * (kf[:, None] if x.ndim == 2 else kf), m, axis=0)
    return y[lam:lam + length]


def assemble(share, prior_tod):
    _, unknowns_of = np.unique(share["pixels"], return_inverse=True)
    p = pointing(share, unknowns_of)
    nu = p.shape[1]
    a, m_bd = np.zeros((nu, nu)), np.zeros((nu, nu))
    b, b_prior = np.zeros(nu), np.zeros(nu)
    chunk = 256  # columns of P at a time: P e_j for a chunk of unknowns is (samples x chunk)
    for k, (lo, hi) in enumerate(share["intervals"]):
        row = share["ninv_rows"][k]
        pk = p[lo:hi]
        pkc = pk.tocsc()
        for c0 in range(0, nu, chunk):
            a[:, c0:c0 + chunk] += pk.T @ toeplitz_apply(row, pkc[:, c0:c0 + chunk].toarray())
        m_bd += (pk.T @ (row[0] * pk)).toarray()
        b += pk.T @ toeplitz_apply(row, share["tod"][lo:hi])
        b_prior += pk.T @ toeplitz_apply(row, prior_tod[lo:hi])
    return (a + a.T) / 2, m_bd, b, b_prior


def pcg_iterations(a, m_bd_inv, b, z, tolerance, max_iterations=5000):
    """A-DEF2 from the deflated start (plain PCG with M_BD when z is None)."""
    nb = np.linalg.norm(b)
    if z is None:
        x = np.zeros_like(b)
        def prec(r): return m_bd_inv @ r
    else:
        az = a @ z
        e_inv = np.linalg.inv(z.T @ az)
        x = z @ (e_inv @ (z.T @ b))
        def prec(r):
            y = m_bd_inv @ r
            return y - z @ (e_inv @ (az.T @ y)) + z @ (e_inv @ (z.T @ r))
    r = b - a @ x
    zr = prec(r)
    p, rz = zr.copy(), r @ zr
    for it in range(1, max_iterations + 1):
        ap = a @ p
        alpha = rz / (p @ ap)
        x += alpha * p
        r -= alpha * ap
        if np.linalg.norm(r) / nb < tolerance:
            return it
        zr = prec(r)
        rz, rz_old = r @ zr, rz
        p = zr + (rz / rz_old) * p
    return None


def eigenspaces(values, below, relative=1e-7):
    """[lo, hi) index ranges of the eigenvalues below `below`, equal ones together."""
    out, i = [], 0
    while i < len(values) and values[i] < below:
        j = i + 1
        while j < len(values) and abs(values[j] - values[i]) <= relative * values[i]:
            j += 1
        out.append((i, j))
        i = j
    return out


def directions(v, m_bd, rhs_map, spaces):
    """For each eigenspace, the M_BD-orthogonal projection of rhs_map onto it."""
    coefficients = v.T @ m_bd @ rhs_map
    return np.array([v[:, lo:hi] @ coefficients[lo:hi] for lo, hi in spaces]).T


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("experiment")
    ap.add_argument("--eps-tol", type=float, default=0.2)
    ap.add_argument("--tolerance", type=float, default=1e-6)
    args = ap.parse_args()
    share = mapmaker.simulate(args.experiment)
    prior = mapmaker.simulate(args.experiment,
                              overrides=["sky.enabled=false", f"noise.realisation={PRIOR_REALISATION}"])
    a, m_bd, b, b_prior = assemble(share, prior["tod"])
    values, v = scipy.linalg.eigh(a, m_bd)  # V^T M_BD V = I
    m_bd_inv = np.linalg.inv(m_bd)
    spaces = eigenspaces(values, args.eps_tol)
    sizes = np.bincount([hi - lo for lo, hi in spaces])
    print(f"unknowns {len(b)}; eigenvalues of M_BD^-1 A {values[0]:.4g} .. {values[-1]:.4g}; "
          f"{spaces[-1][1] if spaces else 0} below eps_tol {args.eps_tol} in {len(spaces)} eigenspaces "
          f"(multiplicities: " + ", ".join(f"{n} of {k}" for k, n in enumerate(sizes) if n) + ")")
    below = spaces[-1][1] if spaces else 0
    rows = [("M_BD", None),
            (f"exact eigenvectors below eps_tol (dim {below})", v[:, :below] if below else None),
            (f"b' direction in each eigenspace (dim {len(spaces)})", directions(v, m_bd, m_bd_inv @ b_prior, spaces)),
            (f"b direction in each eigenspace (dim {len(spaces)})", directions(v, m_bd, m_bd_inv @ b, spaces))]
    for name, z in rows:
        if z is not None:
            z = np.linalg.qr(z)[0]
        print(f"{pcg_iterations(a, m_bd_inv, b, z, args.tolerance)}\t{name}")


if __name__ == "__main__":
    sys.exit(main())
