"""Gathered images against the baseline ../Data/Baseline/cornell_nee_64.exr (the default
estimator, nee, 64 x 64, 16 spp, gather seed 1; made by
scripts/make-baselines.sh). The comparison (rgutil.compare, thresholds justified there) must
let through what does not change the expectation (gather seed, thread count) and must fail
each of: a wrong pdf, a missing colour channel, a moved light."""
import os

import numpy as np
import pytest

import rgutil

BASELINE = os.path.join(rgutil.BASELINES, "cornell_nee_64.exr")


@pytest.fixture(scope="module")
def baseline():
    return rgutil.read_exr(BASELINE)


@pytest.fixture(scope="module")
def seed2():
    return rgutil.gather(seed=2)[1]


def test_baseline_against_itself(baseline):
    r = rgutil.compare(baseline, baseline)
    assert r["passed"] and r["pixel_fraction"] == 0 and r["max_block_t"] == 0


@pytest.mark.parametrize("seed", [2, 3])
def test_other_seed_passes(baseline, seed):
    _, img = rgutil.gather(seed=seed)
    r = rgutil.compare(img, baseline)
    assert r["passed"], r
    # and the images really differ (the test is not comparing a copy)
    assert not np.array_equal(img["Radiance"], baseline["Radiance"])


@pytest.mark.parametrize("threads", [1, 2])
def test_thread_count_passes(baseline, threads):
    _, img = rgutil.gather(seed=2, threads=threads)
    r = rgutil.compare(img, baseline)
    assert r["passed"], r


def test_thread_count_is_bit_identical():
    a = rgutil.gather(seed=2, threads=1)[1]["Radiance"]
    b = rgutil.gather(seed=2, threads=2)[1]["Radiance"]
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("factor", [0.97, 1.03])
def test_wrong_pdf_fails(baseline, seed2, factor):
    """A pdf off by 3 % scales every estimate by 1/(1 +- 0.03)."""
    bad = dict(seed2, Radiance=seed2["Radiance"] * factor)
    r = rgutil.compare(bad, baseline)
    assert not r["passed"], r
    assert min(r["global_t"]) > rgutil.GLOBAL_T, r  # every channel sees it


def test_missing_channel_fails(baseline, seed2):
    L = seed2["Radiance"].copy()
    L[..., 2] = 0.0
    r = rgutil.compare(dict(seed2, Radiance=L), baseline)
    assert not r["passed"], r
    assert r["global_t"][2] > rgutil.GLOBAL_T and max(r["global_t"][:2]) <= rgutil.GLOBAL_T, r


def test_moved_light_fails(baseline):
    """The light moved 60 mm along x (a copy of the scene): the block test sees it."""
    with rgutil.tmpdir() as d:
        _, img = rgutil.gather(obj=rgutil.moved_light_scene(d, 60.0), seed=2)
    r = rgutil.compare(img, baseline)
    assert not r["passed"], r
    assert r["max_block_t"] > rgutil.BLOCK_T, r
