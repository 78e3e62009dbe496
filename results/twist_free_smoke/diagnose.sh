#!/bin/bash
# The loop on data made with the twist-free contact (issue 15): is "the paper's model without its
# twist spring" found, and at what strength? Runs of studies/loop_profile_study.py (smoke, heaps
# at x 300) in R (default: the work folder named in docs/model_error_loop.md "Twisting on the
# paper's model"); data = twist-free seeds 5-8 plus the smoke noise, baseline = the paper's model
# seeds 1-4, plan = twisting_resistance at eta_twist 0 and 0.5 seeds 1-4 (the default plan on this
# baseline). Writes into this script's folder; run from the repo root. history.jsonl is appended to.
set -euo pipefail
R=${1:-runs/frozen_d66128f/runs/studies/loop_profile_smoke_twistfree/runs}
OUT=$(dirname "$0")
S=${SCORIA:-.venv/bin/scoria}
OBS=porosity,porosity_lower_half,coordination_number_all,rattler_fraction_all,floor_load_fraction,angle_of_repose_deg,heap_height,heap_base_diameter,cylinder_drag_fraction
pair() { echo "$R/$1-seed$2" "$R/$1-repose-s300-seed$2"; }
data=() base=() plan=() free=()
for s in 5 6 7 8; do data+=($(pair twisting_resistance-0 $s)); done
for s in 1 2 3 4; do
    base+=($(pair baseline $s)); free+=($(pair twisting_resistance-0 $s))
    plan+=($(pair twisting_resistance-0 $s) $(pair twisting_resistance-0.5 $s))
done
$S measurements from-runs "${data[@]}" --out "$OUT/data.yaml" --observables $OBS \
    --noise-from params/measurements/smoke_noise.yaml --seed 5
$S compare "$OUT/data.yaml" "${base[@]}" --out "$OUT/compare_baseline" --history "$OUT/history.jsonl"
$S diagnose "$OUT/data.yaml" --baseline "${base[@]}" --runs "${plan[@]}" --candidate twisting_resistance \
    --out "$OUT/diagnosis.json"
# the fitted model's runs: the plan's own twist-free seeds 1-4 (the data are seeds 5-8)
$S compare "$OUT/data.yaml" "${free[@]}" --out "$OUT/compare_twist_free" --history "$OUT/history.jsonl"
