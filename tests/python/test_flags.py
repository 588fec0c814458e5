"""Flagged samples through the Python module (issue 30): flags= or a pixel of
-1 take samples out of the solution; noise-free data then give the input map
at every solved pixel whatever the flagged samples hold."""
import numpy as np
import pytest

import mapmaker


def flagged(n, seed=4):
    """10 % at random and a cut of a tenth of the samples."""
    rng = np.random.default_rng(seed)
    f = rng.random(n) < 0.1
    f[n // 3: n // 3 + n // 10] = True
    return f


def noise_free(a, seed=2):
    """An input map at the scan's pixels and its TOD, d = weights . x[pixels]."""
    npix = 12 * a["nside"] ** 2
    x = np.random.default_rng(seed).normal(size=(npix, 3)) * 1e-4
    return x, np.einsum("ts,ts->t", a["weights"], x[a["pixels"]])


def test_noise_free_data_with_flags_give_the_input_map(arrays):
    a = arrays
    x, d = noise_free(a)
    f = flagged(d.size)
    d[f] = 1.0  # a glitch of 1 K in every flagged sample
    r = mapmaker.solve(a["pixels"], d, a["intervals"], nside=a["nside"], weights=a["weights"],
                       ninv_rows=a["ninv_rows"], flags=f, tolerance=1e-12, max_iterations=5000)
    assert r.converged
    solved = r.map[0] != mapmaker.UNSEEN
    assert solved.sum() == r.solved_pixels > 0
    err = np.abs(r.map[:, solved] - x[solved].T).max()
    assert err < 1e-9 * np.abs(x).max(), err
    # A pixel of -1 is the same flag.
    pixels = a["pixels"].copy()
    pixels[f] = -1
    s = mapmaker.solve(pixels, d, a["intervals"], nside=a["nside"], weights=a["weights"],
                       ninv_rows=a["ninv_rows"], tolerance=1e-12, max_iterations=5000)
    assert np.array_equal(s.map, r.map)
    # The hits count the unflagged samples only.
    assert np.array_equal(r.hits, np.bincount(a["pixels"][~f], minlength=12 * a["nside"] ** 2))


def test_integer_flags_are_taken_as_nonzero_flagged(arrays):
    a = arrays
    f = flagged(a["tod"].size)
    kw = dict(nside=a["nside"], weights=a["weights"], ninv_rows=a["ninv_rows"], tolerance=1e-8)
    r = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], flags=f, **kw)
    s = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], flags=f.astype(np.uint8) * 7, **kw)
    assert np.array_equal(r.map, s.map)


def test_bad_flags_are_named(arrays):
    a = arrays
    kw = dict(nside=a["nside"], weights=a["weights"], ninv_rows=a["ninv_rows"])
    with pytest.raises(TypeError, match="flags: expected a bool or integer array"):
        mapmaker.solve(a["pixels"], a["tod"], a["intervals"], flags=np.zeros(a["tod"].size), **kw)
    with pytest.raises(ValueError, match=r"flags has shape \[3\]"):
        mapmaker.solve(a["pixels"], a["tod"], a["intervals"], flags=np.zeros(3, bool), **kw)
