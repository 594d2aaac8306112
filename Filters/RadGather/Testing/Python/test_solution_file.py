"""The solution's file (radgather solve --solution S.vtm, schema in Core/io/SolutionFile.h):
render --solution gives the one-shot render's image bit for bit (no solve), and VTK reads the
same files into vtkRGGather, whose image is the command line's."""
import os
import subprocess

import numpy as np
import pytest
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy

import radgather
import rgutil

CLI = os.environ["RG_CLI"]
RENDER = ["--size", "40", "32", "--spp", "4", "--png", "none", "--quiet"]


@pytest.fixture(scope="module")
def solution(tmp_path_factory):
    d = tmp_path_factory.mktemp("solution")
    vtm = str(d / "cornell.vtm")
    subprocess.run([CLI, "solve", rgutil.CORNELL, "--quiet", "--out", "", "--solution", vtm], check=True,
                   capture_output=True)
    return d, vtm


@pytest.mark.parametrize("est", [["links", "--method", "B"], ["links", "--method", "D", "--hit-samples", "4"],
                                 ["gouraud"], ["nee"]])
def test_render_from_the_file_is_the_one_shot_render(solution, est):
    d, vtm = solution
    a, b = str(d / "a.exr"), str(d / "b.exr")
    subprocess.run([CLI, "render", rgutil.CORNELL, "--estimator"] + est + RENDER + ["--out", a], check=True)
    r = subprocess.run([CLI, "render", rgutil.CORNELL, "--solution", vtm, "--estimator"] + est + RENDER + ["--out", b],
                       check=True, capture_output=True, text=True)
    assert "refine" not in r.stderr  # no solver ran
    with open(a, "rb") as fa, open(b, "rb") as fb:
        assert fa.read() == fb.read()


@pytest.mark.parametrize("est", ["links", "gouraud"])  # Gouraud needs the patches' SourceFace
def test_vtk_reads_the_file_into_the_gather(solution, est):
    d, vtm = solution
    reader = vtkXMLMultiBlockDataReader()
    reader.SetFileName(vtm)
    reader.Update()
    mb = reader.GetOutput()
    assert mb.GetNumberOfBlocks() == 2
    hierarchy, links = mb.GetBlock(0), mb.GetBlock(1)
    g = radgather.vtkRGGather()
    g.SetInputData(0, hierarchy)
    g.SetInputData(1, links)
    # the camera comes with the file (field data of the hierarchy, as the scene reader's)
    g.SetWidth(40)
    g.SetHeight(32)
    g.SetSpp(4)
    g.SetEstimatorName(est)
    g.Update()
    L = vtk_to_numpy(g.GetOutput().GetPointData().GetArray("Radiance")).reshape(32, 40, 3)[::-1]
    exr = str(d / "cli.exr")
    subprocess.run([CLI, "render", "--solution", vtm, "--estimator", est] + RENDER + ["--out", exr], check=True)
    ours = radgather.vtkRGEXRReader()
    ours.SetFileName(exr)
    ours.Update()
    C = vtk_to_numpy(ours.GetOutput().GetPointData().GetArray("Radiance")).reshape(32, 40, 3)[::-1]
    assert np.array_equal(L, C)


def test_render_needs_no_scene_with_a_solution(solution):
    d, vtm = solution
    a, b = str(d / "one_shot.exr"), str(d / "no_scene.exr")
    subprocess.run([CLI, "render", rgutil.CORNELL] + RENDER + ["--out", a], check=True)
    subprocess.run([CLI, "render", "--solution", vtm] + RENDER + ["--out", b], check=True)  # its saved camera
    with open(a, "rb") as fa, open(b, "rb") as fb:
        assert fa.read() == fb.read()
    r = subprocess.run([CLI, "render", "--out", b], capture_output=True, text=True)
    assert r.returncode == 1 and "needs a scene" in r.stderr
