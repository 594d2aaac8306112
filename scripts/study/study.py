#!/usr/bin/env python3
"""What accuracy costs in time: every RadGather setting measured against an independent path
tracer (Mitsuba 3), with plots and a report. Run through scripts/study.sh, which builds RadGather
and makes the Mitsuba venv:

  bash scripts/study.sh [--quick] [--out DIR] [--scenes a,b] [--threads N] [--readme]

Writes DIR (default out/study): report.md, study.json (every measurement, the machine, the
versions, the commit), *.png plots, refs/ (cached Mitsuba references, keyed by a hash of the
exported scene, camera, size and sample count) and runs/ (images kept for the report).
--quick is the CI smoke mode (small images, few samples, solves at eps 2e-4; under 2 minutes on 2 cores).
--readme rewrites the README's study section and Benchmarks/results/study.png (full mode only).
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import metrics  # noqa: E402

SCENES = {
    "cornell_box": "Data/cornell_box.obj",
    "occluded_room": "Data/occluded_room.obj",
    "office": "Data/office.obj",
}

# The final gather's settings. spp ladders stop early when one run passes the time cap.
FULL_LADDER = [4, 16, 64, 256, 1024]
GATHER = [
    # label, radgather render arguments, highest spp (full mode)
    ("hemisphere", ["--estimator", "hemisphere"], 256),
    ("nee", ["--estimator", "nee"], 1024),
    # the paper's NEE: the cosine hemisphere, one sample of it per gather sample, reading each
    # element's average
    ("nee plain", ["--estimator", "nee", "--guide", "0", "--indirect-samples", "1", "--read", "flat"], 256),
    # the default before 2026-12-23: the linear read with the neighbours' corner values
    ("nee linear", ["--estimator", "nee", "--read", "linear"], 256),
    # the default before 2026-12-22: guided, one hemisphere sample per gather sample
    ("nee M1", ["--estimator", "nee", "--indirect-samples", "1"], 256),
    ("nee K2", ["--estimator", "nee", "--bounces", "2"], 256),
    ("nee K3", ["--estimator", "nee", "--bounces", "3"], 64),
    # the unbiased gather: L~ as control variate of a continued path (no bias floor)
    ("nee unbiased", ["--estimator", "nee", "--unbiased", "0.5"], 256),
    ("mis", ["--estimator", "mis"], 256),
    ("formfactors", ["--estimator", "formfactors"], 1),
    ("links A", ["--estimator", "links", "--method", "A"], 256),
    ("links B", ["--estimator", "links", "--method", "B"], 256),
    ("links B sum", ["--estimator", "links", "--method", "B", "--colour", "sum"], 64),
    ("links C", ["--estimator", "links", "--method", "C"], 64),
    ("links D", ["--estimator", "links", "--method", "D"], 64),
    ("links B K16", ["--estimator", "links", "--method", "B", "--hit-samples", "16"], 64),
    ("flat", ["--estimator", "flat"], 16),
    ("gouraud", ["--estimator", "gouraud"], 16),
]
KEEP_SPP = 64  # images kept for the report's panels
DEFAULT_EPS = 5e-5  # RadiosityOptions::eps


def setting_args(kind, value):
    """The radgather options of one solver setting of the sweep."""
    return {"eps": ["--eps", str(value)], "vis_rays": ["--vis-rays", str(value)],
            "patch_size": ["--patch-size", str(value)]}[kind]


class Study:
    def __init__(self, a):
        self.a = a
        self.set_mode(a.quick)
        self.out = os.path.abspath(a.out)
        self.radgather = os.path.join(a.build, "bin", "radgather")
        self.threads = a.threads
        self.t_start = time.perf_counter()
        self.solutions = {}
        os.makedirs(os.path.join(self.out, "runs"), exist_ok=True)
        os.makedirs(os.path.join(self.out, "refs"), exist_ok=True)
        self.J = {"schema": "radgather-study-1", "quick": self.quick, "size": [self.size, self.size],
                  "threads": self.threads, "scenes": {}}

    def set_mode(self, quick):
        """The quick (CI) or full study's image size, reference samples and time cap per run."""
        self.quick = quick
        self.size = 128 if quick else 256
        self.ref_spp = 512 if quick else 8192
        self.cap_s = 8 if quick else 30  # stop a ladder after a run this long

    def log(self, msg):
        print("[study %6.1f s] %s" % (time.perf_counter() - self.t_start, msg), flush=True)

    # ---------------------------------------------------------------- environment
    def environment(self):
        import mts
        cpu = "unknown"
        try:
            with open("/proc/cpuinfo") as f:
                for line in f:
                    if line.startswith("model name"):
                        cpu = line.split(":", 1)[1].strip()
                        break
        except OSError:
            pass
        def git(*args):
            try:
                return subprocess.run(["git", "-C", SRC] + list(args), capture_output=True, text=True,
                                      check=True).stdout.strip()
            except Exception:  # noqa: BLE001
                return "unknown"
        import matplotlib
        import drjit
        self.J["machine"] = {"cpu": cpu, "cores": os.cpu_count(), "threads_used": self.threads,
                             "memory_gib": round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1),
                             "os": platform.platform()}
        self.J["versions"] = {"radgather_commit": git("rev-parse", "HEAD"),
                              "radgather_dirty": git("status", "--porcelain", "--untracked-files=no") != "",
                              "mitsuba": mts.mi.__version__, "drjit": drjit.__version__,
                              "mitsuba_variant": self.variant, "numpy": np.__version__,
                              "matplotlib": matplotlib.__version__, "python": platform.python_version()}
        self.J["date"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")

    # ---------------------------------------------------------------- our renderer
    SOLVER_OPTS = ("--eps", "--vis-rays", "--patch-size")

    @staticmethod
    def split_args(args):
        """A run's arguments as (solver options, render options)."""
        solver, render, i = [], [], 0
        while i < len(args):
            (solver if args[i] in Study.SOLVER_OPTS else render).extend(args[i:i + 2])
            i += 2
        return solver, render

    def proc(self, cmd):
        """One radgather process: wall time, peak RSS (MiB)."""
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        err = p.stderr.read().decode(errors="replace")
        p.stderr.close()
        if os.waitstatus_to_exitcode(status) != 0:
            raise RuntimeError("%s failed:\n%s" % (" ".join(cmd), err))
        return wall, ru.ru_maxrss / 1024.0

    def solution(self, obj, solver_args):
        """The scene solved once per solver setting (`radgather solve --solution`), kept while the
        scene is measured: every gather run at that setting renders it. Its cost, load + mesh +
        radiosity (not the writing of the .vtm), is added to each run's end-to-end time."""
        key = (obj, tuple(solver_args))
        if key not in self.solutions:
            d = os.path.join(self.out, "runs", "solutions")
            os.makedirs(d, exist_ok=True)
            base = os.path.join(d, "s%d" % len(self.solutions))
            cmd = [self.radgather, "solve", obj, "--out", "", "--solution", base + ".vtm", "--stats", base + ".json",
                   "--quiet", "--threads", str(self.threads)] + solver_args
            wall, rss = self.proc(cmd)
            with open(base + ".json") as f:
                st = json.load(f)
            t = st["time_s"]
            self.solutions[key] = {"vtm": base + ".vtm", "stats": st, "peak_rss_mib": rss, "process_wall_s": wall,
                                   "solve_s": t["load"] + t["mesh"] + t["radiosity_total"]}
        return self.solutions[key]

    def drop_solutions(self):
        self.solutions = {}
        shutil.rmtree(os.path.join(self.out, "runs", "solutions"), ignore_errors=True)

    def run(self, obj, args, tag, keep=False):
        """One gather of the scene's solution at this run's solver setting: wall time end to end
        (the solve's, plus the render process's without its reading of the solution), peak
        memory, its stats and its image."""
        exr = os.path.join(self.out, "runs", tag + ".exr")
        js = os.path.join(self.out, "runs", tag + ".json")
        if self.quick and "--eps" not in args:
            args = args + ["--eps", "2e-4"]  # the smoke run: a coarser solve than the default's
        solver_args, render_args = self.split_args(args)
        sol = self.solution(obj, solver_args)
        cmd = [self.radgather, "render", "--solution", sol["vtm"], "--out", exr, "--png", "none", "--stats", js,
               "--quiet", "--threads", str(self.threads), "--size", str(self.size), str(self.size)] + render_args
        wall, rss = self.proc(cmd)
        with open(js) as f:
            st = json.load(f)
        img = self.mts.read_exr(exr)
        if not keep:
            os.remove(exr)
        g, r = st["gather"], sol["stats"]["radiosity"]
        t = dict(st["time_s"])
        t_read = t.pop("load")
        for k in ("load", "mesh", "initial_links", "refine", "solve", "radiosity_total"):
            t[k] = sol["stats"]["time_s"][k]
        rec = {"wall_s": sol["solve_s"] + wall - t_read, "render_process_s": wall, "solution_read_s": t_read,
               "peak_rss_mib": max(rss, sol["peak_rss_mib"]), "time_s": t,
               "spp": g["spp"], "hit_samples": g["hit_samples"], "rays": g["rays"],
               "rays_per_pixel": sum(g["rays"].values()) / float(self.size * self.size),
               "elements": r["elements"], "links": r["links"], "link_store_mib": r["link_store_bytes"] / 2**20,
               "seed": g["seed"]}
        return rec, img

    def score(self, rec, img, ref):
        rec["rel_rmse"] = metrics.rel_rmse(img, ref["img"], ref["mask"])
        rec["rel_rmse_c"] = metrics.rel_rmse_corrected(img, ref["img"], ref["mask"], ref["meta"]["noise_rel"])
        rec["mean_ratio"] = metrics.mean_ratio(img, ref["img"], ref["mask"])
        rec["worst1_share"] = metrics.worst_share(img, ref["img"], ref["mask"])
        if not all(math.isfinite(rec[k]) for k in ("rel_rmse", "rel_rmse_c", "mean_ratio", "worst1_share")):
            raise RuntimeError("non-finite metric for %s" % rec)
        return rec

    # ---------------------------------------------------------------- ground truth
    def reference(self, name, export):
        # What Mitsuba renders: the triangles, the materials and the camera (not the export's
        # annotations, such as its per-triangle normals).
        h = hashlib.sha256()
        with open(os.path.join(export, "scene.json")) as f:
            ex = json.load(f)
        h.update(json.dumps({"camera": ex.get("camera"),
                             "materials": [[m["ply"], m["reflectance"], m["emission"]] for m in ex["materials"]]},
                            sort_keys=True).encode())
        for m in ex["materials"]:
            with open(os.path.join(export, m["ply"]), "rb") as f:
                h.update(f.read())
        h.update(json.dumps({"size": self.size, "spp": self.ref_spp, "integrator": "path -1 box",
                             "mitsuba": self.mts.mi.__version__}).encode())
        key = h.hexdigest()[:16]
        d = os.path.join(self.out, "refs", "%s-%s" % (name, key))
        meta_p = os.path.join(d, "meta.json")
        if os.path.exists(meta_p):
            with open(meta_p) as f:
                meta = json.load(f)
            self.log("%s: cached reference %s" % (name, d))
        else:
            self.log("%s: Mitsuba reference, %d spp in two halves at %d^2 (%s)" %
                     (name, self.ref_spp, self.size, self.variant))
            os.makedirs(d, exist_ok=True)
            halves, secs = [], 0.0
            for k, seed in enumerate((1000, 2000)):
                def prog(done, total, t, k=k):
                    self.log("  half %d: %d/%d spp, %.0f s" % (k + 1, done, total, t))
                img, t = self.mts.render_chunked(export, self.size, self.size, self.ref_spp // 2, seed,
                                                 chunk=512 if self.quick else 1024, progress=prog)
                halves.append(img)
                secs += t
                self.mts.write_exr(os.path.join(d, "half%d.exr" % (k + 1)), img)
            mask = ~self.mts.emitter_mask(export, self.size, self.size)
            np.save(os.path.join(d, "mask.npy"), mask)
            ref = 0.5 * (halves[0] + halves[1])
            self.mts.write_exr(os.path.join(d, "ref.exr"), ref)
            meta = {"key": key, "spp": self.ref_spp, "size": self.size, "variant": self.variant,
                    "seconds": secs, "noise_rel": metrics.noise_from_halves(halves[0], halves[1], mask),
                    "pixels_counted": int(mask.sum()), "pixels_masked": int((~mask).sum())}
            with open(meta_p, "w") as f:
                json.dump(meta, f, indent=2)
        ref = {"img": self.mts.read_exr(os.path.join(d, "ref.exr")), "mask": np.load(os.path.join(d, "mask.npy")),
               "meta": meta, "dir": d}
        self.log("%s: reference noise %.3f%% (relative RMS, from its two halves)" % (name, 100 * meta["noise_rel"]))
        return ref

    def mitsuba_curve(self, name, export, ref):
        ladder = [4, 16] if self.quick else FULL_LADDER
        pts = []
        for i, spp in enumerate(ladder):
            t0 = time.perf_counter()
            img, t_render = self.mts.render(export, self.size, self.size, spp, 50 + i)
            wall = time.perf_counter() - t0
            rec = self.score({"spp": spp, "wall_s": wall, "render_s": t_render}, img, ref)
            pts.append(rec)
            if spp == KEEP_SPP or (self.quick and spp == ladder[-1]):
                self.mts.write_exr(os.path.join(self.out, "runs", "%s_mitsuba_%d.exr" % (name, spp)), img)
            self.log("%s: mitsuba %5d spp  %6.2f%%  mean %.4f  %.2f s" %
                     (name, spp, 100 * rec["rel_rmse"], rec["mean_ratio"], wall))
            if wall > self.cap_s * 2:
                break
        return pts

    # ---------------------------------------------------------------- the measurements
    def gather_curves(self, name, obj, ref):
        curves = {}
        for label, args, top in GATHER:
            ladder = [s for s in ([4, 16] if self.quick else FULL_LADDER) if s <= top] or [min(top, 4)]
            if "--hit-samples" in args:
                ladder = [max(1, s // 16) for s in ladder if s >= 16] or [1]
            pts = []
            for i, spp in enumerate(ladder):
                tag = "%s_%s_%d" % (name, label.replace(" ", "_"), spp)
                keep = spp * (16 if "--hit-samples" in args else 1) == KEEP_SPP or (self.quick and i == len(ladder) - 1)
                rec, img = self.run(obj, args + ["--spp", str(spp), "--seed", str(11 + i)], tag, keep=keep)
                pts.append(self.score(rec, img, ref))
                self.log("%s: %-12s %5d spp  %6.2f%%  mean %.4f  worst1%% %.2f  %.2f s" %
                         (name, label, spp, 100 * rec["rel_rmse"], rec["mean_ratio"], rec["worst1_share"],
                          rec["wall_s"]))
                if rec["wall_s"] > self.cap_s:
                    break
            curves[label] = pts
        return curves

    def solver_sweep(self, name, obj, ref, diag):
        """eps, vis-rays and patch-size: solve cost, the flat image's error, and the bias floor
        of the gathered image (from two independent nee renders, their noise removed)."""
        if self.quick:
            settings = [("eps", 2e-3, []), ("eps", 2e-4, [])]
            bias_spp = 16
        else:
            settings = [("eps", e, []) for e in (2e-3, 5e-4, 2e-4, 5e-5, 2e-5)]
            settings += [("vis_rays", v, []) for v in (4, 64)]
            settings += [("patch_size", round(diag / f, 6), []) for f in (10, 20)]
            bias_spp = 64
        rows = []
        for kind, val, _ in settings:
            opt = setting_args(kind, val)
            tag = "%s_solve_%s_%g" % (name, kind, val)
            flat, fimg = self.run(obj, opt + ["--estimator", "flat", "--spp", "16"], tag + "_flat")
            self.score(flat, fimg, ref)
            a, aimg = self.run(obj, opt + ["--estimator", "nee", "--spp", str(bias_spp), "--seed", "21"], tag + "_a")
            b, bimg = self.run(obj, opt + ["--estimator", "nee", "--spp", str(bias_spp), "--seed", "22"], tag + "_b")
            floor = metrics.bias_floor(aimg, bimg, ref["img"], ref["mask"], ref["meta"]["noise_rel"])
            # nee's noise at this setting: the variance of one image is mean((a - b)^2) / 2, so
            # rel. variance * spp is the coefficient b of err^2 = floor^2 + b / spp.
            m = float(ref["img"][ref["mask"]].mean())
            noise_coeff = float(((aimg - bimg)[ref["mask"]] ** 2).mean() / 2.0) / (m * m) * bias_spp
            t = flat["time_s"]
            row = {"kind": kind, "value": val, "args": opt, "elements": flat["elements"], "links": flat["links"],
                   "link_store_mib": flat["link_store_mib"], "peak_rss_mib": flat["peak_rss_mib"],
                   "solve_s": t["radiosity_total"] + t["mesh"] + t["load"],
                   "wall_flat_s": flat["wall_s"],
                   "flat_rel_rmse": flat["rel_rmse"], "flat_mean_ratio": flat["mean_ratio"],
                   "gather_bias_floor": floor,
                   "gather_mean_ratio": metrics.mean_ratio(0.5 * (aimg + bimg), ref["img"], ref["mask"]),
                   "nee_spp_for_floor": bias_spp, "nee_noise_coeff": noise_coeff,
                   "nee_render_s_per_spp": 0.5 * (a["time_s"]["render"] + b["time_s"]["render"]) / bias_spp}
            rows.append(row)
            self.log("%s: %s=%g  %d elements, %d links, solve %.2f s, flat %.2f%%, gather floor %.2f%% (mean %.4f)" %
                     (name, kind, val, row["elements"], row["links"], row["solve_s"], 100 * row["flat_rel_rmse"],
                      100 * floor, row["gather_mean_ratio"]))
        return rows

    # ---------------------------------------------------------------- analysis
    @staticmethod
    def reach_table(curves, mts_pts, one_bounce_floor=0.0, targets=(0.05, 0.02, 0.01)):
        """Per setting: the time to each target error, measured on its curve or extrapolated by
        err^2 = floor^2 + b / spp. A one-bounce gather's floor is at least `one_bounce_floor`,
        the default solution's bias floor measured by the solver sweep (its own curve, up to 256
        spp, is mostly noise and fits a floor too low); `--bounces` and the unbiased gather fit
        their own."""
        out = {}
        allc = dict(curves)
        allc["mitsuba"] = mts_pts
        for label, pts in allc.items():
            if not pts:
                continue
            times = [p["wall_s"] for p in pts]
            errs = [max(p["rel_rmse_c"], 1e-6) for p in pts]  # the reference's noise removed
            spps = [p["spp"] for p in pts]
            floor, b = metrics.fit_floor(spps, errs)
            if label != "mitsuba" and not label.startswith("nee K") and label != "nee unbiased":
                floor = max(floor, one_bounce_floor)
            # wall time ~ t0 + c * spp (least squares, for extrapolation)
            A = np.stack([np.ones(len(spps)), np.asarray(spps, float)], axis=1)
            (t0, c), *_ = np.linalg.lstsq(A, np.asarray(times), rcond=None)
            if not c > 0:  # noisy short runs (quick mode) can fit a falling time: use the largest run's rate
                c = max(times[-1], 1e-9) / max(spps[-1], 1)
            row = {"floor": floor, "noise_coeff": b, "time_fixed_s": float(t0), "time_per_spp_s": float(c)}
            for x in targets:
                t = metrics.time_to_reach(times, errs, x)
                if t is not None:
                    row["%g" % x] = {"time_s": t, "how": "measured"}
                elif label != "mitsuba" and floor >= 0.9 * x:
                    row["%g" % x] = {"time_s": None, "how": "not reached (floor %.2f%%)" % (100 * floor)}
                else:
                    a2 = 0.0 if label == "mitsuba" else floor ** 2
                    noise = b if label != "mitsuba" else float(np.mean([e * e * s for e, s in zip(errs, spps)][-2:]))
                    spp_needed = noise / max(1e-12, x * x - a2)
                    row["%g" % x] = {"time_s": float(max(t0, 0) + c * spp_needed), "spp": spp_needed,
                                     "how": "extrapolated"}
            out[label] = row
        return out

    @staticmethod
    def findings(curves):
        """The paper's comparisons, on this scene, with our numbers."""
        def at(label, spp):
            for p in curves.get(label, []):
                if p["spp"] == spp:
                    return p
            return None
        def pick_spp(*labels):
            common = set.intersection(*[set(p["spp"] for p in curves.get(l, [])) for l in labels]) if labels else set()
            return max(s for s in common if s <= 256) if any(s <= 256 for s in common) else None
        F = {}
        for key, (x, y, what) in {
            "B_vs_A": ("links B", "links A", "paper: B about 9% lower RMS than A"),
            "C_vs_B": ("links C", "links B", "paper: almost no gain, about 3x the cost"),
            "balance_vs_sum": ("links B", "links B sum", "paper: balance heuristic about 3% less noise"),
            "linksB_vs_nee_equal_spp": ("links B", "nee", "link importance vs hemisphere + next-event"),
            "D_vs_B": ("links D", "links B", "method D: no ray for proven-full links"),
        }.items():
            s = pick_spp(x, y)
            if s is None:
                continue
            px, py = at(x, s), at(y, s)
            F[key] = {"what": what, "spp": s, "rmse_ratio": px["rel_rmse"] / py["rel_rmse"],
                      "time_ratio": px["wall_s"] / py["wall_s"],
                      "gather_time_ratio": px["time_s"]["render"] / max(1e-9, py["time_s"]["render"]),
                      "rays_ratio": px["rays_per_pixel"] / py["rays_per_pixel"],
                      "a": {k: px[k] for k in ("rel_rmse", "mean_ratio", "worst1_share", "wall_s")},
                      "b": {k: py[k] for k in ("rel_rmse", "mean_ratio", "worst1_share", "wall_s")}}
        # links B against nee at equal rays and at equal time, interpolated on B's curve at nee's points
        lb, ne = curves.get("links B", []), curves.get("nee", [])
        if len(lb) >= 2 and ne:
            for axis in ("rays_per_pixel", "wall_s"):
                ratios = []
                for p in ne:
                    e = metrics.interp_loglog([q[axis] for q in lb], [q["rel_rmse"] for q in lb], p[axis])
                    if e is not None:
                        ratios.append({"at": p[axis], "nee": p["rel_rmse"], "links B": e, "ratio": e / p["rel_rmse"]})
                F["linksB_vs_nee_equal_" + ("rays" if axis == "rays_per_pixel" else "time")] = ratios
        return F

    def pipeline_tradeoff(self, curves, sweep, targets=(0.05, 0.02, 0.01)):
        """Best (solver setting, estimator, spp) for each error target, from the model
        err^2 = floor^2 + b/spp and time = wall(setting, flat image) + gather time per spp * spp.
        nee is measured at every setting of the sweep (its floor, its b, its cost: the number
        of emitter patches, hence its noise, changes with --patch-size); the link estimators
        at the default setting, from their curves."""
        cands = []
        for r in sweep:
            if "nee_noise_coeff" in r:
                cands.append(("nee", setting_args(r["kind"], r["value"]), r["gather_bias_floor"], r["nee_noise_coeff"],
                              r["nee_render_s_per_spp"], r["wall_flat_s"]))
        default = next((r for r in sweep if r["kind"] == "eps" and abs(r["value"] - DEFAULT_EPS) < 1e-12), None)
        if default:
            for label in ("links B", "links D", "mis", "nee K2", "nee K3", "nee unbiased"):
                pts = curves.get(label, [])
                if len(pts) < 2:
                    continue
                floor, b = metrics.fit_floor([p["spp"] for p in pts], [max(p["rel_rmse_c"], 1e-6) for p in pts])
                per_spp = float(np.median([p["time_s"]["render"] / p["spp"] for p in pts]))
                # one-bounce gathers share the solution's floor; more bounces have their own, lower,
                # and the unbiased gather none
                f = floor if label.startswith("nee K") or label == "nee unbiased" else max(
                    floor, default["gather_bias_floor"])
                cands.append((label, [], f, b, per_spp, default["wall_flat_s"]))
        out = []
        for x in targets:
            best = None
            for label, args, f, b, per_spp, fixed in cands:
                if f >= x * 0.95:
                    continue
                spp = max(1, int(math.ceil(b / (x * x - f * f))))
                t = fixed + per_spp * spp
                if best is None or t < best["model_time_s"]:
                    best = {"target": x, "estimator": label, "setting": args, "spp": spp, "model_time_s": t, "floor": f}
            out.append(best or {"target": x, "estimator": None})
        return out

    def verify(self, name, obj, ref, rows):
        """Run each recommendation of the trade-off table that takes under the cap, and score it."""
        args_of = {label: args for label, args, _ in GATHER}
        for r in rows:
            if not r.get("estimator") or r["model_time_s"] > 4 * self.cap_s:
                continue
            rec, img = self.run(obj, args_of[r["estimator"]] + r["setting"] + ["--spp", str(r["spp"]), "--seed", "77"],
                                "%s_verify_%g" % (name, r["target"]))
            self.score(rec, img, ref)
            r["measured"] = {k: rec[k] for k in ("rel_rmse", "rel_rmse_c", "mean_ratio", "wall_s")}
            self.log("%s: to reach %.0f%%: %s %s spp %d -> measured %.2f%% in %.1f s" %
                     (name, 100 * r["target"], r["estimator"], " ".join(r["setting"]), r["spp"], 100 * rec["rel_rmse_c"],
                      rec["wall_s"]))

    def machinery(self):
        exe = os.path.join(self.a.build, "bin", "radgather-study")
        js = os.path.join(self.out, "machinery.json")
        cmd = [exe, os.path.join(SRC, SCENES["cornell_box"]), "--json", js] + (["--quick"] if self.quick else [])
        self.log("machinery: " + " ".join(cmd))
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(js) as f:
            return json.load(f)

    # ---------------------------------------------------------------- main
    def main(self):
        os.environ.setdefault("DRJIT_NUM_THREADS", str(self.threads))
        import mts
        self.mts = mts
        self.variant = mts.pick_variant(self.a.variant)
        import drjit
        if hasattr(drjit, "set_thread_count"):
            drjit.set_thread_count(self.threads)
        self.log("Mitsuba %s, variant %s" % (mts.mi.__version__, self.variant))
        self.environment()
        names = self.a.scenes.split(",") if self.a.scenes else (
            ["cornell_box", "occluded_room"] if self.quick else list(SCENES))
        for name in names:
            if name not in SCENES:
                raise SystemExit("study: unknown scene %r (known: %s)" % (name, ", ".join(SCENES)))
            obj = os.path.join(SRC, SCENES[name])
            export = os.path.join(self.out, "export", name)
            if os.path.isdir(export):
                shutil.rmtree(export)
            subprocess.run([self.radgather, "export", obj, "--dir", export], check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(export, "scene.json")) as f:
                ex = json.load(f)
            diag = math.dist(ex["bounds"]["min"], ex["bounds"]["max"])
            ref = self.reference(name, export)
            S = {"obj": SCENES[name], "patches": ex["patches"],
                 "reference": dict(ref["meta"], dir=os.path.relpath(ref["dir"], self.out))}
            S["mitsuba"] = self.mitsuba_curve(name, export, ref)
            S["gather"] = self.gather_curves(name, obj, ref)
            S["solver"] = self.solver_sweep(name, obj, ref, diag)
            self.analyse(name, obj, ref, S)
            self.drop_solutions()
            self.J["scenes"][name] = S
            self.save()
        self.J["machinery"] = self.machinery()
        self.J["study_seconds"] = time.perf_counter() - self.t_start
        self.save()
        self.write_report()

    def reanalyse(self):
        """--reanalyse: the analysis, the verification runs and the report again, from the
        measurements of an earlier run's study.json (no new references or curves)."""
        import mts
        self.mts = mts
        self.variant = mts.pick_variant(self.a.variant)
        with open(os.path.join(self.out, "study.json")) as f:
            self.J = json.load(f)
        self.set_mode(self.J["quick"])  # the run's mode, not this invocation's
        for name, S in self.J["scenes"].items():
            obj = os.path.join(SRC, S["obj"])
            ref = {"img": mts.read_exr(os.path.join(self.out, S["reference"]["dir"], "ref.exr")),
                   "mask": np.load(os.path.join(self.out, S["reference"]["dir"], "mask.npy")), "meta": S["reference"]}
            self.analyse(name, obj, ref, S)
            self.drop_solutions()
        self.save()
        self.write_report()

    def analyse(self, name, obj, ref, S):
        """From a scene's measurements: the times to reach, the paper's findings, the trade-off
        and its verification runs."""
        default = next((r for r in S.get("solver", []) if r["kind"] == "eps" and abs(r["value"] - DEFAULT_EPS) < 1e-12),
                       None)
        S["reach"] = self.reach_table(S["gather"], S["mitsuba"], default["gather_bias_floor"] if default else 0.0)
        S["findings"] = self.findings(S["gather"])
        S["tradeoff"] = self.pipeline_tradeoff(S["gather"], S["solver"])
        self.verify(name, obj, ref, S["tradeoff"])

    def write_report(self):
        import report
        report.write(self.J, self.out, self.mts)
        if self.a.readme:
            report.update_readme(self.J, self.out, SRC)
        self.log("wrote %s" % os.path.join(self.out, "report.md"))

    def save(self):
        p = os.path.join(self.out, "study.json")
        with open(p + ".tmp", "w") as f:
            json.dump(self.J, f, indent=1, allow_nan=False)
        os.replace(p + ".tmp", p)


def parse(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="CI smoke mode: small images, few samples")
    ap.add_argument("--out", default=os.path.join(SRC, "out", "study"))
    ap.add_argument("--build", default=os.path.join(SRC, "build"))
    ap.add_argument("--scenes", default="", help="comma-separated subset of: " + ", ".join(SCENES))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--variant", default=None, help="Mitsuba variant (default: llvm_ad_rgb, else scalar_rgb)")
    ap.add_argument("--readme", action="store_true", help="rewrite the README's study section (full mode)")
    ap.add_argument("--reanalyse", action="store_true",
                    help="redo the analysis and the report from OUT/study.json's measurements")
    a = ap.parse_args(argv)
    if a.readme and a.quick:
        ap.error("--readme needs the full study")
    if a.threads < 1:
        ap.error("--threads must be at least 1")
    return a


if __name__ == "__main__":
    try:
        a = parse()
        st = Study(a)
        st.reanalyse() if a.reanalyse else st.main()
    except (RuntimeError, ValueError, OSError, subprocess.CalledProcessError) as e:
        print("study: error: %s" % e, file=sys.stderr)
        sys.exit(1)
