#!/usr/bin/env python3
"""Solve and gather a scene with a text progress bar per filter, driven by VTK progress events.

    PYTHONPATH=build/lib/python3/site-packages /usr/bin/python3 \
        Filters/Python/examples/progress_bar.py Data/cornell_box.obj --patch-size 95 --out cornell.exr
"""
import argparse
import sys

import radgather
from radgather.progress import ProgressBar


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--patch-size", type=float, default=0.0)
    ap.add_argument("--eps", type=float, default=5e-5)
    ap.add_argument("--size", type=int, nargs=2, default=(256, 256))
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--estimator", default="links")
    ap.add_argument("--out", help="write the image as OpenEXR")
    a = ap.parse_args(argv)

    p = radgather.pipeline(a.scene, patch_size=a.patch_size, eps=a.eps, width=a.size[0],
                           height=a.size[1], spp=a.spp, estimator=a.estimator)
    bar = ProgressBar(stream=sys.stdout)
    bar.watch(p["mesher"], "mesh").watch(p["radiosity"], "radiosity").watch(p["gather"], "gather")
    last = p["gather"]
    if a.out:
        w = radgather.vtkRGEXRWriter()
        w.SetInputConnection(p["gather"].GetOutputPort())
        w.SetFileName(a.out)
        bar.watch(w, "write")
        last = w
    if not last.GetExecutive().Update():
        return 1
    if a.out:
        w.Write()
    stats = p["radiosity"].GetOutput(0).GetFieldData()
    print("elements %d, links %d" % (stats.GetArray("Elements").GetValue(0),
                                     stats.GetArray("Links").GetValue(0)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
