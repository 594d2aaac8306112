"""The study's metrics (scripts/study/metrics.py) on cases with known answers."""
import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "study"))
import metrics  # noqa: E402

RNG = np.random.default_rng(12345)


def ref_image(h=64, w=48):
    y, x = np.mgrid[0:h, 0:w]
    base = 0.5 + 0.4 * np.sin(x / 7.0) * np.cos(y / 5.0)
    return np.stack([base, 0.8 * base, 0.3 + 0.1 * base], axis=2)


def test_identical_images():
    r = ref_image()
    assert metrics.rel_rmse(r, r) == 0.0
    assert metrics.mean_ratio(r, r) == 1.0
    assert metrics.worst_share(r, r) == 0.0


def test_constant_offset():
    r = ref_image()
    c = 0.037
    m = r.mean()
    assert metrics.rel_rmse(r + c, r) == pytest.approx(c / m, rel=1e-12)
    assert metrics.mean_ratio(r + c, r) == pytest.approx((m + c) / m, rel=1e-12)
    # evenly spread error: the worst 1% of pixels (31 of 3072) hold 31/3072 of it
    n = r.shape[0] * r.shape[1]
    assert metrics.worst_share(r + c, r) == pytest.approx(math.ceil(0.01 * n) / n, rel=1e-12)


def test_single_firefly_holds_all_the_error():
    r = ref_image()
    img = r.copy()
    img[10, 20, 1] += 50.0
    assert metrics.worst_share(img, r) == 1.0
    n = r.size
    assert metrics.rel_rmse(img, r) == pytest.approx(math.sqrt(50.0 ** 2 / n) / r.mean(), rel=1e-12)


def test_mask_leaves_pixels_out():
    r = ref_image()
    img = r.copy()
    img[0, 0] = 1e6                     # an emitter seen directly
    mask = np.ones(r.shape[:2], dtype=bool)
    mask[0, 0] = False
    assert metrics.rel_rmse(img, r, mask) == 0.0
    assert metrics.mean_ratio(img, r, mask) == 1.0
    assert metrics.rel_rmse(img, r) > 1.0
    with pytest.raises(ValueError):
        metrics.rel_rmse(img, r, np.zeros_like(mask))
    with pytest.raises(ValueError):
        metrics.rel_rmse(img[:-1], r)


def test_noise_and_bias_from_two_halves():
    """Synthetic renders: truth + a known bias + Gaussian noise of known sigma, 128 x 128 x 3 =
    49152 values. Standard errors of the estimates: sigma from a mean of squares, 0.3%
    (tolerance 2%); the bias floor, 0.7% (tolerance 3%); with no bias its estimate of bias^2 has
    a standard error of 1.2e-5, so 3 of them stay below 0.4 * beta / mean."""
    truth = ref_image(128, 128)
    m = truth.mean()
    sigma, beta, sigma_ref = 0.05, 0.03, 0.004
    ref = truth + RNG.normal(0, sigma_ref, truth.shape)
    h1 = truth + RNG.normal(0, sigma_ref * math.sqrt(2), truth.shape)
    h2 = truth + RNG.normal(0, sigma_ref * math.sqrt(2), truth.shape)
    # the average of two halves with sigma*sqrt(2) each has sigma_ref
    assert metrics.noise_from_halves(h1, h2) == pytest.approx(sigma_ref / m, rel=0.02)
    a = truth + beta + RNG.normal(0, sigma, truth.shape)
    b = truth + beta + RNG.normal(0, sigma, truth.shape)
    assert metrics.bias_floor(a, b, ref, ref_noise_rel=sigma_ref / m) == pytest.approx(beta / m, rel=0.03)
    # without the bias, the floor is (close to) zero: well below the bias above
    assert metrics.bias_floor(a - beta, b - beta, ref, ref_noise_rel=sigma_ref / m) < 0.4 * beta / m
    # the corrected RMSE removes the reference's variance
    img = truth + RNG.normal(0, sigma, truth.shape)
    assert metrics.rel_rmse_corrected(img, ref, ref_noise_rel=sigma_ref / m) == pytest.approx(sigma / m, rel=0.02)
    assert metrics.rel_rmse(img, ref) == pytest.approx(math.hypot(sigma, sigma_ref) / m, rel=0.02)


def test_fit_floor_and_time_to_reach():
    spp = np.array([4, 16, 64, 256, 1024])
    err = np.sqrt(0.02 ** 2 + 0.3 / spp)
    floor, b = metrics.fit_floor(spp, err)
    assert floor == pytest.approx(0.02, rel=1e-9)
    assert b == pytest.approx(0.3, rel=1e-9)
    floor0, b0 = metrics.fit_floor(spp, np.sqrt(0.3 / spp))
    assert floor0 == pytest.approx(0.0, abs=1e-6) and b0 == pytest.approx(0.3, rel=1e-6)
    # error = 1/sqrt(t): reaches 0.1 at t = 100, by log-log interpolation between t = 10 and 1000
    t = [1, 10, 1000]
    e = [1 / math.sqrt(x) for x in t]
    assert metrics.time_to_reach(t, e, 0.1) == pytest.approx(100.0, rel=1e-12)
    assert metrics.time_to_reach(t, e, 0.01) is None
    assert metrics.time_to_reach(t, e, 2.0) == 1.0
    assert metrics.interp_loglog(t, e, 100.0) == pytest.approx(0.1, rel=1e-12)
    assert metrics.interp_loglog(t, e, 5000.0) is None


def test_equal_time_mse():
    """A setting with 1/sqrt(2) of the base's error at every time has half its MSE at equal time;
    one twice as slow at the same spp, with the same error per spp, falls as 1/sqrt(t): at the
    base's time it has twice the MSE. Times outside the setting's runs are left out."""
    base = [{"spp": n, "wall_s": 0.01 * n, "rel_rmse_c": 0.4 / math.sqrt(n)} for n in (4, 16, 64, 256)]
    half = [dict(q, rel_rmse_c=q["rel_rmse_c"] / math.sqrt(2)) for q in base]
    slow = [dict(q, wall_s=2 * q["wall_s"]) for q in base]
    S = {"gather": {"nee plain": base, "half": half, "slow": slow}}
    r = metrics.equal_time_mse(S, "half")
    assert [q["spp"] for q in r] == [4, 16, 64, 256]
    assert all(q["ratio"] == pytest.approx(0.5) for q in r)
    r = metrics.equal_time_mse(S, "slow")
    assert [q["spp"] for q in r] == [16, 64, 256]  # base's 4-spp time is before slow's first run
    assert all(q["ratio"] == pytest.approx(2.0) for q in r)
    assert metrics.equal_time_mse(S, "missing") == []
