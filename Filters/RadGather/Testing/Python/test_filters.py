"""The wrapped RadGather filters from /usr/bin/python3: what each one outputs, that they are
thin (the image equals `radgather render`'s bit for bit), that a solution survives files,
that only what depends on a changed property re-executes, progress, abort and errors."""
import math
import os
import subprocess

import numpy as np
import pytest

import radgather
import rgutil
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkMultiBlockDataSet, vtkPolyData
from vtkmodules.vtkIOXML import (vtkXMLMultiBlockDataReader, vtkXMLMultiBlockDataWriter,
                                 vtkXMLPolyDataReader, vtkXMLPolyDataWriter)
from vtkmodules.vtkRenderingCore import vtkCamera

CLI = os.environ.get("RG_CLI")


def cell(pd, name):
    return vtk_to_numpy(pd.GetCellData().GetArray(name))


def field(pd, name):
    return pd.GetFieldData().GetArray(name).GetTuple(0)


class Events:
    """Counts StartEvent / ProgressEvent / ErrorEvent / WarningEvent of algorithms; the
    observers also keep VTK from printing the expected errors and warnings."""

    def __init__(self, *algs):
        self.starts, self.progress, self.errors, self.warnings = {}, {}, {}, {}
        for a in algs:
            n = a.GetClassName()
            self.starts[n], self.progress[n], self.errors[n], self.warnings[n] = 0, [], [], []
            a.AddObserver(vtkCommand.StartEvent, lambda o, e, n=n: self._start(n))
            a.AddObserver(vtkCommand.ProgressEvent,
                          lambda o, e, n=n: self.progress[n].append(o.GetProgress()))
            a.AddObserver(vtkCommand.ErrorEvent, self._error(self.errors[n]))
            a.AddObserver(vtkCommand.WarningEvent, self._error(self.warnings[n]))

    def _start(self, n):
        self.starts[n] += 1

    def _error(self, into):
        def f(obj, ev, data):
            into.append(data)
        f.CallDataType = 13  # VTK_STRING: receive the message
        return f


@pytest.fixture(scope="module")
def cornell():
    p = radgather.pipeline(rgutil.CORNELL, width=rgutil.SIZE, height=rgutil.SIZE, spp=rgutil.SPP)
    p["gather"].Update()
    return p


def test_reader_materials_and_camera(cornell):
    pd = cornell["reader"].GetOutput()
    assert pd.GetNumberOfPolys() == 16  # floor, ceiling, 3 walls, light, 2 x 5 block faces
    rho, le = cell(pd, "Reflectance"), cell(pd, "Emission")
    assert rho.shape == (16, 3) and le.shape == (16, 3)
    assert np.all((rho >= 0) & (rho < 1))
    emitters = np.flatnonzero(le.max(axis=1) > 0)
    assert len(emitters) == 1  # only the light emits
    assert field(pd, "CameraEye") == (278.0, 273.0, -800.0)
    assert field(pd, "CameraTarget") == (278.0, 273.0, 0.0)
    assert field(pd, "CameraFovY")[0] == pytest.approx(39.3077, abs=1e-12)


def test_mesher_patches(cornell):
    pd = cornell["mesher"].GetOutput()
    # 16 faces, one triangulated into two, and the floor and the ceiling cut along the blocks'
    # and the lamp's outlines (README, Contacts): 142; without the cut, 17.
    assert pd.GetNumberOfCells() == 142
    assert field(pd, "Imprinted")[0] == 2
    area = cell(pd, "Area")
    # The patches tile the input exactly: same total area (rounding only).
    src = cornell["reader"].GetOutput()
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    cs = vtkCellSizeFilter()
    cs.SetInputData(src)
    cs.Update()
    in_area = vtk_to_numpy(cs.GetOutput().GetCellData().GetArray("Area")).sum()
    # The measured Cornell walls are slightly non-planar: VTK's polygon area (projected) and
    # the sum of the mesher's planar pieces agree to 1e-5 (1.3e-6 measured), not to rounding.
    assert area.sum() == pytest.approx(in_area, rel=1e-5)
    assert set(cell(pd, "SourceFace")) == set(range(16))
    assert cell(pd, "Normals").shape == (142, 3)
    plain = radgather.vtkRGMesher()
    plain.SetInputConnection(cornell["reader"].GetOutputPort())
    plain.SetContactGap(0)
    plain.Update()
    assert plain.GetOutput().GetNumberOfCells() == 17
    # The paper-scale mesh of the README: --patch-size 95 --contact-gap 0 -> 366 patches.
    m = radgather.vtkRGMesher()
    m.SetInputConnection(cornell["reader"].GetOutputPort())
    m.SetPatchSize(95)
    m.SetContactGap(0)
    m.Update()
    assert m.GetOutput().GetNumberOfCells() == 366
    assert cell(m.GetOutput(), "Area").sum() == pytest.approx(area.sum(), rel=1e-9)


def square(n=1, reflectance=None):
    """n unit squares side by side in z = 0 (normal +z); optional Reflectance cell array."""
    pts, cells = vtkPoints(), vtkCellArray()
    for i in range(n):
        ids = [pts.InsertNextPoint(x + i, y, 0) for x, y in ((0, 0), (1, 0), (1, 1), (0, 1))]
        cells.InsertNextCell(4, ids)
    pd = vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    if reflectance is not None:
        from vtkmodules.util.numpy_support import numpy_to_vtk
        a = numpy_to_vtk(np.tile(np.asarray(reflectance, float), (n, 1)), deep=1)
        a.SetName("Reflectance")
        pd.GetCellData().AddArray(a)
    return pd


def test_mesher_default_materials():
    m = radgather.vtkRGMesher()
    m.SetInputData(square(2))
    m.SetDefaultReflectance(0.25, 0.5, 0.75)
    m.SetDefaultEmission(1, 2, 3)
    m.Update()
    out = m.GetOutput()
    assert out.GetNumberOfCells() == 2
    np.testing.assert_array_equal(cell(out, "Reflectance"), [[0.25, 0.5, 0.75]] * 2)
    np.testing.assert_array_equal(cell(out, "Emission"), [[1, 2, 3]] * 2)
    # cell arrays win over the defaults, unless switched off
    m.SetInputData(square(2, reflectance=(0.1, 0.2, 0.3)))
    m.Update()
    np.testing.assert_array_equal(cell(m.GetOutput(), "Reflectance"), [[0.1, 0.2, 0.3]] * 2)
    m.UseCellMaterialsOff()
    m.Update()
    np.testing.assert_array_equal(cell(m.GetOutput(), "Reflectance"), [[0.25, 0.5, 0.75]] * 2)


def test_radiosity_outputs(cornell):
    r = cornell["radiosity"]
    leaves, links, hier = (r.GetOutput(i) for i in range(3))
    B, L = cell(leaves, "Radiosity"), cell(leaves, "Radiance")
    np.testing.assert_allclose(B, math.pi * L, rtol=1e-15)
    for name in ("Reflectance", "Emission", "PatchId", "Level", "ElementId"):
        assert leaves.GetCellData().GetArray(name) is not None, name
    # the leaves are exactly the hierarchy's elements without children, in order
    fc = cell(hier, "FirstChild")
    np.testing.assert_array_equal(cell(leaves, "ElementId"), np.flatnonzero(fc < 0))
    assert hier.GetNumberOfCells() == field(leaves, "Elements")[0]
    assert links.GetNumberOfCells() == field(leaves, "Links")[0]
    assert leaves.GetNumberOfCells() == field(leaves, "Leaves")[0]
    # parents and children agree
    par = cell(hier, "Parent")
    inner = np.flatnonzero(fc >= 0)
    for k in range(4):
        np.testing.assert_array_equal(par[fc[inner] + k], inner)
    assert np.all(par[: int(field(leaves, "Patches")[0])] == -1)
    # TotalPower is the sum over leaves of pi L A (all channels): recompute from the output
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    cs = vtkCellSizeFilter()
    cs.SetInputData(leaves)
    cs.Update()
    A = vtk_to_numpy(cs.GetOutput().GetCellData().GetArray("Area"))
    assert (B.sum(axis=1) * A).sum() == pytest.approx(field(leaves, "TotalPower")[0], rel=1e-9)
    assert field(leaves, "Converged")[0] == 1
    # link arrays: VisClass in {0,1,2}, visibility in [0,1], endpoints valid element ids
    vis, cls = cell(links, "Visibility"), cell(links, "VisClass")
    assert np.all((vis >= 0) & (vis <= 1)) and set(np.unique(cls)) <= {0, 1, 2}
    n = hier.GetNumberOfCells()
    for name in ("Receiver", "Source"):
        a = cell(links, name)
        assert a.min() >= 0 and a.max() < n
    assert np.all(vis[cls == 2] == 0) and np.all(vis[cls == 0] == 1)


def test_image_matches_cli_exactly(cornell, tmp_path):
    """The filters only convert: the gather through VTK data equals the CLI's render."""
    if not CLI:
        pytest.skip("RG_CLI not set")
    out = tmp_path / "cli.exr"
    subprocess.run([CLI, "render", rgutil.CORNELL, "--size", str(rgutil.SIZE), str(rgutil.SIZE),
                    "--spp", str(rgutil.SPP), "--out", str(out), "--png", "none", "--quiet"],
                   check=True)
    cli = rgutil.read_exr(str(out))
    mine = rgutil.image_arrays(cornell["gather"].GetOutput())
    for k in ("Radiance", "StdError", "Samples"):
        np.testing.assert_array_equal(mine[k], cli[k])
    assert mine["Samples"].min() == rgutil.SPP


def test_hit_samples_match_cli_exactly(cornell, tmp_path):
    """HitSamples is forwarded: 4 gather samples per camera sample (shadow rays traced as
    packets) equal the CLI's --hit-samples 4 bit for bit, and Samples counts spp * 4."""
    if not CLI:
        pytest.skip("RG_CLI not set")
    out = tmp_path / "cli4.exr"
    spp = max(1, rgutil.SPP // 4)
    subprocess.run([CLI, "render", rgutil.CORNELL, "--size", str(rgutil.SIZE), str(rgutil.SIZE),
                    "--spp", str(spp), "--hit-samples", "4", "--out", str(out), "--png", "none",
                    "--quiet"], check=True)
    cli = rgutil.read_exr(str(out))
    g = cornell["gather"]
    old = (g.GetSpp(), g.GetHitSamples())
    try:
        g.SetSpp(spp)
        g.SetHitSamples(4)
        g.Update()
        mine = rgutil.image_arrays(g.GetOutput())
    finally:
        g.SetSpp(old[0])
        g.SetHitSamples(old[1])
        g.Update()
    for k in ("Radiance", "StdError", "Samples"):
        np.testing.assert_array_equal(mine[k], cli[k])
    assert mine["Samples"].min() == spp * 4


def test_image_orientation(cornell):
    """VTK row 0 is the bottom: the light (brightest pixels) is in the top rows."""
    L = rgutil.image_arrays(cornell["gather"].GetOutput())["Radiance"].sum(axis=2)
    rows = np.flatnonzero(L.max(axis=1) == L.max())
    assert rows.min() > 0.8 * rgutil.SIZE
    img = cornell["gather"].GetOutput()
    assert img.GetDimensions() == (rgutil.SIZE, rgutil.SIZE, 1)
    assert img.GetPointData().GetScalars().GetName() == "Radiance"


def sized_gather():
    g = radgather.vtkRGGather()
    g.SetWidth(rgutil.SIZE)
    g.SetHeight(rgutil.SIZE)
    g.SetSpp(rgutil.SPP)
    return g


def write_vtp(pd, path):
    w = vtkXMLPolyDataWriter()
    w.SetInputData(pd)
    w.SetFileName(str(path))
    assert w.Write() == 1


def test_gather_from_files(cornell, tmp_path):
    """Links and hierarchy written to .vtp (and together to .vtm) and read back give the
    same image, bit for bit (the XML files store the doubles exactly)."""
    r = cornell["radiosity"]
    ref = rgutil.image_arrays(cornell["gather"].GetOutput())
    write_vtp(r.GetOutput(2), tmp_path / "hierarchy.vtp")
    write_vtp(r.GetOutput(1), tmp_path / "links.vtp")
    readers = []
    for name in ("hierarchy.vtp", "links.vtp"):
        rd = vtkXMLPolyDataReader()
        rd.SetFileName(str(tmp_path / name))
        readers.append(rd)
    g = sized_gather()
    g.SetInputConnection(0, readers[0].GetOutputPort())
    g.SetInputConnection(1, readers[1].GetOutputPort())
    g.Update()
    np.testing.assert_array_equal(rgutil.image_arrays(g.GetOutput())["Radiance"], ref["Radiance"])

    mb = vtkMultiBlockDataSet()
    for i, name in enumerate(("Elements", "Links", "Hierarchy")):
        mb.SetBlock(i, r.GetOutput(i))
        mb.GetMetaData(i).Set(vtkMultiBlockDataSet.NAME(), name)
    w = vtkXMLMultiBlockDataWriter()
    w.SetInputData(mb)
    w.SetFileName(str(tmp_path / "solution.vtm"))
    assert w.Write() == 1
    rd = vtkXMLMultiBlockDataReader()
    rd.SetFileName(str(tmp_path / "solution.vtm"))
    rd.Update()
    back = rd.GetOutput()
    g2 = sized_gather()
    g2.SetInputData(0, back.GetBlock(2))
    g2.SetInputData(1, back.GetBlock(1))
    g2.Update()
    np.testing.assert_array_equal(rgutil.image_arrays(g2.GetOutput())["Radiance"], ref["Radiance"])


def test_exr_round_trip(cornell, tmp_path):
    w = radgather.vtkRGEXRWriter()
    w.SetInputConnection(cornell["gather"].GetOutputPort())
    w.SetFileName(str(tmp_path / "img.exr"))
    assert w.Write() == 1
    back = rgutil.read_exr(str(tmp_path / "img.exr"))
    ref = rgutil.image_arrays(cornell["gather"].GetOutput())
    for k in ref:
        np.testing.assert_array_equal(back[k], ref[k])


def test_only_dependents_re_execute():
    p = radgather.pipeline(rgutil.CORNELL, width=32, height=32, spp=4)
    ev = Events(p["reader"], p["mesher"], p["radiosity"], p["gather"])
    g = p["gather"]
    g.Update()
    assert ev.starts == {"vtkRGSceneReader": 1, "vtkRGMesher": 1, "vtkRGRadiosity": 1, "vtkRGGather": 1}
    first = rgutil.image_arrays(g.GetOutput())["Radiance"]
    # a new camera re-runs the gather only; the restored solution is reused too
    g.UseSceneCameraOff()
    g.SetEye(278, 273, -700)
    g.Update()
    assert ev.starts == {"vtkRGSceneReader": 1, "vtkRGMesher": 1, "vtkRGRadiosity": 1, "vtkRGGather": 2}
    assert g.GetRestoreCount() == 1
    assert not np.array_equal(rgutil.image_arrays(g.GetOutput())["Radiance"], first)
    g.SetSpp(8)
    g.Update()
    assert ev.starts["vtkRGRadiosity"] == 1 and ev.starts["vtkRGGather"] == 3
    # a vtkCamera: moving it re-runs the gather
    cam = vtkCamera()
    cam.SetPosition(278, 273, -800)
    cam.SetFocalPoint(278, 273, 0)
    cam.SetViewUp(0, 1, 0)
    cam.SetViewAngle(39.3077)
    g.SetCamera(cam)
    g.SetSpp(4)
    g.Update()
    assert ev.starts["vtkRGGather"] == 4
    np.testing.assert_array_equal(rgutil.image_arrays(g.GetOutput())["Radiance"], first)
    cam.SetPosition(278, 273, -750)
    g.Update()
    assert ev.starts["vtkRGGather"] == 5 and ev.starts["vtkRGRadiosity"] == 1
    # a solver property re-runs the solver and the gather, not the mesher
    p["radiosity"].SetEps(4e-4)
    g.Update()
    assert ev.starts == {"vtkRGSceneReader": 1, "vtkRGMesher": 1, "vtkRGRadiosity": 2, "vtkRGGather": 6}
    assert g.GetRestoreCount() == 2
    # nothing changed: nothing runs
    g.Update()
    assert ev.starts["vtkRGGather"] == 6


def test_progress_is_reported():
    p = radgather.pipeline(rgutil.CORNELL, width=64, height=64, spp=4)
    ev = Events(p["radiosity"], p["gather"])
    p["gather"].Update()
    for n in ("vtkRGRadiosity", "vtkRGGather"):
        pr = ev.progress[n]
        assert len(pr) >= 5, (n, pr)                   # intermediate events, not just 0 and 1
        assert all(0 <= a <= 1 for a in pr)
        assert all(b >= a for a, b in zip(pr, pr[1:]))  # monotone
        assert pr[-1] == 1.0


@pytest.mark.parametrize("which", ["radiosity", "gather"])
def test_abort(which):
    p = radgather.pipeline(rgutil.CORNELL, width=64, height=64, spp=4)
    alg = p[which]
    ev = Events(alg)

    def stop(obj, _ev):
        if obj.GetProgress() > 0.1:
            obj.SetAbortExecute(1)
    alg.AddObserver(vtkCommand.ProgressEvent, stop)
    alg.Update()
    # An abort is the user's wish, not a failure: a warning, no error.
    warns, errs = ev.warnings[alg.GetClassName()], ev.errors[alg.GetClassName()]
    assert any("aborted" in w for w in warns), (warns, errs)
    assert not any("aborted" in e for e in errs), errs
    out = alg.GetOutputDataObject(0)
    assert out.GetNumberOfPoints() == 0
    pr = ev.progress[alg.GetClassName()]
    assert pr[-1] == 1.0 and max(pr[:-1]) < 0.9  # it stopped early (the executive ends at 1)


def failing(alg):
    ev = Events(alg)
    ok = alg.GetExecutive().Update()
    errs = ev.errors[alg.GetClassName()]
    return ok, errs, alg.GetOutputDataObject(0)


def test_errors_leave_empty_output(tmp_path):
    r = radgather.vtkRGSceneReader()
    r.SetFileName(str(tmp_path / "missing.obj"))
    ok, errs, out = failing(r)
    assert ok == 0 and out.GetNumberOfCells() == 0 and "missing.obj" in " ".join(errs)

    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 7\n")
    r.SetFileName(str(bad))
    ok, errs, out = failing(r)
    assert ok == 0 and out.GetNumberOfCells() == 0 and "bad.obj" in " ".join(errs)

    m = radgather.vtkRGMesher()
    m.SetInputData(square(1, reflectance=(1.5, 0.5, 0.5)))  # reflectance must be < 1
    ok, errs, out = failing(m)
    assert ok == 0 and out.GetNumberOfCells() == 0 and errs

    # A material array with the wrong number of tuples or components.
    from vtkmodules.util.numpy_support import numpy_to_vtk
    for shape, expect in (((3, 3), "tuples"), ((2, 2), "components")):
        pd = square(2)
        a = numpy_to_vtk(np.full(shape, 0.5), deep=1)
        a.SetName("Reflectance")
        pd.GetCellData().AddArray(a)
        m = radgather.vtkRGMesher()
        m.SetInputData(pd)
        ok, errs, out = failing(m)
        assert ok == 0 and out.GetNumberOfCells() == 0 and "Reflectance" in " ".join(errs) and expect in " ".join(errs)

    pentagon = vtkPolyData()
    pts = vtkPoints()
    for a in range(5):
        pts.InsertNextPoint(math.cos(2 * math.pi * a / 5), math.sin(2 * math.pi * a / 5), 0)
    cells = vtkCellArray()
    cells.InsertNextCell(5, list(range(5)))
    pentagon.SetPoints(pts)
    pentagon.SetPolys(cells)
    rad = radgather.vtkRGRadiosity()
    rad.SetInputData(pentagon)
    ok, errs, out = failing(rad)
    assert ok == 0 and out.GetNumberOfCells() == 0 and errs  # no materials, not a patch

    g = radgather.vtkRGGather()
    g.SetInputData(0, square(1))  # no hierarchy arrays
    g.SetInputData(1, vtkPolyData())
    ok, errs, out = failing(g)
    assert ok == 0 and out.GetNumberOfPoints() == 0 and "Parent" in " ".join(errs)


def test_estimator_names():
    g = radgather.vtkRGGather()
    assert g.GetEstimatorName() == "nee" and g.GetEstimator() == g.NEXT_EVENT
    for i, name in enumerate(["hemisphere", "nee", "formfactors", "links", "flat", "gouraud"]):
        g.SetEstimatorName(name)
        assert g.GetEstimator() == i and g.GetEstimatorName() == name
    ev = Events(g)
    g.SetEstimatorName("nonsense")
    assert g.GetEstimator() == 5 and ev.errors["vtkRGGather"]
    g.SetMethodName("D")
    assert g.GetMethod() == g.METHOD_D
    g.SetColourName("sum")
    assert g.GetColour() == g.COLOUR_SUM
