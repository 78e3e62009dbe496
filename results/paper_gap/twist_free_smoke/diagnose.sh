#!/bin/bash
# The paper's own numbers (n, N_c, the 31 deg angle of repose; sample 1) against the paper's model
# with and without YADE's twist spring (issue 18): no simulation, the runs of
# docs/model_error_loop.md "Twisting on the paper's model" (smoke specimens, heaps at x 300).
# baseline = the paper's model seeds 1-8; plan = twisting_resistance at eta_twist 0 (seeds 1-8)
# and 0.5 (seeds 1-4), the default plan on this baseline. The paper's N_c read two ways (cmc and
# all spheres, studies/paper_gap_study.py measurement_variants). Run from the repo root; writes
# into this script's folder (history_*.jsonl are appended to).
set -euo pipefail
R=${1:-runs/frozen_d66128f/runs/studies/loop_profile_smoke_twistfree/runs}
OUT=$(dirname "$0")
S=${SCORIA:-.venv/bin/scoria}
PY=${PYTHON:-.venv/bin/python}
pair() { echo "$R/$1-seed$2" "$R/$1-repose-s300-seed$2"; }
base=() free=() plan=()
for s in 1 2 3 4 5 6 7 8; do base+=($(pair baseline $s)); free+=($(pair twisting_resistance-0 $s)); done
plan=("${free[@]}")
for s in 1 2 3 4; do plan+=($(pair twisting_resistance-0.5 $s)); done
$PY -c "import sys; sys.path.insert(0, 'studies'); import paper_gap_study as p; p.measurement_variants(sys.argv[1])" "$OUT"
for nc in coordination_number coordination_number_all; do
    only=porosity,$nc,angle_of_repose_deg
    $S compare "$OUT/meas_$nc.yaml" --only $only "${base[@]}" --out "$OUT/compare_baseline_$nc" --history "$OUT/history_$nc.jsonl"
    $S diagnose "$OUT/meas_$nc.yaml" --only $only --baseline "${base[@]}" --runs "${plan[@]}" \
        --candidate twisting_resistance --out "$OUT/diagnosis_$nc.json"
    $S compare "$OUT/meas_$nc.yaml" --only $only "${free[@]}" --out "$OUT/compare_twist_free_$nc" --history "$OUT/history_$nc.jsonl"
done
