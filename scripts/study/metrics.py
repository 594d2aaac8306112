"""The study's error metrics, the same for every image (ours and Mitsuba's). Images are HxWx3
arrays of radiance; `mask` is True for the pixels that count (those that do not see an emitter
directly). Pure numpy, tested by Testing/Python/test_study_metrics.py."""
import math

import numpy as np


def _masked(img, ref, mask):
    img = np.asarray(img, dtype=np.float64)
    ref = np.asarray(ref, dtype=np.float64)
    if img.shape != ref.shape:
        raise ValueError("image %s and reference %s differ in shape" % (img.shape, ref.shape))
    if mask is None:
        mask = np.ones(img.shape[:2], dtype=bool)
    if mask.shape != img.shape[:2]:
        raise ValueError("mask %s does not match the image %s" % (mask.shape, img.shape))
    if not mask.any():
        raise ValueError("the mask leaves no pixel")
    return img[mask], ref[mask]


def rel_rmse(img, ref, mask=None):
    """sqrt(mean over pixels and channels of (img - ref)^2) / mean(ref)."""
    return rel_rmse_corrected(img, ref, mask, 0.0)


def rel_rmse_corrected(img, ref, mask=None, ref_noise_rel=0.0):
    """rel_rmse with the reference's own variance removed: sqrt(max(0, MSE - (ref_noise_rel *
    mean(ref))^2)) / mean(ref). An independent image's MSE against a noisy reference is its own
    MSE against the truth plus the reference's variance, so this estimates the former."""
    a, r = _masked(img, ref, mask)
    m = r.mean()
    if not m > 0:
        raise ValueError("the reference's mean is not positive")
    return float(math.sqrt(max(0.0, ((a - r) ** 2).mean() - (ref_noise_rel * m) ** 2)) / m)


def mean_ratio(img, ref, mask=None):
    """The image mean over the reference mean (1 = no bias in the mean)."""
    a, r = _masked(img, ref, mask)
    return float(a.mean() / r.mean())


def worst_share(img, ref, mask=None, fraction=0.01):
    """Share of the squared error (summed over channels per pixel) held by the worst `fraction`
    of pixels, at least one pixel. 1 when a single pixel holds all the error; about `fraction`
    for error spread evenly; 0 for identical images."""
    a, r = _masked(img, ref, mask)
    e = ((a - r) ** 2).sum(axis=1)
    total = e.sum()
    if total == 0:
        return 0.0
    k = max(1, int(math.ceil(fraction * e.size)))
    top = np.partition(e, e.size - k)[e.size - k:]
    return float(top.sum() / total)


def noise_from_halves(h1, h2, mask=None):
    """Relative RMS error of the average (h1 + h2)/2 of two independent renders: the variance of
    the average is mean((h1 - h2)^2) / 4, whatever the per-pixel sampling (stratified or not)."""
    a, b = _masked(h1, h2, mask)
    m = 0.5 * (a + b).mean()
    return float(math.sqrt(((a - b) ** 2).mean() / 4.0) / m)


def bias_floor(a, b, ref, mask=None, ref_noise_rel=0.0):
    """Relative RMS bias of an estimator from two independent renders a, b of it: the MSE of
    their average against the reference, minus the average's variance (mean((a-b)^2)/4) and the
    reference's (ref_noise_rel * mean(ref))^2. Clamped at 0."""
    x, y = _masked(a, b, mask)
    _, r = _masked(a, ref, mask)
    m = r.mean()
    mse = ((0.5 * (x + y) - r) ** 2).mean()
    var = ((x - y) ** 2).mean() / 4.0 + (ref_noise_rel * m) ** 2
    return float(math.sqrt(max(0.0, mse - var)) / m)


def fit_floor(spp, err):
    """Fit of err^2 = a + b/spp with a, b >= 0 (error = bias floor + noise that falls as
    1/sqrt(spp)), by least squares on the relative residuals (a + b/spp - err^2) / err^2, so that
    the low-spp points, whose squared errors are largest, do not hide the floor. Returns
    (floor = sqrt(a), b)."""
    spp = np.asarray(spp, dtype=np.float64)
    e2 = np.asarray(err, dtype=np.float64) ** 2
    w = 1.0 / e2
    X = np.stack([np.ones_like(spp), 1.0 / spp], axis=1) * w[:, None]
    sol, *_ = np.linalg.lstsq(X, e2 * w, rcond=None)
    a, b = float(sol[0]), float(sol[1])
    if a < 0:  # no floor visible: pure 1/spp
        x = (1 / spp) * w
        a, b = 0.0, float((x * (e2 * w)).sum() / (x * x).sum())
    if b < 0:  # no noise visible: constant
        a, b = float((e2 * w * w).sum() / (w * w).sum()), 0.0
    return math.sqrt(a), b


def time_to_reach(times, errs, target):
    """First time at which a curve (points sorted by time) reaches `target`, by log-log
    interpolation between measured points. None if it is not reached within the points."""
    pts = sorted(zip(times, errs))
    if pts and pts[0][1] <= target:
        return float(pts[0][0])
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e1 <= target < e0:
            f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return float(math.exp(math.log(t0) + f * (math.log(t1) - math.log(t0))))
    return None


def interp_loglog(xs, ys, x):
    """y at x on the log-log polyline through (xs, ys) sorted by x; None outside the range."""
    pts = sorted(zip(xs, ys))
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1:
            if x1 == x0:
                return float(y0)
            f = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return float(math.exp(math.log(y0) + f * (math.log(y1) - math.log(y0))))
    return None


def equal_time_mse(S, label, base="nee plain"):
    """At each of `base`'s runs, the MSE of `label` at the same end-to-end time over base's:
    label's rel_rmse_c on its log-log polyline over wall time (interp_loglog; times outside
    label's runs are left out). A list of {spp, wall_s, ratio} (base's spp and time)."""
    x = S["gather"].get(label, [])
    times = [q["wall_s"] for q in x]
    errs = [max(q["rel_rmse_c"], 1e-6) for q in x]
    out = []
    for p in sorted(S["gather"].get(base, []), key=lambda q: q["wall_s"]):
        e = interp_loglog(times, errs, p["wall_s"])
        if e is not None:
            out.append({"spp": p["spp"], "wall_s": p["wall_s"], "ratio": (e / max(p["rel_rmse_c"], 1e-6)) ** 2})
    return out
