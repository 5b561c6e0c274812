#!/usr/bin/env bash
# deltactl as a careless user drives it: every user error ends in exit 2 or 4 with a message
# naming the flag, field or file, within a bounded time; output folders are written safely
# (no overwrite without --force, said before planning; never through a symlink; an older plan's
# report/ does not survive a new plan).
#   deltactl_safety_test.sh DELTACTL PAPER_YAML
set -uo pipefail
ctl="$1"
paper="$2"
tmp="$(mktemp -d /tmp/delta-safety.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect EXIT REGEX -- ARGS...: runs deltactl (at most 30 s), checks exit code and output.
expect() {
  local want="$1" regex="$2"
  shift 3
  local out rc
  out="$(timeout 30 "$ctl" "$@" 2>&1)"
  rc=$?
  if [[ $rc -ne $want ]]; then
    fail "deltactl $* -> exit $rc, expected $want: $out"
  elif ! [[ "$out" =~ $regex ]]; then
    fail "deltactl $* -> output does not match '$regex': $out"
  else
    echo "ok: deltactl $* -> $rc"
  fi
}

# -- files (finding 5) --------------------------------------------------------------------------
expect 0 '"status":"ok"' -- plan --local --config "$paper" --algorithm none --out "$tmp/plan" --json
mkdir -p "$tmp/plan/report" && echo old > "$tmp/plan/report/old.md"
cp "$tmp/plan/plan.yaml" "$tmp/plan.yaml.before"
# An existing plan is refused before planning (a long search would otherwise run first).
expect 4 'plan\.yaml.* exists; add --force' -- plan --local --config "$paper" --iterations 100000 \
  --out "$tmp/plan" --json
cmp -s "$tmp/plan/plan.yaml" "$tmp/plan.yaml.before" || fail "a refused plan changed plan.yaml"
# A folder holding anything but a plan's entries is never replaced, even with --force.
echo mine > "$tmp/plan/notes.txt"
expect 4 "notes\.txt' is not part of" -- plan --local --config "$paper" --algorithm none \
  --out "$tmp/plan" --force --json
[[ "$(cat "$tmp/plan/notes.txt" 2>/dev/null)" == mine ]] || fail "a refused plan touched notes.txt"
rm "$tmp/plan/notes.txt"
# --force replaces the folder whole: nothing of the older plan (report/, executions, front) stays.
echo old > "$tmp/plan/execution.csv" && echo old > "$tmp/plan/pareto.csv"
expect 0 '"status":"ok"' -- plan --local --config "$paper" --algorithm none --seed 7 \
  --out "$tmp/plan" --force --json
[[ -e "$tmp/plan/report" ]] && fail "the older plan's report/ survived a new plan"
[[ "$(cd "$tmp/plan" && ls -A | tr '\n' ' ')" == \
   "baseline.csv convergence.csv plan.json plan.yaml trajectory.csv " ]] ||
  fail "stale entries beside the new plan: $(ls -A "$tmp/plan")"
ls -a "$tmp" "$tmp/plan" | grep -q '\.tmp-' && fail "temporary files left beside the plan folder"
# A symlinked --out (or a symlinked file in it) is never followed, even with --force.
mkdir -p "$tmp/victim" && echo precious > "$tmp/victim/plan.yaml"
ln -s "$tmp/victim" "$tmp/link"
expect 4 'symlink' -- plan --local --config "$paper" --algorithm none --out "$tmp/link" --force --json
expect 4 'symlink' -- plan --local --config "$paper" --algorithm none --out "$tmp/link/sub" --json
mkdir -p "$tmp/real" && ln -s "$tmp/victim/plan.yaml" "$tmp/real/plan.yaml"
expect 4 'symlink' -- plan --local --config "$paper" --algorithm none --out "$tmp/real" --force --json
[[ "$(cat "$tmp/victim/plan.yaml")" == precious ]] || fail "a symlink's target was overwritten"
# A folder that cannot be created is said before planning.
expect 4 'cannot create' -- plan --local --config "$paper" --iterations 100000 --out /proc/delta-x --json
# report --out: an existing report.md needs --force.
mkdir -p "$tmp/rep" && echo old > "$tmp/rep/report.md"
expect 4 'report\.md.* exists' -- report "$tmp/plan" --out "$tmp/rep" --json
# The report folder is replaced whole: a stale figure does not survive; a report that fails
# half-way (gnuplot failing on the path figure) leaves the older report byte-identical.
if command -v gnuplot > /dev/null; then
  expect 0 '"status":"ok"' -- plan --local --config "$paper" --algorithm iboa --population 6 \
    --iterations 2 --out "$tmp/rplan" --json
  expect 0 '"status":"ok"' -- report "$tmp/rplan" --out "$tmp/rep" --force --json
  echo stale > "$tmp/rep/stale.png"
  cp -a "$tmp/rep" "$tmp/rep.before"
  printf '#!/bin/sh\ncase "$*" in *path_yoz*) exit 1 ;; esac\nexec gnuplot "$@"\n' > "$tmp/gp-fails"
  chmod +x "$tmp/gp-fails"
  expect 1 '"status":"gnuplot_error"' -- report "$tmp/rplan" --out "$tmp/rep" --force \
    --gnuplot "$tmp/gp-fails" --json
  diff -r "$tmp/rep.before" "$tmp/rep" > /dev/null || fail "a failed report changed the older one"
  expect 0 '"status":"ok"' -- report "$tmp/rplan" --out "$tmp/rep" --force --json
  [[ -e "$tmp/rep/stale.png" ]] && fail "a stale figure survived a new report"
  ls -a "$tmp" | grep -q '\.tmp-' && fail "a staging folder was left beside the report"
fi

# -- exit codes (finding 6) ---------------------------------------------------------------------
expect 2 'file: got .*a folder' -- plan --local --config "$tmp" --json
expect 2 'file: got .*a folder' -- ik --config "$tmp" --point 0 0 -1.2 --json
if "$ctl" execute --help | grep -q -- --plan; then
  expect 4 'cannot create' -- execute --plan "$tmp/plan" --out /proc/delta-x --timeout 5 --domain 149 --json
  # A tampered plan whose baseline leaves the workspace is the file's fault: exit 2.
  mkdir -p "$tmp/tampered" && cp "$tmp/plan/plan.yaml" "$tmp/tampered/"
  sed -i 's/- \[-0.02, 0.12, -1.15\]/- [-0.02, 0.12, -1.45]/' "$tmp/tampered/plan.yaml"
  expect 2 'tampered/plan\.yaml: task\.key_points' -- execute --plan "$tmp/tampered" --which baseline \
    --timeout 5 --domain 149 --json
  # -- timeouts (finding 7): validated alike on every command
  for t in 0 -1 1e308; do
    expect 2 '--timeout: got' -- execute --plan "$tmp/plan" --timeout "$t" --domain 149 --json
    expect 2 '--timeout: got' -- plan --config "$paper" --timeout "$t" --domain 149 --json
  done
fi

# -- bounded work (findings 2, 3) ---------------------------------------------------------------
sed 's/velocity_deg_s: 600/velocity_deg_s: 1e-9/' "$paper" > "$tmp/lim9.yaml"
expect 2 'limits\.velocity_deg_s: got 1e-09' -- plan --local --config "$tmp/lim9.yaml" --time-limit 2 --json
sed 's/dense_step_s: 0.0001/dense_step_s: 1e-9/' "$paper" > "$tmp/step9.yaml"
expect 2 'sampling\.dense_step_s' -- plan --local --config "$tmp/step9.yaml" --json
sed 's/dense_step_s: 0.0001/dense_step_s: 1e-300/' "$paper" > "$tmp/step300.yaml"
expect 2 'sampling\.dense_step_s: got 1e-300' -- plan --local --config "$tmp/step300.yaml" --json
expect 2 '--step: got' -- verify --trajectory "$tmp/plan/plan.yaml" --step 1e-12 --json
# --time-limit bounds the baseline too (a fine dense step makes it take tens of ms).
sed 's/dense_step_s: 0.0001/dense_step_s: 3e-6/' "$paper" > "$tmp/fine.yaml"
expect 3 '"status":"timeout".*reached during the baseline' -- plan --local --config "$tmp/fine.yaml" \
  --population 10 --iterations 5 --time-limit 0.001 --json

# --time-limit bounds a Pareto front too: its searches share it, its dense checks have their own.
expect 3 '"status":"timeout".*reached during the Pareto front.s dense checks' -- plan --local \
  --config "$tmp/fine.yaml" --algorithm iboa --population 4 --iterations 1 --pareto 100 \
  --time-limit 0.5 --json

# -- messages (finding 8) -----------------------------------------------------------------------
sed 's/L1: 0.500 /L1: 1e308 /' "$paper" > "$tmp/geo.yaml"
expect 2 'geometry\.L1: got 1e\+308' -- plan --local --config "$tmp/geo.yaml" --json
sed 's/min_factor: 0.3/min_factor: 5e-324/' "$paper" > "$tmp/minf.yaml"
expect 2 'intervals\.min_factor' -- plan --local --config "$tmp/minf.yaml" --json
sed 's/velocity_deg_s: 600/velocity_deg_s: 1e308/' "$paper" > "$tmp/v308.yaml"
expect 2 'limits\.velocity_deg_s: got 1e\+308' -- plan --local --config "$tmp/v308.yaml" --json
{ cat "$paper"; echo '---'; echo 'garbage: [1'; } > "$tmp/trailing.yaml"
expect 2 'file: got' -- plan --local --config "$tmp/trailing.yaml" --json

if [[ $failures -gt 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
