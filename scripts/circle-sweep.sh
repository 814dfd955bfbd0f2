#!/usr/bin/env bash
# Robustness sweep of DGFNC's start-up (docs/dgfnc-startup.md): 105 circles — periods
# {3, 3.5, 3.9, 4, 4.1, 4.5, 5} s × radii {20, 28, 30, 32, 40} mm × start phases {0, 1, 2.5} rad —
# each run headless for 8 s from rest, counted as passing when the tool-error RMS over [2, 8] s is
# ≤ 0.010 mm and no fault stopped it. Needs a built tree (scripts/build.sh).
#   bash scripts/circle-sweep.sh                 # the defaults (ramp_in 0.5 s)
#   bash scripts/circle-sweep.sh '"ramp_in": 0'   # extra trajectory fields, e.g. the paper's jump start
#   bash scripts/circle-sweep.sh '' '"sigma_c": 10' # extra controller params
#   bash scripts/circle-sweep.sh '' '' '"control_period": 0.0002, "substeps": 1'  # simulation settings
#   bash scripts/circle-sweep.sh '"ramp_in": 0' '' '' paper   # a controller preset: the paper's start and controller
set -euo pipefail
cd "$(dirname "$0")/.."
trajectory_extra=${1:-}
params_extra=${2:-}
simulation_extra=${3:-}
preset=${4:-default}
psplab=build/release/server/psplab
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0 total=0
for period in 3 3.5 3.9 4 4.1 4.5 5; do
  for radius in 0.02 0.028 0.03 0.032 0.04; do
    for phase in 0 1 2.5; do
      file=$work/case.json
      printf '{"name": "sweep", "duration": 8, "trajectory": {"kind": "circle", "period": %s, "radius": %s, "phase": %s%s},
        "simulation": {%s}, "controller": {"kind": "dgfnc", "preset": "%s", "params": {%s}},
        "output": {"windows": [{"name": "steady", "from": 2, "to": 8}]}}' \
        "$period" "$radius" "$phase" "${trajectory_extra:+, $trajectory_extra}" "$simulation_extra" "$preset" "$params_extra" > "$file"
      summary=$("$psplab" run "$file" || true)
      rms=$(grep -o '"tool_error_rms_mm": [0-9.e+-]*' <<<"$summary" | head -1 | awk '{print $2}')
      faulted=$(grep -c '"fault": "' <<<"$summary" || true)
      total=$((total + 1))
      if [ "$faulted" = 0 ] && awk -v r="$rms" 'BEGIN { exit !(r <= 0.010) }'; then
        pass=$((pass + 1))
      else
        echo "fail: period $period s, radius $radius m, phase $phase rad: rms ${rms:-?} mm$([ "$faulted" = 0 ] || echo ', faulted')"
      fi
    done
  done
done
echo "$pass passed, $((total - pass)) failed"
