"""mapmaker.fit_noise (issue 30): the noise model fitted to a noise-only TOD
recovers the simulated sigma2, f_knee and alpha within their errors, and the
map solved with the fitted model equals the map with the true one within a
small fraction of the map noise."""
import numpy as np

import mapmaker
from conftest import SCAN, SCAN_OVERRIDES


def noise_only(alpha, realisation):
    return mapmaker.simulate(SCAN, overrides=SCAN_OVERRIDES + ["sky.enabled=false", f"noise.alpha={alpha}",
                                                               f"noise.realisation={realisation}"])


def test_the_fit_recovers_the_simulated_model_within_its_errors():
    pulls = []
    for r in range(5):
        sim = noise_only(1.6, r)
        noise, errors = mapmaker.fit_noise(sim["tod"], sim["intervals"], sample_rate_hz=sim["noise"]["sample_rate_hz"])
        for key in ("sigma2_k2", "fknee_hz", "alpha"):
            pulls += list((noise[key] - sim["noise"][key]) / errors[key])
    pulls = np.abs(np.array(pulls))
    assert np.mean(pulls < 2) >= 0.85, pulls
    assert pulls.max() < 4.5, pulls


def test_the_map_from_the_fitted_model_is_the_true_models_within_the_noise():
    """With apodized rows: a fitted alpha above 2 (2.28 on one interval here)
    band-limited to lambda_t = 128 without apodization gives rows whose sum is
    negative, and the I map's large scales blow up (docs/python.md)."""
    sim = noise_only(2.0, 0)
    noise, _ = mapmaker.fit_noise(sim["tod"], sim["intervals"], sample_rate_hz=sim["noise"]["sample_rate_hz"])
    kw = dict(nside=sim["nside"], psi=sim["psi"], lambda_t=sim["lambda_t"], apodize=True, tolerance=1e-8)
    true = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], noise=sim["noise"], **kw)
    fitted = mapmaker.solve(sim["pixels"], sim["tod"], sim["intervals"], noise=noise, **kw)
    seen = true.map[0] != mapmaker.UNSEEN
    assert np.array_equal(seen, fitted.map[0] != mapmaker.UNSEEN)
    m_true, m_fit = true.map[:, seen], fitted.map[:, seen]
    m_true = m_true - m_true.mean(axis=1, keepdims=True)  # the I offset is unconstrained (docs/method.md)
    m_fit = m_fit - m_fit.mean(axis=1, keepdims=True)
    ratio = np.std(m_fit - m_true, axis=1) / np.std(m_true, axis=1)
    assert np.all(ratio < 0.1), ratio  # measured: 3.3 % in I, 1.1 and 1.3 % in Q and U


def test_fit_noise_names_a_bad_interval():
    import pytest
    with pytest.raises(ValueError, match="interval 0"):
        mapmaker.fit_noise(np.zeros(10), np.array([[0, 10]]), sample_rate_hz=50.0)


def test_flagged_samples_are_left_out_of_the_fit():
    """A 1 K glitch in 2 % of the samples wrecks the fit unless flags= says
    they are not noise; with it the simulated model is found within 3 of its
    errors in every interval."""
    sim = noise_only(1.6, 0)
    tod = sim["tod"].copy()
    flags = np.random.default_rng(1).random(tod.size) < 0.02
    tod[flags] += 1.0
    rate = sim["noise"]["sample_rate_hz"]
    wrecked, _ = mapmaker.fit_noise(tod, sim["intervals"], sample_rate_hz=rate)
    fitted, errors = mapmaker.fit_noise(tod, sim["intervals"], sample_rate_hz=rate, flags=flags)
    assert np.all(wrecked["sigma2_k2"] > 100 * sim["noise"]["sigma2_k2"]), wrecked
    for key in ("sigma2_k2", "fknee_hz", "alpha"):
        pulls = np.abs(fitted[key] - sim["noise"][key]) / errors[key]
        assert np.all(pulls < 3), (key, pulls)
