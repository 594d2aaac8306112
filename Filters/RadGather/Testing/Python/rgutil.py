"""Helpers of the RadGather filter tests: running the pipeline, reading images as numpy
arrays, and the statistical image comparison used against the baselines."""
import os
import shutil
import tempfile

import numpy as np

import radgather
from vtkmodules.util.numpy_support import vtk_to_numpy

DATA = os.environ.get("RG_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", "Data"))
BASELINES = os.environ.get("RG_BASELINE_DIR",
                           os.path.join(os.path.dirname(__file__), "..", "Data", "Baseline"))
CORNELL = os.path.join(DATA, "cornell_box.obj")

# The image the baselines hold: small, quick (about 0.1 s to solve, 0.1 s to gather).
SIZE, SPP = 64, 16


def image_arrays(img):
    """vtkImageData -> dict of (H, W, c) arrays, row 0 = bottom (VTK order)."""
    nx, ny, _ = img.GetDimensions()
    pd = img.GetPointData()
    out = {}
    for name, c in (("Radiance", 3), ("StdError", 3), ("Samples", 1)):
        a = pd.GetArray(name)
        assert a is not None, name
        out[name] = vtk_to_numpy(a).reshape(ny, nx, c).astype(np.float64)
    return out


def read_exr(path):
    r = radgather.vtkRGEXRReader()
    r.SetFileName(path)
    r.Update()
    return image_arrays(r.GetOutput())


def gather(obj=CORNELL, **kw):
    """Run the whole pipeline and return (pipeline dict, image arrays)."""
    opts = dict(width=SIZE, height=SIZE, spp=SPP)
    opts.update(kw)
    p = radgather.pipeline(obj, **opts)
    assert p["gather"].GetExecutive().Update() == 1
    return p, image_arrays(p["gather"].GetOutput())


def moved_light_scene(directory, dx=60.0):
    """A copy of the Cornell box with the light moved by dx mm along x."""
    src = open(CORNELL).read().splitlines()
    out, in_light = [], False
    for line in src:
        if line.startswith("o "):
            in_light = line.strip() == "o light"
        if in_light and line.startswith("v "):
            x, y, z = (float(t) for t in line.split()[1:4])
            line = "v %g %g %g" % (x + dx, y, z)
        out.append(line)
    path = os.path.join(directory, "cornell_box.obj")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    shutil.copy(os.path.join(DATA, "cornell_box.mtl"), directory)
    return path


# ---- the comparison ---------------------------------------------------------------------
# Given the radiosity solution, every pixel of a gathered image is an independent Monte Carlo
# mean with its own estimated standard error se (the Core gives it per pixel and channel).
# For two renderings of the same expectation (another gather seed, another thread count) the
# per-pixel difference d = a - b has Var(d) = se_a^2 + se_b^2, and z = d / sqrt(se_a^2 + se_b^2)
# is symmetric about 0: swapping the two independent, identically distributed renderings
# flips its sign. Three tests, each with a false-alarm rate we can state:
#  * pixels:  at most PIXEL_FRACTION of the |z| exceed PIXEL_K. z is roughly a t variable
#             with ~2(spp-1) = 30 degrees of freedom, P(|t30| > 4) = 4e-4, so 1 % leaves a
#             margin of 25x for the heavier tails of 16-sample means.
#  * global:  per channel the self-normalised sum T = sum(z) / sqrt(sum(z^2)). For independent
#             symmetric z the signs are fair coins given the |z|, so Hoeffding's inequality
#             bounds P(|T| > t) <= 2 exp(-t^2 / 2) whatever the tails: t = 4.5 gives 8e-5 per
#             channel.
#  * blocks:  the same T over each 8 x 8 block and channel; (64/8)^2 x 3 = 192 tests, and
#             t = 5 gives, by Bonferroni, 192 * 2 exp(-12.5) = 1.4e-3 for the whole image.
# A pixel where both standard errors are 0 (background, zero-variance estimates) must agree to
# float precision (the floor below). T sees a bias of a few per cent of the radiance (a wrong
# pdf normalisation, a lost channel, a moved light), which no per-pixel test at 16 spp can.
PIXEL_K, PIXEL_FRACTION = 4.0, 0.01
BLOCK, BLOCK_T = 8, 5.0
GLOBAL_T = 4.5


def _selfnorm(z, axis):
    return z.sum(axis=axis) / np.sqrt(np.maximum((z * z).sum(axis=axis), 1e-300))


def compare(a, b):
    """Statistics and verdict of image a against reference b (dicts from image_arrays)."""
    La, Lb = a["Radiance"], b["Radiance"]
    assert La.shape == Lb.shape, (La.shape, Lb.shape)
    d = La - Lb
    var = a["StdError"] ** 2 + b["StdError"] ** 2
    floor = (1e-6 * np.maximum(np.abs(La), np.abs(Lb))) ** 2 + 1e-30
    z = d / np.sqrt(var + floor)
    pixel_fraction = float(np.mean(np.abs(z) > PIXEL_K))
    H, W, _ = z.shape
    hb, wb = H // BLOCK, W // BLOCK
    zb = z[: hb * BLOCK, : wb * BLOCK].reshape(hb, BLOCK, wb, BLOCK, 3)
    block_t = float(np.max(np.abs(_selfnorm(zb, (1, 3)))))
    global_t = np.abs(_selfnorm(z, (0, 1)))
    result = {
        "pixel_fraction": pixel_fraction,
        "max_block_t": block_t,
        "global_t": [float(g) for g in global_t],
        "mean_a": [float(m) for m in La.mean(axis=(0, 1))],
        "mean_b": [float(m) for m in Lb.mean(axis=(0, 1))],
    }
    result["passed"] = bool(pixel_fraction <= PIXEL_FRACTION and block_t <= BLOCK_T and
                            np.all(global_t <= GLOBAL_T))
    return result


def tmpdir():
    return tempfile.TemporaryDirectory(prefix="rgtest-")
