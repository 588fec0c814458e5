#!/usr/bin/env python3
"""Reads a `mapmaker export` directory with numpy alone and checks it against
docs/data_format.md: every array's shape and dtype against the manifest, the
pointing weights (1, cos 2psi, sin 2psi), the intervals tiling the samples,
the N^-1 rows, and, the export having no noise, d = P x exactly.
Exits 77 (ctest: skipped) when numpy or PyYAML is missing.
usage: read_export.py DIR"""
import os
import sys

try:
    import numpy as np
    import yaml
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)


def main(d):
    with open(os.path.join(d, "manifest.yaml")) as f:
        m = yaml.safe_load(f)
    assert m["format"] == "mapmaker-problem" and m["format_version"] == 1, m
    assert m["ordering"] == "RING" and m["units"] == "K_CMB"
    nside, ns = m["nside"], len(m["stokes"])
    a = {}
    for name, entry in m["arrays"].items():
        a[name] = np.load(os.path.join(d, entry["file"]))
        assert a[name].dtype == np.dtype(entry["dtype"]), (name, a[name].dtype)
        assert list(a[name].shape) == entry["shape"], (name, a[name].shape, entry["shape"])
    n = a["pixels"].shape[0]
    assert a["tod"].shape == (n,) and a["weights"].shape == (n, ns)
    assert a["pixels"].min() >= 0 and a["pixels"].max() < 12 * nside**2
    w = a["weights"]
    assert np.all(w[:, 0] == 1.0)
    assert np.allclose(w[:, 1] ** 2 + w[:, 2] ** 2, 1.0, rtol=0, atol=1e-12)
    iv = a["intervals"]
    assert iv[0, 0] == 0 and iv[-1, 1] == n and np.all(iv[1:, 0] == iv[:-1, 1])
    rows = a["ninv_rows"]
    assert rows.shape == (iv.shape[0], m["lambda_t"] + 1) and np.all(rows[:, 0] > 0)
    sky = a["sky"]
    assert sky.shape == (12 * nside**2, ns)
    model = sky[a["pixels"], 0] + sky[a["pixels"], 1] * w[:, 1] + sky[a["pixels"], 2] * w[:, 2]
    err = np.max(np.abs(a["tod"] - model))
    assert err <= 1e-12 * np.max(np.abs(a["tod"])), err
    print(f"ok: {n} samples, {iv.shape[0]} interval(s), {len(np.unique(a['pixels']))} pixels, "
          f"max |d - P x| = {err:.3g} K")


if __name__ == "__main__":
    main(sys.argv[1])
