"""The README's examples stay true: every fenced `sh` block runs as written, in a fresh shell
(an empty environment but PATH=/usr/bin:/bin and HOME, so no pyenv python and no PYTHONPATH
leak in), from a temporary working directory that links to the checkout's build/, Data/,
Filters/, scripts/, ..., so that the outputs land there (the scripts find their checkout through
their own path, which is the link). Four blocks are not run here:
`bash scripts/test.sh` is what runs this test, the full `bash scripts/study.sh` (30 minutes)
is covered by its quick mode (Study.Quick), and `bash scripts/sanitize.sh` and
`bash scripts/fuzz.sh --ci` (their own builds) run in scripts/test.sh after ctest. The `python` block must be the code that
Python.pyvista runs (Filters/Python/examples/pyvista_cornell.py, between its README marks)."""
import os
import re
import subprocess

import pytest

SRC = os.path.abspath(os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")))
NOT_RUN = {"bash scripts/test.sh": "runs this test", "bash scripts/study.sh": "Study.Quick runs its quick mode",
           "bash scripts/sanitize.sh": "scripts/test.sh runs it after ctest",
           "bash scripts/fuzz.sh --ci": "scripts/test.sh runs it after ctest"}


def blocks(lang):
    with open(os.path.join(SRC, "README.md")) as f:
        text = f.read()
    return [m.group(1).strip() for m in re.finditer(r"^```%s\n(.*?)^```" % lang, text, re.S | re.M)]


def test_the_readme_has_its_commands():
    sh = blocks("sh")
    assert sh[0] == "bash scripts/demo.sh" and sh[1] == "bash scripts/test.sh"  # the first two commands
    assert "bash scripts/study.sh" in sh


@pytest.mark.parametrize("block", [b for b in blocks("sh") if b not in NOT_RUN])
def test_sh_block_runs_as_written(block, tmp_path):
    for name in ("build", "Data", "Filters", "scripts", "Core", "Apps", "Benchmarks", "Testing", "CMakeLists.txt"):
        os.symlink(os.path.join(SRC, name), tmp_path / name)
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", str(tmp_path)), "LANG": "C.UTF-8"}
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", block], cwd=tmp_path, env=env, capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, "%s\n--- stdout\n%s\n--- stderr\n%s" % (block, r.stdout[-3000:], r.stderr[-3000:])
    if block == "bash scripts/demo.sh":  # it writes into out/ what the README lists
        for f in ("cornell_elements.vtp", "cornell_links.vtp", "cornell.exr", "cornell.png", "cornell_solve.json",
                  "cornell_render.json"):
            assert os.path.getsize(tmp_path / "out" / f) > 0, f
    if "progress_bar.py" in block:
        assert os.path.getsize(tmp_path / "cornell.exr") > 0


def test_python_block_is_the_tested_example():
    (block,) = blocks("python")
    with open(os.path.join(SRC, "Filters", "Python", "examples", "pyvista_cornell.py")) as f:
        code = f.read()
    example = code.split("# --- README ---\n", 1)[1].split("# --- end README ---", 1)[0].strip()
    # the example takes the scene and screenshot from its command line
    example = example.replace("radgather.pipeline(scene,", 'radgather.pipeline("Data/cornell_box.obj",')
    example = example.replace("screenshot=png)", 'screenshot="out.png")')
    assert block == example
