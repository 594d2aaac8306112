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


def _camel(name):
    return "".join(w[:1].upper() + w[1:] for w in name.split("_"))


def pipeline(obj_file, **options):
    """The whole chain reader -> mesher -> radiosity -> gather, returned as a dict of the
    four algorithms (nothing is executed until an Update).

    Every keyword is a filter property in snake case, forwarded to its setter: the mesher's
    (patch_size, ...), the radiosity's (eps, vis_rays, quad_order, oracle, min_area, tolerance,
    ...) and the gather's (spp, hit_samples, width, height, method, colour, max_rejection,
    nee_sum_limit, occluded_weight, eye, ...). `estimator`, `method` and `colour` take names
    (SetEstimatorName...). `seed` and `threads` go to both the radiosity and the gather. The
    defaults are the filters' own, the same as the command line's (radgather options)."""
    reader = vtkRGSceneReader()
    reader.SetFileName(str(obj_file))
    mesher = vtkRGMesher()
    mesher.SetInputConnection(reader.GetOutputPort())
    radiosity = vtkRGRadiosity()
    radiosity.SetInputConnection(mesher.GetOutputPort())
    gather = vtkRGGather()
    gather.SetInputConnection(0, radiosity.GetOutputPort(HIERARCHY))
    gather.SetInputConnection(1, radiosity.GetOutputPort(LINKS))
    for key, value in options.items():
        prop = _camel(key)
        targets = [f for f in (mesher, radiosity, gather) if hasattr(f, "Set" + prop + "Name") or
                   (hasattr(f, "Set" + prop) and hasattr(f, "Get" + prop))]
        if key in ("seed", "threads"):
            targets = [radiosity, gather]
        if not targets:
            raise TypeError("pipeline() got an unknown option %r (a property of vtkRGMesher, vtkRGRadiosity "
                            "or vtkRGGather in snake case)" % key)
        for f in targets:
            if isinstance(value, str) and hasattr(f, "Set" + prop + "Name"):
                getattr(f, "Set" + prop + "Name")(value)
            elif isinstance(value, (tuple, list)):
                getattr(f, "Set" + prop)(*value)
            else:
                getattr(f, "Set" + prop)(value)
    return {"reader": reader, "mesher": mesher, "radiosity": radiosity, "gather": gather}
