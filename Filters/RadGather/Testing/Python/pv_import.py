"""pvpython: `import radgather` (PYTHONPATH = the build's site-packages) and run it."""
import radgather
from vtkmodules.util.numpy_support import vtk_to_numpy

import os
p = radgather.pipeline(os.path.join(os.environ["RG_DATA_DIR"], "cornell_box.obj"),
                       width=16, height=16, spp=2)
assert p["gather"].GetExecutive().Update() == 1
img = p["gather"].GetOutput()
assert img.GetDimensions() == (16, 16, 1)
L = vtk_to_numpy(img.GetPointData().GetArray("Radiance"))
assert L.shape == (256, 3) and L.min() >= 0 and 0.05 < L.mean() < 5, L.mean()
print("radgather import ok:", radgather.__file__)
