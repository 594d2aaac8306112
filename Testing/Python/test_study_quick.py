"""The study's CI smoke run: `study.py --quick` end to end (export, Mitsuba references, our
renders, solver sweep, trade-off, machinery, report), then its outputs must be well formed and
every number finite and in range. No timing is asserted. Runs in the Mitsuba venv."""
import json
import math
import os
import re
import subprocess
import sys

import pytest

SRC = os.environ.get("RG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.environ.get("RG_BUILD_DIR", os.path.join(SRC, "build"))


def strict_load(path):
    def bad(c):
        raise ValueError("non-finite number %s in %s" % (c, path))
    with open(path) as f:
        return json.load(f, parse_constant=bad)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    r = subprocess.run([sys.executable, os.path.join(SRC, "scripts", "study", "study.py"), "--quick",
                        "--out", str(out), "--build", BUILD], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return str(out), strict_load(os.path.join(str(out), "study.json"))


def finite(x, lo=-math.inf, hi=math.inf):
    return isinstance(x, (int, float)) and math.isfinite(x) and lo <= x <= hi


def test_machine_versions_commit(study):
    _, J = study
    assert J["schema"] == "radgather-study-1" and J["quick"] is True
    m, v = J["machine"], J["versions"]
    assert m["cpu"] and m["cores"] >= 1 and m["threads_used"] >= 1
    assert re.fullmatch(r"[0-9a-f]{40}|unknown", v["radgather_commit"])
    assert v["mitsuba"] == "3.9.1" and v["mitsuba_variant"] in ("llvm_ad_rgb", "scalar_rgb")


def test_every_measurement_is_finite_and_in_range(study):
    _, J = study
    assert set(J["scenes"]) == {"cornell_box", "occluded_room"}
    for name, S in J["scenes"].items():
        r = S["reference"]
        assert finite(r["noise_rel"], 1e-4, 0.2), name
        assert r["pixels_counted"] > 0.9 * (r["pixels_counted"] + r["pixels_masked"])
        assert len(S["gather"]) >= 10 and len(S["mitsuba"]) >= 2
        for label, pts in S["gather"].items():
            assert pts, label
            for p in pts:
                assert finite(p["rel_rmse"], 1e-4, 100) and finite(p["rel_rmse_c"], 0, 100), (name, label, p)
                assert finite(p["mean_ratio"], 0.5, 2.0), (name, label, p)
                assert finite(p["worst1_share"], 0.0099, 1.0), (name, label, p)
                assert finite(p["wall_s"], 0) and finite(p["peak_rss_mib"], 1)
                assert p["rays"]["camera"] == p["spp"] * J["size"][0] * J["size"][1]
                assert finite(p["rays_per_pixel"], p["spp"])
                for k in ("load", "mesh", "radiosity_total", "render"):
                    assert finite(p["time_s"][k], 0), (name, label, k)
        # the estimators that sample L~ without bias agree with the independent path tracer on the
        # image mean within the radiosity solution's bias (measured 1-3% at the default eps)
        for label in ("nee", "links B", "links D"):
            assert abs(S["gather"][label][-1]["mean_ratio"] - 1) < 0.05, (name, label)
        for p in S["mitsuba"]:
            assert abs(p["mean_ratio"] - 1) < 0.1 and finite(p["rel_rmse"], 1e-4, 5)
        for row in S["solver"]:
            assert row["elements"] > 0 and row["links"] > 0
            assert finite(row["gather_bias_floor"], 0, 1) and finite(row["flat_rel_rmse"], 0, 1)
        for label, row in S["reach"].items():
            for x in ("0.05", "0.02", "0.01"):
                t = row[x]["time_s"]
                assert t is None or finite(t, 0), (label, x)
        assert S["findings"]["B_vs_A"]["spp"] > 0
        for t in S["tradeoff"]:
            assert t["estimator"] is None or (t["spp"] >= 1 and finite(t["model_time_s"], 0))
    M = J["machinery"]
    assert all(finite(v, 0.01, 1e6) for v in M["per_sample_ns"].values())
    for est, by in M["ray_rate"].items():
        for th, ks in by.items():
            for k, r in ks.items():
                assert finite(r["ratio_to_raw"], 0, 2), (est, th, k)
    assert finite(M["threads"]["2"]["speedup"], 0.1, 4)


def test_report_and_plots(study):
    out, J = study
    with open(os.path.join(out, "report.md")) as f:
        text = f.read()
    pngs = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", text)
    assert len(pngs) == 3 * len(J["scenes"])
    for p in pngs:
        with open(os.path.join(out, p), "rb") as f:
            head = f.read(8)
        assert head == b"\x89PNG\r\n\x1a\n" and os.path.getsize(os.path.join(out, p)) > 5000, p
    for name in J["scenes"]:
        assert "## %s" % name in text
    assert not re.search(r"\bnan\b|\binf\b", text, re.I)
