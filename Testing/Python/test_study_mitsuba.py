"""The study's ground truth: `radgather export` + scripts/study/mts.py must render the same scene
as RadGather, with the same conventions. Runs in the Mitsuba venv (Testing/run-in-mitsuba-venv.sh).
- A furnace (a closed cube, every face rho = 0.5, Le = 1) must give Le / (1 - rho) = 2.
- Every exported triangle is hit on its front side (RadGather's patch normal, from scene.json) by
  a ray along minus that normal, and Mitsuba sees the same normal.
- The camera: our image of the Cornell box matches Mitsuba's, and a mirrored one does not.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

SRC = os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RG_CLI", os.path.join(SRC, "build", "bin", "radgather"))
sys.path.insert(0, os.path.join(SRC, "scripts", "study"))
import metrics  # noqa: E402
import mts  # noqa: E402

SCENES = ["cornell_box", "occluded_room", "office"]


def export(obj, d):
    subprocess.run([CLI, "export", obj, "--dir", str(d)], check=True, capture_output=True)
    return str(d)


def furnace_obj(path, rho=0.5, le=1.0):
    # Unit cube, faces counter-clockwise seen from inside (normals inward).
    v = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    faces = [(1, 2, 3, 4), (5, 8, 7, 6), (1, 5, 6, 2), (4, 3, 7, 8), (1, 4, 8, 5), (2, 6, 7, 3)]
    with open(path, "w") as f:
        f.write("# radgather-camera eye 0.5 0.5 0.05 target 0.5 0.5 1 up 0 1 0 fovy 60\n")
        f.write("mtllib furnace.mtl\n")
        for p in v:
            f.write("v %g %g %g\n" % p)
        f.write("usemtl wall\n")
        for q in faces:
            f.write("f %d %d %d %d\n" % q)
    with open(os.path.join(os.path.dirname(path), "furnace.mtl"), "w") as f:
        f.write("newmtl wall\nKd %g %g %g\nKe %g %g %g\n" % (rho, rho, rho, le, le, le))


@pytest.fixture(scope="module")
def variant():
    return mts.pick_variant()


def test_furnace_gives_le_over_one_minus_rho(tmp_path, variant):
    obj = tmp_path / "furnace.obj"
    furnace_obj(str(obj))
    d = export(str(obj), tmp_path / "ex")
    # Two independent renders: the standard error of the image mean from their difference.
    a, _ = mts.render(d, 32, 32, 256, 1)
    b, _ = mts.render(d, 32, 32, 256, 2)
    mean = 0.5 * (a + b).mean()
    se = np.sqrt(((a - b) ** 2).mean() / 4.0 / a.size)
    # 5 standard errors, plus float32 accumulation over 256 samples (1e-5 relative)
    assert abs(mean - 2.0) < 5 * se + 2e-5, (mean, se)
    # and RadGather: the same scene, its own furnace test's tolerance (the hierarchical
    # solution's discretisation error is inherited by the one-bounce gather, bounded by eps)
    out = tmp_path / "ours.exr"
    subprocess.run([CLI, "render", str(obj), "--size", "32", "32", "--spp", "64", "--estimator", "nee",
                    "--out", str(out), "--png", "none", "--quiet"], check=True)
    ours = mts.read_exr(str(out)).mean()
    assert abs(ours - 2.0) < 0.01 * 2.0, ours


def read_ply(path):
    with open(path, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            header += f.readline()
        nv = int(header.split(b"element vertex ")[1].split()[0])
        nf = int(header.split(b"element face ")[1].split()[0])
        xyz = np.frombuffer(f.read(12 * nv), dtype="<f4").reshape(nv, 3)
        rec = np.frombuffer(f.read(13 * nf), dtype=np.dtype([("n", "u1"), ("i", "<i4", 3)]))
    assert (rec["n"] == 3).all()
    return xyz.astype(np.float64), rec["i"]


@pytest.mark.parametrize("scene", SCENES)
def test_every_triangle_is_hit_on_its_front(tmp_path, scene):
    d = export(os.path.join(SRC, "Data", scene + ".obj"), tmp_path / scene)
    mts.mi.set_variant("scalar_rgb")  # one ray at a time
    try:
        sc = mts.mi.load_dict(mts.scene_dict(d, 8, 8, 1, 1))
        with open(os.path.join(d, "scene.json")) as f:
            ex = json.load(f)
        diag = np.linalg.norm(np.subtract(ex["bounds"]["max"], ex["bounds"]["min"]))
        ids = {s.id(): s for s in sc.shapes()}
        checked = 0
        for k, m in enumerate(ex["materials"]):
            xyz, tri = read_ply(os.path.join(d, m["ply"]))
            assert len(m["triangle_normals"]) == len(tri)
            for t, (i, j, l) in enumerate(tri):
                p0, p1, p2 = xyz[i], xyz[j], xyz[l]
                n = np.asarray(m["triangle_normals"][t])  # RadGather's patch normal: its front
                c = (p0 + p1 + p2) / 3
                o = c + 1e-4 * diag * n
                si = sc.ray_intersect(mts.mi.Ray3f(o.tolist(), (-n).tolist()))
                assert si.is_valid(), (scene, m["name"], t)
                assert si.shape.id() == "m%d" % k and si.prim_index == t, (scene, m["name"], t, si.shape.id())
                assert np.dot(np.array(si.n), n) > 0.999, (scene, m["name"], t)  # front side, same normal
                checked += 1
        assert len(ids) == len(ex["materials"]) and checked >= ex["patches"]
    finally:
        mts.pick_variant()


def test_camera_matches_ours(tmp_path, variant):
    obj = os.path.join(SRC, "Data", "cornell_box.obj")
    d = export(obj, tmp_path / "cb")
    ref, _ = mts.render(d, 64, 64, 256, 3)
    mask = ~mts.emitter_mask(d, 64, 64)
    out = tmp_path / "ours.exr"
    subprocess.run([CLI, "render", obj, "--size", "64", "64", "--spp", "64", "--estimator", "nee",
                    "--out", str(out), "--png", "none", "--quiet"], check=True)
    ours = mts.read_exr(str(out))
    # Measured: 10% at 256^2 (noise of both images and the solution's 2% bias); at 64^2 each pixel
    # averages 16 times the area. A mirrored or flipped camera puts the red wall where the green
    # one is: over 100%.
    assert metrics.rel_rmse(ours, ref, mask) < 0.2
    assert metrics.rel_rmse(ours[:, ::-1], ref, mask) > 0.5
    assert metrics.rel_rmse(ours[::-1], ref, mask) > 0.5
    assert abs(metrics.mean_ratio(ours, ref, mask) - 1) < 0.05


def test_unbiased_gather_converges_to_mitsuba(tmp_path, variant):
    # `--unbiased` continues paths where the one-bounce gather reads L~, with L~ as a control
    # variate: its image mean must match Mitsuba's, however coarse the solution. At patch level
    # (`--eps 1e30`, no refinement) the one-bounce gather's mean is off by far more than the
    # standard errors (both measured from two independent images each: pixels independent).
    obj = os.path.join(SRC, "Data", "cornell_box.obj")
    d = export(obj, tmp_path / "cb")
    mask = ~mts.emitter_mask(d, 64, 64)
    halves = [mts.render(d, 64, 64, 1024, seed)[0] for seed in (5, 6)]

    def mean_se(a, b):
        m = 0.5 * (a + b)[mask].mean()
        return m, np.sqrt(((a - b)[mask] ** 2).mean() / 4.0 / a[mask].size)

    ref, se_ref = mean_se(*halves)

    def ours(extra):
        imgs = []
        for seed in (1, 2):
            out = tmp_path / ("ours%d.exr" % seed)
            subprocess.run([CLI, "render", obj, "--size", "64", "64", "--spp", "128", "--estimator", "nee",
                            "--eps", "1e30", "--seed", str(seed), "--out", str(out), "--png", "none", "--quiet"]
                           + extra, check=True)
            imgs.append(mts.read_exr(str(out)))
        return mean_se(*imgs)

    ub, se_ub = ours(["--unbiased", "0.5"])
    one, se_one = ours([])
    se = np.hypot(se_ref, se_ub)
    print("mitsuba %.5f +- %.5f, unbiased %.5f +- %.5f, one-bounce %.5f +- %.5f" % (ref, se_ref, ub, se_ub, one, se_one))
    assert abs(ub - ref) < 4 * se, (ub, ref, se)
    assert abs(one - ref) > 10 * np.hypot(se_ref, se_one), (one, ref)
