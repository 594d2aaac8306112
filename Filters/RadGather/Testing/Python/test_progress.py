"""The progress-bar example draws a bar per filter from VTK progress events, ending at 100 %."""
import os
import re
import subprocess
import sys

import rgutil

SCRIPT = os.path.join(os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")),
                      "Filters", "Python", "examples", "progress_bar.py")


def test_progress_bar_script(tmp_path):
    out = tmp_path / "img.exr"
    r = subprocess.run([sys.executable, SCRIPT, rgutil.CORNELL, "--size", "64", "64", "--spp", "4",
                        "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    frames = re.split(r"[\r\n]+", r.stdout)  # text mode turns each \r into \n
    for name in ("radiosity", "gather"):
        pcts = [int(m.group(1)) for f in frames for m in [re.match(r"%s\s+\[[#.]{40}\]\s+(\d+)%%" % name, f)] if m]
        assert len(pcts) >= 3, (name, r.stdout)                 # drawn more than start and end
        assert pcts == sorted(pcts) and pcts[-1] == 100, (name, pcts)
    assert re.search(r"gather\s+\[#{40}\] 100%\n", r.stdout)
    assert "elements" in r.stdout
    img = rgutil.read_exr(str(out))
    assert img["Radiance"].shape == (64, 64, 3) and img["Samples"].min() == 4


def test_progress_bar_class():
    import io
    import radgather
    from radgather.progress import ProgressBar
    p = radgather.pipeline(rgutil.CORNELL, width=32, height=32, spp=2)
    buf = io.StringIO()
    bar = ProgressBar(width=10, stream=buf).watch(p["gather"], "g")
    p["gather"].Update()
    h = bar.history["g"]
    assert h[-1] == 1.0 and len(h) >= 3
    assert buf.getvalue().endswith("g          [##########] 100%\n")
