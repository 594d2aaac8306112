#!/usr/bin/env bash
# The end-to-end scale run: a lecture hall of about 100 k input polygons (720 seats on round
# legs, 48 lamps, scripts/study/make_hall.py) read from MGF, meshed, solved and gathered in one
# `radgather render` at the default settings, with its progress shown, under /usr/bin/time.
# Writes DIR/hall.mgf, DIR/seat.mgf, DIR/hall.exr (+ .png), DIR/stats.json and DIR/report.md
# (time per phase, patches, links, peak memory, against the budget of issue 11: 10 minutes and
# 4 GiB on the machine it runs on).
#   bash scripts/hall.sh [--out DIR] [--cols 30] [--rows 24] [--size 512 384] [--spp 64]
#                        [--threads 2] [--no-build] [-- extra radgather render options]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
die() { echo "hall: error: $*" >&2; exit 2; }

OUT="$src/out/hall"; COLS=30; ROWS=24; W=512; H=384; SPP=64; THREADS=2; NOBUILD=0; EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="${2:?--out needs a directory}"; shift 2;;
    --cols) COLS="${2:?}"; shift 2;;
    --rows) ROWS="${2:?}"; shift 2;;
    --size) W="${2:?}"; H="${3:?--size needs a width and a height}"; shift 3;;
    --spp) SPP="${2:?}"; shift 2;;
    --threads) THREADS="${2:?}"; shift 2;;
    --no-build) NOBUILD=1; shift;;
    --) shift; EXTRA=("$@"); break;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0;;
    *) die "unknown argument '$1' (see --help)";;
  esac
done
[ -x /usr/bin/time ] || die "/usr/bin/time is missing (Debian package 'time')"
[ "$NOBUILD" -eq 1 ] || bash "$here/build.sh" "$src/build" >/dev/null
RG="$src/build/bin/radgather"
[ -x "$RG" ] || die "no $RG (build first, or drop --no-build)"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
/usr/bin/python3 "$here/study/make_hall.py" "$OUT" --cols "$COLS" --rows "$ROWS"

cmd=("$RG" render "$OUT/hall.mgf" --out "$OUT/hall.exr" --size "$W" "$H" --spp "$SPP" --threads "$THREADS"
     --stats "$OUT/stats.json" "${EXTRA[@]}")
echo "[hall] ${cmd[*]}" >&2
# The progress bar goes to the terminal; /usr/bin/time's figures to their own file.
set +e
/usr/bin/time -v -o "$OUT/time.txt" "${cmd[@]}" | tee "$OUT/render.log"
rc=${PIPESTATUS[0]}
set -e
[ "$rc" -eq 0 ] || die "radgather render failed (exit $rc); see above"

/usr/bin/python3 - "$OUT" "$src" "$COLS" "$ROWS" "${cmd[*]}" <<'EOF'
import json, os, re, subprocess, sys
out, src, cols, rows, cmd = sys.argv[1:]
s = json.load(open(os.path.join(out, "stats.json")))
tv = open(os.path.join(out, "time.txt")).read()
wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", tv).group(1)
sec = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall.split(":"))))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv).group(1)) / 2**20
mesh, rad, ts, g = s.get("mesh", {}), s.get("radiosity", {}), s.get("time_s", {}), s.get("gather", {})
want = json.load(open(os.path.join(out, "expected.json")))["input_polygons"]
if mesh.get("input_faces") != want:
    sys.exit("hall: error: RadGather read %s input faces from hall.mgf, make_hall.py wrote %d" %
             (mesh.get("input_faces"), want))
try:
    cpu = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")][0]
except Exception:
    cpu = "?"
try:
    commit = subprocess.run(["git", "-C", src, "describe", "--always", "--dirty"], capture_output=True,
                            text=True).stdout.strip() or "n/a"
except Exception:
    commit = "n/a"
def f(x, d=3):
    return "-" if x is None else ("%.*g" % (d, x) if isinstance(x, float) else "{:,}".format(x))
L = ["# End to end: a lecture hall of %s input polygons\n" % f(mesh.get("input_faces")),
     "`%s`\n" % cmd.replace(src + "/", ""),
     "%s x %s seats (scripts/study/make_hall.py), at RadGather's default settings; commit %s, %s, %d cores.\n"
     % (cols, rows, commit, cpu, os.cpu_count() or 0),
     "| | |", "|---|---|",
     "| input polygons | %s |" % f(mesh.get("input_faces")),
     "| patches (after contact imprinting) | %s |" % f(mesh.get("patches")),
     "| elements / links | %s / %s (%s from clusters) |" % (f(rad.get("elements")), f(rad.get("links")),
                                                        f(rad.get("cluster_links"))),
     "| time: load, mesh, initial links, refine, solve (s) | %s, %s, %s, %s, %s |" % tuple(
         f(ts.get(k)) for k in ("load", "mesh", "initial_links", "refine", "solve")),
     "| time: gather (s) | %s (%s x %s, %s spp, %s, %s rays a sample) |" % (
         f(ts.get("render")), g.get("width"), g.get("height"), g.get("spp"), g.get("estimator"),
         f(g.get("rays_per_sample"))),
     "| wall clock, whole process (s) | %.1f (budget 600: %s) |" % (sec, "met" if sec <= 600 else "NOT met"),
     "| peak resident memory (GiB) | %.2f (budget 4: %s) |" % (rss, "met" if rss <= 4 else "NOT met"),
     "", "Per-phase times are RadGather's own (`stats.json`, `time_s`); wall clock and peak memory are"
     " `/usr/bin/time -v` of the whole process (`time.txt`).", ""]
open(os.path.join(out, "report.md"), "w").write("\n".join(L))
print("\n".join(L))
EOF
