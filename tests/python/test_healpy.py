"""The map goes through healpy as any HEALPix map: written, read back, masked, drawn."""
import os

import healpy as hp
import numpy as np

import mapmaker
from conftest import TOLERANCE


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
