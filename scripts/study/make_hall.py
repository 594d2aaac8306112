#!/usr/bin/env python3
"""Write a lecture hall in MGF with about 100 k input polygons, for the end-to-end scale run
(scripts/hall.sh):

  OUT/seat.mgf  one seat: a seat and a backrest (boxes of 6 faces each) on four round legs
                (MGF cylinders, which RadGather tessellates into 32 faces each), resting on the
                floor at z = 0.
  OUT/hall.mgf  a closed 30 x 40 x 8 m hall (z up, metres), 48 ceiling lamps, a stage, a
                lectern, and the seats in an array of COLS x ROWS (xf -a, the MGF array
                transform), facing the stage.

The geometry is made here, so it carries no third-party terms. Every wall and face is
counter-clockwise seen from the side it faces. The seats' legs stand on the floor and their
tops carry the seat, so RadGather's contact imprinting (--contact-gap) cuts their outlines into
the floor and the seat's underside.

  make_hall.py OUT [--cols 30] [--rows 24]
"""
import argparse
import json
import os

W, D, H = 30.0, 40.0, 8.0  # the hall: x across, y from the stage back, z up
CIRCLE_SEGMENTS = 32  # RadGather's kMgfCircleSegments (Core/scene/Scene.h): faces a cylinder becomes


class Mgf:
    def __init__(self):
        self.lines, self.nv, self.polygons = [], 0, 0

    def add(self, *ls):
        self.lines.extend(ls)

    def vertex(self, p):
        name = "v%d" % self.nv
        self.nv += 1
        self.add("v %s =" % name, "\tp %.6g %.6g %.6g" % tuple(p))
        return name

    def face(self, pts):
        """One polygon, counter-clockwise seen from the side it faces."""
        self.add("f " + " ".join(self.vertex(p) for p in pts))
        self.polygons += 1

    def cyl(self, a, b, r):
        self.add("cyl %s %.6g %s" % (self.vertex(a), r, self.vertex(b)))
        self.polygons += CIRCLE_SEGMENTS

    def quad(self, o, u, v):
        """o, o+u, o+u+v, o+v: facing u x v."""
        self.face([o, [o[i] + u[i] for i in range(3)], [o[i] + u[i] + v[i] for i in range(3)],
                   [o[i] + v[i] for i in range(3)]])

    def box(self, lo, hi, skip=()):
        """An axis-aligned box facing out; skip: faces left out ('-z', '+x', ...)."""
        x0, y0, z0 = lo
        x1, y1, z1 = hi
        dx, dy, dz = x1 - x0, y1 - y0, z1 - z0
        faces = {
            "-x": ([x0, y0, z0], [0, 0, dz], [0, dy, 0]), "+x": ([x1, y0, z0], [0, dy, 0], [0, 0, dz]),
            "-y": ([x0, y0, z0], [dx, 0, 0], [0, 0, dz]), "+y": ([x0, y1, z0], [0, 0, dz], [dx, 0, 0]),
            "-z": ([x0, y0, z0], [0, dy, 0], [dx, 0, 0]), "+z": ([x0, y0, z1], [dx, 0, 0], [0, dy, 0]),
        }
        for k, (o, u, v) in faces.items():
            if k not in skip:
                self.quad(o, u, v)

    def write(self, path, header):
        with open(path, "w") as f:
            f.write("".join("# %s\n" % h for h in header))
            f.write("\n".join(self.lines) + "\n")


def seat(path):
    m = Mgf()
    m.add("c red =", "\tcxy 0.52 0.33", "m seat =", "\trd 0.3", "c", "m steel =", "\trd 0.5")
    m.add("m seat")
    m.box([-0.25, -0.25, 0.45], [0.25, 0.25, 0.5])      # the seat, on the legs
    m.box([-0.25, 0.22, 0.5], [0.25, 0.27, 1.0], skip=("-z",))  # the backrest, on the seat
    m.add("m steel")
    for x in (-0.2, 0.2):
        for y in (-0.2, 0.2):
            m.cyl([x, y, 0.0], [x, y, 0.45], 0.02)
    m.write(path, ["One seat of hall.mgf (scripts/study/make_hall.py): legs on z = 0, facing -y."])
    return m.polygons


def hall(path, cols, rows, seat_polygons):
    m = Mgf()
    m.add("c", "m wall =", "\trd 0.6", "m ceiling =", "\trd 0.75", "m floor =", "\trd 0.3",
          "c wood =", "\tcxy 0.45 0.40", "m stage =", "\trd 0.45",
          "c warm =", "\tcct 4000", "m lamp =", "\trd 0.8", "\ted 4000", "c")
    # The shell, facing in.
    m.add("m floor")
    m.quad([0, 0, 0], [W, 0, 0], [0, D, 0])
    m.add("m ceiling")
    m.quad([0, 0, H], [0, D, 0], [W, 0, 0])
    m.add("m wall")
    m.quad([0, 0, 0], [0, 0, H], [W, 0, 0])
    m.quad([0, D, 0], [W, 0, 0], [0, 0, H])
    m.quad([0, 0, 0], [0, D, 0], [0, 0, H])
    m.quad([W, 0, 0], [0, 0, H], [0, D, 0])
    # The stage along the front wall (its back is on the wall, its bottom on the floor), a
    # lectern on it.
    m.add("m stage")
    m.box([3, 0, 0], [W - 3, 5, 1.0], skip=("-y", "-z"))
    m.box([W / 2 - 0.4, 2.5, 1.0], [W / 2 + 0.4, 3.1, 2.2], skip=("-z",))
    # 48 lamps 1 cm below the ceiling, facing down.
    m.add("m lamp")
    for i in range(6):
        for j in range(8):
            x, y = 2.5 + 5 * i - 0.6, 2.5 + 5 * j - 0.6
            m.quad([x, y, H - 0.01], [0, 1.2, 0], [1.2, 0, 0])
    # The seats: COLS across at 0.8 m, ROWS back from y = 8 at 1.2 m.
    x0 = (W - 0.8 * (cols - 1)) / 2
    m.add("xf -t %.6g 8 0 -a %d -t 0.8 0 0 -a %d -t 0 1.2 0" % (x0, cols, rows), "i seat.mgf", "xf")
    m.write(path, ["A lecture hall of %d seats for RadGather's end-to-end scale run, written by" % (cols * rows),
                   "scripts/study/make_hall.py (z up, metres).",
                   "radgather-camera eye 15 39 6 target 15 4 1 up 0 0 1 fovy 60"])
    return m.polygons + cols * rows * seat_polygons


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--cols", type=int, default=30)
    ap.add_argument("--rows", type=int, default=24)
    a = ap.parse_args()
    if a.cols < 1 or a.rows < 1 or 0.8 * (a.cols - 1) + 0.5 > W - 1 or 8 + 1.2 * (a.rows - 1) + 0.5 > D - 0.5:
        ap.error("--cols and --rows must be positive and fit the hall (at most %d x %d)" %
                 (int((W - 1.5) / 0.8) + 1, int((D - 9) / 1.2) + 1))
    os.makedirs(a.out, exist_ok=True)
    n_seat = seat(os.path.join(a.out, "seat.mgf"))
    n = hall(os.path.join(a.out, "hall.mgf"), a.cols, a.rows, n_seat)
    # What RadGather must read: scripts/hall.sh checks its count of input faces against this.
    with open(os.path.join(a.out, "expected.json"), "w") as f:
        json.dump({"input_polygons": n, "seats": a.cols * a.rows, "polygons_per_seat": n_seat}, f)
    print("make_hall: %s: %d seats, %d polygons" % (os.path.join(a.out, "hall.mgf"), a.cols * a.rows, n))


if __name__ == "__main__":
    main()
