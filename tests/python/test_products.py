"""The map products on mapmaker.Result (issue 30): rcond, the white-noise
covariance and the binned map beside the map, UNSEEN outside the solved
pixels; under white noise the binned map is the GLS map."""
import numpy as np

import mapmaker


def test_products_beside_the_map(arrays):
    a = arrays
    white = a["ninv_rows"][:, :1].copy()  # lag 0 alone: N^-1 diagonal
    r = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], nside=a["nside"], weights=a["weights"],
                       ninv_rows=white, tolerance=1e-12, max_iterations=3000)
    npix = 12 * a["nside"] ** 2
    assert r.rcond.shape == (npix,) and r.cov.shape == (6, npix) and r.binned.shape == (3, npix)
    solved = r.map[0] != mapmaker.UNSEEN
    for product in (r.rcond, r.cov[0], r.cov[5], r.binned[0]):
        assert np.all(product[~solved] == mapmaker.UNSEEN)
    assert np.all((r.rcond[solved] > 0) & (r.rcond[solved] <= 1))
    assert np.all(r.cov[0][solved] > 0) and np.all(r.cov[3][solved] > 0)
    assert np.allclose(r.binned[:, solved], r.map[:, solved], rtol=0, atol=1e-8 * np.abs(r.map[:, solved]).max())
    # I's variance for one white-noise weight c_0 per interval: 1 / sum of c_0 over the hits when Q, U
    # decouple; here an upper bound check: sigma_I^2 >= 1 / (c_0 max * hits).
    c0 = white[:, 0].max()
    assert np.all(r.cov[0][solved] >= 1 / (c0 * r.hits[solved]) * (1 - 1e-12))
