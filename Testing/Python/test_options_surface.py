"""One options surface: every option of `radgather solve` and `radgather render` that is not
about the command line's own files has a property of the same meaning, default and name in the
VTK filters (Mesher, Radiosity, Gather) and in the ParaView XML. The CLI describes its options
with `radgather options` (CLI11's own list); the XML is parsed; the filters are asked."""
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

import radgather

SRC = os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ["RG_CLI"]

# CLI option -> (proxy / filter, property); None: the command line's own business.
MAP = {
    "eps": ("Radiosity", "Eps"), "patch-size": ("Mesher", "PatchSize"), "min-area": ("Radiosity", "MinArea"),
    "vis-rays": ("Radiosity", "VisRays"), "quad-order": ("Radiosity", "QuadOrder"),
    "oracle": ("Radiosity", "Oracle"), "tol": ("Radiosity", "Tolerance"), "seed": ("Radiosity", "Seed"),
    "threads": ("Radiosity", "Threads"),
    "spp": ("Gather", "Spp"), "hit-samples": ("Gather", "HitSamples"), "max-rejection": ("Gather", "MaxRejection"),
    "nee-sum-limit": ("Gather", "NeeSumLimit"), "occluded-weight": ("Gather", "OccludedWeight"),
    "estimator": ("Gather", "Estimator"), "method": ("Gather", "Method"), "colour": ("Gather", "Colour"),
    "size": ("Gather", ("Width", "Height")), "camera": ("Gather", ("Eye", "Target", "Up", "FovY")),
    # files and terminal: writers and the pipeline do these in VTK
    "scene": None, "quiet": None, "out": None, "png": None, "exposure": None, "stats": None, "elements": None,
    "links": None, "solution": None,  # in VTK: vtkXMLMultiBlockDataReader reads the .vtm
}
ENUMS = {"oracle": ["bfa", "spread"], "method": ["A", "B", "C", "D"], "colour": ["sum", "balance"]}


def cli_options():
    return json.loads(subprocess.run([CLI, "options"], capture_output=True, text=True, check=True).stdout)


def xml_props():
    root = ET.parse(os.path.join(SRC, "Filters", "Plugin", "RadGather.xml")).getroot()
    out = {}
    for proxy in root.iter("SourceProxy"):
        name = proxy.get("name").replace("RadGather", "")
        out[name] = {p.get("name"): p for p in proxy if p.get("name") and p.tag.endswith("Property")}
    return out


def filters():
    return {"Mesher": radgather.vtkRGMesher(), "Radiosity": radgather.vtkRGRadiosity(), "Gather": radgather.vtkRGGather()}


def test_every_cli_option_is_mapped():
    for sub, opts in cli_options().items():
        for o in opts:
            assert o["name"] in MAP, "%s --%s has no VTK/ParaView counterpart in this test's table" % (sub, o["name"])


def test_xml_and_filters_have_each_option_with_the_cli_default():
    xml, flt = xml_props(), filters()
    seen = set()
    for sub, opts in cli_options().items():
        for o in opts:
            target = MAP[o["name"]]
            if target is None or o["name"] in seen:
                continue
            seen.add(o["name"])
            proxy, props = target
            for prop in (props if isinstance(props, tuple) else (props,)):
                assert prop in xml[proxy], "RadGather.xml: %s lacks %s (CLI --%s)" % (proxy, prop, o["name"])
                assert hasattr(flt[proxy], "Set" + prop) and hasattr(flt[proxy], "Get" + prop), (proxy, prop)
            if isinstance(props, tuple):
                continue
            xml_default = xml[proxy][props].get("default_values")
            vtk_default = getattr(flt[proxy], "Get" + props)()
            d = o["default"]
            if o["name"] == "estimator":
                reg = json.loads(subprocess.run([CLI, "estimators", "--json"], capture_output=True, text=True,
                                                check=True).stdout)
                d = [e["name"] for e in reg].index(d)
            elif o["name"] in ENUMS:
                d = ENUMS[o["name"]].index(d)
            assert float(xml_default) == pytest.approx(float(d)), (o["name"], xml_default, d)
            assert float(vtk_default) == pytest.approx(float(d)), (o["name"], vtk_default, d)


def test_image_size_and_camera_defaults():
    g = radgather.vtkRGGather()
    xml = xml_props()["Gather"]
    assert (g.GetWidth(), g.GetHeight()) == (256, 256)
    assert [float(xml[k].get("default_values")) for k in ("Width", "Height")] == [256.0, 256.0]
    # no scene's camera as the default: rg::Camera's own (eye at the origin, looking along +z)
    assert g.GetEye() == (0.0, 0.0, 0.0) and g.GetTarget() == (0.0, 0.0, 1.0) and g.GetFovY() == 40.0
    assert xml["Eye"].get("default_values").split() == ["0", "0", "0"]


def test_python_pipeline_forwards_every_option():
    p = radgather.pipeline(os.path.join(SRC, "Data", "cornell_box.obj"), patch_size=95, eps=1e-3, vis_rays=4,
                           quad_order=2, spp=3, hit_samples=2, max_rejection=5, nee_sum_limit=3,
                           occluded_weight=0.2, estimator="nee", method="C", colour="sum", seed=7, threads=1,
                           width=20, height=10, eye=(1, 2, 3))
    m, r, g = p["mesher"], p["radiosity"], p["gather"]
    assert m.GetPatchSize() == 95 and r.GetEps() == 1e-3 and r.GetVisRays() == 4 and r.GetQuadOrder() == 2
    assert (g.GetSpp(), g.GetHitSamples(), g.GetMaxRejection(), g.GetNeeSumLimit()) == (3, 2, 5, 3)
    assert g.GetOccludedWeight() == 0.2 and g.GetEstimatorName() == "nee"
    assert g.GetMethod() == 2 and g.GetColour() == 0  # C, sum
    assert r.GetSeed() == g.GetSeed() == 7 and r.GetThreads() == g.GetThreads() == 1
    assert (g.GetWidth(), g.GetHeight(), g.GetEye()) == (20, 10, (1.0, 2.0, 3.0))
    with pytest.raises(TypeError):
        radgather.pipeline("x.obj", no_such_option=1)
    # the defaults are the filters' (and the command line's)
    d = radgather.pipeline("x.obj")["gather"]
    assert (d.GetWidth(), d.GetSpp(), d.GetEstimatorName()) == (256, 16, "links")
