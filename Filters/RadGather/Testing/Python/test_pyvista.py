"""The pyvista path: scripts/pyvista-venv.sh makes the venv (skipped when PyPI cannot be
reached), then the README's example runs under xvfb-run in it and must agree with the plain
VTK pipeline."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import radgather
import rgutil

SRC = os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
BUILD = os.environ.get("RG_BUILD_DIR", os.path.join(SRC, "build"))
WITH_X = os.path.join(SRC, "Testing", "run-with-x.sh")  # its own Xvfb, set-up retried


@pytest.fixture(scope="module")
def venv_python():
    r = subprocess.run(["bash", os.path.join(SRC, "scripts", "pyvista-venv.sh"), os.path.join(BUILD, "pyvenv")],
                       capture_output=True, text=True, timeout=600)
    if r.returncode == 75:
        pytest.skip("pyvista not installed: PyPI cannot be reached (%s)" % r.stderr.strip())
    assert r.returncode == 0, r.stderr
    return r.stdout.strip().splitlines()[-1]


def test_pyvista_version_and_vtk(venv_python):
    r = subprocess.run([venv_python, "-c", "import pyvista, vtkmodules; print(pyvista.__version__, vtkmodules.__file__)"],
                       capture_output=True, text=True, check=True)
    version, vtkpath = r.stdout.split()
    assert version.startswith("0.44.")
    assert vtkpath.startswith("/usr/lib/python3/dist-packages/")  # ParaView's VTK from Debian


def test_readme_example(venv_python, tmp_path):
    png = tmp_path / "cornell.png"
    r = subprocess.run(["bash", WITH_X, "150", venv_python, os.path.join(SRC, "Filters", "Python", "examples", "pyvista_cornell.py"),
                        rgutil.CORNELL, str(png)], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    m = re.search(r"leaves (\d+), mean radiance (\S+) (\S+) (\S+)", r.stdout)
    assert m, r.stdout
    # the same pipeline in plain VTK gives the same numbers (deterministic; printed to 9 digits)
    p = radgather.pipeline(rgutil.CORNELL, patch_size=95, width=200, height=200, spp=16)
    p["gather"].Update()
    assert int(m.group(1)) == p["radiosity"].GetOutput(0).GetNumberOfCells()
    ref = rgutil.image_arrays(p["gather"].GetOutput())["Radiance"].reshape(-1, 3).mean(axis=0)
    np.testing.assert_allclose([float(m.group(i)) for i in (2, 3, 4)], ref, rtol=1e-5)
    # the screenshot: 800 x 400; pyvista's default background is a light grey, so look for
    # the scene's colours: the red and the green wall in both halves
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    rd = vtkPNGReader()
    rd.SetFileName(str(png))
    rd.Update()
    w, h, _ = rd.GetOutput().GetDimensions()
    assert (w, h) == (800, 400)
    px = vtk_to_numpy(rd.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[..., :3]
    px = px.astype(int)
    for half in (px[:, : w // 2], px[:, w // 2:]):
        red = (half[..., 0] > 100) & (half[..., 0] > 2 * half[..., 1])
        green = (half[..., 1] > 80) & (half[..., 1] > 1.3 * half[..., 0])
        assert red.mean() > 0.005 and green.mean() > 0.005, (red.mean(), green.mean())
