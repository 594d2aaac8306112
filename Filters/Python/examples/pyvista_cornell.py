"""The README's pyvista example: load the Cornell box, solve, gather, then show the radiosity on
the mesh and the gathered image side by side, saved as a screenshot.
    xvfb-run -a build/pyvenv/bin/python Filters/Python/examples/pyvista_cornell.py Data/cornell_box.obj out.png
(ctest's Python.pyvista runs it.) The block between the marks is the README's code."""
import sys

scene, png = (sys.argv[1:3] + ["Data/cornell_box.obj", "out.png"][len(sys.argv) - 1:])[:2]

# --- README ---
import numpy as np
import pyvista as pv
import radgather

p = radgather.pipeline(scene, patch_size=95, width=200, height=200, spp=16)
p["gather"].Update()                                           # mesh, solve, gather
mesh = pv.wrap(p["radiosity"].GetOutput(radgather.ELEMENTS))   # cell data Radiosity, Radiance
image = pv.wrap(p["gather"].GetOutput())                       # point data Radiance, StdError

L = image.point_data["Radiance"]
scale = 1 / np.percentile(L @ [0.2126, 0.7152, 0.0722], 99)    # one exposure for both
tonemap = lambda x: (255 * np.clip(x * scale, 0, 1) ** (1 / 2.2)).astype(np.uint8)
mesh.cell_data["Colour"] = tonemap(mesh.cell_data["Radiance"])
image.point_data["Colour"] = tonemap(L)

pl = pv.Plotter(shape=(1, 2), window_size=(800, 400), off_screen=True)
pl.subplot(0, 0)
pl.add_mesh(mesh, scalars="Colour", rgb=True, lighting=False)
pl.camera_position = [tuple(mesh.field_data[k].ravel()) for k in ("CameraEye", "CameraTarget", "CameraUp")]
pl.camera.view_angle = float(mesh.field_data["CameraFovY"].ravel()[0])
pl.subplot(0, 1)
pl.add_mesh(image, scalars="Colour", rgb=True, lighting=False)
pl.view_xy()
pl.show(screenshot=png)
# --- end README ---

print("leaves %d, mean radiance %.9g %.9g %.9g"
      % ((mesh.n_cells,) + tuple(L.mean(axis=0, dtype=np.float64))))
