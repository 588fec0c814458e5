"""The map goes through healpy as any HEALPix map: written, read back, masked, drawn."""
import os

import healpy as hp
import numpy as np
import pytest

import mapmaker
from conftest import SCAN, TOLERANCE


def test_a_round_trip_through_healpy(arrays, tmp_path):
    a = arrays
    r = mapmaker.solve(a["pixels"], a["tod"], a["intervals"], nside=a["nside"], weights=a["weights"],
                       ninv_rows=a["ninv_rows"], tolerance=TOLERANCE)
    assert mapmaker.UNSEEN == hp.UNSEEN
    assert hp.get_nside(r.map[0]) == a["nside"]
    path = str(tmp_path / "map.fits")
    hp.write_map(path, r.map, dtype=np.float64, column_units="K_CMB")
    back = hp.read_map(path, field=None, dtype=None)
    assert np.array_equal(np.asarray(back), r.map)
    masked = hp.ma(r.map[0])
    assert masked.count() == r.solved_pixels
    # healpy's view of the unseen pixels and ours agree with the hits.
    assert np.all(r.hits[masked.mask] == 0) or r.excluded_pixels > 0
    hp.mollview(r.map[0], title="I", unit="K_CMB")
    import matplotlib.pyplot as plt
    png = str(tmp_path / "i.png")
    plt.savefig(png)
    plt.close("all")
    assert os.path.getsize(png) > 1000


def test_nest_pixels_are_converted_and_solve_as_their_ring_ones():
    # NEST indices were taken as RING without a word (issue 30).
    sim = mapmaker.simulate(SCAN)
    nest = hp.ring2nest(sim["nside"], sim["pixels"])
    args = dict(nside=sim["nside"], psi=sim["psi"], ninv_rows=sim["ninv_rows"])
    ring = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], **args)
    from_nest = mapmaker.solve(nest, sim["tod"], sim["intervals"], ordering="NEST", **args)
    assert np.array_equal(from_nest.map, ring.map) and from_nest.iterations == ring.iterations
    with pytest.raises(ValueError, match=r'ordering: expected "RING" or "NEST", got "nested"'):
        mapmaker.solve(nest, sim["tod"], sim["intervals"], ordering="nested", **args)
