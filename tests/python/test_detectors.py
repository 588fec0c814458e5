"""A focal plane (scan.detectors) through the module: simulate() gives each
detector's intervals with their own noise and says which detector each
interval is; solving those arrays with their PSD parameters is the CLI's run,
bit for bit; and without a modulated polariser four detector angles solve
I, Q and U where one cannot."""
import os

import healpy as hp
import numpy as np
import yaml

import mapmaker
from conftest import REPO, history_text, run_cli

CL = os.path.join(REPO, "data", "FFP10_wdipole_lensedCls.dat")


def focal_plane(polariser="medium"):
    return {
        "name": "fp",
        "seed": 4,
        "scan": {"type": "big_circles", "nside": 32, "polariser": polariser,
                 "circles": {"count": 4, "revolutions": 2, "samples_per_revolution": 1024},
                 "detectors": [{"offset_deg": [0, 0], "psi_deg": 0},
                               {"offset_deg": [0, 0.2], "psi_deg": 45, "sigma2_k2": 2.0e-9},
                               {"offset_deg": [0.5, -0.2], "psi_deg": 90, "fknee_hz": 0.2},
                               {"offset_deg": [-0.5, 0.1], "psi_deg": 135}]},
        "sky": {"nside": 32, "cl_file": CL},
        "noise": {"sigma2_k2": 1.0e-9, "fknee_hz": 0.5},
        "solver": {"lambda_t": 128, "tolerance": 1e-8},
        "output": {"plots": False},
    }


def test_simulate_names_each_intervals_detector_and_its_noise():
    sim = mapmaker.simulate(focal_plane())
    k = 4  # one interval per circle, per detector
    assert sim["intervals"].shape == (4 * k, 2)
    assert np.array_equal(sim["detector"], np.repeat(np.arange(4), k))
    noise = sim["noise"]
    assert np.array_equal(noise["sigma2_k2"], np.repeat([1e-9, 2e-9, 1e-9, 1e-9], k))
    assert np.array_equal(noise["fknee_hz"], np.repeat([0.5, 0.5, 0.2, 0.5], k))
    assert sim["sky"].shape == (3, 12 * 32**2)  # healpy's layout, as Result.map
    # The second detector's white noise is its own: with sky and 1/f off,
    # its samples' variance is its σ² (4 × 8192 samples: 1 % statistical error).
    white = mapmaker.simulate(focal_plane(), overrides=["sky.enabled=false", "noise.fknee_hz=0"])
    tod, iv, det = white["tod"], white["intervals"], white["detector"]
    for d, sigma2 in [(0, 1e-9), (1, 2e-9)]:
        samples = np.concatenate([tod[b:e] for (b, e), dd in zip(iv, det) if dd == d])
        assert abs(samples.var() / sigma2 - 1) < 0.05, (d, samples.var())


def test_solving_the_simulated_arrays_is_the_cli_run(tmp_path):
    spec = tmp_path / "fp.yaml"
    spec.write_text(yaml.safe_dump(focal_plane()))
    done = run_cli(["run", str(spec), "--out", str(tmp_path / "cli")])
    assert done.returncode == 0, done.stderr
    history = [l.split("\t")[2].strip() for l in open(tmp_path / "cli" / "history.tsv").readlines()[1:]]
    sim = mapmaker.simulate(str(spec))
    result = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], psi=sim["psi"],
                            noise=sim["noise"], lambda_t=sim["lambda_t"], tolerance=1e-8)
    assert result.converged
    assert history_text(result.residuals) == history


def test_four_detector_angles_solve_iqu_without_modulation():
    spec = focal_plane("fixed")
    spec["noise"] = {"enabled": False}
    spec["solver"]["tolerance"] = 1e-12
    spec["solver"]["max_iterations"] = 3000
    sim = mapmaker.simulate(spec)
    result = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], nside=sim["nside"], psi=sim["psi"],
                            noise={"sigma2_k2": 1e-9, "fknee_hz": 0.5, "sample_rate_hz": sim["sample_rate_hz"]},
                            lambda_t=sim["lambda_t"], tolerance=1e-12, max_iterations=3000)
    assert result.converged
    good = result.map[0] != hp.UNSEEN
    assert good.sum() > 0.5 * np.count_nonzero(result.hits)
    # The noise-free map is the input sky in every solved pixel, to round-off (the sky is ~100 μK).
    assert np.max(np.abs(result.map[:, good] - sim["sky"][:, good])) < 1e-12
    # The first detector alone sees each pixel at one angle: nothing is left to solve.
    one = sim["detector"] == 0
    last = sim["intervals"][one][-1, 1]
    try:
        mapmaker.solve(sim["pixels"][:last], sim["tod"][:last], sim["intervals"][one], nside=sim["nside"],
                       psi=sim["psi"][:last], noise={"sigma2_k2": 1e-9, "fknee_hz": 0.5,
                                                     "sample_rate_hz": sim["sample_rate_hz"]},
                       lambda_t=sim["lambda_t"])
    except Exception as e:  # noqa: BLE001: the module's error type is the test's subject
        assert "no pixel left to solve for" in str(e), e
    else:
        raise AssertionError("one detector at one angle solved I, Q and U")
