"""pvbatch: load the RadGather plugin and run the whole pipeline on the Cornell box through
ParaView's proxies (the names and labels of Filters/Plugin/RadGather.xml).
    pvbatch pv_plugin_pipeline.py RadGather.so cornell_box.obj cornell_nee_64.exr
Checks: the solution's sizes, a 64 x 64 gather (gather seed 2) against the baseline with the
statistical comparison of rgutil (the same test that a seed change must pass), a drop-down
property, and a rendering of the radiosity-coloured elements saved as a screenshot."""
import os
import sys
import tempfile

import paraview.simple as pvs
from paraview import servermanager
from paraview.simple import (GetActiveViewOrCreate, LoadPlugin, OutputPort, Render,
                             SaveScreenshot, Show, ColorBy)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rgutil  # noqa: E402

plugin, scene, baseline = sys.argv[1:4]
LoadPlugin(plugin, remote=False)  # adds the constructors to paraview.simple
ns = vars(pvs)
for name in ("RadGatherSceneReader", "RadGatherMesher", "RadGatherRadiosity", "RadGatherFinalGather",
             "RadGatherOpenEXRReader"):
    assert name in ns, (name, sorted(k for k in ns if k.startswith("RadGather")))

reader = ns["RadGatherSceneReader"](FileName=scene)
mesher = ns["RadGatherMesher"](Input=reader)
assert mesher.PatchSize == 0.0
radiosity = ns["RadGatherRadiosity"](Input=mesher)
assert abs(radiosity.RefinementEps - 5e-5) < 1e-18 and radiosity.ShadowRaysPerLink == 16
gather = ns["RadGatherFinalGather"](Hierarchy=OutputPort(radiosity, 2), Links=OutputPort(radiosity, 1))
gather.Width, gather.Height, gather.SamplesPerPixel, gather.Seed = rgutil.SIZE, rgutil.SIZE, rgutil.SPP, 2
assert gather.Estimator == "Next-event estimation", gather.Estimator  # drop-down text
gather.UpdatePipeline()

leaves = servermanager.Fetch(radiosity, idx=0)
hierarchy = servermanager.Fetch(radiosity, idx=2)
fd = leaves.GetFieldData()
assert leaves.GetNumberOfCells() == fd.GetArray("Leaves").GetValue(0) > 1000
assert hierarchy.GetNumberOfCells() == fd.GetArray("Elements").GetValue(0)
assert fd.GetArray("Patches").GetValue(0) == 142  # 17, the floor and the ceiling cut (README, Contacts)
img = servermanager.Fetch(gather)
assert img.GetDimensions() == (rgutil.SIZE, rgutil.SIZE, 1)
result = rgutil.compare(rgutil.image_arrays(img), rgutil.read_exr(baseline))
print("comparison with the baseline:", result)
assert result["passed"], result

# The drop-down takes the estimator by its label; the same pipeline re-gathers with it.
gather.Estimator = "Link importance sampling"
gather.UpdatePipeline()
links = rgutil.image_arrays(servermanager.Fetch(gather))
assert links["Samples"].min() == rgutil.SPP

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [200, 200]
display = Show(OutputPort(radiosity, 0), view)
ColorBy(display, ("CELLS", "Radiosity", "Magnitude"))
Render(view)
shot = os.path.join(tempfile.mkdtemp(prefix="rgpv-"), "elements.png")
SaveScreenshot(shot, view, ImageResolution=[200, 200])
assert os.path.getsize(shot) > 1000
print("pvbatch pipeline ok")
