#!/usr/bin/env bash
# Command-line regression tests for dembreak: determinism, --set overrides, output files and
# bad input, all through the real binary.
#
#   DEMBREAK=/path/to/dembreak bash cli_regression.sh <folder of this script>
#
# Prints one PASS/FAIL/SKIP line per check and finishes with "N passed, M failed"; exits
# non-zero when any check failed. SKIP marks a known bug in src/ (the note says which); such a
# check turns into a PASS by itself once the bug is fixed.
set -u

HERE=${1:-$(cd "$(dirname "$0")" && pwd)}
SCEN="$HERE/scenarios"
BAD="$SCEN/bad"
if [[ -z "${DEMBREAK:-}" || ! -x "$DEMBREAK" ]]; then
  echo "cli_regression.sh: set DEMBREAK to the dembreak executable (got '${DEMBREAK:-}')" >&2
  exit 2
fi
SMALL="$SCEN/small.toml"
PERIODIC="$SCEN/periodic.toml"
for f in "$SMALL" "$PERIODIC"; do
  [[ -f "$f" ]] || { echo "cli_regression.sh: missing scenario $f" >&2; exit 2; }
done

WORK=$(mktemp -d "${TMPDIR:-/tmp}/dembreak-cli.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
# Other jobs may share the cores: sleeping (not spinning) OpenMP threads keep 2-thread runs fast
# under oversubscription. This changes scheduling only, never results.
export OMP_WAIT_POLICY=passive
RUN_TIMEOUT=${RUN_TIMEOUT:-60}

passed=0 failed=0 skipped=0
pass() { echo "PASS: $*"; passed=$((passed + 1)); }
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
skip() { echo "SKIP: $*"; skipped=$((skipped + 1)); }
check() {  # check "description" command...
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}

# run NAME ARGS...: dembreak run ARGS --out $WORK/NAME --quiet; sets RC, OUT (folder), ERR (stderr file).
RC=0 OUT="" ERR=""
run() {
  local name=$1; shift
  OUT="$WORK/$name"
  ERR="$WORK/$name.stderr"
  timeout "$RUN_TIMEOUT" "$DEMBREAK" run "$@" --out "$OUT" --quiet ${RUN_OVERWRITE---overwrite} >"$WORK/$name.stdout" 2>"$ERR"
  RC=$?
}
# run_ok NAME ARGS...: as run, and a FAIL line (returns 1) unless it exits 0 with both outputs.
run_ok() {
  local name=$1
  run "$@"
  if [[ $RC -ne 0 || ! -s "$OUT/summary.json" || ! -s "$OUT/history.csv" ]]; then
    fail "run '$name' (${*:2}) exited $RC: $(head -c 400 "$ERR")"
    return 1
  fi
  return 0
}
same_outputs() { cmp -s "$1/summary.json" "$2/summary.json" && cmp -s "$1/history.csv" "$2/history.csv"; }
# The same results from scenarios written differently (a value in other units, another history
# interval): summary.json equal but for the resolved scenario's hash (provenance.scenario_sha256).
same_summary_but_scenario() {
  python3 -c 'import json,sys
a, b = (json.load(open(f + "/summary.json")) for f in sys.argv[1:3])
for s in (a, b): s["provenance"].pop("scenario_sha256")
sys.exit(0 if a == b else 1)' "$1" "$2"
}
same_results() { same_summary_but_scenario "$1" "$2" && cmp -s "$1/history.csv" "$2/history.csv"; }
# same_events_and_summary A B FILE...: the event logs FILE... byte-identical, the summaries as above.
same_events_and_summary() {
  local a=$1 b=$2 f; shift 2
  for f in "$@"; do cmp -s "$a/$f" "$b/$f" || return 1; done
  same_summary_but_scenario "$a" "$b"
}
differ_outputs() { ! cmp -s "$1/summary.json" "$2/summary.json" && ! cmp -s "$1/history.csv" "$2/history.csv"; }
no_partial_files() { [[ -z "$(find "$1" \( -name '*.part' -o -name '*.tmp' \) -print -quit 2>/dev/null)" ]]; }

start=$SECONDS

# ---------------------------------------------------------------- determinism --------------
for sc in small periodic; do
  file="$SCEN/$sc.toml"
  run_ok "$sc.t2a" "$file" --threads 2 || continue
  run_ok "$sc.t2b" "$file" --threads 2 || continue
  check "$sc: same scenario and seed twice with --threads 2 -> identical summary.json and history.csv" \
    same_outputs "$WORK/$sc.t2a" "$WORK/$sc.t2b"
  # Thread-count independence (per-particle gather in fixed order, fixed-chunk reductions).
  for t in 1 3; do
    if run_ok "$sc.t$t" "$file" --threads "$t"; then
      if same_outputs "$WORK/$sc.t2a" "$WORK/$sc.t$t"; then
        pass "$sc: --threads $t and --threads 2 give identical summary.json and history.csv"
      else
        fail "$sc: --threads $t and --threads 2 differ (thread-count dependent results)"
        cmp "$WORK/$sc.t2a/summary.json" "$WORK/$sc.t$t/summary.json" | sed 's/^/    /'
        cmp "$WORK/$sc.t2a/history.csv" "$WORK/$sc.t$t/history.csv" | sed 's/^/    /'
      fi
    fi
  done
done

# ---------------------------------------------------------------- seed and --set -----------
base="$WORK/small.t2a"
if [[ -s "$base/summary.json" ]]; then
  if run_ok seed7 "$SMALL" --threads 2 --set seed=7; then
    check "a different seed (--set seed=7) gives a different summary.json and history.csv" \
      differ_outputs "$base" "$OUT"
    check "--set seed=7 is in scenario.resolved.toml and summary.json" \
      bash -c 'grep -qx "seed = 7" "$1/scenario.resolved.toml" && grep -q "\"seed\": 7," "$1/summary.json"' _ "$OUT"
  fi

  if run_ok count200 "$SMALL" --threads 2 --set stages.0.count=200; then
    check "--set stages.0.count=200 gives 200 particles and a different result" \
      bash -c '[[ "$(sed -n "s/^  \"particles\": \([0-9]*\),$/\1/p" "$1/summary.json")" == 200 ]] &&
               ! cmp -s "$1/summary.json" "$2/summary.json"' _ "$OUT" "$base"
    check "--set stages.0.count=200 is in the [[stages]] table of scenario.resolved.toml" \
      grep -qx "count = 200" "$OUT/scenario.resolved.toml"
    run_ok count200.rerun "$OUT/scenario.resolved.toml" --threads 2 &&
      check "the resolved scenario of a --set run re-runs to identical results" \
        same_outputs "$WORK/count200" "$WORK/count200.rerun"
  fi

  # A unit string through --set: bare (shell-quoted) and TOML-quoted, and the same value in SI.
  if run_ok mod_bare "$SMALL" --threads 2 --set "material.contact_modulus=5 GPa"; then
    check "--set material.contact_modulus=\"5 GPa\" changes the result" \
      bash -c '! cmp -s "$1/summary.json" "$2/summary.json"' _ "$OUT" "$base"
    check "--set material.contact_modulus=\"5 GPa\" is in scenario.resolved.toml" \
      grep -qx "contact_modulus = '5 GPa'" "$OUT/scenario.resolved.toml"
    run_ok mod_quoted "$SMALL" --threads 2 --set 'material.contact_modulus="5 GPa"' &&
      check "--set with a TOML-quoted string ('key=\"5 GPa\"') equals the bare string" \
        same_outputs "$WORK/mod_bare" "$WORK/mod_quoted"
    run_ok mod_si "$SMALL" --threads 2 --set material.contact_modulus=5e9 &&
      check "--set material.contact_modulus=5e9 (SI number) equals \"5 GPa\"" \
        same_results "$WORK/mod_bare" "$WORK/mod_si"
  fi
fi

# ---------------------------------------------------------------- output files -------------
for sc in small periodic; do
  dir="$WORK/$sc.t2a"
  [[ -s "$dir/history.csv" ]] || continue
  check "$sc: history.csv header starts with step,time_s,stage,kinetic_energy_J,unbalanced_ratio,contacts,dt_s" \
    bash -c 'head -n1 "$1" | grep -q "^step,time_s,stage,kinetic_energy_J,unbalanced_ratio,contacts,dt_s,"' _ "$dir/history.csv"
  walls=$(grep -c '"stress_Pa"' "$dir/summary.json")
  cols=$(head -n1 "$dir/history.csv" | tr ',' '\n' | grep -c '^stress_.*_Pa$')
  check "$sc: history.csv has one stress column per wall ($cols columns, $walls walls)" \
    bash -c '[[ $1 -gt 0 && $1 -eq $2 ]] && for w in $(python3 -c "import json,sys; print(*json.load(open(sys.argv[1]))[\"walls\"])" "$3/summary.json"); do
               head -n1 "$3/history.csv" | tr "," "\n" | grep -qx "stress_${w}_Pa" || exit 1; done' _ "$cols" "$walls" "$dir"
  check "$sc: summary.json has format_version 2 (docs/user-guide.md, \"Output format changes\")" \
    python3 -c 'import json, sys; sys.exit(json.load(open(sys.argv[1])).get("format_version") != 2)' "$dir/summary.json"
  check "$sc: every history.csv row has as many fields as the header, and there are data rows" \
    awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit (bad || NR < 2) }' "$dir/history.csv"
  if run_ok "$sc.rerun" "$dir/scenario.resolved.toml" --threads 2; then
    check "$sc: scenario.resolved.toml re-runs to an identical summary.json and history.csv" \
      same_outputs "$dir" "$WORK/$sc.rerun"
    check "$sc: re-running the resolved scenario reproduces it exactly" \
      cmp -s "$dir/scenario.resolved.toml" "$WORK/$sc.rerun/scenario.resolved.toml"
  fi
done

leftovers=$(find "$WORK" -mindepth 2 \( -name '*.part' -o -name '*.tmp' \) -printf '%P ')
ndirs=$(find "$WORK" -mindepth 1 -maxdepth 1 -type d | wc -l)
if [[ $ndirs -gt 0 && -z "$leftovers" ]]; then
  pass "no .part or .tmp files left in any of the $ndirs output folders"
else
  fail "no .part or .tmp files left after successful runs: found '${leftovers}' in $ndirs folders"
fi

# ---------------------------------------------------------------- bad input ----------------
# expect_input_error NAME PATTERN [ARGS...]: exit code exactly 2 and stderr matching PATTERN
# (grep -E). Prints the exit code and message on failure.
expect_input_error() {
  local name=$1 pattern=$2; shift 2
  run "bad.$name" "$@" --threads 1
  if [[ $RC -eq 2 ]] && grep -Eq -- "$pattern" "$ERR"; then
    pass "bad input '$name': exit 2, message matches /$pattern/"
  else
    fail "bad input '$name': exit $RC (want 2), stderr: $(head -c 400 "$ERR")"
  fi
}
# In files: FILE:LINE:COLUMN: dotted.key
loc() { printf '%s:[0-9]+:[0-9]+: %s' "$1.toml" "$2"; }

expect_input_error stage_name_duplicate "stages\.1\.name: 'generate' is already the name of stages\.0" \
  "$SCEN/genesis.toml" --set stages.1.name=generate
expect_input_error stage_name_characters "stages\.0\.name: 'a b': a stage name is letters" \
  "$SCEN/genesis.toml" --set "stages.0.name=a b"
# VTK encodings and the frames' collection.
expect_input_error vtk_ascii_compressed "output\.vtk_compress: ASCII files are not compressed" \
  "$SMALL" --set output.vtk_format=ascii --set output.vtk_compress=true
expect_input_error vtk_format_unknown "output\.vtk_format: \"text\" is not one of" "$SMALL" --set output.vtk_format=text
expect_input_error vtk_collection_not_pvd "output\.vtk_collection: 'frames\.xml' must end in \.pvd" \
  "$SMALL" --set output.vtk_collection=frames.xml
expect_input_error malformed_toml   "malformed_toml\.toml:12:[0-9]+: malformed TOML" "$BAD/malformed_toml.toml"
expect_input_error unknown_key_top  "$(loc unknown_key_top colour): unknown key"                "$BAD/unknown_key_top.toml"
expect_input_error unknown_key_table "$(loc unknown_key_table material\\.poisson): unknown key" "$BAD/unknown_key_table.toml"
expect_input_error unknown_key_stage "$(loc unknown_key_stage stages\\.0\\.radius_mean): unknown key" "$BAD/unknown_key_stage.toml"
expect_input_error wrong_type       "$(loc wrong_type material\\.friction):"                   "$BAD/wrong_type.toml"
expect_input_error wrong_type_integer "$(loc wrong_type_integer seed): expected an integer"    "$BAD/wrong_type_integer.toml"
expect_input_error negative_radius  "$(loc negative_radius stages\\.0\\.radius_min): .*out of range" "$BAD/negative_radius.toml"
expect_input_error radius_max_below_min "$(loc radius_max_below_min stages\\.0\\.radius_max):.*radius_min" "$BAD/radius_max_below_min.toml"
expect_input_error bad_unit         "$(loc bad_unit stages\\.0\\.radius_min):.*MPa.*length"    "$BAD/bad_unit.toml"
expect_input_error wrong_dimension_unit "$(loc wrong_dimension_unit material\\.contact_modulus):.*mm.*stress" "$BAD/wrong_dimension_unit.toml"
expect_input_error unknown_unit     "$(loc unknown_unit stages\\.0\\.radius_min):.*unknown unit 'parsecs'" "$BAD/unknown_unit.toml"
expect_input_error unknown_stage_type "$(loc unknown_stage_type stages\\.0\\.type):.*squash"   "$BAD/unknown_stage_type.toml"
expect_input_error unreachable_porosity "$(loc unreachable_porosity stages\\.0\\.target_porosity):" "$BAD/unreachable_porosity.toml"
expect_input_error psd_not_monotone "$(loc psd_not_monotone stages\\.0\\.size_distribution\\.passing): element 2 = 0\\.5 is below element 1 = 0\\.6" "$BAD/psd_not_monotone.toml"
expect_input_error walls_overlap    "$(loc walls_overlap domain\\.hi):.*overlap"               "$BAD/walls_overlap.toml"
expect_input_error move_wall_unknown "$(loc move_wall_unknown stages\\.1\\.wall):.*'top'"       "$BAD/move_wall_unknown.toml"
expect_input_error missing_key      "$(loc missing_key stages\\.0\\.radius_min): missing required key" "$BAD/missing_key.toml"
expect_input_error misspelt_required_key "$(loc misspelt_required_key stages\\.0\\.raduis_min): unknown key; did you mean 'radius_min'\\?" \
  "$BAD/misspelt_required_key.toml"
expect_input_error misspelt_table   "$(loc misspelt_table domian): unknown key; did you mean 'domain'\\?" "$BAD/misspelt_table.toml"
expect_input_error hertz_poisson_half "$(loc hertz_poisson_half material\\.poisson_ratio): .*out of range" "$BAD/hertz_poisson_half.toml"
expect_input_error hertz_linear_key "$(loc hertz_linear_key material\\.contact_modulus): unknown key" "$BAD/hertz_linear_key.toml"
expect_input_error missing_key_table "$(loc missing_key_table material\\.contact_modulus): missing required key" "$BAD/missing_key_table.toml"
# Found only once the run starts (they need the packing's time step), so no file position.
expect_input_error timestep_too_large "integration\.timestep.*above the stable limit"          "$BAD/timestep_too_large.toml"
expect_input_error move_wall_through "wall 'zmax'.*opposite wall 'zmin'.*velocity"             "$BAD/move_wall_through.toml"
# A run that fails keeps its partial time series as history.csv.part, never as history.csv.
failed_run_output_is_marked_partial() { [[ ! -e "$1/history.csv" && ! -e "$1/summary.json" && -e "$1/history.csv.part" ]]; }
for name in timestep_too_large move_wall_through; do
  [[ -d "$WORK/bad.$name" ]] &&
    check "failed run '$name' leaves history.csv.part only (no complete-looking outputs)" failed_run_output_is_marked_partial "$WORK/bad.$name"
done

# --set with bad paths and values.
expect_input_error set_index_past_end "stages\.9\.steps.*past the end" "$SMALL" --set stages.9.steps=5
expect_input_error set_unknown_table  "nosuch: unknown key"            "$SMALL" --set nosuch.key=1
expect_input_error set_through_scalar "seed\.x"                        "$SMALL" --set seed.x=1
expect_input_error set_no_value       "--set 'seed'.*key=value"        "$SMALL" --set seed
expect_input_error set_bad_unit       "stages\.pack\.radius_min.*MPa"     "$SMALL" --set "stages.0.radius_min=50 MPa"
expect_input_error set_wrong_type     "material\.friction"             "$SMALL" --set material.friction=true

expect_input_error set_array_index_not_number "domain\.hi.*index" "$SMALL" --set domain.hi.x=1
expect_input_error set_array_index_trailing_junk "stages\.3x.*index" "$SMALL" --set stages.3x.steps=5
expect_input_error infinite_value "$(loc infinite_value material\\.contact_modulus):.*finite" "$BAD/infinite_value.toml"

# ---------------------------------------------------------------- bonds and crack log -------
BONDED="$SCEN/bonded.toml"
events_match_history() {  # events_match_history DIR LOG COLUMN: history's COLUMN = events of LOG up to its step
  python3 - "$@" <<'PY'
import bisect, csv, sys
d, log, column = sys.argv[1:]
steps = sorted(int(r["step"]) for r in csv.DictReader(open(f"{d}/{log}")))
rows = list(csv.DictReader(open(f"{d}/history.csv")))
# The row of step N is the state after N cycles: it counts the events of steps <= N (user guide, "Steps").
bad = [r["step"] for r in rows if int(r[column]) != bisect.bisect_right(steps, int(r["step"]))]
assert steps and rows and not bad, (len(steps), bad[:5])
PY
}
crack_log_matches_summary() {
  python3 - "$1" <<'PY'
import csv, json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))["bonds"]
rows = list(csv.DictReader(open(f"{d}/cracks.csv")))
t = sum(r["mode"] == "tension" for r in rows)
sh = sum(r["mode"] == "shear" for r in rows)
by_stage = {}
for r in rows:
    by_stage.setdefault(r["stage"], {"tension": 0, "shear": 0})[r["mode"]] += 1
ok = (t == s["broken_tension"] and sh == s["broken_shear"] and t + sh > 0
      and by_stage == s["broken_by_stage"] and s["intact"] + s["removed"] + t + sh == s["installed"])
sys.exit(0 if ok else 1)
PY
}
# A history row every step: an event stamped with the step count at its cycle's start (one less)
# would show in the row before the one that counts it.
if run_ok bonded.a "$BONDED" --threads 2 --set output.history_interval=1; then
  check "bonded packing loaded past failure: cracks.csv counts match summary.json (by mode and stage)" \
    crack_log_matches_summary "$WORK/bonded.a"
  check "cracks.csv has a header row naming its columns" \
    bash -c 'head -1 "$1/cracks.csv" | grep -q "^step,time_s,stage,mode,x_m,y_m,z_m,id_a,id_b,radius_multiplier,sigma_max_Pa,tau_max_Pa$"' _ "$WORK/bonded.a"
  check "cracks.csv counts steps as history.csv does: the row of step N counts the failures of steps <= N" \
    events_match_history "$WORK/bonded.a" cracks.csv broken_bonds
  if run_ok bonded.b "$BONDED" --threads 1; then
    check "bonded run: identical crack log and summary with 1 and 2 threads" \
      same_events_and_summary "$WORK/bonded.a" "$WORK/bonded.b" cracks.csv
  fi
fi
expect_input_error bond_fraction "$(loc bond_bad_fraction stages\\.bond\\.fraction):.*\\[0, 1\\]" "$BAD/bond_bad_fraction.toml"
expect_input_error bond_strength "$(loc bond_bad_tensile_strength stages\\.bond\\.tensile_strength):.*>= 0" "$BAD/bond_bad_tensile_strength.toml"
expect_input_error bond_modulus "$(loc bond_bad_cement_modulus stages\\.bond\\.cement_modulus):.*> 0" "$BAD/bond_bad_cement_modulus.toml"
expect_input_error bond_multiplier "$(loc bond_bad_radius_multiplier stages\\.bond\\.radius_multiplier):.*\\(0, 1\\]" "$BAD/bond_bad_radius_multiplier.toml"

# ---------------------------------------------------------------- grain crushing ----------
CRUSHING="$SCEN/crushing.toml"
crushing_log_matches_summary() {  # crushing.csv: one row per crushed grain, each at or above its strength
  python3 - "$1" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/crushing.csv")))
s = json.load(open(sys.argv[1] + "/summary.json"))["crushing"]
assert s["crushed"] == len(rows) > 0, (s, len(rows))
assert len({r["particle_id"] for r in rows}) == len(rows), "a grain crushed twice"
assert all(float(r["sigma_ch_Pa"]) >= float(r["strength_Pa"]) > 0 for r in rows)
assert sum(s["crushed_by_stage"].values()) == len(rows)
PY
}
if run_ok crushing.a "$CRUSHING" --threads 2 --set output.history_interval=1; then
  check "crushing.csv has the header step,stage,particle_id,x_m,y_m,z_m,radius_m,sigma_ch_Pa,strength_Pa" \
    bash -c 'head -1 "$1/crushing.csv" | grep -qx "step,stage,particle_id,x_m,y_m,z_m,radius_m,sigma_ch_Pa,strength_Pa"' _ "$WORK/crushing.a"
  check "crushing run: crushing.csv rows match summary.json, each grain once, sigma_ch >= strength" \
    crushing_log_matches_summary "$WORK/crushing.a"
  check "crushing.csv counts steps as history.csv does: the row of step N counts the grains crushed in steps <= N" \
    events_match_history "$WORK/crushing.a" crushing.csv crushed
  if run_ok crushing.b "$CRUSHING" --threads 1; then
    check "crushing run: identical crushing.csv, cracks.csv and summary with 1 and 2 threads" \
      same_events_and_summary "$WORK/crushing.a" "$WORK/crushing.b" crushing.csv cracks.csv
  fi
  if run_ok crushing.control "$CRUSHING" --threads 2 --set stages.3.enabled=false --set stages.4.failure=false; then
    check "control run (crushing and bond failure off): no crushed grain, no broken bond" python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert s["crushing"]["crushed"] == 0 and not s["crushing"]["enabled"], s["crushing"]
assert s["bonds"]["broken_tension"] == 0 and s["bonds"]["broken_shear"] == 0, s["bonds"]
assert open(sys.argv[2]).read() == "step,stage,particle_id,x_m,y_m,z_m,radius_m,sigma_ch_Pa,strength_Pa\n"' \
      "$OUT/summary.json" "$OUT/crushing.csv"
  fi
fi
expect_input_error crushing_strength "$(loc crushing_negative_strength crushing\\.mean_strength):.*out of range" \
  "$BAD/crushing_negative_strength.toml"
expect_input_error crushing_unknown_key "$(loc crushing_unknown_key crushing\\.crushed_stiffnes_factor): unknown key" \
  "$BAD/crushing_unknown_key.toml"

# ---------------------------------------------------------------- genesis, checkpoints -----
GENESIS="$SCEN/genesis.toml"
same_run() { cmp -s "$1/summary.json" "$2/summary.json" && cmp -s "$1/history.csv" "$2/history.csv" &&
             cmp -s "$1/final.ckpt" "$2/final.ckpt"; }
if run_ok genesis.a "$GENESIS" --threads 2 && run_ok genesis.b "$GENESIS" --threads 2; then
  check "genesis: same seed and threads give byte-identical checkpoints, summary and history" \
    same_run "$WORK/genesis.a" "$WORK/genesis.b"
  check "genesis: bonds installed = round(0.3 x eligible contacts)" python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
b = [st for st in s["stages"] if st["type"] == "bond"][0]
assert b["bonds_installed"] == int(0.3 * b["eligible_contacts"] + 0.5), b
assert s["specimen"]["bonds_installed"] == b["bonds_installed"]' "$WORK/genesis.a/summary.json"
  check "genesis: summary reports particles, porosity, coordination, floaters and axis stresses at target" python3 -c '
import json, sys
sp = json.load(open(sys.argv[1]))["specimen"]
assert sp["particles"] > 100 and 0.2 < sp["porosity"] < 0.7 and sp["coordination_number"] > 3, sp
assert sp["floaters_removed"] > 0
for axis, target in (("x", 2e6), ("y", 1e6), ("z", 1.5e6)):
    assert abs(sp["wall_stress_by_axis_Pa"][axis] / target - 1) < 0.005, (axis, sp)' "$WORK/genesis.a/summary.json"
  check "a stage above the quasi-static inertial number (the isotropic servo's start) is warned of, on stderr and in its report" \
    python3 -c '
import json, re, sys
err = open(sys.argv[2]).read()
assert re.search(r"warning: stage .isotropic.: inertial number [0-9.e-]+ > 0.001", err), err
st = {s["name"]: s for s in json.load(open(sys.argv[1]))["stages"]}
assert st["isotropic"]["inertial_number_max"] > 1e-3 and "not quasi-static" in st["isotropic"]["warnings"][0]
assert st["load"]["inertial_number_max"] < 1e-3 and "warnings" not in st["load"]' \
    "$WORK/genesis.a/summary.json" "$WORK/genesis.a.stderr"
  if run_ok genesis.resume "$GENESIS" --threads 2 --resume "$WORK/genesis.a/mid.ckpt"; then
    check "resume from a save stage: final checkpoint, summary and history byte-identical to the straight run" \
      same_run "$WORK/genesis.a" "$WORK/genesis.resume"
  fi
  # SIGINT during the loading stage: a checkpoint, exit 128+2, and a resume that ends identically.
  rm -rf "$WORK/genesis.int"
  OMP_WAIT_POLICY=passive "$DEMBREAK" run "$GENESIS" --threads 2 --quiet --out "$WORK/genesis.int" --set seed=5 \
    >"$WORK/genesis.int.stdout" 2>"$WORK/genesis.int.stderr" &
  pid=$!
  for _ in $(seq 600); do [[ -e "$WORK/genesis.int/mid.ckpt" ]] && break; sleep 0.02; done
  kill -INT $pid 2>/dev/null
  wait $pid
  irc=$?
  if [[ $irc -eq 130 && -s "$WORK/genesis.int/interrupted.ckpt" ]]; then
    pass "SIGINT: exit 130 with interrupted.ckpt"
    check "SIGINT: the resume hint repeats the overrides and the thread count" \
      grep -qE "continue with: dembreak run [^ ]*genesis.toml --out [^ ]*genesis.int --set seed=5 --threads 2 --resume [^ ]*interrupted.ckpt" \
      "$WORK/genesis.int.stderr"
    check "SIGINT: no complete-looking summary.json or history.csv" \
      bash -c '[[ ! -e "$1/summary.json" && ! -e "$1/history.csv" && -e "$1/history.csv.part" ]]' _ "$WORK/genesis.int"
    if run_ok genesis.int "$GENESIS" --threads 2 --resume "$WORK/genesis.int/interrupted.ckpt"; then
      check "resume after SIGINT: final checkpoint, summary and history byte-identical to the straight run" \
        same_run "$WORK/genesis.a" "$WORK/genesis.int"
    fi
  else
    fail "SIGINT during the run: exit $irc (want 130), files: $(ls "$WORK/genesis.int" | tr '\n' ' ')"
  fi
  cp "$WORK/genesis.a/mid.ckpt" "$WORK/truncated.ckpt" && truncate -s 5000 "$WORK/truncated.ckpt"
  expect_input_error resume_truncated "truncated.ckpt.*truncated" "$GENESIS" --resume "$WORK/truncated.ckpt"
  cp "$WORK/genesis.a/mid.ckpt" "$WORK/corrupt.ckpt" &&
    printf '\xff' | dd of="$WORK/corrupt.ckpt" bs=1 seek=40000 conv=notrunc status=none
  expect_input_error resume_corrupted "corrupt.ckpt.*checksum" "$GENESIS" --resume "$WORK/corrupt.ckpt"
  expect_input_error resume_foreign "not a dembreak checkpoint" "$GENESIS" --resume "$SMALL"
  expect_input_error resume_other_scenario "stages \[.*resume with the scenario that wrote it" \
    "$SMALL" --resume "$WORK/genesis.a/mid.ckpt"
  # A checkpoint an older dembreak wrote mid-stage (format 5, before contact_law was a key of the
  # resolved scenario) resumes and runs to the end at the straight run's steps. Not compared byte
  # for byte: the file holds the state of a -march=native build of one machine, and other flags
  # (the sanitizer build) or another CPU change the last bits of what follows.
  V5="$HERE/../verification/data/resume-v5.toml"
  if run_ok v5.straight "$V5" --threads 1 && run_ok v5.resume "$V5" --threads 1 \
       --resume "$HERE/../verification/data/resume-v5.ckpt"; then
    # Its history rows came with the old header (before the columns carried their units): the
    # resumed history.csv has this dembreak's header.
    check "format-5 checkpoint: resumed by this dembreak to the end, history at the straight run's steps, today's header" \
      bash -c "cmp -s <(cut -d, -f1 '$WORK/v5.straight/history.csv') <(cut -d, -f1 '$WORK/v5.resume/history.csv') &&
               cmp -s <(head -n1 '$WORK/v5.straight/history.csv') <(head -n1 '$WORK/v5.resume/history.csv') &&
               [[ -s '$WORK/v5.resume/specimen.ckpt' ]]"
  fi
  expect_input_error resume_other_settings "written under another scenario \(there .friction = 0\.0., here .friction = 0\.2" \
    "$GENESIS" --set material.friction=0.2 --resume "$WORK/genesis.a/mid.ckpt"
  # A periodic checkpoint written on a step where the servo checks its targets (step 9100 of the
  # load stage, where the straight run stops): the resumed stage checks before cycling on, and
  # reports the largest inertial number of all its cycles, as the straight run does.
  if run_ok genesis.periodic "$GENESIS" --threads 2 --set output.checkpoint_interval=700; then
    cp "$WORK/genesis.periodic/checkpoint.ckpt" "$WORK/periodic.ckpt"
    if run_ok genesis.periodic_resume "$GENESIS" --threads 2 --set output.checkpoint_interval=700 \
         --resume "$WORK/periodic.ckpt"; then
      check "resume from a periodic checkpoint on a check step: summary, history and final checkpoint byte-identical" \
        same_run "$WORK/genesis.periodic" "$WORK/genesis.periodic_resume"
    fi
  fi
  # A scenario that starts from the saved specimen.
  printf 'specimen = "%s"\n[[stages]]\ntype = "servo"\nname = "reload"\ntargets = { all = "0.5 MPa" }\nramp_cycles = 500\n' \
    "$WORK/genesis.a/mid.ckpt" >"$WORK/from_specimen.toml"
  if run_ok from_specimen "$WORK/from_specimen.toml" --threads 2; then
    check "specimen = FILE: the saved specimen is servoed to 0.5 MPa on every wall" python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert all(abs(w["stress_Pa"] / 5e5 - 1) < 0.005 for w in s["walls"].values()), s["walls"]
assert s["bonds"]["installed"] > 0' "$OUT/summary.json"
  fi
  # move_wall interrupted mid-stage: the resumed stage reports the whole stage's cycles and the
  # displacement from where the wall stood when the stage began, as the straight run does.
  printf 'specimen = "%s"\n[output]\ncheckpoint_interval = 250\nkeep_checkpoints = true\n[[stages]]\ntype = "move_wall"\nname = "push"\nwall = "zmax"\nvelocity = "0.01 m/s"\nsteps = 600\n' \
    "$WORK/genesis.a/mid.ckpt" >"$WORK/move_wall.toml"
  if run_ok move_wall "$WORK/move_wall.toml" --threads 2; then
    cp "$(ls "$OUT"/checkpoint-*-push.ckpt | head -1)" "$WORK/move_wall_mid.ckpt"
    if run_ok move_wall.resume "$WORK/move_wall.toml" --threads 2 --resume "$WORK/move_wall_mid.ckpt"; then
      check "move_wall resumed mid-stage: summary.json (its cycles and displacement) and history byte-identical" \
        same_outputs "$WORK/move_wall" "$WORK/move_wall.resume"
    fi
  fi
  # Measurement and drilling on the saved 12 × 12 × 10 mm specimen: regions and holes that do
  # not fit, analytic cases outside their range.
  on_specimen() {  # on_specimen NAME STAGE-TOML: a scenario of one stage on the saved specimen
    printf 'specimen = "%s"\n[[stages]]\n%b\n' "$WORK/genesis.a/mid.ckpt" "$2" >"$WORK/$1.toml"
  }
  on_specimen sphere_outside 'type = "measure"\nname = "m"\nregions = "spheres"\ncentres = [["6 mm", "6 mm", "5 mm"]]\nradius = "8 mm"'
  expect_input_error sphere_outside "stage 'm': measurement region outside the specimen: region 0 .*beyond wall" \
    "$WORK/sphere_outside.toml"
  on_specimen ring_outside 'type = "measure"\nname = "m"\nregions = "rings"\nradii = ["1 mm", "3 mm", "7 mm"]'
  expect_input_error ring_outside "stage 'm': measurement region outside the specimen: the outermost ring" \
    "$WORK/ring_outside.toml"
  on_specimen hole_too_large 'type = "drill"\nname = "d"\nradius = "4 mm"'
  expect_input_error hole_too_large "stage 'd': radius = 0.004 m leaves .* of rock to wall .*min_rock_diameters" \
    "$WORK/hole_too_large.toml"
  on_specimen ratio_radius_in_hole 'type = "drill"\nname = "d"\nradius = "2 mm"\nratio_radius = "1.5 mm"'
  expect_input_error ratio_radius_in_hole "$(loc ratio_radius_in_hole stages\\.d\\.ratio_radius):.*0\\.0015 m must exceed the hole radius 0\\.002 m" \
    "$WORK/ratio_radius_in_hole.toml"
  on_specimen risnes_collapse 'type = "measure"\nname = "m"\nregions = "rings"\nradii = ["2 mm", "4 mm"]\nrisnes = { inner_radius = "2 mm", outer_radius = "5 mm", outer_stress = "2000 MPa" }'
  expect_input_error risnes_collapse "$(loc risnes_collapse stages\\.m\\.risnes\\.outer_stress):.*collapse load" \
    "$WORK/risnes_collapse.toml"
  on_specimen kirsch_in_hole 'type = "measure"\nname = "m"\ninner_radius = "1 mm"\nouter_radius = "3 mm"\nkirsch = { sigma_H = "40 MPa", sigma_h = "20 MPa", sigma_v = "30 MPa", hole_radius = "2 mm" }'
  expect_input_error kirsch_in_hole "$(loc kirsch_in_hole stages\\.m\\.inner_radius):.*inside the hole" \
    "$WORK/kirsch_in_hole.toml"
  # properties_from: the analytic material of a triaxial run's summary.json (MaterialProperties.h)
  printf '{"triaxial": {"cohesion_Pa": 2e6, "friction_angle_deg": 40.0, "peaks": [{"sigma3_Pa": 0.0, "poisson": 6.0}]}}\n' \
    >"$WORK/unconfined_only.json"
  printf '{"stages": []}\n' >"$WORK/no_triaxial.json"
  risnes_from='type = "measure"\nname = "m"\nregions = "rings"\nradii = ["2 mm", "4 mm"]\nrisnes = { inner_radius = "2 mm", outer_radius = "5 mm", outer_stress = "5 MPa"'
  on_specimen risnes_from_and_value "$risnes_from, cohesion = \"4 MPa\", properties_from = \"$WORK/no_triaxial.json\" }"
  expect_input_error risnes_from_and_value "$(loc risnes_from_and_value stages\\.m\\.risnes\\.cohesion):.*either this value or properties_from" \
    "$WORK/risnes_from_and_value.toml"
  on_specimen risnes_from_missing "$risnes_from, properties_from = \"$WORK/nothing.json\" }"
  expect_input_error risnes_from_missing "$(loc risnes_from_missing stages\\.m\\.risnes\\.properties_from):.*nothing\\.json': no such file" \
    "$WORK/risnes_from_missing.toml"
  on_specimen risnes_from_no_triaxial "$risnes_from, properties_from = \"$WORK/no_triaxial.json\" }"
  expect_input_error risnes_from_no_triaxial "$(loc risnes_from_no_triaxial stages\\.m\\.risnes\\.properties_from):.*no triaxial block" \
    "$WORK/risnes_from_no_triaxial.toml"
  on_specimen risnes_from_unconfined "$risnes_from, properties_from = \"$WORK/unconfined_only.json\" }"
  expect_input_error risnes_from_unconfined "$(loc risnes_from_unconfined stages\\.m\\.risnes\\.properties_from):.*no confined test" \
    "$WORK/risnes_from_unconfined.toml"
  on_specimen fit_range_alone "$risnes_from, fit_sigma3_max = \"10 MPa\" }"
  expect_input_error fit_range_alone "$(loc fit_range_alone stages\\.m\\.risnes\\.fit_sigma3_max):.*only with properties_from" \
    "$WORK/fit_range_alone.toml"
  on_specimen poisson_source_alone "$risnes_from, poisson_source = \"bulk\" }"
  expect_input_error poisson_source_alone "$(loc poisson_source_alone stages\\.m\\.risnes\\.poisson_source):.*only with properties_from" \
    "$WORK/poisson_source_alone.toml"
  on_specimen kirsch_fit_range 'type = "measure"\nname = "m"\ninner_radius = "3 mm"\nouter_radius = "4 mm"\nkirsch = { sigma_H = "40 MPa", sigma_h = "20 MPa", sigma_v = "30 MPa", hole_radius = "2 mm", properties_from = "'"$WORK/unconfined_only.json"'", fit_sigma3_max = "10 MPa" }'
  expect_input_error kirsch_fit_range "$(loc kirsch_fit_range stages\\.m\\.kirsch\\.fit_sigma3_max):.*risnes table only" \
    "$WORK/kirsch_fit_range.toml"
  printf '[material]\ncontact_modulus = 1e9\n' >>"$WORK/from_specimen.toml"
  expect_input_error specimen_with_material "from_specimen\.toml:[0-9]+:[0-9]+: material: comes from the specimen" \
    "$WORK/from_specimen.toml"
fi
expect_input_error servo_tensile_target "$(loc servo_tensile_target stages\\.0\\.targets\\.x):.*tensile" "$BAD/servo_tensile_target.toml"
expect_input_error servo_unknown_wall "$(loc servo_unknown_wall stages\\.0\\.targets\\.top):.*unknown wall 'top'" "$BAD/servo_unknown_wall.toml"
expect_input_error walls_crossed "$(loc walls_crossed walls):.*'low' and 'high'.*overlap" "$BAD/walls_crossed.toml"
# The triaxial stage's keys.
expect_input_error triaxial_negative_confining "$(loc triaxial_negative_confining stages\\.0\\.confining_stresses):.*-5 MPa is tensile" "$BAD/triaxial_negative_confining.toml"
expect_input_error triaxial_repeated_confining "$(loc triaxial_repeated_confining stages\\.0\\.confining_stresses):.*repeats" "$BAD/triaxial_repeated_confining.toml"
expect_input_error triaxial_zero_rate "$(loc triaxial_zero_rate stages\\.0\\.strain_rate):.*out of range.*> 0" "$BAD/triaxial_zero_rate.toml"
expect_input_error triaxial_bad_drop "$(loc triaxial_bad_drop stages\\.0\\.post_peak_drop):.*1\\.5.*out of range" "$BAD/triaxial_bad_drop.toml"
expect_input_error triaxial_unknown_key "$(loc triaxial_unknown_key stages\\.0\\.confinement): unknown key" "$BAD/triaxial_unknown_key.toml"
expect_input_error triaxial_no_walls "stages\\.0\\.axis: a triaxial test needs exactly one planar wall" "$BAD/triaxial_no_walls.toml"
# The place and prescribe stages: the key, or the ball (index, key or file line, position) and
# what it meets; before the run when the scenario alone decides it (the first stage places into the
# model as the scenario gives it), else when the stage runs.
expect_input_error place_negative_radius "$(loc place_negative_radius stages\\.pair\\.balls\\.1\\.radius): .*out of range" "$BAD/place_negative_radius.toml"
expect_input_error place_overlap "place_overlap\\.toml: stages\\.pair: stage 'pair': ball 1 \\(stages\\.pair\\.balls\\.1\\) at \\(0\\.0055, 0\\.005, 0\\.005\\) m, radius 0\\.001 m, overlaps ball 0 of this stage" "$BAD/place_overlap.toml"
expect_input_error place_outside_wall "place_outside_wall\\.toml: stages\\.ball: stage 'ball': ball 0 .* overlaps wall 'zmax' by 0\\.0005 m" "$BAD/place_outside_wall.toml"
expect_input_error place_into_pack "stage 'extra': ball 0 \\(stages\\.extra\\.balls\\.0\\) at \\(0\\.005, 0\\.005, 0\\.005\\) m, radius 0\\.002 m, overlaps ball id [0-9]+" "$BAD/place_into_pack.toml"
expect_input_error place_file_missing "$(loc place_file stages\\.from-file\\.file): ball file '[^']*/no-such-balls\\.csv': cannot open it" "$BAD/place_file.toml"
printf 'x,y,z,radius\n0.005,0.005,0.005,-0.001\n' >"$WORK/negative_radius.csv"
expect_input_error place_file_negative_radius "stages\\.from-file\\.file: ball file '.*negative_radius\\.csv':2: radius -0\\.001 m must be positive" \
  "$BAD/place_file.toml" --set "stages.0.file=$WORK/negative_radius.csv"
expect_input_error prescribe_unknown_id "stage 'hold': ids: ball id 5 does not exist \\(the model holds 2 balls, ids up to 1\\)" "$BAD/prescribe_unknown_id.toml"
expect_input_error prescribe_two_selections "$(loc prescribe_two_selections stages\\.hold\\.id_range): select the balls by exactly one of" "$BAD/prescribe_two_selections.toml"

# ---------------------------------------------------------------- analytic solutions -------
# analytic ARGS...: dembreak analytic ARGS; sets RC, AOUT (stdout file), AERR (stderr file).
AOUT="$WORK/analytic.stdout" AERR="$WORK/analytic.stderr"
analytic() { timeout "$RUN_TIMEOUT" "$DEMBREAK" analytic "$@" >"$AOUT" 2>"$AERR"; RC=$?; }
KIRSCH=(kirsch --sigma-H "40 MPa" --sigma-h "20 MPa" --sigma-v 30e6 --nu 0.2)
RISNES=(risnes --inner-radius "8 mm" --outer-radius 0.08 --cohesion "4.3 MPa" --friction-angle 46.5 --nu 0.2
        --outer-stress "50 MPa")
analytic "${KIRSCH[@]}"
check "analytic kirsch: exit 0, exact header, 37 rows (0..180 deg every 5) at the wall" \
  bash -c '[[ $1 -eq 0 && "$(head -n1 "$2")" == "theta_deg,r_over_a,srr_MPa,stt_MPa,srt_MPa,szz_MPa" && $(wc -l <"$2") -eq 38 ]]' _ "$RC" "$AOUT"
check "analytic kirsch: values with units or in plausible SI give no warning" bash -c '[[ ! -s $1 ]]' _ "$AERR"
analytic kirsch --sigma-H 50 --sigma-h "20 MPa" --sigma-v 30e6 --nu 0.2
check "analytic kirsch: a bare --sigma-H 50 (50 Pa) runs and warns: did you mean \"50 MPa\"" \
  bash -c '[[ $1 -eq 0 && $(grep -c "^dembreak: warning: --sigma-H: 50 (50 Pa) is outside the plausible range \[0.001, 1000\] MPa; did you mean \"50 MPa\"?$" "$2") -eq 1 && $(wc -l <"$2") -eq 1 ]]' _ "$RC" "$AERR"
analytic risnes --inner-radius 0.008 --outer-radius 0.08 --cohesion "4.3 MPa" --friction-angle 30 --nu 0.2 --outer-stress 5
check "analytic risnes: a bare --outer-stress 5 (5 Pa) runs and warns: did you mean \"5 MPa\"" \
  bash -c '[[ $1 -eq 0 && $(grep -c "^dembreak: warning: --outer-stress: 5 (5 Pa) .*did you mean \"5 MPa\"?$" "$2") -eq 1 && $(wc -l <"$2") -eq 1 ]]' _ "$RC" "$AERR"
analytic "${KIRSCH[@]}"
# docs/model.md §8a: σ_θθ(90°) = 3σH − σh = 100 MPa, σ_zz = 38 MPa; σ_θθ(0°) = 20, σ_zz = 22.
check "analytic kirsch: wall rows at 0 and 90 deg are the docs/model.md worked example" \
  bash -c 'grep -qx "0,1,0.000000,20.000000,0.000000,22.000000" "$1" &&
           grep -qx "90,1,0.000000,100.000000,0.000000,38.000000" "$1"' _ "$AOUT"
analytic "${KIRSCH[@]}" --r-over-a 1.5,2 --theta-step 30
cp "$AOUT" "$WORK/kirsch_list.csv"
analytic "${KIRSCH[@]}" --r-over-a 1.5 --r-over-a 2 --theta-step 30
check "analytic kirsch: --r-over-a as a comma list equals the repeated option; 2 x 7 rows" \
  bash -c '[[ $1 -eq 0 ]] && cmp -s "$2" "$3" && [[ $(wc -l <"$2") -eq 15 ]]' _ "$RC" "$AOUT" "$WORK/kirsch_list.csv"
# analytical.py kirsch_field(40, 20, 30, 0.2, 1, 1.5, 30°) = (15.7407, 35.3704, −11.2263, 28.2222).
check "analytic kirsch: r/a = 1.5, theta = 30 deg matches analytical.py (tensor sign of srt)" \
  grep -qx "30,1.5,15.740741,35.370370,-11.226255,28.222222" "$AOUT"
analytic "${RISNES[@]}" --plastic-radius
check "analytic risnes --plastic-radius: R_c = 10.239570 mm (analytical.py 10.240)" \
  bash -c '[[ $1 -eq 0 && "$(cat "$2")" == "10.239570" ]]' _ "$RC" "$AOUT"
analytic "${RISNES[@]}" --points 100
check "analytic risnes: exact header, 100 rows from 8 to 80 mm, sr(R_i) = 0 and sr(R_o) = 50 MPa" \
  bash -c '[[ $1 -eq 0 && "$(head -n1 "$2")" == "r_mm,sr_MPa,st_MPa,sz_MPa" && $(wc -l <"$2") -eq 101 ]] &&
           sed -n 2p "$2" | grep -qx "8.000000,0.000000,21.556070,4.311214" &&
           tail -n1 "$2" | grep -q "^80.000000,50.000000,"' _ "$RC" "$AOUT"
check "analytic kirsch and risnes: every column has a unit suffix or is dimensionless (checks.py)" \
  python3 -c 'import csv, sys
sys.path.insert(0, sys.argv[1])
from checks import unitless_columns
bad = [(f, unitless_columns(next(csv.reader(open(f))))) for f in sys.argv[2:]]
sys.exit(1 if any(b for _, b in bad) else 0)' "$HERE" "$WORK/kirsch_list.csv" "$AOUT"
# expect_analytic_error NAME PATTERN ARGS...: exit code exactly 2, stderr matching PATTERN.
expect_analytic_error() {
  local name=$1 pattern=$2; shift 2
  analytic "$@"
  if [[ $RC -eq 2 ]] && grep -Eq -- "$pattern" "$AERR"; then
    pass "analytic bad input '$name': exit 2, message matches /$pattern/"
  else
    fail "analytic bad input '$name': exit $RC (want 2), stderr: $(head -c 400 "$AERR")"
  fi
}
expect_analytic_error nu_too_large "--nu '0.7'.*\(-1, 0\.5\)" kirsch --sigma-H 40e6 --sigma-h 20e6 --sigma-v 30e6 --nu 0.7
expect_analytic_error stress_unit "--sigma-h '20 mm'.*stress" kirsch --sigma-H 40e6 --sigma-h "20 mm" --sigma-v 30e6 --nu 0.2
expect_analytic_error r_inside_hole "--r-over-a '0.5'" "${KIRSCH[@]}" --r-over-a 2,0.5
expect_analytic_error outer_not_above_inner "--outer-radius '5 mm'.*--inner-radius" \
  risnes --inner-radius "8 mm" --outer-radius "5 mm" --cohesion 4.3e6 --friction-angle 46.5 --nu 0.2 --outer-stress 5e7
expect_analytic_error negative_radius "--inner-radius '-8 mm'" \
  risnes --inner-radius "-8 mm" --outer-radius "80 mm" --cohesion 4.3e6 --friction-angle 46.5 --nu 0.2 --outer-stress 5e7
expect_analytic_error friction_angle "--friction-angle '95'.*\(0, 90\)" \
  risnes --inner-radius "8 mm" --outer-radius "80 mm" --cohesion 4.3e6 --friction-angle 95 --nu 0.2 --outer-stress 5e7

# ---------------------------------------------------------------- absurd magnitudes ---------------
# Finite values the engine's arithmetic cannot hold (they made the state inf or NaN) are refused
# before the run, naming the key and the value; a state that still diverges stops with exit 3
# (tests/unit/test_state_check.cpp).
expect_input_error gravity_1e308 "integration\.gravity: value 1e\+308 .*outside the magnitudes the engine holds" \
  "$SMALL" --set "integration.gravity=[1e308, 0, 0]"
expect_input_error density_1e-300 "material\.density: value 1e-300 .*outside the magnitudes" \
  "$SMALL" --set "material.density=1e-300"
expect_input_error modulus_1e300 "material\.contact_modulus: value 1e\+300 .*outside the magnitudes" \
  "$SMALL" --set "material.contact_modulus=1e300"
expect_input_error radius_1e-300 "stages\.pack\.radius_min: value 1e-300 .*outside the magnitudes" \
  "$SMALL" --set "stages.0.radius_min=1e-300"
expect_input_error timestep_1e-300 "integration\.timestep: value 1e-300 .*outside the magnitudes" \
  "$SMALL" --set "integration.timestep=1e-300"

# ---------------------------------------------------------------- validate, --version, names ---
QUICK_BREAKOUT="$HERE/../../examples/quick-breakout.toml"
validate() {  # validate NAME ARGS...: dembreak validate ARGS; sets RC, VOUT, VERR
  VOUT="$WORK/validate.$1.stdout" VERR="$WORK/validate.$1.stderr"; shift
  SECONDS_BEFORE=$SECONDS
  timeout 20 "$DEMBREAK" validate "$@" >"$VOUT" 2>"$VERR"; RC=$?
  VSECONDS=$((SECONDS - SECONDS_BEFORE))
}
validate ok "$QUICK_BREAKOUT"
check "validate accepts the quick breakout and lists its stages by name" \
  bash -c '[[ $0 -eq 0 ]] && grep -q "valid; 20 stages: generate, expand" "$1"' "$RC" "$VOUT"
validate hole "$QUICK_BREAKOUT" --set "stages.drill.radius=2.5 cm" --set "stages.drill.ratio_radius=3 cm"
check "validate refuses a hole that leaves too little rock, naming the stage, within 2 s (exit $RC, ${VSECONDS} s)" \
  bash -c '[[ $0 -eq 2 && $2 -le 2 ]] && grep -q "stages.drill: stage .drill.: radius = 0.025 m leaves" "$1"' "$RC" "$VERR" "$VSECONDS"
validate byname "$QUICK_BREAKOUT" --set "stages.far-field.targets.x=60 MPa" --set "stages.breakout.threshold=0.01"
check "--set addresses stages by name" bash -c '[[ $0 -eq 0 ]]' "$RC"
validate badname "$QUICK_BREAKOUT" --set "stages.far-feild.targets.x=60 MPa"
check "--set with an unknown stage name lists the names (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "nor the name of an element (names: generate, expand" "$1"' "$RC" "$VERR"
# Plausible ranges (src/io/ParameterTable.h): the quick breakout draws no warning; a bare number
# for a stress is Pa, runs, and is warned of with the unit it fits in.
validate quiet "$QUICK_BREAKOUT"
check "validate prints no input warning for the quick breakout" bash -c '[[ $0 -eq 0 && ! -s "$1" ]]' "$RC" "$VERR"
validate plausible "$QUICK_BREAKOUT" --set "stages.far-field.targets.x=50"
check "validate warns of targets.x = 50 (50 Pa) with the unit meant, and accepts it (exit $RC)" \
  bash -c '[[ $0 -eq 0 ]] && grep -q "valid; 20 stages" "$2" &&
           grep -Eq "^dembreak: warning: .*stages\.far-field\.targets\.x: 50 \(50 Pa\) is outside the plausible range \[0\.001, 1000\] MPa; did you mean \"50 MPa\"\?$" "$1" &&
           [[ $(wc -l < "$1") -eq 1 ]]' "$RC" "$VERR" "$VOUT"
# A run lists its input warnings in summary.json (a sweep reads them there), and prints them once.
if run_ok warned "$SCEN/small.toml" --set "material.friction=3"; then
  check "a run with a value outside its plausible range lists it in summary.json's input_warnings" \
    python3 -c 'import json, sys
w = json.load(open(sys.argv[1] + "/summary.json"))["input_warnings"]
assert len(w) == 1 and w[0].endswith("small.toml (command line or default): material.friction: 3 (3) is outside the plausible range [0, 2]"), w
assert open(sys.argv[2]).read().count("is outside the plausible range") == 1' "$OUT" "$ERR"
fi
validate hard "$QUICK_BREAKOUT" --set "stages.breakout.threshold=-0.01"
check "a value outside the hard range of its description is refused with the key and value (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "stages\.breakout\.threshold: value -0.01 is out of range: allowed > 0" "$1"' "$RC" "$VERR"
# Outputs stay inside --out and never overwrite the run's own files.
for bad in "stages.drilled.file=../x.ckpt" "stages.drilled.file=/tmp/x.ckpt" "stages.final.directory=../vtk" \
           "stages.fig6.output=../x.png" "stages.drilled.file=summary.json" "stages.breakout.report_file=sub/../../x.json" \
           "output.vtk_directory=../vtk" "output.vtk_collection=/tmp/series.pvd" "stages.drilled.file=." \
           "stages.fig6.input=../breakout.json" "stages.fig6.input=" "stages.fig6.input= breakout.json" \
           "stages.drilled.file=cracks.csv" "stages.drilled.file=checkpoint-0000040000-drill.ckpt"; do
  validate escape "$QUICK_BREAKOUT" --set "$bad"
  check "an output name, or a figure's input, that leaves --out, takes a run file or is blank is refused: --set $bad (exit $RC)" \
    bash -c '[[ $0 -eq 2 ]] && grep -Eq "(absolute path|leaves the run|a file the run writes itself|folder itself|must not be empty|starts or ends with a blank)" "$1"' "$RC" "$VERR"
done
validate inside "$QUICK_BREAKOUT" --set "stages.drilled.file=states/drilled.ckpt"
check "an output name in a sub-folder of --out is accepted (exit $RC)" bash -c '[[ $0 -eq 0 ]]' "$RC"
run threads.absurd "$SMALL" --threads 100000
check "--threads 100000 is refused with exit 2 naming the machine's limit (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "hardware threads; use at most" "$1"' "$RC" "$ERR"
# A new run into a folder that holds an earlier run's outputs is refused without --overwrite.
RUN_OVERWRITE="" run again.first "$SMALL" --threads 1
RUN_OVERWRITE="" run again.first "$SMALL" --threads 1
check "a second run into the same --out without --overwrite is refused with exit 2 (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "holds the outputs of an earlier run (summary.json" "$1"' "$RC" "$ERR"
printf 'stale' >"$OUT/checkpoint-0099999999-settle.ckpt"
printf 'stale' >"$OUT/interrupted.ckpt"
printf 'kept' >"$OUT/notes.txt"
run again.first "$SMALL" --threads 1
check "with --overwrite it runs (exit $RC)" bash -c '[[ $0 -eq 0 && -s "$1/summary.json" ]]' "$RC" "$OUT"
check "--overwrite removes the earlier run's checkpoints (a numbered one past this run's end, interrupted.ckpt) and keeps other files" \
  bash -c '[[ ! -e "$0/checkpoint-0099999999-settle.ckpt" && ! -e "$0/interrupted.ckpt" && -s "$0/notes.txt" ]]' "$OUT"
# Sizes that would take the host's memory are refused before any allocation (under a 2 GB
# address-space limit, so a regression allocates and fails instead of passing; not in a sanitizer
# build, whose shadow memory reserves far more address space).
limit_memory() { [[ -n "${DEMBREAK_SANITIZE:-}" ]] || ulimit -v 2000000; }
(limit_memory; timeout 20 "$DEMBREAK" run "$SMALL" --out "$WORK/huge" --quiet --threads 1 \
   --set 'domain.hi=["10 m", "10 m", "10 m"]' --set stages.0.radius_min=1e-6 --set stages.0.radius_max=1e-6 \
   >/dev/null 2>"$WORK/huge.stderr"); RC=$?
check "a pack of ~1e20 balls is refused naming the estimate and max_particles (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "target_porosity: this pack would create about 1.43e+20 balls.*max_particles" "$1"' \
  "$RC" "$WORK/huge.stderr"
(limit_memory; timeout 20 "$DEMBREAK" run "$SMALL" --out "$WORK/lattice" --quiet --threads 1 \
   --set crushing.lattice_spacing=1e-9 >/dev/null 2>"$WORK/lattice.stderr"); RC=$?
check "a crushing lattice of 1e-9 m is refused naming the bound (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "crushing.lattice_spacing: 1e-09 m would sample" "$1"' "$RC" "$WORK/lattice.stderr"
# SIGTERM during a long pack (about 450,000 insertions): exit 143 with interrupted.ckpt, and the
# resume repeats the insertion to the same packing as the straight run.
cat >"$WORK/pack_only.toml" <<'EOF_PACK'
seed = 9
[domain]
hi = ["8 cm", "8 cm", "4 cm"]
[material]
contact_modulus = "7 GPa"
[[stages]]
type = "pack"
name = "generate"
radius_min = "0.3 mm"
radius_max = "0.5 mm"
radius_scale = 0.5
target_porosity = 0.5
[[stages]]
type = "save"
name = "packed"
file = "packed.ckpt"
EOF_PACK
if run_ok pack.straight "$WORK/pack_only.toml" --threads 1; then
  rm -rf "$WORK/pack.term"
  "$DEMBREAK" run "$WORK/pack_only.toml" --out "$WORK/pack.term" --quiet --threads 1 >/dev/null 2>"$WORK/pack.term.stderr" &
  pid=$!
  sleep 0.5
  kill -TERM $pid 2>/dev/null
  wait $pid; RC=$?
  check "SIGTERM during pack: exit 143 with interrupted.ckpt (exit $RC)" \
    bash -c '[[ $0 -eq 143 && -s "$1/interrupted.ckpt" && ! -e "$1/summary.json" ]]' "$RC" "$WORK/pack.term"
  RUN_OVERWRITE="" run pack.term "$WORK/pack_only.toml" --threads 1 --resume "$WORK/pack.term/interrupted.ckpt"
  check "resume after SIGTERM during pack: summary and saved packing byte-identical to the straight run (exit $RC)" \
    bash -c '[[ $0 -eq 0 ]] && cmp -s "$1/summary.json" "$2/summary.json" && cmp -s "$1/packed.ckpt" "$2/packed.ckpt"' \
    "$RC" "$WORK/pack.straight" "$WORK/pack.term"
fi
# A binary file given as a size distribution: refused, quoting its first line without raw bytes.
head -c 3000 "$DEMBREAK" >"$WORK/binary_psd.csv"
printf 'seed = 1\n[domain]\nhi = ["1 cm", "1 cm", "1 cm"]\n[material]\ncontact_modulus = "7 GPa"\n[[stages]]\ntype = "pack"\nname = "p"\ntarget_porosity = 0.5\nsize_distribution = { file = "%s" }\n' \
  "$WORK/binary_psd.csv" >"$WORK/binary_psd.toml"
"$DEMBREAK" validate "$WORK/binary_psd.toml" >/dev/null 2>"$WORK/binary_psd.stderr"; RC=$?
check "a binary size-distribution file is refused with exit 2, its first line quoted as printable text (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "header .?ELF" "$1" && ! LC_ALL=C grep -q "[^[:print:][:space:]…]" <(LC_ALL=C tr -d "\200-\377" <"$1")' \
  "$RC" "$WORK/binary_psd.stderr"
# Filesystem problems a user causes: exit 2 with the path, never an internal error.
touch "$WORK/a_file"
mkdir -p "$WORK/a_folder"
printf 'specimen = "%s"\n[[stages]]\ntype = "cycle"\nname = "c"\nsteps = 10\n' "$WORK/a_folder" >"$WORK/folder_specimen.toml"
for case in "out_is_file|is a file, not a folder|$SMALL --out $WORK/a_file" \
            "out_below_file|'$WORK/a_file' is a file, not a folder|$SMALL --out $WORK/a_file/sub" \
            "out_empty|an output folder is needed|$SMALL --out ''" \
            "resume_folder|checkpoint '$WORK/a_folder': is a folder|$SMALL --out $WORK/fs.resume --resume $WORK/a_folder" \
            "specimen_folder|specimen: checkpoint '$WORK/a_folder': is a folder|$WORK/folder_specimen.toml --out $WORK/fs.specimen"; do
  IFS='|' read -r name pattern args <<<"$case"
  eval "timeout 20 \"\$DEMBREAK\" run $args --quiet --threads 1" >/dev/null 2>"$WORK/fs.$name.stderr"; RC=$?
  check "filesystem: $name exits 2 naming the path (exit $RC)" \
    bash -c '[[ $0 -eq 2 ]] && grep -qF -- "$2" "$1" && ! grep -q "internal error" "$1"' "$RC" "$WORK/fs.$name.stderr" "$pattern"
done
# A full disk: the genesis into a 300 kB tmpfs mounted in a private mount namespace (as root, or
# through a user namespace): exit 2 naming the file whose write failed, no temporary file left,
# no summary. Where neither can mount (a container without the privilege), the case is reported
# as not run.
if unshare -rm true 2>/dev/null; then
  unshare -rm bash -c 'mkdir -p "$1/full" && mount -t tmpfs -o size=300k tmpfs "$1/full" &&
    timeout 60 "$2" run "$3" --out "$1/full/run" --quiet --threads 1 >/dev/null 2>"$1/full.stderr"; rc=$?
    ls -A "$1/full/run" >"$1/full.files" 2>/dev/null; exit $rc' _ "$WORK" "$DEMBREAK" "$GENESIS"; RC=$?
  check "full disk: exit 2 naming the file being written, no temporary file or summary left (exit $RC)" \
    bash -c '[[ $0 -eq 2 ]] && grep -q "No space left on device" "$1" && grep -qF "$3/full/run/" "$1" &&
             ! grep -q "internal error" "$1" && ! grep -q "\.tmp$" "$2" && ! grep -qx "summary.json" "$2"' \
    "$RC" "$WORK/full.stderr" "$WORK/full.files" "$WORK"
else
  echo "NOT RUN: full disk (this machine cannot mount a private tmpfs)"
fi
# Bad sweep files (docs/user-guide.md, "Sweeps"): exit 2, the key named at its position, nothing run.
expect_sweep_error() {  # NAME PATTERN: scenarios/bad/NAME.toml
  local name=$1 pattern=$2
  timeout 20 "$DEMBREAK" sweep "$BAD/$name.toml" --out "$WORK/$name" --quiet >/dev/null 2>"$WORK/$name.stderr"; RC=$?
  if [[ $RC -eq 2 ]] && grep -Eq -- "$pattern" "$WORK/$name.stderr" && [[ ! -e "$WORK/$name" ]]; then
    pass "bad sweep '$name': exit 2, message matches /$pattern/, nothing run"
  else
    fail "bad sweep '$name': exit $RC (want 2), stderr: $(head -c 400 "$WORK/$name.stderr")"
  fi
}
expect_sweep_error sweep_unknown_key "$(loc sweep_unknown_key parameters\\.0\\.unti): unknown key; did you mean 'unit'\\?"
expect_sweep_error sweep_missing_base "$(loc sweep_missing_base base): no scenario file '[^']*/no-such-scenario\\.toml'"
expect_sweep_error sweep_empty_grid "$(loc sweep_empty_grid grid\\.sigmaH): an empty list"
# The production bench runs the base case's mix: bonds, servo walls, grains crushing in the window.
timeout 120 "$DEMBREAK" bench --production --particles 2000 --steps 100 --warmup 50 --threads 1 --json \
  >"$WORK/bench.json" 2>"$WORK/bench.stderr"; RC=$?
check "bench --production: exit 0, about 30 % of the contacts bonded and 1–5 % of the grains crushed (exit $RC)" \
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); n=r["particles"]
assert r["benchmark"] == "production" and r["bonded_fraction"] == 0.3 and r["bonds_intact"] > 0.2 * r["contacts"], r
assert 0.01 * n <= r["crushed"] <= 0.05 * n, r["crushed"]' "$WORK/bench.json"
# --dense-packing: the first run builds the packing and writes it, the second reads it and runs the
# same model (the same end state, to the last bit of its kinetic energy); another N is refused.
for k in 1 2; do
  timeout 120 "$DEMBREAK" bench --production --particles 2000 --steps 100 --warmup 50 --threads 1 --json \
    --dense-packing "$WORK/dense-2000.ckpt" >"$WORK/bench-dense-$k.json" 2>"$WORK/bench-dense-$k.stderr"
done
check "bench --dense-packing: written once, then read; both runs equal to the one without it" \
  python3 -c 'import json,sys; a, b, c = (json.load(open(f)) for f in sys.argv[1:4])
assert not a["dense_packing_read"] and b["dense_packing_read"], (a, b)
for k in ("kinetic_energy_J", "contacts", "crushed", "bonds_intact", "timestep_s", "candidate_pairs",
          "neighbor_rebuilds"):
    assert a[k] == b[k] == c[k], (k, a[k], b[k], c[k])' \
  "$WORK/bench-dense-1.json" "$WORK/bench-dense-2.json" "$WORK/bench.json"
timeout 60 "$DEMBREAK" bench --particles 2001 --steps 10 --threads 1 --dense-packing "$WORK/dense-2000.ckpt" \
  >/dev/null 2>"$WORK/bench-dense-other.stderr"; RC=$?
check "bench --dense-packing of another N: exit 2, the file's and the asked packing named (exit $RC)" \
  bash -c '[[ $0 -eq 2 ]] && grep -q "holds the packing of particles = 2000, seed = 1, not that of particles = 2001, seed = 1" "$1"' \
  "$RC" "$WORK/bench-dense-other.stderr"
# The peers' packing (bench/peers/): a jammed periodic cell at solid fraction 0.661, written as the
# text format --packing reads and a LAMMPS data file of the same values, then benched.
timeout 120 "$DEMBREAK" bench --write-packing "$WORK/peers.txt" --particles 1500 --seed 4 --threads 1 --json \
  >"$WORK/peers.json" 2>"$WORK/peers.stderr"; RC=$?
check "bench --write-packing: exit 0, solid fraction 0.661, jammed (Z 4.5–6.5), three files of the same values (exit $RC)" \
  python3 -c 'import json,sys; w=json.load(open(sys.argv[1])); p=sys.argv[2]
assert abs(w["solid_fraction"] - 0.661) < 1e-3 and 4.5 < w["contacts_per_particle"] < 6.5, w
assert w["mean_stress_Pa"] > 0, w
text = [l.split() for l in open(p) if not l.startswith("#")]
atoms = open(p + ".lammps").read().split("Atoms # sphere")[1].split()
atoms = [atoms[k:k + 7] for k in range(0, len(atoms), 7)]
assert len(text) == len(atoms) == w["particles"] == 1500, (len(text), len(atoms))
for t, a in zip(text, atoms):
    assert a[4:7] == t[0:3] and float(a[2]) == 2 * float(t[3]), (t, a)
pairs = [l.split() for l in open(p + ".contacts")]
assert len(pairs) == w["overlapping_pairs"] and all(int(i) < int(j) < 1500 for i, j in pairs)' \
  "$WORK/peers.json" "$WORK/peers.txt"
timeout 60 "$DEMBREAK" bench --packing "$WORK/peers.txt" --steps 20 --warmup 10 --threads 1 --json \
  >"$WORK/peers-bench.json" 2>"$WORK/peers-bench.stderr"; RC=$?
check "bench --packing reads the written packing: exit 0, 1500 balls, Z within 5 % of the written one (exit $RC)" \
  python3 -c 'import json,sys; w=json.load(open(sys.argv[1])); r=json.load(open(sys.argv[2]))
assert r["particles"] == 1500 and abs(r["contacts_per_particle"] / w["contacts_per_particle"] - 1) < 0.05, (w, r)' \
  "$WORK/peers.json" "$WORK/peers-bench.json"
# Provenance: the resolved scenario's SHA-256 as sha256sum gives it, and the readings in force.
run_ok provenance "$SMALL" --threads 1 &&
check "summary.json provenance: scenario_sha256 equals sha256sum of scenario.resolved.toml; interpretation recorded" \
  python3 -c 'import hashlib,json,sys; d=sys.argv[1]; s=json.load(open(d + "/summary.json"))["provenance"]
assert s["scenario_sha256"] == hashlib.sha256(open(d + "/scenario.resolved.toml", "rb").read()).hexdigest(), s
i = s["interpretation"]
assert i["contact_law"] == "linear" and i["stiffness_convention"] == "pfc4" and i["crushing"]["recovery"], i' \
  "$WORK/provenance"
"$DEMBREAK" --version >"$WORK/version.txt" 2>&1; RC=$?
check "--version prints the version and the git revision (exit $RC)" \
  bash -c '[[ $0 -eq 0 ]] && grep -Eq "^dembreak [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{12}|^dembreak [0-9]+\.[0-9]+\.[0-9]+ \(git unknown" "$1"' "$RC" "$WORK/version.txt"

note=""
[[ $skipped -gt 0 ]] && note=", $skipped skipped (known bugs in src/, see the SKIP lines)"
echo "runtime $((SECONDS - start)) s$note"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
