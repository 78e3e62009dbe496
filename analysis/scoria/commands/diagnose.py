"""`scoria diagnose MEASUREMENTS --baseline RUN... (--plan DIR | --runs RUN...)`.

--plan writes the yade-batch tables of the fingerprint runs (baseline + each candidate effect at
two or more strengths, at the baseline's seeds); run them with ``./run_all.sh batch TABLE``, then
the same command with ``--runs`` (or ``--runs-from runs/<table name>``) collects them and ranks
the candidates (see scoria.diagnose). After a ``match``, rerun the model at the fitted strength
with fresh seeds and give those runs as ``--rerun``: if they fail the measurements the verdict
becomes ``refine`` with the plan level to add (then diagnose again with the rerun's runs and the
new level's in ``--runs``). The same after a borderline ``not_in_library`` (the message names the
strength to rerun): if the rerun passes, ``refine`` asks for the rerun's runs in ``--runs``.
"""
import glob
import os
import re

from ..atomic import write_json, write_text
from ..runs import load_all
from ..candidates import check_candidates, default_candidates, parse_candidate, plan_tables
from ..compare import compare
from ..readings import read_run
from ..diagnose import LIBRARY, as_json, diagnose_runs, judge_rerun, rerun_strength
from ..text import diagnosis_lines
from ..errors import ScoriaInputError
from ._shared import add_only_argument, measurements_of
from ..options import seed_list
from ..outputs import check_file, default_output, json_with_keys, text_starting

#: The first two lines of every plan table (how an earlier plan is told from a user's table).
PLAN_HEAD = ("# script: ", "# scoria diagnose --plan")


def register(sub):
    p = sub.add_parser("diagnose", help="rank candidate effects that would explain the misfit of a baseline")
    p.add_argument("measurements")
    p.add_argument("--baseline", nargs="+", required=True, metavar="RUN_DIR", help="runs of the current model")
    p.add_argument("--plan", metavar="DIR", help="write the yade-batch tables of the needed runs into DIR")
    p.add_argument("--plan-name", default="diagnose", help="table name prefix (run folders runs/<name>_<test>/)")
    p.add_argument("--candidate", action="append", default=[], metavar="NAME[.PARAM=v1,v2] | KEY=v1,v2[@KEY=V]",
                   help="candidate model change (repeatable): a library effect (NAME, NAME.PARAM=v1,v2), any "
                        "numeric params key (material.mu_f=0.4,0.55), a choice (preparation.method="
                        "fill_then_switch), with context @KEY=VALUE (scoria.candidates); default: the "
                        f"library {', '.join(LIBRARY)} minus the baseline's effects")
    p.add_argument("--seeds", type=seed_list, metavar="S1,S2,...",
                   help="comma-separated seeds (whole numbers >= 0) for the plan (default: the baseline's)")
    p.add_argument("--runs", nargs="*", default=[], metavar="RUN_DIR", help="the plan's runs (collect)")
    p.add_argument("--runs-from", action="append", default=[], metavar="DIR",
                   help="collect every run folder (with meta.yaml) below DIR")
    p.add_argument("--rerun", nargs="+", default=[], metavar="RUN_DIR",
                   help="runs made after this diagnosis at its best candidate's fitted strength (fresh seeds, "
                        "both tests): compared with the measurements; if they fail, a match becomes `refine` with "
                        "the next plan level; if they pass, a borderline not_in_library becomes `refine` "
                        "(the rerun's runs are the level to add; scoria.diagnose.judge_rerun)")
    p.add_argument("--out", default=default_output("diagnose"),
                   help="diagnosis JSON (default ./diagnosis.json); an existing file is replaced only if it "
                        "is an earlier diagnosis")
    add_only_argument(p)
    p.set_defaults(func=run)


def _candidates(args, base_effects):
    if not args.candidate:
        return default_candidates(base_effects)
    out = [c for text in args.candidate for c in parse_candidate(text)]
    names = [c.name for c in out]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ScoriaInputError(f"--candidate {twice[0]}: given twice")
    return out


def _check_outputs(args, inputs):
    """Every file the command will write, checked before any work (scoria.outputs rules)."""
    if args.plan:
        if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]*", args.plan_name) or ".." in args.plan_name:
            raise ScoriaInputError(f"--plan-name {args.plan_name}: must be a plain name (letters, digits, "
                                   "_ . -): it names the table files and the run folders")
        if os.path.lexists(args.plan) and not os.path.isdir(args.plan):
            raise ScoriaInputError(f"--plan {args.plan}: exists and is not a folder")
        return [check_file(os.path.join(args.plan, f"{args.plan_name}_{test}.table"), inputs,
                           option="--plan", owned=text_starting(*PLAN_HEAD), what="plan table")
                for test in ("specimen", "repose")]
    return [check_file(args.out, inputs, owned=json_with_keys("verdict", "candidates"), what="diagnosis JSON")]


def run(args):
    inputs = [args.measurements, *args.baseline, *args.runs, *args.runs_from, *args.rerun]
    if args.plan and args.rerun:
        raise ScoriaInputError("--rerun: judges a diagnosis (with --runs), not a plan (--plan)")
    for text in args.candidate:                                  # a bad --candidate: before any work
        parse_candidate(text)
    _check_outputs(args, inputs)
    obs = measurements_of(args, args.measurements)
    baseline = load_all(args.baseline)
    cands = _candidates(args, baseline[0]["effects"])
    check_candidates(cands, baseline)
    rerun = load_all(args.rerun) if args.rerun else []
    if args.plan:
        tables, total = plan_tables(obs, baseline, cands, args.seeds)
        for test, text in tables.items():
            path = os.path.join(args.plan, f"{args.plan_name}_{test}.table")
            write_text(path, text)
            print(f"wrote {path}: run it with ./run_all.sh batch {path}")
        print(f"the diagnosis costs {total} simulations ({len(cands)} candidates: "
              + ", ".join(c.name if c.kind == "categorical" else
                          f"{c.name} at {', '.join(f'{s:g}' for s in c.levels)}"
                          + (" (read from the baseline's packings)" if c.kind == "reading" else "")
                          for c in cands) + ")")
        return 0
    dirs = list(args.runs)
    for root in args.runs_from:
        found = sorted(os.path.dirname(m) for m in glob.glob(os.path.join(root, "*", "meta.yaml")))
        if not found:
            raise ScoriaInputError(f"--runs-from {root}: no run folders (*/meta.yaml) there")
        dirs.extend(found)
    if not dirs and not all(c.kind == "reading" for c in cands):
        raise ScoriaInputError("give --plan DIR to write the runs needed, or --runs/--runs-from to collect them")
    plan = load_all(dirs) if dirs else []            # readings alone read the baseline's runs
    result = diagnose_runs(obs, baseline, plan, candidates=cands)
    if rerun:
        top = result["candidates"][0] if result["candidates"] else None
        if top is not None and top.get("kind") == "reading":
            # a reading is rerun by reading the fresh runs of the baseline's model at its strength
            rerun = [read_run(r, top["key"], top["strength"]) for r in rerun]
        strength = rerun_strength(result, baseline, rerun, cands)       # bad --rerun: before writing
        judge_rerun(result, compare(obs, rerun), strength)
    for line in diagnosis_lines(result):
        print(line)
    if result["ignored"]:
        print(f"note: {len(result['ignored'])} run(s) ignored (not one effect away from the baseline, "
              f"or not a candidate): {', '.join(result['ignored'][:6])}")
    print(f"the diagnosis used {result['n_simulations']} simulations"
          + (f" and read {result['n_read']} of them another way" if result.get("n_read") else ""))
    write_json(args.out, as_json(result))
    print(f"wrote {args.out}")
    return 0
