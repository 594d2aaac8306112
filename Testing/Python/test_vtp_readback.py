"""The elements and links files written by `radgather solve` are valid VTK XML PolyData:
VTK's own reader opens them, and what it reads agrees with the stats file."""
import json
import os
import subprocess
import tempfile

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy

CLI = os.environ["RG_CLI"]
DATA = os.environ["RG_DATA_DIR"]


def read(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    assert r.GetErrorCode() == 0
    return r.GetOutput()


def test_cornell_elements_and_links_read_back():
    with tempfile.TemporaryDirectory() as d:
        el, ln, st = (os.path.join(d, n) for n in ("e.vtp", "l.vtp", "s.json"))
        subprocess.run([CLI, "solve", os.path.join(DATA, "cornell_box.obj"), "--quiet",
                        "--out", el, "--links", ln, "--stats", st], check=True)
        stats = json.load(open(st))
        pd = read(el)
        assert pd.GetNumberOfCells() == stats["radiosity"]["leaves"]
        cd = pd.GetCellData()
        for name, comps in (("Radiosity", 3), ("Radiance", 3), ("Reflectance", 3),
                            ("Emission", 3), ("PatchId", 1), ("Level", 1)):
            a = cd.GetArray(name)
            assert a is not None, name
            assert a.GetNumberOfComponents() == comps
        rad = vtk_to_numpy(cd.GetArray("Radiosity"))
        radiance = vtk_to_numpy(cd.GetArray("Radiance"))
        # Radiosity = pi * radiance, exactly as written (9 significant digits).
        assert abs(rad - 3.141592653589793 * radiance).max() <= 1e-8 * rad.max()
        # Nothing is negative or NaN; the light (Ke 17 12 4) is the brightest element.
        assert (rad >= 0).all()
        assert radiance[:, 0].max() >= 17.0
        links = read(ln)
        assert links.GetNumberOfCells() == stats["radiosity"]["links"]
        ff = vtk_to_numpy(links.GetCellData().GetArray("FormFactor"))
        vis = vtk_to_numpy(links.GetCellData().GetArray("Visibility"))
        assert ((ff > 0) & (ff <= 1)).all()
        cls = vtk_to_numpy(links.GetCellData().GetArray("VisClass"))
        assert ((vis >= 0) & (vis <= 1)).all()
        # Class and visibility agree: full links see everything, occluded ones nothing.
        assert (vis[cls == 0] == 1).all() and (vis[cls == 2] == 0).all()
        assert (cls == 1).any() and (cls == 2).any()
