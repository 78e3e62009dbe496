#!/usr/bin/env bash
# Entry point of the scoria DEM suite: params -> yade_scripts -> runs/<name>/ -> scoria -> report.
#
#   ./run_all.sh                 main job (installs what it needs, then specimens, analysis, repose sweep, report)
#   ./run_all.sh test            set up (yade, the venv, slurm for its tests) and run the whole test suite
#   ./run_all.sh paper [--status] both paper-scale specimens (30 cm cube), the paper's analysis, the report -> results/paper_scale/
#   ./run_all.sh specimen ...    one cubic specimen   (see --help)
#   ./run_all.sh repose ...      one angle-of-repose test (see --help)
#   ./run_all.sh effects         list the physical effects (plug-ins) a run can switch on
#   ./run_all.sh scoria ...      the analysis CLI inside the project's virtual environment
#   ./run_all.sh setup           only install (yade from Debian, the venv; `test` also installs chromium)
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$PWD
VENV=$ROOT/.venv
YADE_PY=/usr/bin/python3          # YADE's own Python (Debian); the launcher runs under it
export PYTHONUNBUFFERED=1

say() { printf '[run_all] %s\n' "$*" >&2; }

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

ensure_yade() {
    # yade's own Python (/usr/bin/python3) also needs PyYAML (params) and scipy (scoria under
    # YADE's Python); Debian's yade package does not depend on either, so they are named here.
    local debs="yade python3-yaml python3-scipy python3-numpy"
    if command -v yade >/dev/null 2>&1 && "$YADE_PY" -c "import yaml, numpy, scipy" 2>/dev/null; then return; fi
    say "installing Debian's $debs with apt-get (about a minute)"
    as_root apt-get update -qq
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq $debs >/dev/null
    command -v yade >/dev/null || { say "error: yade still not on PATH after apt-get install"; exit 1; }
}

ensure_venv() {
    local stamp=$VENV/.installed-$(sha1sum pyproject.toml | cut -c1-12)
    if [ -x "$VENV/bin/python" ] && [ -f "$stamp" ]; then return; fi
    local py
    py=$(command -v python3)
    say "creating the analysis venv in .venv with $py and installing scoria (pip install -e .[test,fast]; fast = numba, the compiled PSD kernels)"
    if ! "$py" -m venv "$VENV" 2>/dev/null; then
        say "python3 has no venv module: installing python3-venv with apt-get"
        as_root apt-get update -qq
        DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq python3-venv >/dev/null
        "$py" -m venv "$VENV"
    fi
    "$VENV/bin/python" -m pip install -q --upgrade pip
    "$VENV/bin/python" -m pip install -q -e ".[test,fast]"
    rm -f "$VENV"/.installed-*
    touch "$stamp"
}

ensure_slurm() {
    # The SLURM tests start a private single-node cluster (tests/helpers/slurm_cluster.py) from
    # Debian's packages; their postinst starts no daemon without systemd, and nothing is configured
    # in /etc. A failed install is not fatal here: those tests then fail under CI=true, skip elsewhere.
    local debs="slurmctld slurmd slurm-client munge" p missing=""
    for p in munged slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
        command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || missing="$missing $p"
    done
    [ -z "$missing" ] && return
    say "installing Debian's $debs with apt-get for the SLURM tests (missing:$missing; about 20 s)"
    { as_root apt-get update -qq && DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq $debs >/dev/null; } ||
        say "warning: could not install $debs: the SLURM tests will fail under CI=true and skip elsewhere"
}

ensure_chromium() {
    # The report's browser test (tests/analysis/test_report_browser.py) opens the page in Debian's
    # chromium headless; under CI=true it fails without it. ~30 s with apt-get (measured: 26 s).
    # A failed install is not fatal here, as for slurm: the browser test fails under CI=true.
    if command -v chromium >/dev/null 2>&1; then return; fi
    say "installing Debian's chromium with apt-get (the report's browser test; about half a minute)"
    { as_root apt-get update -qq && DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq chromium >/dev/null; } ||
        say "warning: could not install chromium: the report's browser test will fail under CI=true and skip elsewhere"
}

setup() { ensure_yade; ensure_venv; }

scoria() { "$VENV/bin/scoria" "$@"; }

launch() { "$YADE_PY" "$ROOT/yade_scripts/launch.py" "$@"; }

main_job() {
    setup
    local t0=$SECONDS
    say "main job: specimens of both samples (quick profile), analysis, repose sweep, report -> runs/"
    # Each step is a function below; steps are added by their issues.
    for step in main_specimens main_analysis main_repose main_report; do
        if declare -F "$step" >/dev/null; then say "step $step"; "$step"; fi
    done
    say "main job done in $((SECONDS - t0)) s; results under runs/"
}

# Run folders of a yade-batch table: runs/<table name>/<description>/ (description = 1st column).
table_runs() {
    local name; name=$(basename "$1" .table)
    grep -v '^[[:space:]]*#' "$1" | awk 'NF && !h {h=1; next} NF {print $1}' | sed "s|^|runs/$name/|"
}

# Every job of a table checks its own folder first (scene.exit_if_exported): exported with the
# same resolved params -> exits at once; other params (e.g. a changed default) -> runs again and
# replaces the export when done; killed -> resumes from its checkpoint. So the main job can be
# killed and rerun, and never reports specimens made with other params.
run_table() {
    launch batch "$1"
}

main_specimens() {
    # Both samples on the quick profile, one single-thread job per core (yade-batch).
    run_table params/batch/specimens_quick.table
}

main_analysis() {
    # Fabric of each specimen (reduced cube: the largest cmc that keeps the 2 Dmin margin).
    local r
    for r in $(table_runs params/batch/specimens_quick.table); do
        scoria analyze "$r" --cmc-edge-fit --out "$r/analysis"
    done
}

main_repose() {
    # Reduced mu_f x mu_r sweep (quick profile), then Figure 6/7 and the calibration to 31 deg.
    run_table params/batch/repose_sweep_reduced.table
    scoria calibrate runs/repose_sweep_reduced --target 31 --sigma 1 --out runs/report/calibration
}

main_report() {
    # The comparison with the paper's values, then one page (HTML + Markdown) of the paper's
    # tables and figures beside ours: both samples, the calibration, the comparison.
    local runs; runs=$(table_runs params/batch/specimens_quick.table)
    # shellcheck disable=SC2086
    scoria compare params/measurements/paper.yaml $runs --out runs/report/compare --no-history
    local opt=(--compare runs/report/compare)
    [ -f runs/report/calibration/calibration.json ] && opt+=(--calibration runs/report/calibration)
    [ -f runs/report/model_error_history.jsonl ] && opt+=(--history runs/report/model_error_history.jsonl)
    # shellcheck disable=SC2086
    scoria report $runs "${opt[@]}" --out runs/report/specimens_quick
    say "report: $ROOT/runs/report/specimens_quick/report.html (and report.md beside it)"
}

paper_job() {
    # Both paper-scale specimens (a yade-batch table, one job per core, resumable: a rerun skips
    # what is exported and resumes what was killed), then the paper's analysis settings (cmc of
    # 12 Dmax, 1e7 Monte Carlo points, PSD with 1e6, the cmc-size study), the comparison with
    # the paper's values and the report, into the committed results folder (docs/specimen.md
    # "Paper scale"). Options: --table T, --results DIR, --points N, --psd-points N, --status,
    # --cmc-edge-fit (specimens smaller than the paper's cube: the largest cmc that fits).
    local table=params/batch/specimens_paper.table results=results/paper_scale points=1e7 psd=1e6 status= cmc=()
    while [ $# -gt 0 ]; do
        case "$1" in
            --table) table=$2; shift 2 ;;
            --results) results=$2; shift 2 ;;
            --points) points=$2; shift 2 ;;
            --psd-points) psd=$2; shift 2 ;;
            --status) status=1; shift ;;
            --cmc-edge-fit) cmc=(--cmc-edge-fit); shift ;;
            *) say "error: paper: unknown option '$1' (--table T, --results DIR, --points N, --psd-points N, --status, --cmc-edge-fit)"; exit 2 ;;
        esac
    done
    [ -f "$table" ] || { say "error: paper: --table $table: no such file"; exit 2; }
    local i r runs=() names=() base=${SCORIA_RUNS:-runs}      # $SCORIA_RUNS moves runs/ (scene/table.py)
    while read -r r; do names+=("$(basename "$r")"); runs+=("$base/${r#runs/}"); done < <(table_runs "$table")
    if [ -n "$status" ]; then
        # the last progress line of each row's log: stage, step, criterion and time left
        local i log
        for i in "${!runs[@]}"; do
            log=$(dirname "${runs[$i]}")/specimen.py.${names[$i]}.log
            if [ -f "${runs[$i]}/meta.yaml" ] && [ -f "${runs[$i]}/spheres.txt" ]; then echo "${names[$i]}: exported"
            elif [ -f "$log" ]; then echo "${names[$i]}: $(grep '^\[specimen' "$log" | tail -1)"
            else echo "${names[$i]}: not started"; fi
        done
        return
    fi
    # the results folder holds what this job writes per row (meta.yaml, spheres.txt.gz, analysis/)
    # and compare/, report/ (scoria guards those): anything else there is not ours to overwrite
    local f
    for i in "${!names[@]}"; do
        [ -d "$results/${names[$i]}" ] || continue
        for f in "$results/${names[$i]}"/* "$results/${names[$i]}"/.[!.]*; do
            [ -e "$f" ] || continue
            case "$(basename "$f")" in meta.yaml|spheres.txt.gz|analysis) ;;
                *) say "error: paper: $f was not written by this job (the results folder of row ${names[$i]}): move it or choose --results"; exit 2 ;;
            esac
        done
    done
    ensure_yade; ensure_venv
    launch batch "$table"
    for i in "${!runs[@]}"; do
        [ -f "${runs[$i]}/spheres.txt" ] || { say "error: ${runs[$i]} not exported (see its log; rerun ./run_all.sh paper to resume)"; exit 1; }
    done
    mkdir -p "$results"
    for i in "${!runs[@]}"; do
        local res=$results/${names[$i]}
        mkdir -p "$res"
        scoria analyze "${runs[$i]}" --points "$points" --psd-points "$psd" "${cmc[@]}" --out "$res/analysis"
        cp "${runs[$i]}/meta.yaml" "$res/meta.yaml"
        gzip -9 -c "${runs[$i]}/spheres.txt" > "$res/spheres.txt.gz.part" && mv "$res/spheres.txt.gz.part" "$res/spheres.txt.gz"
    done
    local rows=("${names[@]/#/$results/}")
    scoria compare params/measurements/paper.yaml "${rows[@]}" --out "$results/compare" --no-history
    scoria report "${rows[@]}" --compare "$results/compare" --out "$results/report"
    say "paper scale: $ROOT/$results/report/report.html (and report.md beside it)"
}

cmd=${1:-main}
[ $# -gt 0 ] && shift
case "$cmd" in
    main) main_job ;;
    setup) setup ;;
    test)
        setup
        ensure_slurm
        ensure_chromium
        # One pytest-xdist worker per core, whole files per worker (the yade tests build their
        # simulations in module fixtures): the yade tests are single-threaded simulations, so on
        # the 2-core CI machine this halves the wall time. A caller's own -n (or -p no:xdist) wins.
        par=(-n "${SCORIA_TEST_WORKERS:-auto}" --dist loadfile)
        case " $* " in *" -n "*|*" -n="*|*" -n"[0-9]*|*"no:xdist"*) par=() ;; esac
        say "running the test suite: $VENV/bin/python -m pytest ${par[*]} $*"
        exec "$VENV/bin/python" -m pytest "${par[@]}" "$@"
        ;;
    batch)
        # A SLURM submission, status or wait needs no yade here (the nodes run it), only the
        # launcher's PyYAML; without it, or for a local run, install as for every other command.
        case " $* " in
            *" --slurm "*|*" --status "*|*" --wait "*) "$YADE_PY" -c "import yaml" 2>/dev/null || ensure_yade ;;
            *) ensure_yade ;;
        esac
        launch batch "$@" ;;
    paper) paper_job "$@" ;;
    specimen|repose|effects) ensure_yade; launch "$cmd" "$@" ;;
    scoria) ensure_venv; scoria "$@" ;;
    -h|--help|help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' ;;
    *) say "error: unknown command '$cmd' (try ./run_all.sh --help)"; exit 2 ;;
esac
