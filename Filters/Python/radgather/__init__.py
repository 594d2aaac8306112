"""RadGather VTK filters for Python (and pvpython): the classes of the compiled module
RadGatherFilters, plus `radgather.progress` (a text progress bar on VTK progress events).

    import radgather
    reader = radgather.vtkRGSceneReader(FileName="Data/cornell_box.obj")
    mesher = radgather.vtkRGMesher(); mesher.SetInputConnection(reader.GetOutputPort())
    solver = radgather.vtkRGRadiosity(); solver.SetInputConnection(mesher.GetOutputPort())
    gather = radgather.vtkRGGather(); gather.SetWidth(128); gather.SetHeight(128)
    gather.SetInputConnection(0, solver.GetOutputPort(2))   # element hierarchy
    gather.SetInputConnection(1, solver.GetOutputPort(1))   # links
    gather.Update()
"""
# The compiled module depends on these VTK modules; importing them first registers their
# classes with the wrapping.
from vtkmodules import vtkCommonCore, vtkCommonDataModel, vtkCommonExecutionModel  # noqa: F401
from vtkmodules import vtkIOCore, vtkRenderingCore  # noqa: F401

from .RadGatherFilters import (  # noqa: F401
    vtkRGEXRReader,
    vtkRGEXRWriter,
    vtkRGGather,
    vtkRGMesher,
    vtkRGRadiosity,
    vtkRGSceneReader,
)

#: output ports of vtkRGRadiosity
ELEMENTS, LINKS, HIERARCHY = 0, 1, 2

__all__ = ["vtkRGSceneReader", "vtkRGMesher", "vtkRGRadiosity", "vtkRGGather",
           "vtkRGEXRReader", "vtkRGEXRWriter", "ELEMENTS", "LINKS", "HIERARCHY", "pipeline"]


def pipeline(obj_file, patch_size=0.0, eps=2e-4, width=128, height=128, spp=16, seed=1,
             estimator="links", threads=0):
    """The whole chain reader -> mesher -> radiosity -> gather, returned as a dict of the
    four algorithms (nothing is executed until an Update)."""
    reader = vtkRGSceneReader()
    reader.SetFileName(str(obj_file))
    mesher = vtkRGMesher()
    mesher.SetPatchSize(patch_size)
    mesher.SetInputConnection(reader.GetOutputPort())
    radiosity = vtkRGRadiosity()
    radiosity.SetEps(eps)
    radiosity.SetThreads(threads)
    radiosity.SetInputConnection(mesher.GetOutputPort())
    gather = vtkRGGather()
    gather.SetWidth(width)
    gather.SetHeight(height)
    gather.SetSpp(spp)
    gather.SetSeed(seed)
    gather.SetThreads(threads)
    gather.SetEstimatorName(estimator)
    gather.SetInputConnection(0, radiosity.GetOutputPort(HIERARCHY))
    gather.SetInputConnection(1, radiosity.GetOutputPort(LINKS))
    return {"reader": reader, "mesher": mesher, "radiosity": radiosity, "gather": gather}
