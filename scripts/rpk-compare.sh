#!/usr/bin/env bash
# Side-by-side comparison of RadGather's hierarchical radiosity solver with RenderPark's
# Galerkin radiosity (the C++ port OscarChavarro/rpkCpp) on one of RenderPark's MGF scenes,
# same machine: elements, links, wall/CPU time, peak RSS, emitted power.
#
#   bash scripts/rpk-compare.sh --rpk PATH [--scene hospital] [--out out/rpk] [options]
#
#   --rpk PATH          rpkCpp source tree (has CMakeLists.txt, src/, etc/) or a build directory
#                       holding the `rpk` executable (its source is then read from CMakeCache.txt).
#                       rpkCpp is never a dependency of RadGather: it is only run, from PATH.
#   --rpk-build DIR     where to build rpkCpp (default: PATH/build); built only if DIR/rpk is missing
#   --scene NAME|FILE   hospital (default), cube, corridor, examp1, floor_gloss, soda, office1,
#                       office2, office3, classroom, or an .mgf path.  `hospital` resolves to the
#                       top-level file of etc/hospital (the one no other file includes and whose
#                       include closure is largest: hosp.mgf), or to the file it includes that
#                       already has all its other includes (structure.mgf: hosp.mgf repeats its
#                       objects, which rpk would solve twice and RadGather drops).
#   --fallback NAME     scene used when RadGather's MGF reader rejects --scene (default: office3,
#                       the largest RenderPark MGF scene both programs read, see below)
#   --out DIR           output directory (default: out/rpk); report in DIR/report.md
#   --threads "1 2"     RadGather thread counts to time (rpk is single-threaded)
#   --iterations N      rpk Galerkin iterations (default 10, as in the issue)
#   --rpk-eps E         rpk -gr-link-error-threshold (default: rpk's own default 1e-5)
#   --rpk-min-area A    rpk -gr-min-elem-area        (default: rpk's own default 1e-6)
#   --rg-oracle O       RadGather's --oracle (default error: rpk's criterion, the receiver's
#                       reflectance times the kernel's variation; bfa is RadGather's default)
#   --contact-gap G     RadGather's --contact-gap (default 0: the input faces as rpk meshes them;
#                       RadGather's own default, 1e-3, cuts the outlines of resting objects into
#                       the faces under them, which turns office3's 44 k faces into 171 k patches)
#   --timeout S         kill a run after S seconds of wall time (default 900 = 15 min)
#   --mem-limit-gb G    kill a run whose RSS exceeds G GiB (default 6)
#   --radgather BIN     time this radgather binary instead of building (a copy is timed either way)
#   --no-build          do not run scripts/build.sh (use build/bin/radgather as is)
#   --rg-build DIR      RadGather build directory for scripts/build.sh (default: build/)
#   --keep-logs         keep rpk's full stdout (it dumps the element hierarchy every iteration)
#   --report-only       no runs: rewrite DIR/report.md from the runs already in DIR/runs
#
# Parameter mapping (from rpkCpp src/GALERKIN/GalerkinState.cpp and
# processing/HierarchicalRefinementStrategy.cpp):
#   rpk defaults: hierarchical, Jacobi gathering, clustering on (isotropic), lazy linking,
#   error norm POWER_ERROR, relLinkErrorThreshold 1e-5, relMinElemArea 1e-6, linear basis,
#   exact visibility (shaft culling), receiver cubature degree 5 / source degree 4,
#   batch iterations 1 (10 given on the command line).
#   * rpk refines a link when  pi * A_receiver * err(L)  >  eps_rpk * max over patches of the
#     patch's self-emitted power (max RGB component).  RadGather refines when
#     pi * L * F * A_receiver  >  eps_rg * total emitted power.  Same form, different reference
#     power, so  eps_rg = eps_rpk * P_max_patch / P_total  (both taken from rpk's own
#     "Stats:" report of the scene, gray values).  rpk's err(L) is the receiver's reflectance
#     times the kernel's variation over its cubature points times the source radiance, which is
#     RadGather's --oracle error (the script's default); its default bfa weighs the whole
#     transported power, so at equal thresholds it refines more.
#   * --min-area: same definition (fraction of the total scene area) -> --min-area = 1e-6.
#   * clustering: rpk default on -> --clustering on.
#   * iterations: RadGather has no fixed count; it iterates to --tol (default 1e-5); rpk does
#     exactly N Jacobi sweeps with a refinement pass in each.
#   * --quad-order 3 (3x3 Gauss, exact to degree 5) matches rpk's degree-5 receiver rule;
#     --vis-rays 16 (default) stands for rpk's exact shaft-culled visibility.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"

die() { echo "rpk-compare: error: $*" >&2; exit 2; }
log() { echo "[rpk-compare] $*" >&2; }

RPK=""; RPK_BUILD=""; SCENE="hospital"; FALLBACK="office3"; OUT="out/rpk"; THREADS="1 2"
ITER=10; RPK_EPS="1e-5"; CGAP=0; RPK_MINAREA="1e-6"; TIMEOUT=900; MEMGB=6; RG_BIN=""; NOBUILD=0; KEEP=0; REPORT_ONLY=0; RG_BUILD="$src/build"
ORACLE=error
while [ $# -gt 0 ]; do
  case "$1" in
    --rpk) RPK="${2:?--rpk needs a path}"; shift 2;;
    --rpk-build) RPK_BUILD="${2:?}"; shift 2;;
    --scene) SCENE="${2:?}"; shift 2;;
    --fallback) FALLBACK="${2:?}"; shift 2;;
    --out) OUT="${2:?}"; shift 2;;
    --threads) THREADS="${2:?}"; shift 2;;
    --iterations) ITER="${2:?}"; shift 2;;
    --rpk-eps) RPK_EPS="${2:?}"; shift 2;;
    --rpk-min-area) RPK_MINAREA="${2:?}"; shift 2;;
    --contact-gap) CGAP="${2:?}"; shift 2;;
    --rg-oracle) ORACLE="${2:?}"; shift 2;;
    --timeout) TIMEOUT="${2:?}"; shift 2;;
    --mem-limit-gb) MEMGB="${2:?}"; shift 2;;
    --radgather) RG_BIN="${2:?}"; shift 2;;
    --no-build) NOBUILD=1; shift;;
    --rg-build) RG_BUILD="${2:?}"; shift 2;;
    --keep-logs) KEEP=1; shift;;
    --report-only) REPORT_ONLY=1; NOBUILD=1; shift;;
    -h|--help) sed -n '2,50p' "$0" | sed 's/^# \{0,1\}//'; exit 0;;
    *) die "unknown argument '$1' (see --help)";;
  esac
done

[ -n "$RPK" ] || die "--rpk PATH_TO_RPKCPP is required (an rpkCpp source tree or build directory)"
[ -e "$RPK" ] || die "--rpk '$RPK' does not exist"
[ -d "$RPK" ] || die "--rpk '$RPK' is not a directory"
[ -x /usr/bin/time ] || die "/usr/bin/time is missing (Debian package 'time': apt-get install time)"
[ -x /usr/bin/python3 ] || die "/usr/bin/python3 is missing"
RPK="$(cd "$RPK" && pwd)"

# --- locate rpkCpp source and build --------------------------------------------------------
RPK_SRC=""
if [ -f "$RPK/CMakeLists.txt" ] && grep -q 'project(rpk)' "$RPK/CMakeLists.txt"; then
  RPK_SRC="$RPK"
  RPK_BUILD="${RPK_BUILD:-$RPK/build}"
elif [ -x "$RPK/rpk" ]; then
  RPK_BUILD="$RPK"
  if [ -f "$RPK/CMakeCache.txt" ]; then
    RPK_SRC="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$RPK/CMakeCache.txt")"
  fi
  [ -n "$RPK_SRC" ] && [ -d "$RPK_SRC/etc" ] ||
    die "'$RPK' holds an rpk executable but its source tree (with etc/ scenes) was not found via CMakeCache.txt; pass the source tree to --rpk and the build to --rpk-build"
else
  die "'$RPK' is neither an rpkCpp source tree (CMakeLists.txt with project(rpk)) nor a build directory with an 'rpk' executable"
fi
[ -d "$RPK_SRC/etc" ] || die "rpkCpp source '$RPK_SRC' has no etc/ directory (scenes)"
RPK_BUILD="$(mkdir -p "$RPK_BUILD" && cd "$RPK_BUILD" && pwd)"
case "$RPK_BUILD/" in "$src"/*) die "build rpkCpp outside RadGather's tree (--rpk-build), not in '$RPK_BUILD'";; esac

# --- scene resolution -----------------------------------------------------------------------
resolve_scene() {  # NAME|FILE -> absolute .mgf path
  local s="$1" f=""
  case "$s" in
    *.mgf) f="$s";;
    hospital)
      f="$(/usr/bin/python3 - "$RPK_SRC/etc/hospital" <<'PY'
import os, re, sys
d = sys.argv[1]
if not os.path.isdir(d):
    sys.exit(0)
files = sorted(f for f in os.listdir(d) if f.endswith('.mgf'))
inc = {}
for f in files:
    deps = set()
    for line in open(os.path.join(d, f), errors='replace'):
        m = re.match(r'\s*i\s+(\S+)', line)
        if m:
            p = os.path.normpath(os.path.join(d, m.group(1)))
            if os.path.dirname(p) == os.path.normpath(d):
                deps.add(os.path.basename(p))
    inc[f] = deps
included = set().union(*inc.values()) if inc else set()
def closure(f, seen):
    for g in inc.get(f, ()):
        if g not in seen:
            seen.add(g); closure(g, seen)
    return seen
roots = [f for f in files if f not in included]
best = max(roots, key=lambda f: (len(closure(f, set())), os.path.getsize(os.path.join(d, f))), default=None)
# hosp.mgf includes structure.mgf and then again every object structure.mgf already includes, so
# half its faces are copies (RadGather drops them, rpk does not): compare on the included file
# that has all the top file's other includes, the same scene without its copies.
if best:
    for g in sorted(inc[best]):
        if (inc[best] - {g}) <= inc.get(g, set()):
            print("[rpk-compare] %s repeats every include of %s: using %s (the scene without its copies)"
                  % (best, g, g), file=sys.stderr)
            best = g
            break
if best: print(os.path.join(d, best))
PY
)";;
    cube|corridor|examp1|floor_gloss|soda) f="$RPK_SRC/etc/$s.mgf";;
    office1|graz) f="$RPK_SRC/etc/office1/graz.mgf";;
    office2) f="$RPK_SRC/etc/office2/office2.mgf";;
    office3) f="$RPK_SRC/etc/office3/office.mgf";;
    classroom|salon) f="$RPK_SRC/etc/salon/classroom.mgf";;
    *) die "unknown scene '$s' (hospital, cube, corridor, examp1, floor_gloss, soda, office1, office2, office3, classroom or an .mgf path)";;
  esac
  [ -n "$f" ] && [ -f "$f" ] || die "scene '$s' not found (looked for '${f:-etc/hospital/<top-level>.mgf}' under $RPK_SRC)"
  echo "$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"
}

SCENE_FILE="$(resolve_scene "$SCENE")"
log "scene $SCENE -> $SCENE_FILE"

# --- rpkCpp dependencies (its README: cmake build-essential freeglut3-dev libglu1-mesa-dev) --
RPK_PKGS=(build-essential cmake freeglut3-dev libglu1-mesa-dev libgl-dev time)
missing=()
for p in "${RPK_PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing Debian packages for rpkCpp: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" ||
    die "apt-get install ${missing[*]} failed"
fi

# --- build rpkCpp (out of RadGather's tree, 2 jobs) -----------------------------------------
RPK_EXE="$RPK_BUILD/rpk"
if [ ! -x "$RPK_EXE" ] && [ "$REPORT_ONLY" -eq 0 ]; then
  log "building rpkCpp: $RPK_SRC -> $RPK_BUILD (-j2)"
  cmake -S "$RPK_SRC" -B "$RPK_BUILD" -DCMAKE_BUILD_TYPE=Release >"$RPK_BUILD/cmake.log" 2>&1 ||
    { tail -30 "$RPK_BUILD/cmake.log" >&2; die "rpkCpp cmake configure failed (log: $RPK_BUILD/cmake.log)"; }
  cmake --build "$RPK_BUILD" -j 2 >"$RPK_BUILD/build.log" 2>&1 ||
    { tail -30 "$RPK_BUILD/build.log" >&2; die "rpkCpp build failed (log: $RPK_BUILD/build.log)"; }
  [ -x "$RPK_EXE" ] || die "rpkCpp build finished but $RPK_EXE is missing"
else
  log "rpkCpp already built: $RPK_EXE"
fi

# --- build RadGather and snapshot the binary ------------------------------------------------
mkdir -p "$OUT"; OUT="$(cd "$OUT" && pwd)"
mkdir -p "$OUT/bin" "$OUT/runs"
if [ -n "$RG_BIN" ]; then
  [ -x "$RG_BIN" ] || die "--radgather '$RG_BIN' is not an executable"
else
  if [ "$NOBUILD" -eq 0 ]; then
    # Another build in the same tree (ninja has no lock): wait for it, up to 10 minutes.
    for _ in $(seq 120); do pgrep -x ninja >/dev/null || break; log "waiting for a running ninja to finish"; sleep 5; done
    log "building RadGather (scripts/build.sh)"
    (cd "$src" && bash scripts/build.sh "$RG_BUILD") >"$OUT/radgather-build.log" 2>&1 ||
      { tail -30 "$OUT/radgather-build.log" >&2; die "RadGather build failed (log: $OUT/radgather-build.log)"; }
  fi
  RG_BIN="$RG_BUILD/bin/radgather"
  [ -x "$RG_BIN" ] || die "$RG_BIN is missing (build RadGather first)"
fi
# Time a private copy, so a rebuild of build/ during the runs cannot disturb them.
RG="$OUT/bin/radgather"
if [ "$REPORT_ONLY" -eq 0 ] || [ ! -x "$RG" ]; then cp "$RG_BIN" "$RG"; fi
log "timing RadGather copy $RG (from $RG_BIN)"

# --- runner: /usr/bin/time -v, wall-clock and RSS watchdog ----------------------------------
RUNNER="$OUT/bin/run.py"
cat >"$RUNNER" <<'PY'
# run.py TAG TIMEOUT_S MEMLIMIT_KB STDOUT STDERR -- CMD...  -> prints a JSON line with the outcome
import json, os, re, signal, subprocess, sys, time
tag, timeout_s, memlim_kb, out_path, err_path = sys.argv[1:6]
cmd = sys.argv[7:]
timeout_s = float(timeout_s); memlim_kb = int(memlim_kb)
tfile = err_path + '.time'
load0 = os.getloadavg()
t0 = time.time()
with open(out_path, 'wb') as fo, open(err_path, 'wb') as fe:
    p = subprocess.Popen(['/usr/bin/time', '-v', '-o', tfile] + cmd, stdout=fo, stderr=fe,
                         start_new_session=True)
    killed = None; peak_seen = 0
    def tree_rss(root):
        kids = {}; rss = {}
        for pid in os.listdir('/proc'):
            if not pid.isdigit(): continue
            try:
                st = open('/proc/%s/stat' % pid).read()
                ppid = int(st.rsplit(')', 1)[1].split()[1])
                kids.setdefault(ppid, []).append(int(pid))
                for l in open('/proc/%s/status' % pid):
                    if l.startswith('VmRSS:'): rss[int(pid)] = int(l.split()[1])
            except Exception:
                pass
        tot = 0; stack = list(kids.get(root, []))  # children of /usr/bin/time
        while stack:
            q = stack.pop(); tot += rss.get(q, 0); stack += kids.get(q, [])
        return tot
    while p.poll() is None:
        time.sleep(0.5)
        r = tree_rss(p.pid); peak_seen = max(peak_seen, r)
        el = time.time() - t0
        why = None
        if el > timeout_s: why = 'timeout after %.0f s' % el
        elif r > memlim_kb: why = 'RSS %.2f GiB over the limit' % (r / 2**20)
        if why and killed is None:
            killed = why
            # Signal the program, not /usr/bin/time, so that time still reports on it.
            kids = []
            for d in os.listdir('/proc'):
                try:
                    if d.isdigit() and open('/proc/%s/stat' % d).read().rsplit(')', 1)[1].split()[1] == str(p.pid):
                        kids.append(int(d))
                except Exception:
                    pass
            for k in kids:
                try: os.kill(k, signal.SIGTERM)
                except ProcessLookupError: pass
            if not kids:
                try: os.killpg(p.pid, signal.SIGTERM)
                except ProcessLookupError: pass
            for _ in range(20):
                if p.poll() is not None: break
                time.sleep(0.5)
            if p.poll() is None:
                try: os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError: pass
    rc = p.wait()
wall = time.time() - t0
res = {'tag': tag, 'rc': rc, 'killed': killed, 'wall_s': round(wall, 2), 'load_avg_start': load0[0],
       'load_avg_end': os.getloadavg()[0], 'watchdog_peak_rss_kb': peak_seen, 'cmd': cmd}
try:
    tv = open(tfile).read()
    def g(k):
        m = re.search(re.escape(k) + r':\s*(.+)', tv); return m.group(1).strip() if m else None
    res['user_s'] = float(g('User time (seconds)')) if g('User time (seconds)') else None
    res['sys_s'] = float(g('System time (seconds)')) if g('System time (seconds)') else None
    res['max_rss_kb'] = int(g('Maximum resident set size (kbytes)') or 0)
    e = g('Elapsed (wall clock) time (h:mm:ss or m:ss)')
    if e:
        s = 0.0
        for part in e.split(':'): s = s * 60 + float(part)
        res['elapsed_s'] = s
    res['exit_status'] = int(g('Exit status') or -1)
except FileNotFoundError:
    pass
if killed:  # last progress line of the run (progress bars redraw with \r)
    try:
        txt = open(err_path, 'rb').read().decode('utf-8', 'replace').replace('\r', '\n')
        lines = [l.strip() for l in txt.split('\n') if l.strip()]
        res['last_progress'] = lines[-6:]
    except Exception:
        pass
print(json.dumps(res))
PY
MEMKB=$(( MEMGB * 1024 * 1024 ))

# --- does RadGather's reader take the scene? (parse + mesh only: `export`) ------------------
# Meshed with the timed run's --contact-gap: at the default, 1e-3, imprinting the hospital's
# contacts alone took minutes before either timed run.
rg_reads() {  # FILE -> 0 if it parses; message in $OUT/runs/<name>.reader.txt
  local f="$1" tag; tag="$(basename "$f" .mgf)"
  local tmp; tmp="$(mktemp -d)"
  if "$RG" export "$f" --contact-gap "$CGAP" --dir "$tmp" >"$OUT/runs/$tag.reader.txt" 2>&1; then rm -rf "$tmp"; return 0; fi
  rm -rf "$tmp"; return 1
}

# --- one rpk run ----------------------------------------------------------------------------
run_rpk() {  # FILE TAG
  local f="$1" tag="$2"
  log "rpk on $(basename "$f"): -iterations $ITER -radiance-method Galerkin (eps $RPK_EPS, min area $RPK_MINAREA)"
  (cd "$RPK_SRC" && /usr/bin/python3 "$RUNNER" "rpk-$tag" "$TIMEOUT" "$MEMKB" \
      "$OUT/runs/rpk-$tag.stdout" "$OUT/runs/rpk-$tag.stderr" -- \
      "$RPK_EXE" "$f" -raytracing-method none -iterations "$ITER" -radiance-method Galerkin \
      -gr-link-error-threshold "$RPK_EPS" -gr-min-elem-area "$RPK_MINAREA") >"$OUT/runs/rpk-$tag.json"
  # rpk dumps the whole element hierarchy every iteration: keep only its report lines.
  grep -a -v -E '^\s*(\* |- |\. |\[[0-9]+\] |--->|= GalerkinElement)' "$OUT/runs/rpk-$tag.stdout" \
    >"$OUT/runs/rpk-$tag.log" || true
  [ "$KEEP" -eq 1 ] || rm -f "$OUT/runs/rpk-$tag.stdout"
}

# --- one RadGather run ----------------------------------------------------------------------
run_rg() {  # FILE TAG THREADS EPS
  local f="$1" tag="$2" t="$3" eps="$4"
  log "RadGather on $(basename "$f"), $t thread(s): --eps $eps --min-area $RPK_MINAREA --clustering on --contact-gap $CGAP --oracle $ORACLE"
  /usr/bin/python3 "$RUNNER" "rg-$tag-t$t" "$TIMEOUT" "$MEMKB" \
      "$OUT/runs/rg-$tag-t$t.stdout" "$OUT/runs/rg-$tag-t$t.stderr" -- \
      "$RG" solve "$f" --eps "$eps" --min-area "$RPK_MINAREA" --clustering on --contact-gap "$CGAP" --oracle "$ORACLE" --threads "$t" \
      --out "" --stats "$OUT/runs/rg-$tag-t$t.stats.json" >"$OUT/runs/rg-$tag-t$t.json"
}

# --- plan -----------------------------------------------------------------------------------
# Both programs on --scene; if RadGather's reader rejects it, or rpk does not finish it, rpk is
# still reported alone on it and both run side by side on --fallback.
rpk_ok() { [ -f "$OUT/runs/rpk-$1.log" ] && grep -q 'Computations finished' "$OUT/runs/rpk-$1.log" &&
           grep -q '"rc": 0,' "$OUT/runs/rpk-$1.json"; }
RG_SCENE="$SCENE_FILE"; READER_NOTE=""; S0="$(basename "$SCENE_FILE" .mgf)"
if ! rg_reads "$SCENE_FILE"; then
  READER_NOTE="$(grep -m1 'error' "$OUT/runs/$S0.reader.txt" || tail -1 "$OUT/runs/$S0.reader.txt")"
  log "RadGather's MGF reader rejects $SCENE_FILE: $READER_NOTE"
fi
[ "$REPORT_ONLY" -eq 1 ] || run_rpk "$SCENE_FILE" "$S0"
if ! rpk_ok "$S0"; then
  READER_NOTE="${READER_NOTE:+$READER_NOTE; }rpk did not finish $SCENE_FILE (see $OUT/runs/rpk-$S0.stderr)"
  log "rpk did not finish $SCENE_FILE"
fi
if [ -n "$READER_NOTE" ]; then
  RG_SCENE="$(resolve_scene "$FALLBACK")"
  [ "$RG_SCENE" != "$SCENE_FILE" ] || die "the fallback scene is the failing scene itself ($SCENE_FILE)"
  log "falling back to $RG_SCENE for the side-by-side runs"
  rg_reads "$RG_SCENE" || die "RadGather cannot read the fallback scene either: $(cat "$OUT/runs/$(basename "$RG_SCENE" .mgf).reader.txt")"
fi
T="$(basename "$RG_SCENE" .mgf)"
if [ "$RG_SCENE" != "$SCENE_FILE" ]; then
  [ "$REPORT_ONLY" -eq 1 ] || run_rpk "$RG_SCENE" "$T"
  rpk_ok "$T" || die "rpk did not finish the fallback scene $RG_SCENE either (see $OUT/runs/rpk-$T.stderr)"
fi
EPS_RG="$(/usr/bin/python3 - "$OUT/runs/rpk-$T.log" "$RPK_EPS" <<'PY'
import re, sys
t = open(sys.argv[1], errors='replace').read()
tot = re.search(r'totalEmittedPower\s*\.*:\s*([0-9.eE+-]+)', t)
mx = re.search(r'maxSelfEmittedPower\s*\.*:\s*([0-9.eE+-]+)', t)
if not (tot and mx) or float(tot.group(1)) <= 0:
    sys.exit("no emitted-power statistics in rpk's output")
print('%.3g' % (float(sys.argv[2]) * float(mx.group(1)) / float(tot.group(1))))
PY
)" || die "could not derive RadGather's --eps from rpk's scene statistics ($OUT/runs/rpk-$T.log)"
log "mapped eps: rpk $RPK_EPS x P_max_patch/P_total -> RadGather --eps $EPS_RG"
[ "$REPORT_ONLY" -eq 1 ] || for t in $THREADS; do run_rg "$RG_SCENE" "$T" "$t" "$EPS_RG"; done

# --- report ---------------------------------------------------------------------------------
RPK_CGAP="$CGAP" RPK_ORACLE="$ORACLE" /usr/bin/python3 - "$OUT" "$SCENE" "$SCENE_FILE" "$RG_SCENE" "$EPS_RG" "$RPK_EPS" "$RPK_MINAREA" \
    "$ITER" "$THREADS" "$READER_NOTE" "$RPK_SRC" "$RPK_EXE" "$RG_BIN" <<'PY'
import glob, json, os, re, subprocess, sys, platform
out, scene, scene_file, rg_scene, eps_rg, rpk_eps, min_area, iters, threads, reader_note, rpk_src, rpk_exe, rg_bin = sys.argv[1:14]
runs = os.path.join(out, 'runs')
def J(p):
    try: return json.load(open(p))
    except Exception: return None
def fmt(x, nd=3):
    if x is None: return '-'
    if isinstance(x, float):
        return ('%.' + str(nd) + 'g') % x if abs(x) < 1e4 else '{:,.0f}'.format(x)
    if isinstance(x, int): return '{:,}'.format(x)
    return str(x)
def rpk_row(tag):
    r = J(os.path.join(runs, 'rpk-%s.json' % tag)) or {}
    t = open(os.path.join(runs, 'rpk-%s.log' % tag), errors='replace').read() if os.path.exists(os.path.join(runs, 'rpk-%s.log' % tag)) else ''
    def last(rx, cast=float):
        m = re.findall(rx, t); return cast(m[-1]) if m else None
    return dict(
        program='rpk (rpkCpp Galerkin, %s it.)' % iters, threads=1, scene=tag,
        elements=last(r'Nr\. elements:\s*(\d+)', int), links=last(r'Nr\. interactions:\s*(\d+)', int),
        clusters=last(r'clusters:\s*(\d+)', int), iterations=last(r'Iteration:\s*(\d+)', int),
        solver_cpu_s=last(r'CPU time:\s*([0-9.eE+-]+)'), wall_s=r.get('elapsed_s', r.get('wall_s')),
        user_s=r.get('user_s'), peak_mib=(r.get('max_rss_kb') or 0) / 1024 or None,
        emitted_W=last(r'totalEmittedPower\s*\.*:\s*([0-9.eE+-]+)'),
        total_W=None, area=last(r'totalArea\s*\.*:\s*([0-9.eE+-]+)'),
        max_patch_W=last(r'maxSelfEmittedPower\s*\.*:\s*([0-9.eE+-]+)'),
        rc=r.get('rc'), killed=r.get('killed'), load=(r.get('load_avg_start'), r.get('load_avg_end')),
        last_progress=r.get('last_progress'),
        done=('Computations finished' in t))
def rg_row(tag, th):
    r = J(os.path.join(runs, 'rg-%s-t%s.json' % (tag, th))) or {}
    s = J(os.path.join(runs, 'rg-%s-t%s.stats.json' % (tag, th))) or {}
    rad = s.get('radiosity', {}); ts = s.get('time_s', {})
    em = rad.get('emitted_power_W'); tot = rad.get('total_power_W')
    return dict(
        program='RadGather (--clustering on --oracle %s)' % os.environ.get('RPK_ORACLE', 'bfa'), threads=int(th), scene=tag,
        elements=rad.get('elements'), links=rad.get('links'), clusters=rad.get('clusters'),
        iterations=rad.get('iterations'), solver_cpu_s=None, radiosity_total_s=ts.get('radiosity_total'),
        wall_s=r.get('elapsed_s', r.get('wall_s')), user_s=r.get('user_s'),
        peak_mib=(r.get('max_rss_kb') or 0) / 1024 or None,
        solver_peak_mib=(rad.get('peak_memory_bytes') or 0) / 2**20 or None,
        emitted_W=em / 3 if em else None, total_W=tot / 3 if tot else None,
        patches=s.get('mesh', {}).get('patches'), converged=rad.get('converged'),
        rc=r.get('rc'), killed=r.get('killed'), load=(r.get('load_avg_start'), r.get('load_avg_end')),
        last_progress=r.get('last_progress'), done=bool(s))
T = os.path.basename(rg_scene)[:-4]
rows = [rpk_row(T)] + [rg_row(T, th) for th in threads.split()]
L = []
L.append('# RadGather vs RenderPark (rpkCpp) Galerkin radiosity\n')
L.append('Scene requested: `%s` -> `%s`' % (scene, scene_file))
if rg_scene != scene_file:
    L.append('\n**Not run side by side on the requested scene**: `%s`  ' % reader_note)
    L.append('Side-by-side scene (fallback): `%s`.' % rg_scene)
    h = rpk_row(os.path.basename(scene_file)[:-4])
    L.append('\nrpk alone on `%s`: %s elements, %s links (%s clusters), solver CPU %s s, wall %s s, peak RSS %s MiB, '
             'emitted %s W, area %s m2%s.' % (os.path.basename(scene_file), fmt(h['elements']), fmt(h['links']),
             fmt(h['clusters']), fmt(h['solver_cpu_s']), fmt(h['wall_s']), fmt(h['peak_mib']), fmt(h['emitted_W']),
             fmt(h['area']), '' if h['done'] else ' (**did not finish**: rc %s %s)' % (h['rc'], h['killed'] or '')))
L.append('\n## Side by side on `%s`\n' % os.path.basename(rg_scene))
L.append('| program | threads | elements | links | iterations | solver time (s) | wall (s) | user CPU (s) | peak RSS (MiB) | emitted power (W, RGB mean) | total power (W, RGB mean) | status |')
L.append('|---|---|---|---|---|---|---|---|---|---|---|---|')
for r in rows:
    st = 'ok' if r['done'] and not r['killed'] and r['rc'] == 0 else 'FAILED rc=%s %s' % (r['rc'], r['killed'] or '')
    L.append('| %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |' % (
        r['program'], r['threads'], fmt(r['elements']), fmt(r['links']), fmt(r['iterations']),
        fmt(r.get('solver_cpu_s') if r.get('solver_cpu_s') is not None else r.get('radiosity_total_s')),
        fmt(r['wall_s']), fmt(r['user_s']), fmt(r['peak_mib'], 4), fmt(r['emitted_W']), fmt(r['total_W']), st))
L.append('')
L.append('- rpk "solver time" is its own `CPU time` (Galerkin iterations only); RadGather\'s is `time_s.radiosity_total` '
         '(initial links + refinement + solve, wall). "wall", "user CPU", "peak RSS" are `/usr/bin/time -v` of the whole process.')
for r in rows[1:]:
    if r.get('solver_peak_mib'):
        L.append('- RadGather %d thread(s): its own `radiosity.peak_memory_bytes` = %s MiB; %s patches, %s clusters, converged=%s.' % (
            r['threads'], fmt(r['solver_peak_mib'], 4), fmt(r.get('patches')), fmt(r['clusters']), r.get('converged')))
    if r.get('killed'):
        L.append('- RadGather %d thread(s) was stopped (%s); last progress: `%s`' % (r['threads'], r['killed'], ' | '.join(r.get('last_progress') or [])))
L.append('- rpk: %s clusters; the power columns: rpk prints the gray (RGB mean) emitted power; RadGather\'s `emitted_power_W`/`total_power_W` are RGB sums, shown /3. '
         'rpk reports no total (emitted + reflected) power.' % fmt(rows[0]['clusters']))
L.append('- load average (1 min) at start/end of each run: ' + ', '.join('%s t%d %s/%s' % (r['program'].split()[0], r['threads'], fmt(r['load'][0]), fmt(r['load'][1])) for r in rows)
         + ' (2 cores; a load above the run\'s own threads means another job competed).')
L.append('\n## Parameters\n')
L.append('| | rpk | RadGather |')
L.append('|---|---|---|')
L.append('| link error threshold | `-gr-link-error-threshold %s` (POWER_ERROR norm: vs eps x max single-patch emitted power = %s W) | `--eps %s` (= %s x P_max_patch / P_total = %s x %s / %s; vs eps x total emitted power) |' % (
    rpk_eps, fmt(rows[0]['max_patch_W']), eps_rg, rpk_eps, rpk_eps, fmt(rows[0]['max_patch_W']), fmt(rows[0]['emitted_W'])))
L.append('| refinement oracle | error of the reflected power: rho_receiver x kernel variation x L_source | `--oracle %s`%s |' % (
    os.environ.get('RPK_ORACLE', 'bfa'), ' (the same criterion)' if os.environ.get('RPK_ORACLE') == 'error' else ' (not the same criterion)'))
L.append('| minimum element area | `-gr-min-elem-area %s` (x total area) | `--min-area %s` (x total area) |' % (min_area, min_area))
L.append('| clustering | on (default, isotropic) | `--clustering on` |')
L.append('| contact imprinting | none | `--contact-gap %s`%s |' % (os.environ.get('RPK_CGAP', '0'), ' (off: the same input faces)' if float(os.environ.get('RPK_CGAP', '0')) == 0 else ''))
L.append('| iterations | `-iterations %s` Jacobi sweeps, refinement in each | to `--tol 1e-5` (default) |' % iters)
L.append('| basis / quadrature | linear basis (default), receiver cubature degree 5 | constant, `--quad-order 3` (3x3 Gauss, degree 5) |')
L.append('| visibility | exact, shaft culling | `--vis-rays 16` (default) |')
L.append('| threads | 1 (single-threaded) | `--threads %s` |' % ' / '.join(threads.split()))
L.append('\n## Machine and programs\n')
try: cpu = [l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')][0]
except Exception: cpu = '?'
L.append('- %s, %d cores, %s' % (cpu, os.cpu_count(), platform.platform()))
def git_rev(d):
    try: return subprocess.run(['git', '-C', d, 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True).stdout.strip() or 'n/a'
    except Exception: return 'n/a'
L.append('- rpk: `%s` (source `%s`, git %s)' % (rpk_exe, rpk_src, git_rev(rpk_src)))
L.append('- RadGather: copy of `%s` timed as `%s/bin/radgather`' % (rg_bin, out))
L.append('- logs and `/usr/bin/time -v` output in `%s/runs/`' % out)
L.append('\n## Commands run (each under `/usr/bin/time -v`, rpk from its source directory)\n')
L.append('```')
import shlex
for j in sorted(glob.glob(os.path.join(runs, '*.json'))):
    if j.endswith('.stats.json'): continue
    r = J(j)
    if r and r.get('cmd'): L.append(' '.join(shlex.quote(c) for c in r['cmd']))
L.append('```')
open(os.path.join(out, 'report.md'), 'w').write('\n'.join(L) + '\n')
PY
echo
cat "$OUT/report.md"
