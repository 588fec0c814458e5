#!/usr/bin/env python3
"""Demo 1 of docs/tutorial.md, from Python: the map-making problem.

Simulates experiments/demos/1_mapmaking.yaml (a small grid scan: 256,000
samples, nside 128, I Q U, 1/f noise with f_knee = 1 Hz), solves it with the
block-diagonal preconditioner through the `mapmaker` module, prints the
row `mapmaker run` writes to runs.tsv for it (samples, pixels, iterations,
map errors: the same numbers), and draws the input sky, the solved map and
their difference in I with healpy. About 5 s on 2 cores.

usage (from the repository root, after scripts/setup.sh):
  PYTHONPATH=build/python python3 experiments/demos/1_mapmaking.py [--out DIR]
"""
import argparse
import os

import healpy as hp
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mapmaker  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def map_errors_uk(solved, sky, seen):
    """runs.tsv's map_err_i_uk and map_err_qu_uk: the RMS over the solved
    pixels of solved − input, μK; I after removing its mean (1/f noise leaves
    the monopole unconstrained), Q and U as sqrt((ΔQ² + ΔU²) / 2)."""
    d = solved[:, seen] - sky[:, seen]
    di = d[0] - d[0].mean()
    return 1e6 * np.sqrt(np.mean(di**2)), 1e6 * np.sqrt(0.5 * np.mean(d[1] ** 2 + d[2] ** 2))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    # Under the repository's results/, wherever the demo is started from.
    parser.add_argument("--out", default=os.path.normpath(os.path.join(HERE, "..", "..", "results", "demo1_mapmaking_py")),
                        help="folder for the PNGs (default: the repository's results/demo1_mapmaking_py)")
    args = parser.parse_args()

    # The arrays `mapmaker run` would solve: pointing, TOD, intervals, N⁻¹ rows, input sky.
    sim = mapmaker.simulate(os.path.join(HERE, "1_mapmaking.yaml"))
    result = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], psi=sim["psi"],
                            ninv_rows=sim["ninv_rows"], preconditioner="bd", tolerance=1e-6)

    seen = result.map[0] != mapmaker.UNSEEN
    err_i, err_qu = map_errors_uk(result.map, sim["sky"], seen)
    print("samples  pixels  excluded_pixels  iterations  converged  map_err_i_uk  map_err_qu_uk")
    print(f"{result.samples:<8} {result.solved_pixels:<7} {result.excluded_pixels:<16} {result.iterations:<11} "
          f"{str(result.converged).lower():<10} {err_i:<13.7g} {err_qu:.7g}")

    # The three views of the tutorial, in μK, the I mean offset taken out of the
    # solved map (the monopole the data cannot see); grey outside the solved pixels.
    offset = np.mean(result.map[0, seen] - sim["sky"][0, seen])
    views = {"input": sim["sky"][0], "map": result.map[0] - offset}
    views["residual"] = views["map"] - views["input"]
    os.makedirs(args.out, exist_ok=True)
    # The patch's centre: the mean direction of its pixels (longitudes wrap at 0°).
    lon, lat = hp.vec2ang(np.mean(hp.pix2vec(sim["nside"], np.flatnonzero(seen)), axis=1), lonlat=True)
    rot = (lon[0], lat[0])
    for name, values in views.items():
        m = np.where(seen, 1e6 * values, hp.UNSEEN)
        hp.gnomview(m, rot=rot, xsize=500, reso=3.0, title=f"demo 1: {name} I", unit="μK", cmap="RdBu_r")
        hp.graticule(dpar=5, dmer=5)
        path = os.path.join(args.out, f"demo1_{name}_i.png")
        plt.savefig(path, dpi=100)
        plt.close("all")
        print("plot:", path)


if __name__ == "__main__":
    main()
