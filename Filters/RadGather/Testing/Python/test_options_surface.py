"""One options surface: the option table in Core (Core/Options.h, printed by `radgather options`)
names every option of the mesh, solve and gather stages with its VTK / ParaView property, its
default and its valid range or choices. This test checks the rest against it: each CLI option is
in the table or is the command line's own (files, terminal); the ParaView XML and the VTK filters
have each property, with the table's default; the XML's slider ranges offer only valid values;
the filters' clamps are the table's range; the drop-downs have one entry per choice."""
import json
import math
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

import radgather

SRC = os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
CLI = os.environ["RG_CLI"]

# Which filter (and ParaView proxy) holds each stage's options. The gather also has the solve's
# Seed and Threads (one --seed drives both stages on the command line).
STAGE_FILTERS = {"mesh": ["Mesher"], "solve": ["Radiosity"], "gather": ["Gather"]}
SHARED = {"seed": ["Gather"], "threads": ["Gather"]}
# The command line's own options: files, the terminal, and two that VTK spells as several
# properties (checked in test_image_size_and_camera_defaults).
CLI_ONLY = {"scene", "quiet", "out", "png", "exposure", "stats", "elements", "links", "solution", "dir",
            "size", "camera"}


@pytest.fixture(scope="module")
def table():
    return json.loads(subprocess.run([CLI, "options"], capture_output=True, text=True, check=True).stdout)


def entries(table):
    for stage in ("mesh", "solve", "gather"):
        for o in table[stage]:
            for proxy in STAGE_FILTERS[stage] + SHARED.get(o["name"], []):
                yield proxy, o


def xml_props():
    root = ET.parse(os.path.join(SRC, "Filters", "Plugin", "RadGather.xml")).getroot()
    out = {}
    for proxy in root.iter("SourceProxy"):
        name = proxy.get("name").replace("RadGather", "")
        out[name] = {p.get("name"): p for p in proxy if p.get("name") and p.tag.endswith("Property")}
    return out


def filters():
    return {"Mesher": radgather.vtkRGMesher(), "Radiosity": radgather.vtkRGRadiosity(), "Gather": radgather.vtkRGGather()}


def vtk_value(o):
    """The table's default as the VTK / XML value (a choice is its index)."""
    return float(o["choices"].index(o["default"]) if o["type"] == "choice" else o["default"])


def test_every_cli_option_is_in_the_table_or_the_command_lines_own(table):
    names = {o["name"] for stage in ("mesh", "solve", "gather") for o in table[stage]}
    for sub, opts in table["cli"].items():
        for o in opts:
            assert o["name"] in names or o["name"] in CLI_ONLY, "%s --%s is in neither" % (sub, o["name"])
    # and the table's options are all on the command line, where they belong
    assert {o["name"] for o in table["cli"]["solve"]} >= {o["name"] for o in table["mesh"] + table["solve"]}
    assert {o["name"] for o in table["cli"]["render"]} >= names
    # with the table's defaults
    cli_default = {o["name"]: o["default"] for o in table["cli"]["render"]}
    for stage in ("mesh", "solve", "gather"):
        for o in table[stage]:
            d = cli_default[o["name"]]
            if o["type"] == "choice":
                assert d == o["default"], o["name"]
            else:
                assert float(d) == pytest.approx(float(o["default"])), o["name"]


def test_xml_and_filters_have_each_option_with_the_tables_default(table):
    xml, flt = xml_props(), filters()
    for proxy, o in entries(table):
        prop = o["vtk"]
        assert prop in xml[proxy], "RadGather.xml: %s lacks %s (--%s)" % (proxy, prop, o["name"])
        f = flt[proxy]
        assert hasattr(f, "Set" + prop) and hasattr(f, "Get" + prop), (proxy, prop)
        assert float(xml[proxy][prop].get("default_values")) == pytest.approx(vtk_value(o)), (proxy, prop)
        assert float(getattr(f, "Get" + prop)()) == pytest.approx(vtk_value(o)), (proxy, prop)


def test_xml_ranges_offer_only_valid_values(table):
    xml = xml_props()
    for proxy, o in entries(table):
        if o["type"] == "choice":
            continue
        dom = [d for d in xml[proxy][o["vtk"]] if d.tag.endswith("RangeDomain")]
        for d in dom:
            lo, hi = d.get("min"), d.get("max")
            if lo is not None:
                assert float(lo) > o["lo"] if o["lo_open"] else float(lo) >= o["lo"], (proxy, o["name"], lo)
            if hi is not None and o["hi"] is not None:
                assert float(hi) <= o["hi"], (proxy, o["name"], hi)


def test_filters_clamp_to_the_tables_range(table):
    flt = filters()
    for proxy, o in entries(table):
        if o["type"] == "choice" or o["name"] == "patch-size":
            continue  # choices: the drop-down test; patch size: no upper limit, see below
        f, prop = flt[proxy], o["vtk"]
        set_, get = getattr(f, "Set" + prop), getattr(f, "Get" + prop)
        big = 1e200 if o["type"] == "real" else 2 ** 31 - 1
        set_(big)
        if o["hi"] is None:  # no upper limit: a huge value stays as it is
            assert get() == pytest.approx(big), (proxy, prop, "no upper limit", get())
        else:
            assert get() == pytest.approx(o["hi"]), (proxy, prop, "upper clamp", get())
        set_(-1e300 if o["type"] == "real" else -(2 ** 31))
        if o["lo_open"]:  # the clamp keeps the value valid: just above the table's lower end
            assert o["lo"] < get() <= 1e-9, (proxy, prop, "lower clamp", get())
        else:
            assert get() == pytest.approx(o["lo"]), (proxy, prop, "lower clamp", get())
    m = flt["Mesher"]
    m.SetPatchSize(-1.0)
    assert m.GetPatchSize() == 0.0


def test_drop_downs_have_one_entry_per_choice(table):
    xml = xml_props()
    for proxy, o in entries(table):
        if o["type"] != "choice":
            continue
        enum = [d for d in xml[proxy][o["vtk"]] if d.tag == "EnumerationDomain"]
        assert len(enum) == 1, (proxy, o["name"])
        values = [int(e.get("value")) for e in enum[0]]
        assert values == list(range(len(o["choices"]))), (proxy, o["name"], values)
        if o["name"] != "estimator":  # its own test: Python.registry
            texts = [e.get("text") for e in enum[0]]
            for c, t in zip(o["choices"], texts):
                assert t.lower().startswith(c.lower()), (proxy, o["name"], c, t)


def test_the_table_refuses_what_it_says(table):
    """The CLI refuses a value just outside each range, with the table's message (exit 1)."""
    scene = os.path.join(SRC, "Data", "cornell_box.obj")
    for stage in ("mesh", "solve", "gather"):
        for o in table[stage]:
            if o["type"] == "choice":
                bad = "no-such-" + o["name"]
            elif o["hi"] is not None:
                bad = str(o["hi"] + (1 if o["type"] == "int" else o["hi"]))
            else:
                bad = str(o["lo"] - 1)
            r = subprocess.run([CLI, "render", scene, "--out", "never.exr", "--" + o["name"], bad],
                               capture_output=True, text=True)
            assert r.returncode == 1, (o["name"], bad, r.stderr)
            if o["type"] != "choice":
                assert "%s (%s) must be in" % (o["name"], o["vtk"]) in r.stderr, r.stderr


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
    assert (d.GetWidth(), d.GetSpp(), d.GetEstimatorName()) == (256, 16, "nee")
