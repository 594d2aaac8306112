"""What RenderPark's and RadGather's radiosity solutions are worth: each program's solution on an
MGF scene measured against its own solution at a quarter of the refinement threshold, beside the
time and memory it took, so that the two are compared at equal accuracy and not only at equal
settings (scripts/rpk-compare.sh compares them at the same settings).

    /usr/bin/python3 scripts/study/rpk_accuracy.py --rpk PATH/rpk --scene SCENE.mgf
        [--rpk-eps 1e-5] [--rg-eps 8.3e-7,1.3e-6,3e-6] [--threads 2] [--out out/rpk-accuracy]

--rpk is an rpkCpp executable (scripts/rpk-compare.sh --rpk SOURCE builds one); rpkCpp is never a
dependency of RadGather, it is only run. /usr/bin/python3 sees ParaView's VTK (vtkmodules).

The error of a solution: at the leaf centroids of the finer solution, the coarser one's radiance
(luminance, Rec. 709 weights) against the finer one's, area-weighted, as relative L1
(sum A |Y - Y_ref| / sum A Y_ref) and relative L2 (the same with squares, then the square root),
and the ratio of the means. Emitters are left out.
  * RenderPark: its radiance VRML model (-radiance-model-savefile), written through its default
    Lightness tone map with -brightness-adjust -6 so that no surface clips at 1. The map is
    display = L * s(m)/m with m the largest channel and s(m) = 1.16 (W m / Lref)^0.33 - 0.16
    (9.033 W m / Lref below 0.008856), Lref fixed by the scene at load, so it is inverted up to one
    factor common to both runs, which the relative errors do not see. Values are 3 digits (%.3g).
    rpk's elements carry a linear basis: its radiance at a point is interpolated from the leaf's
    vertex values (the leaf's own interpolation weights, vtkCell::EvaluatePosition). The reference runs twice the iterations (20 for 10).
  * RadGather: the elements .vtp of `radgather solve` (leaves, radiance constant per leaf); the
    coarser solution's leaf holding each reference centroid, on the same patch.
A solution is measured against its own program's finer one, which is the discretisation error
the threshold buys, not the distance to the exact answer: what both programs get wrong alike
(their visibility sampling, RenderPark's unconverged iterations at both thresholds) is not in it.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
Y709 = np.array([0.2126, 0.7152, 0.0722])


def timed(cmd, log):
    """Runs cmd, its output to log; returns (wall seconds, peak RSS MiB) from /usr/bin/time."""
    tf = log + ".time"
    t = time.time()
    with open(log, "w") as f:
        p = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", tf] + cmd, stdout=f, stderr=subprocess.STDOUT)
    wall = time.time() - t
    if p.returncode != 0:
        raise SystemExit("failed (%d): %s (see %s)" % (p.returncode, " ".join(cmd), log))
    return wall, float(open(tf).read().split()[-1]) / 1024.0


def vrml_block(txt, key):
    i = txt.index(key)
    i = txt.index("[", i) + 1
    return np.array(txt[i:txt.index("]", i)].replace(",", " ").split(), dtype=float)


def load_rpk(path):
    """rpk's VRML model: vertices, luminance per vertex (NaN where clipped), faces."""
    t = open(path).read()
    P = vrml_block(t, "point [").reshape(-1, 3)
    C = vrml_block(t, "color [").reshape(-1, 3)
    idx = vrml_block(t, "coordIndex [").astype(np.int64)
    m = C.max(axis=1)
    rel = np.where(m > 9.033 * 0.008856, ((m + 0.16) / 1.16) ** (1 / 0.33), m / 9.033)
    L = C * np.where(m > 0, rel / np.maximum(m, 1e-30), 0.0)[:, None]
    Y = L @ Y709
    Y[m >= 0.999] = np.nan  # clipped: an emitter, or a brightness adjustment too small
    faces, cur = [], []
    for v in idx:
        if v < 0:
            faces.append(cur)
            cur = []
        else:
            cur.append(int(v))
    return P, Y, faces


def face_area(P, f):
    a = np.zeros(3)
    for k in range(1, len(f) - 1):
        a += np.cross(P[f[k]] - P[f[0]], P[f[k + 1]] - P[f[0]])
    return 0.5 * np.linalg.norm(a)


def errors(y, yref, w):
    m = np.isfinite(y) & np.isfinite(yref)
    share = float(np.sum(w[m]) / np.sum(w[np.isfinite(yref)]))
    y, yref, w = y[m], yref[m], w[m]
    return {"rel_l1": float(np.sum(w * np.abs(y - yref)) / np.sum(w * yref)),
            "rel_l2": float(np.sqrt(np.sum(w * (y - yref) ** 2) / np.sum(w * yref ** 2))),
            "mean": float(np.sum(w * y) / np.sum(w * yref)), "matched": int(m.sum()), "points": int(len(m)),
            "area_matched": share}


def rpk_error(fine, coarse):
    from vtkmodules.vtkCommonCore import reference, vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkGenericCell, vtkPolyData, vtkStaticCellLocator
    from vtkmodules.util.numpy_support import numpy_to_vtk
    Pf, Yf, Ff = load_rpk(fine)
    cen = np.array([Pf[f].mean(axis=0) for f in Ff])
    yf = np.array([Yf[f].mean() for f in Ff])
    af = np.array([face_area(Pf, f) for f in Ff])
    Pc, Yc, Fc = load_rpk(coarse)
    src = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(Pc)))
    src.SetPoints(pts)
    cells = vtkCellArray()
    for f in Fc:
        cells.InsertNextCell(len(f))
        for v in f:
            cells.InsertCellPoint(v)
    src.SetPolys(cells)
    # The coarse leaf nearest each centroid (on it, to rounding), and its vertex values
    # interpolated there (vtkProbeFilter's cell search missed 40% of the area on the hospital).
    loc = vtkStaticCellLocator()
    loc.SetDataSet(src)
    loc.BuildLocator()
    cell, cp, cid, sid, d2 = vtkGenericCell(), [0.0, 0.0, 0.0], reference(0), reference(0), reference(0.0)
    pc, closest, w = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0] * 16
    dist2 = reference(0.0)
    tol2 = (1e-6 * float(np.linalg.norm(Pc.max(axis=0) - Pc.min(axis=0)))) ** 2
    yc = np.full(len(cen), np.nan)
    for i, x in enumerate(cen):
        loc.FindClosestPoint(x, cp, cell, cid, sid, d2)
        if int(cid) < 0 or float(d2) > tol2:
            continue
        f = Fc[int(cid)]
        cell.EvaluatePosition(cp, closest, sid, pc, dist2, w)
        yc[i] = sum(w[k] * Yc[v] for k, v in enumerate(f))
    e = errors(yc, yf, af)
    e["leaves"] = len(Fc)
    return e


def load_rg(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    cs = vtkCellSizeFilter()
    cs.SetInputData(pd)
    cs.ComputeAreaOn()
    cs.Update()
    cd = pd.GetCellData()
    area = vtk_to_numpy(cs.GetOutput().GetCellData().GetArray("Area")).astype(float)
    Y = vtk_to_numpy(cd.GetArray("Radiance")) @ Y709
    emit = vtk_to_numpy(cd.GetArray("Emission")).max(axis=1) > 0
    return pd, area, Y, emit, vtk_to_numpy(cd.GetArray("PatchId"))


def rg_error(fine, coarse):
    from vtkmodules.vtkCommonCore import reference
    from vtkmodules.vtkCommonDataModel import vtkGenericCell, vtkStaticCellLocator
    from vtkmodules.vtkFiltersCore import vtkCellCenters
    from vtkmodules.util.numpy_support import vtk_to_numpy
    pf, af, yf, ef, patf = load_rg(fine)
    cc = vtkCellCenters()
    cc.SetInputData(pf)
    cc.Update()
    cen = vtk_to_numpy(cc.GetOutput().GetPoints().GetData())
    pc, _, yc0, _, patc = load_rg(coarse)
    loc = vtkStaticCellLocator()
    loc.SetDataSet(pc)
    loc.BuildLocator()
    yc = np.full(len(cen), np.nan)
    cp, cid, sid, d2, cell = [0.0, 0.0, 0.0], reference(0), reference(0), reference(0.0), vtkGenericCell()
    for i, x in enumerate(cen):
        if ef[i]:
            continue
        loc.FindClosestPoint(x, cp, cell, cid, sid, d2)
        c = int(cid)
        if c >= 0 and patc[c] == patf[i] and float(d2) < 1e-10:
            yc[i] = yc0[c]
    yf = np.where(ef, np.nan, yf)
    e = errors(yc, yf, af)
    e["leaves"] = int(pc.GetNumberOfCells())
    return e


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rpk", required=True, help="rpkCpp executable")
    ap.add_argument("--scene", required=True, help=".mgf scene (RenderPark's hospital: etc/hospital/structure.mgf)")
    ap.add_argument("--rpk-eps", type=float, default=1e-5, help="rpk -gr-link-error-threshold (default 1e-5, its own)")
    ap.add_argument("--rpk-min-area", type=float, default=1e-6)
    ap.add_argument("--rg-eps", default="8.3e-7,1.3e-6,3e-6",
                    help="RadGather --eps values, comma-separated; the default's first is the eps that "
                         "scripts/rpk-compare.sh maps rpk's 1e-5 to on structure.mgf")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--radgather", default=os.path.join(SRC, "build", "bin", "radgather"))
    ap.add_argument("--out", default="out/rpk-accuracy")
    ap.add_argument("--reuse", action="store_true", help="take a run's figures and output from --out when present")
    a = ap.parse_args()
    for f in (a.rpk, a.scene, a.radgather):
        if not os.path.isfile(f):
            raise SystemExit("rpk_accuracy: error: no such file: " + f)
    os.makedirs(a.out, exist_ok=True)
    rows = []

    def cached(tag, out, run):
        """run() -> dict, kept beside its output `out` as TAG.json; --reuse takes it from there."""
        meta = os.path.join(a.out, tag + ".json")
        if a.reuse and os.path.isfile(meta) and os.path.isfile(out):
            print("[rpk-accuracy] reusing " + meta, file=sys.stderr, flush=True)
            return json.load(open(meta))
        m = run()
        json.dump(m, open(meta, "w"))
        return m

    def rpk(eps, iters, tag):
        wrl = os.path.join(a.out, "rpk-%s.wrl" % tag)

        def run():
            print("[rpk-accuracy] rpk eps %g, %d iterations" % (eps, iters), file=sys.stderr, flush=True)
            log = os.path.join(a.out, "rpk-%s.log" % tag)
            wall, mib = timed([a.rpk, a.scene, "-raytracing-method", "none", "-iterations", str(iters),
                               "-radiance-method", "Galerkin", "-gr-link-error-threshold", repr(eps),
                               "-gr-min-elem-area", repr(a.rpk_min_area), "-brightness-adjust", "-6",
                               "-radiance-model-savefile", wrl], log)
            m = {"wall": wall, "rss": mib, "links": None, "cpu": None}
            for line in open(log, errors="replace"):  # its last statistics block
                if line.startswith("Nr. interactions:"):
                    m["links"] = int(line.split(":")[1])
                elif line.startswith("CPU time:"):
                    m["cpu"] = float(line.split(":")[1].split()[0])
            os.remove(log)  # it dumps the element hierarchy every iteration
            return m
        return wrl, cached("rpk-" + tag, wrl, run)

    fine_wrl, fm = rpk(a.rpk_eps / 4, 20, "ref")
    coarse_wrl, cm = rpk(a.rpk_eps, 10, "run")
    e = rpk_error(fine_wrl, coarse_wrl)
    rows.append(dict(program="rpk (Galerkin, 10 it.)", threads=1, eps=a.rpk_eps, **cm, **e))
    rows.append(dict(program="rpk reference (20 it.)", threads=1, eps=a.rpk_eps / 4, **fm, leaves=None))

    def rg(eps, tag):
        vtp = os.path.join(a.out, "rg-%s.vtp" % tag)

        def run():
            print("[rpk-accuracy] RadGather eps %g" % eps, file=sys.stderr, flush=True)
            st = os.path.join(a.out, "rg-%s.stats.json" % tag)
            wall, mib = timed([a.radgather, "solve", a.scene, "--eps", repr(eps), "--min-area", repr(a.rpk_min_area),
                               "--clustering", "on", "--contact-gap", "0", "--oracle", "error", "--threads",
                               str(a.threads), "--out", vtp, "--stats", st], os.path.join(a.out, "rg-%s.log" % tag))
            s = json.load(open(st))
            return {"wall": wall, "rss": mib, "links": s["radiosity"]["links"], "cpu": None,
                    "solver": s["time_s"]["radiosity_total"]}
        return vtp, cached("rg-" + tag, vtp, run)

    eps_list = [float(x) for x in a.rg_eps.split(",")]
    ref_eps = min(eps_list) / 4
    ref_vtp, rm = rg(ref_eps, "ref")
    for eps in eps_list:
        vtp, m = rg(eps, "%g" % eps)
        rows.append(dict(program="RadGather (--oracle error)", threads=a.threads, eps=eps, **m, **rg_error(ref_vtp, vtp)))
    rows.append(dict(program="RadGather reference", threads=a.threads, eps=ref_eps, **rm, leaves=None))
    json.dump(rows, open(os.path.join(a.out, "accuracy.json"), "w"), indent=1)
    L = ["# Radiosity solutions at equal accuracy: RadGather and RenderPark (rpkCpp)", "",
         "Scene `%s`. Each solution against its own program's solution at a quarter of its threshold: "
         "leaf-centroid luminance, area-weighted, emitters left out (scripts/study/rpk_accuracy.py). "
         "Solver: RadGather's radiosity_total; rpk's own CPU time of its solver (its wall time here includes "
         "writing the VRML model after every iteration, which this comparison needs and scripts/rpk-compare.sh "
         "does not do)." % a.scene, "",
         "| program | threads | eps | links | leaves | wall (s) | solver (s) | peak RSS (MiB) | rel. L1 | rel. L2 | mean / reference | points matched | area matched |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        r["solver_s"] = "%.1f" % (r.get("solver") or r.get("cpu")) if (r.get("solver") or r.get("cpu")) else "-"
        if r.get("leaves") is None:
            L.append("| %s | %d | %g | %s | - | %.1f | %s | %.0f | (reference) | | | | |" % (
                r["program"], r["threads"], r["eps"], format(r["links"], ",") if r.get("links") else "-", r["wall"],
                r["solver_s"], r["rss"]))
            continue
        L.append("| %s | %d | %g | %s | %s | %.1f | %s | %.0f | %.2f%% | %.2f%% | %.4f | %d / %d | %.1f%% |" % (
            r["program"], r["threads"], r["eps"], format(r["links"], ",") if r.get("links") else "-",
            format(r["leaves"], ","), r["wall"], r["solver_s"], r["rss"], 100 * r["rel_l1"], 100 * r["rel_l2"], r["mean"],
            r["matched"], r["points"], 100 * r["area_matched"]))
    open(os.path.join(a.out, "report.md"), "w").write("\n".join(L) + "\n")
    print("\n".join(L))


if __name__ == "__main__":
    main()
