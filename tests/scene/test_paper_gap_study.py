"""The paper-gap study (studies/paper_gap_study.py) refuses contradictory or missing inputs in one
line, exit 2, before any simulation and without writing anything."""
import json
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

import paper_gap_study as study  # noqa: E402


@pytest.mark.parametrize("extra, words", [
    (["--next-round"], "--next-round: only with --heaps-at"),
    (["--heaps-at", "300"], "--heaps-at: only with --joint"),
    (["--joint", "--heaps-at", "0.5"], "a density scaling in [1, 1e6]"),
    (["--joint", "--heaps-at", "300"], "run --joint first"),
    (["--transfer", "--joint"], "not with --joint or --heaps-at"),
    (["--transfer", "--transfer-from", "MISSING"], "No such file"),
    (["--transfer", "--transfer-from", "NOFIX"], "names no fix3"),
    (["--transfer", "--transfer-tests", "heap"], "invalid choice"),
    (["--reading", "--joint"], "--reading: a specimen-only round of its own"),
    (["--samples", "sample1", "sample2"], "--samples: only with --reading"),
    (["--reading", "--samples", "sample3"], "invalid choice"),
])
def test_bad_options_are_refused_before_any_run(tmp_path, capsys, extra, words):
    (tmp_path / "nofix.json").write_text(json.dumps({"fix": ["material.mu_f=0.5"]}))
    extra = [str(tmp_path / "missing.json") if x == "MISSING" else str(tmp_path / "nofix.json") if x == "NOFIX"
             else x for x in extra]
    out, results = tmp_path / "w", tmp_path / "r"
    with pytest.raises(SystemExit) as exc:
        study.main(["--out", str(out), "--results", str(results), *extra])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert words in err[-1]
    assert not out.exists() and not results.exists()


def test_the_committed_smoke_fit_is_a_valid_transfer_source():
    """The default --transfer-from is the committed round-3 summary, with the keys transfer() reads."""
    with open(os.path.join(ROOT, "results", "paper_gap", "smoke_joint", "summary_joint3_s300.json")) as fh:
        fit = json.load(fh)
    assert fit["fix_from"] in study.NC_DEFINITIONS
    assert all("=" in x for x in fit["fix3"])


def test_the_reading_candidates_parse_and_plan_no_reading_rows():
    """READING is valid --candidate text; only the fill friction becomes plan rows (a reading is read)."""
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    from scoria.candidates import parse_candidate, plan_tables
    cands = [c for text in study.READING for c in parse_candidate(text)]
    assert [c.kind for c in cands] == ["numeric", "reading"]
    base = [{"kind": "specimen", "sample": "sample1", "seed": s, "profile": "smoke", "params": {}, "effects": {}}
            for s in study.SEEDS]
    _, total = plan_tables([{"test": "specimen", "sample": "sample1"}], base, cands)
    assert total == len(study.SEEDS) * (1 + 4)


def test_a_plan_row_of_sample_2_is_launched_as_sample_2(tmp_path, monkeypatch):
    """table_jobs carries each row's sample to the launcher (a two-sample plan must not build sample
    1 twice under sample 2's names)."""
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import model_error_loop_study as loop
    from scoria.candidates import parse_candidate, plan_tables
    cands = [c for text in study.READING for c in parse_candidate(text)]
    base = [{"kind": "specimen", "sample": smp, "seed": s, "profile": "smoke", "params": {}, "effects": {}}
            for smp in ("sample1", "sample2") for s in (1, 2)]
    tables, _ = plan_tables([{"test": "specimen", "sample": "sample1"}, {"test": "specimen", "sample": "sample2"}],
                            base, cands)
    table = tmp_path / "plan_specimen.table"
    table.write_text(tables["specimen"])
    calls = []
    monkeypatch.setattr(loop.subprocess, "call", lambda cmd, **kw: calls.append(cmd) or 1)
    for job in loop.table_jobs(str(table), str(tmp_path / "runs")):
        loop.simulate(job, "smoke")
    samples = {os.path.basename(c[c.index("--out") + 1]).split("-")[-2]: c[c.index("--sample") + 1] for c in calls}
    assert samples == {"sample1": "sample1", "sample2": "sample2"}
    assert all(c.count("--sample") == 1 for c in calls) and len(calls) == 2 * 2 * 4
