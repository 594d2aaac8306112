"""Mitsuba 3 ground truth for the study: the scene that `radgather export` wrote, rendered with
Mitsuba's unidirectional path tracer (unbiased; Russian roulette from depth 5) through the same
pinhole camera with a box pixel filter (each sample counts for the pixel it falls in only).

Conventions shared with RadGather, checked by Testing/Python/test_study.py:
- one-sided diffuse surfaces (Mitsuba's `diffuse` is black from behind, like our patches);
- area emitters emit radiance Ke from the front side only;
- RGB variants: reflectance and radiance are per channel, exactly as in our solver;
- `fov_axis` y is our vertical field of view; row 0 of the image is its top.
"""
import json
import os
import time

import numpy as np

_LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"
if os.path.exists(_LLVM) and "DRJIT_LIBLLVM_PATH" not in os.environ:
    os.environ["DRJIT_LIBLLVM_PATH"] = _LLVM

import mitsuba as mi  # noqa: E402


def pick_variant(preferred=None):
    """llvm_ad_rgb when Dr.Jit finds an LLVM (Debian's libllvm19), else scalar_rgb."""
    wanted = [preferred] if preferred else ["llvm_ad_rgb", "scalar_rgb"]
    for v in wanted:
        try:
            mi.set_variant(v)
            mi.Float(1.0)  # forces the JIT back end to load
            return v
        except Exception:  # noqa: BLE001 (an absent LLVM raises several kinds)
            continue
    raise RuntimeError("no usable Mitsuba variant among %s" % wanted)


def load_export(export_dir):
    with open(os.path.join(export_dir, "scene.json")) as f:
        return json.load(f)


def scene_dict(export_dir, width, height, spp, seed, camera=None, max_depth=-1, override=None):
    """The Mitsuba scene of an export. override(material) may return a changed material dict
    (reflectance, emission), e.g. for the emitter mask."""
    ex = load_export(export_dir)
    cam = camera or ex["camera"]
    T = mi.ScalarTransform4f
    d = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": max_depth, "hide_emitters": False},
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": float(cam["fovy_deg"]),
            "to_world": T().look_at(origin=cam["eye"], target=cam["target"], up=cam["up"]),
            "film": {"type": "hdrfilm", "width": int(width), "height": int(height),
                     "rfilter": {"type": "box"}, "pixel_format": "rgb", "component_format": "float32"},
            "sampler": {"type": "independent", "sample_count": int(spp), "seed": int(seed)},
        },
    }
    for k, m in enumerate(ex["materials"]):
        if override:
            m = override(m)
        shape = {
            "type": "ply",
            "filename": os.path.join(export_dir, m["ply"]),
            "face_normals": True,
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(m["reflectance"])}},
        }
        if max(m["emission"]) > 0:
            shape["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": list(m["emission"])}}
        d["m%d" % k] = shape
    return d


def render(export_dir, width, height, spp, seed, **kw):
    """Returns (image HxWx3 float64, seconds of mi.render including JIT compilation)."""
    scene = mi.load_dict(scene_dict(export_dir, width, height, spp, seed, **kw))
    t0 = time.perf_counter()
    img = mi.render(scene, spp=int(spp), seed=int(seed))
    arr = np.array(img, dtype=np.float64)
    return arr[:, :, :3], time.perf_counter() - t0


def render_chunked(export_dir, width, height, spp, seed, chunk=1024, progress=None, **kw):
    """spp samples as independent chunks (seeds seed, seed+1, ...) averaged: bounded memory and
    progress for long references."""
    scene = mi.load_dict(scene_dict(export_dir, width, height, min(spp, chunk), seed, **kw))
    acc = np.zeros((height, width, 3))
    done, k, t0 = 0, 0, time.perf_counter()
    while done < spp:
        n = min(chunk, spp - done)
        img = mi.render(scene, spp=n, seed=int(seed) * 100003 + k)
        acc += np.array(img, dtype=np.float64)[:, :, :3] * n
        done += n
        k += 1
        if progress:
            progress(done, spp, time.perf_counter() - t0)
    return acc / spp, time.perf_counter() - t0


def emitter_mask(export_dir, width, height, spp=256, dilate=1):
    """Pixels that see an emitter directly (any sample of the box filter), grown by `dilate`
    pixels: the pixels the metrics leave out. Rendered with max_depth 1 and black surfaces."""
    def black(m):
        m = dict(m)
        m["reflectance"] = [0.0, 0.0, 0.0]
        return m
    img, _ = render(export_dir, width, height, spp, 7, max_depth=1, override=black)
    mask = img.max(axis=2) > 0
    for _ in range(dilate):
        g = mask.copy()
        g[1:, :] |= mask[:-1, :]
        g[:-1, :] |= mask[1:, :]
        g[:, 1:] |= mask[:, :-1]
        g[:, :-1] |= mask[:, 1:]
        mask = g
    return mask


def write_exr(path, img):
    mi.util.write_bitmap(path, np.ascontiguousarray(img, dtype=np.float32), write_async=False)


def read_exr(path):
    """RGB of an EXR as HxWx3 float64, found by channel name (our files hold R, G, B,
    StdError.R/G/B and Samples; EXR stores channels in alphabetical order)."""
    b = mi.Bitmap(path)
    s = b.struct_()
    names = [s[i].name for i in range(len(s))]
    arr = np.array(b, dtype=np.float64)
    if arr.ndim == 2:
        arr = arr[:, :, None]
    try:
        return arr[:, :, [names.index(c) for c in ("R", "G", "B")]]
    except ValueError:
        raise ValueError("%s has no R, G, B channels (it has %s)" % (path, names))
