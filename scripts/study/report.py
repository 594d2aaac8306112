"""The study's report: report.md with matplotlib plots, from study.json's content."""
import os
import re
import shutil

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import metrics  # noqa: E402  (the study puts scripts/study on the path)

STYLE = {
    "mitsuba": dict(color="black", marker="s", ls="-", lw=2),
    "nee": dict(color="tab:blue", marker="o", lw=2),
    "nee plain": dict(color="tab:cyan", marker="o", ls="--"),
    "nee M1": dict(color="tab:blue", marker=".", ls=":"),
    "nee linear": dict(color="tab:olive", marker="o", ls=":"),
    "nee K2": dict(color="tab:blue", marker="s", ls="--"),
    "nee K3": dict(color="navy", marker="^", ls=":"),
    "nee unbiased": dict(color="darkgreen", marker="*", ls="-."),
    "mis": dict(color="teal", marker="h", ls="-"),
    "hemisphere": dict(color="tab:gray", marker="v"),
    "formfactors": dict(color="tab:brown", marker="x"),
    "links A": dict(color="tab:orange", marker="^"),
    "links B": dict(color="tab:red", marker="o", lw=2),
    "links B sum": dict(color="tab:red", marker=".", ls="--"),
    "links C": dict(color="tab:purple", marker="d"),
    "links D": dict(color="tab:green", marker="D"),
    "links B K16": dict(color="tab:pink", marker="*", ls=":"),
    "flat": dict(color="tab:olive", marker="P", ms=8, ls="none"),
    "gouraud": dict(color="tab:cyan", marker="X", ms=8, ls="none"),
}


def pct(x):
    return "–" if x is None else "%.2f%%" % (100 * x)


def secs(x):
    return "–" if x is None else ("%.1f s" % x if x < 100 else "%.0f s" % x)


def _curves_axes(ax, S, xkey, with_mitsuba, title):
    if "reference" in S:
        ax.axhline(100 * S["reference"]["noise_rel"], color="k", lw=1.5, alpha=0.25)
    for label, pts in list(S["gather"].items()) + ([("mitsuba", S["mitsuba"])] if with_mitsuba else []):
        if not pts:
            continue
        x = [p[xkey] for p in pts]
        y = [100 * p["rel_rmse"] for p in pts]
        ax.plot(x, y, label="Mitsuba path tracer" if label == "mitsuba" else label, **STYLE.get(label, {}))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    for lvl in (5, 2, 1):
        ax.axhline(lvl, color="k", lw=0.6, ls=":")
    ax.set_ylabel("relative RMSE [%]")
    ax.set_title(title, fontsize=10)


def plot_scene(name, S, out):
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    _curves_axes(axs[0], S, "rays_per_pixel", False, "%s: error against rays per pixel (ours)" % name)
    axs[0].set_xlabel("rays per pixel (camera + shadow + hemisphere)")
    _curves_axes(axs[1], S, "wall_s", True, "%s: error against wall time, end to end" % name)
    axs[1].set_xlabel("wall time [s] (load, mesh, solve, gather, write; Mitsuba: load + render)")
    axs[1].legend(fontsize=7, ncol=2, loc="lower left")
    fig.tight_layout()
    p = os.path.join(out, "%s_curves.png" % name)
    fig.savefig(p, dpi=90)
    plt.close(fig)
    return os.path.basename(p)


def plot_solver(name, S, out):
    rows = S["solver"]
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.5))
    for kind, mk in (("eps", "o-"), ("vis_rays", "s"), ("patch_size", "^")):
        rs = [r for r in rows if r["kind"] == kind]
        if not rs:
            continue
        t = [r["solve_s"] for r in rs]
        axs[0].plot(t, [100 * max(r["gather_bias_floor"], 1e-4) for r in rs], mk, label="gather bias floor, " + kind)
        axs[0].plot(t, [100 * r["flat_rel_rmse"] for r in rs], mk, mfc="none", label="flat radiosity image, " + kind)
        for r in rs:
            axs[0].annotate("%s %g" % (kind.replace("_", "-"), r["value"]), (r["solve_s"], 100 * max(r["gather_bias_floor"], 1e-4)),
                            fontsize=6, xytext=(3, 3), textcoords="offset points")
        axs[1].plot([r["elements"] for r in rs], [r["links"] for r in rs], mk, label=kind)
    axs[0].set_xscale("log")
    axs[0].set_yscale("log")
    axs[0].set_xlabel("mesh + solve time [s]")
    axs[0].set_ylabel("relative RMSE against Mitsuba [%]")
    axs[0].set_title("%s: what the radiosity solution limits" % name, fontsize=10)
    axs[0].grid(True, which="both", alpha=0.3)
    axs[0].legend(fontsize=7)
    axs[1].set_xscale("log")
    axs[1].set_yscale("log")
    axs[1].set_xlabel("elements")
    axs[1].set_ylabel("links")
    axs[1].grid(True, which="both", alpha=0.3)
    axs[1].legend(fontsize=7)
    axs[1].set_title("%s: solution size" % name, fontsize=10)
    fig.tight_layout()
    p = os.path.join(out, "%s_solver.png" % name)
    fig.savefig(p, dpi=90)
    plt.close(fig)
    return os.path.basename(p)


def plot_images(name, S, out, mts):
    runs = os.path.join(out, "runs")
    ref = mts.read_exr(os.path.join(out, S["reference"]["dir"], "ref.exr"))
    scale = 1.0 / max(1e-12, np.percentile(ref.mean(axis=2), 99))
    panels = [("Mitsuba reference", ref)]
    spp_of = {label: max((p["spp"] for p in pts if p["spp"] <= 64), default=None) for label, pts in S["gather"].items()}
    for label in ("nee", "links B", "links D"):
        s = spp_of.get(label)
        f = os.path.join(runs, "%s_%s_%s.exr" % (name, label.replace(" ", "_"), s))
        if s and os.path.exists(f):
            panels.append(("%s, %d spp" % (label, s), mts.read_exr(f)))
    for f in sorted(os.listdir(runs)):
        if f.startswith(name + "_mitsuba_") and f.endswith(".exr"):
            panels.append(("Mitsuba, %s spp" % f[len(name) + 9:-4], mts.read_exr(os.path.join(runs, f))))
            break
    fig, axs = plt.subplots(1, len(panels) + 1, figsize=(3 * (len(panels) + 1), 3.3))
    for ax, (t, im) in zip(axs, panels):
        ax.imshow(np.clip(im * scale, 0, 1) ** (1 / 2.2))
        ax.set_title(t, fontsize=8)
        ax.axis("off")
    if len(panels) > 2:
        mask = np.load(os.path.join(out, S["reference"]["dir"], "mask.npy"))
        d = np.where(mask, np.abs(panels[2][1] - ref).mean(axis=2), 0) / max(1e-12, ref[mask].mean())
        im = axs[-1].imshow(d, cmap="magma", vmin=0, vmax=0.5)
        axs[-1].set_title("|%s - ref| / mean(ref)" % panels[2][0].split(",")[0], fontsize=8)
        axs[-1].axis("off")
        fig.colorbar(im, ax=axs[-1], fraction=0.046)
    else:
        axs[-1].axis("off")
    fig.tight_layout()
    p = os.path.join(out, "%s_images.png" % name)
    fig.savefig(p, dpi=90)
    plt.close(fig)
    return os.path.basename(p)


def plot_summary(J, path):
    names = list(J["scenes"])
    fig, axs = plt.subplots(1, len(names), figsize=(5 * len(names), 4.2), squeeze=False)
    for ax, name in zip(axs[0], names):
        S = J["scenes"][name]
        sub = {"gather": {k: v for k, v in S["gather"].items()
                          if k in ("nee", "nee M1", "nee plain", "nee K2", "nee K3", "nee unbiased", "mis", "links B")},
               "mitsuba": S["mitsuba"], "reference": S["reference"]}
        _curves_axes(ax, sub, "wall_s", True, name)
        ax.set_xlabel("wall time, end to end [s]")
    axs[0][0].legend(fontsize=8)
    fig.suptitle("RadGather vs Mitsuba 3: relative RMSE against a converged Mitsuba reference, %d^2, %d threads"
                 % (J["size"][0], J["threads"]), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def _gather_table(S):
    L = ["| setting | spp | rays/pixel | rel. RMSE | mean/ref | worst 1% share | wall s | gather s |",
         "|---|---|---|---|---|---|---|---|"]
    for label, pts in S["gather"].items():
        for p in pts:
            L.append("| %s | %d%s | %.1f | %s | %.4f | %.2f | %.2f | %.2f |" % (
                label, p["spp"], " × %d" % p["hit_samples"] if p["hit_samples"] > 1 else "", p["rays_per_pixel"],
                pct(p["rel_rmse"]), p["mean_ratio"], p["worst1_share"], p["wall_s"], p["time_s"]["render"]))
    for p in S["mitsuba"]:
        L.append("| Mitsuba path tracer | %d | – | %s | %.4f | %.2f | %.2f | %.2f |" % (
            p["spp"], pct(p["rel_rmse"]), p["mean_ratio"], p["worst1_share"], p["wall_s"], p["render_s"]))
    return L


def _reach_table(S):
    L = ["| setting | to 5% | to 2% | to 1% | floor (fitted; a one-bounce gather's at least the solution's, from the solver sweep) |", "|---|---|---|---|---|"]
    for label, r in S["reach"].items():
        cells = []
        for x in ("0.05", "0.02", "0.01"):
            c = r[x]
            if c["time_s"] is None:
                cells.append(c["how"])
            else:
                cells.append(secs(c["time_s"]) + ("" if c["how"] == "measured" else " (extrapolated)"))
        L.append("| %s | %s | %.2f%% |" % ("Mitsuba path tracer" if label == "mitsuba" else label,
                                          " | ".join(cells), 100 * r["floor"]))
    return L


def _findings(S):
    F = S["findings"]
    L = []
    for key, f in F.items():
        if isinstance(f, dict):
            L.append("- **%s** (%s), at %d spp: RMSE ratio %.3f, end-to-end time ratio %.2f, gather time ratio %.2f, "
                     "rays ratio %.2f; worst-1%% shares %.2f vs %.2f; means %.4f vs %.4f." % (
                         key.replace("_", " "), f["what"], f["spp"], f["rmse_ratio"], f["time_ratio"],
                         f["gather_time_ratio"], f["rays_ratio"], f["a"]["worst1_share"], f["b"]["worst1_share"],
                         f["a"]["mean_ratio"], f["b"]["mean_ratio"]))
        else:
            L.append("- **%s**: " % key.replace("_", " ") + "; ".join(
                "at %.3g: links B %s vs nee %s (ratio %.2f)" % (r["at"], pct(r["links B"]), pct(r["nee"]), r["ratio"])
                for r in f) if f else "- **%s**: no overlap of the curves" % key.replace("_", " "))
    return L


def write(J, out, mts):
    m, v = J["machine"], J["versions"]
    L = ["# RadGather accuracy–cost study", "",
         "%s · %s · %d cores (%d threads used), %s GiB · commit `%s`%s · Mitsuba %s (`%s`) · %s mode · %.0f s" % (
             J["date"], m["cpu"], m["cores"], m["threads_used"], m["memory_gib"], v["radgather_commit"][:12],
             " (uncommitted changes)" if v["radgather_dirty"] else "", v["mitsuba"], v["mitsuba_variant"],
             "quick" if J["quick"] else "full", J.get("study_seconds", 0)), "",
         "Ground truth: Mitsuba 3's path tracer (unbiased, box pixel filter, the same triangles, materials and "
         "camera, exported by `radgather export`). Metrics over the pixels that do not see an emitter (grown by "
         "one pixel): relative RMSE = sqrt(mean (img − ref)²) / mean(ref); mean/ref = image mean over the "
         "reference mean; worst 1% share = share of the squared error held by the worst 1% of pixels. Wall time "
         "is end to end: a `radgather render` process (load, mesh, solve, gather, write), and for Mitsuba "
         "`load_dict` + `render` in a warm process (its JIT compilation included, Python start-up not).", ""]
    for name, S in J["scenes"].items():
        r = S["reference"]
        L += ["## %s" % name, "",
              "`%s`, %d patches. Reference: %d spp in two independent halves (%s), its own noise %.3f%% "
              "(relative RMS, from the halves' difference), %d pixels counted, %d left out; %.0f s to render." % (
                  S["obj"], S["patches"], r["spp"], r["variant"], 100 * r["noise_rel"], r["pixels_counted"],
                  r["pixels_masked"], r["seconds"]), "",
              "![curves](%s)" % plot_scene(name, S, out), "",
              "![images](%s)" % plot_images(name, S, out, mts), "",
              "### Time to reach an error", ""] + _reach_table(S) + [
              "", "From the relative RMSE with the reference's own variance removed (`rel_rmse_c` in "
              "study.json), by log-log interpolation between measured points; extrapolated from a least-squares "
              "fit err² = floor² + b/spp and time linear in spp (Mitsuba: floor 0, it is unbiased). The grey line "
              "in the plots is the reference's own noise.", "", "### The paper's findings, re-measured here", ""] + _findings(S) + [
              "", "### Whole pipeline: the cheapest setting for an error", "",
              "| target | use | model time | bias floor of that setting | measured (reference noise removed) |",
              "|---|---|---|---|---|"]
        for t in S["tradeoff"]:
            if not t.get("estimator"):
                L.append("| %s | not reachable with the measured eps values | – | – | – |" % pct(t["target"]))
                continue
            meas = t.get("measured")
            words = ["--estimator", t["estimator"].replace("links ", "links --method ")]
            words += t["setting"] if "setting" in t else ["--eps", "%g" % t["eps"]]
            L.append("| %s | `%s --spp %d` | %s | %s | %s |" % (
                pct(t["target"]), " ".join(words), t["spp"],
                secs(t["model_time_s"]), pct(t["floor"]),
                "%s in %s" % (pct(meas.get("rel_rmse_c", meas["rel_rmse"])), secs(meas["wall_s"])) if meas else "not run (long)"))
        L += ["", "### Radiosity solver", "", "![solver](%s)" % plot_solver(name, S, out), "",
              "| setting | elements | links | link store MiB | peak RSS MiB | mesh+solve s | flat image RMSE | "
              "gather bias floor | gather mean/ref |", "|---|---|---|---|---|---|---|---|---|"]
        for row in S["solver"]:
            L.append("| %s %g | %d | %d | %.1f | %.0f | %.2f | %s | %s | %.4f |" % (
                row["kind"].replace("_", "-"), row["value"], row["elements"], row["links"], row["link_store_mib"],
                row["peak_rss_mib"], row["solve_s"], pct(row["flat_rel_rmse"]), pct(row["gather_bias_floor"]),
                row["gather_mean_ratio"]))
        L += ["", "Bias floor: the RMS error of the gathered image's expectation (two independent nee renders: "
              "the MSE of their average minus its variance, mean((a−b)²)/4, and the reference's).", "",
              "### Every measurement", ""] + _gather_table(S) + [""]
    M = J.get("machinery", {})
    if M:
        L += ["## Cost of the machinery (Cornell box, one run)", "",
              "| estimator | threads | K | shadow Mrays/s | raw Embree Mrays/s | ratio |", "|---|---|---|---|---|---|"]
        for est, by in M.get("ray_rate", {}).items():
            for th, ks in by.items():
                for k, r in ks.items():
                    L.append("| %s | %s | %s | %.2f | %.2f | %.0f%% |" % (
                        est, th, k[1:], r["shadow_mrays_per_s"], M["raw_mrays_per_s"][th], 100 * r["ratio_to_raw"]))
        if "per_sample_ns" in M:
            L += ["", "| operation (one call, 1 thread) | ns |", "|---|---|"]
            for k, ns in M["per_sample_ns"].items():
                L.append("| %s | %.1f |" % (k, ns))
        if "threads" in M:
            L += ["", "Gather thread scaling (links B, 128², 16 spp): " + ", ".join(
                "%s thread(s) %.3f s (×%.2f)" % (th, r["time_s"], r["speedup"]) for th, r in M["threads"].items())]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")


BEGIN, END = "<!-- study:begin (scripts/study.sh --readme writes this) -->", "<!-- study:end -->"


def update_readme(J, out, src):
    res = os.path.join(src, "Benchmarks", "results")
    os.makedirs(res, exist_ok=True)
    plot_summary(J, os.path.join(res, "study.png"))
    shutil.copy(os.path.join(out, "study.json"), os.path.join(res, "study.json"))
    m, v = J["machine"], J["versions"]
    L = [BEGIN, "",
         "Measured %s on %s (%d cores, %d threads), commit `%s`, Mitsuba %s `%s`; %d², reference noise %s. "
         "Relative RMSE over pixels that do not see an emitter; times end to end. Full report: "
         "`out/study/report.md`; raw numbers: `Benchmarks/results/study.json`." % (
             J["date"], m["cpu"], m["cores"], m["threads_used"], v["radgather_commit"][:12], v["mitsuba"],
             v["mitsuba_variant"], J["size"][0],
             ", ".join("%s %.2f%%" % (n, 100 * S["reference"]["noise_rel"]) for n, S in J["scenes"].items())), "",
         "| scene | setting | 64 spp: rel. RMSE | mean/ref | worst 1% share | time | time to 2% | time to 1% |",
         "|---|---|---|---|---|---|---|---|"]
    for name, S in J["scenes"].items():
        for label in ("nee", "nee linear", "nee M1", "nee plain", "nee K2", "nee K3", "nee unbiased", "mis", "links B",
                      "mitsuba"):
            pts = S["mitsuba"] if label == "mitsuba" else S["gather"].get(label, [])
            p = next((q for q in pts if q["spp"] == 64), None)
            if not p:
                continue
            def reach(x):
                r = S["reach"][label][x]
                return r["how"] if r["time_s"] is None else secs(r["time_s"]) + (
                    "" if r["how"] == "measured" else " (extrap.)")
            L.append("| %s | %s | %s | %.4f | %.2f | %s | %s | %s |" % (
                name, "Mitsuba path tracer" if label == "mitsuba" else label, pct(p["rel_rmse"]), p["mean_ratio"],
                p["worst1_share"], secs(p["wall_s"]), reach("0.02"), reach("0.01")))
    L += ["", "Equal time end to end against the paper's NEE (`nee plain`: `--guide 0 --indirect-samples 1 --read flat`): "
          "the MSE (the references' noise removed) of each setting, interpolated log-log at the times of "
          "`nee plain`'s runs at 64 and 256 spp, over `nee plain`'s:", "",
          "| scene | setting | at 64 spp's time | at 256 spp's time |", "|---|---|---|---|"]
    for name, S in J["scenes"].items():
        for label in ("nee", "nee linear", "nee M1", "mis"):
            r = {q["spp"]: q for q in metrics.equal_time_mse(S, label)}
            if not r:
                continue
            L.append("| %s | %s | %s | %s |" % (name, label, *(
                "%.2f (%s)" % (r[n]["ratio"], secs(r[n]["wall_s"])) if n in r else "–" for n in (64, 256))))
    L += ["", "![RadGather vs Mitsuba](Benchmarks/results/study.png)", "", END]
    path = os.path.join(src, "README.md")
    with open(path) as f:
        text = f.read()
    block = "\n".join(L)
    if BEGIN in text and END in text:
        text = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: block, text, flags=re.S)
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    with open(path, "w") as f:
        f.write(text)
