"""One registry of estimators (Core/gather/Registry.cpp) feeds the CLI, vtkRGGather and the
ParaView drop-down: they must agree, name for name and in the same order."""
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import radgather

SRC = os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
CLI = os.environ["RG_CLI"]


def registry():
    r = subprocess.run([CLI, "estimators", "--json"], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


def xml_entries(prop):
    root = ET.parse(os.path.join(SRC, "Filters", "Plugin", "RadGather.xml")).getroot()
    for p in root.iter("IntVectorProperty"):
        if p.get("name") == prop:
            dom = p.find("EnumerationDomain")
            return p, [(int(e.get("value")), e.get("text")) for e in dom.findall("Entry")]
    raise AssertionError("no %s property in RadGather.xml" % prop)


def test_registry_is_complete():
    reg = registry()
    assert [e["name"] for e in reg] == ["hemisphere", "nee", "formfactors", "links", "flat", "gouraud", "mis"]
    for e in reg:
        assert e["label"] and e["help"] and (e["section"].startswith("2.") or e["section"] == "new")
    assert [e["name"] for e in reg if e["uses_method"]] == ["links"]
    assert [e["name"] for e in reg if e["display"]] == ["flat", "gouraud"]


def test_paraview_dropdown_matches_registry():
    reg = registry()
    prop, entries = xml_entries("Estimator")
    assert entries == [(i, e["label"]) for i, e in enumerate(reg)]
    assert int(prop.get("default_values")) == [e["name"] for e in reg].index("nee")


def test_vtk_filter_matches_registry():
    reg = registry()
    g = radgather.vtkRGGather()
    assert g.GetEstimatorName() == "nee"
    assert g.GetEstimator() == [e["name"] for e in reg].index("nee")
    for i, e in enumerate(reg):
        g.SetEstimator(i)
        assert g.GetEstimatorName() == e["name"]
        g.SetEstimatorName(e["name"].upper())
        assert g.GetEstimator() == i
    assert radgather.vtkRGGather.MIS == len(reg) - 1
    g.SetEstimator(len(reg))  # clamped
    assert g.GetEstimator() == len(reg) - 1
