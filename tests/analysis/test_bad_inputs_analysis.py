"""Issue 12, analysis side: bad inputs and output folders of every ``scoria`` command.

Each case asserts the exit status, that stderr is one line naming the file / option / field and
holds no traceback, and that nothing outside the command's own output changed (the whole tmp
tree is hashed before and after). Run folders are synthetic (tests/helpers/packings.py), no YADE.
"""
import hashlib
import json
import os
import stat
import subprocess
import sys

import pytest
import yaml

from model_error_fixtures import make_run, run_scoria
from packings import simple_cubic, write_run

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "params", "measurements", "paper.yaml")
SMOKE_NOISE = os.path.join(ROOT, "params", "measurements", "smoke_noise.yaml")
FAST = ["--cmc-edge", "4", "--points", "2000", "--sensitivity-points", "1000", "--no-psd", "--quiet",
        "--no-figures"]
SPECIMEN_META = {"format_version": 1, "kind": "specimen", "name": "sc12", "sample": "sample1",
                 "domain": {"min": [0.0, 0.0, 0.0], "max": [0.024, 0.024, 0.024]}}


# ----------------------------------------------------------------------------- helpers


def tree(root):
    """{relative path: sha256 (files) or 'dir' or 'link'} of everything below ``root``."""
    out = {}
    for base, dirs, files in os.walk(root):
        for d in dirs:
            out[os.path.relpath(os.path.join(base, d), root)] = "dir"
        for f in files:
            p = os.path.join(base, f)
            if os.path.islink(p):
                out[os.path.relpath(p, root)] = "link"
                continue
            with open(p, "rb") as fh:
                out[os.path.relpath(p, root)] = hashlib.sha256(fh.read()).hexdigest()
    return out


def refused(res, *needles):
    """Exit 2, one stderr line holding every needle, no traceback."""
    assert res.returncode == 2, (res.returncode, res.stdout[-2000:], res.stderr[-2000:])
    assert "Traceback" not in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def cli_subprocess(*args, cwd):
    """The real CLI (``python -m scoria``): what a user sees, tracebacks included."""
    return subprocess.run([sys.executable, "-m", "scoria", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def check_refused(tmp_path, args, *needles, cwd=None, subprocess_=False):
    """Run a command that must be refused; assert the tree under tmp_path did not change."""
    before = tree(tmp_path)
    res = cli_subprocess(*args, cwd=cwd or tmp_path) if subprocess_ else run_scoria(*args, cwd=cwd or tmp_path)
    line = refused(res, *needles)
    assert tree(tmp_path) == before, "a refused command changed files"
    return line


@pytest.fixture
def specimen(tmp_path):
    """A 12^3 simple-cubic specimen folder (spheres.txt + meta.yaml, kind specimen)."""
    c, r = simple_cubic(12, radius=1e-3)
    return str(write_run(tmp_path / "runs" / "sc12", c, r, meta=dict(SPECIMEN_META)))


@pytest.fixture
def heap(tmp_path):
    """A synthetic 31 deg repose heap folder (kind repose)."""
    from scoria.repose import synthetic_cone
    c, r = synthetic_cone(31.0, 0.1, 0.0015, seed=6, floor_z=0.01)
    return str(write_run(tmp_path / "runs" / "heap", c, r, meta={
        "format_version": 1, "kind": "repose", "name": "heap", "sample": "sample1",
        "repose": {"floor_z": 0.01, "axis_xy": [0.0, 0.0]}}))


def _measurements(tmp_path, entries, version=1, name="m.yaml"):
    doc = {"observables": entries}
    if version is not None:
        doc = {"format_version": version, **doc}
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return str(path)


def _porosity(**kw):
    e = {"name": "porosity", "test": "specimen", "sample": "sample1", "value": 0.41, "sigma": 0.01,
         "units": "1", "kind": "laboratory", "source": "test"}
    e.update(kw)
    return e


# ----------------------------------------------------------------------------- 1. output folders


def test_analyze_in_place_is_refused_and_deletes_nothing(tmp_path, specimen):
    check_refused(tmp_path, ["analyze", specimen, "--out", specimen] + FAST,
                  f"--out {specimen}", "also an input")
    assert sorted(os.listdir(specimen)) == ["meta.yaml", "spheres.txt"]


def test_out_dot_inside_the_run_is_refused(tmp_path, specimen):
    check_refused(tmp_path, ["analyze", ".", "--out", "."] + FAST, "--out .", "also an input", cwd=specimen)


def test_out_containing_the_input_is_refused(tmp_path, specimen):
    runs = os.path.dirname(specimen)
    check_refused(tmp_path, ["analyze", specimen, "--out", runs] + FAST, f"--out {runs}", "contains the input")


@pytest.mark.parametrize("command", ["analyze", "psd", "repose", "report", "calibrate", "compare"])
def test_out_an_existing_file_is_refused_not_hidden(tmp_path, specimen, command):
    target = tmp_path / "results.txt"
    target.write_text("my notes\n")
    args = {"analyze": ["analyze", specimen], "psd": ["psd", specimen], "repose": ["repose", specimen],
            "report": ["report", specimen], "calibrate": ["calibrate", os.path.dirname(specimen)],
            "compare": ["compare", PAPER, specimen]}[command]
    check_refused(tmp_path, args + ["--out", str(target)], f"--out {target}", "not a folder")
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".")]      # no .part.old


def test_out_below_a_file_is_refused(tmp_path, specimen):
    (tmp_path / "f").write_text("x")
    check_refused(tmp_path, ["analyze", specimen, "--out", str(tmp_path / "f" / "sub")] + FAST,
                  "cannot be created", "is not a folder")


def test_out_a_symlink_is_refused(tmp_path, specimen):
    (tmp_path / "real").mkdir()
    os.symlink(tmp_path / "real", tmp_path / "link")
    check_refused(tmp_path, ["analyze", specimen, "--out", str(tmp_path / "link")] + FAST, "symbolic link")


def test_a_user_folder_is_refused(tmp_path, specimen):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    check_refused(tmp_path, ["analyze", specimen, "--out", str(mine)] + FAST, f"--out {mine}", "notes.txt")


def test_a_user_file_added_to_an_output_is_kept(tmp_path, specimen):
    assert run_scoria("analyze", specimen, *FAST).returncode == 0
    out = os.path.join(specimen, "analysis")
    with open(os.path.join(out, "notes.txt"), "w") as fh:
        fh.write("my reading of the result")
    check_refused(tmp_path, ["analyze", specimen] + FAST, "notes.txt", "did not write")


@pytest.mark.parametrize("command", ["psd", "repose"])
def test_another_commands_output_is_refused(tmp_path, specimen, command):
    assert run_scoria("analyze", specimen, *FAST).returncode == 0
    out = os.path.join(specimen, "analysis")
    check_refused(tmp_path, [command, specimen, "--out", out], "output of 'scoria analyze'",
                  f"not of 'scoria {command}'")


def test_own_output_replaced_whole_with_marker_and_umask(tmp_path, specimen):
    old = os.umask(0o027)
    try:
        assert run_scoria("analyze", specimen, *FAST).returncode == 0
        assert run_scoria("analyze", specimen, *FAST).returncode == 0           # its own: replaced
    finally:
        os.umask(old)
    out = os.path.join(specimen, "analysis")
    marker = json.load(open(os.path.join(out, ".scoria-output.json")))
    assert marker["command"] == "analyze" and marker["files"] == ["analysis.json"]
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o750
    assert stat.S_IMODE(os.stat(os.path.join(out, "analysis.json")).st_mode) == 0o640
    assert sorted(os.listdir(specimen)) == ["analysis", "meta.yaml", "spheres.txt"]   # no leftovers


def test_legacy_output_is_replaced_but_not_one_with_a_subfolder(tmp_path, specimen):
    legacy = tmp_path / "legacy"
    legacy.mkdir()
    (legacy / "analysis.json").write_text('{"old": true}')
    (legacy / "fig13_gamma_alpha.png").write_bytes(b"png")
    assert run_scoria("analyze", specimen, "--out", str(legacy), *FAST).returncode == 0
    assert "porosity" in json.load(open(legacy / "analysis.json"))
    odd = tmp_path / "odd"
    (odd / "sub").mkdir(parents=True)
    (odd / "analysis.json").write_text("{}")
    check_refused(tmp_path, ["analyze", specimen, "--out", str(odd)] + FAST, "holds sub/")


def test_output_checked_before_the_input_is_read(tmp_path, specimen, monkeypatch):
    import scoria.io

    def boom(*a, **k):
        raise AssertionError("the input was loaded before the output folder was checked")
    monkeypatch.setattr(scoria.io, "load_packing", boom)
    check_refused(tmp_path, ["analyze", specimen, "--out", specimen] + FAST, "also an input")


# ----------------------------------------------------------------------------- 2. repose


def test_repose_on_a_specimen_is_refused(tmp_path, specimen):
    check_refused(tmp_path, ["repose", specimen], "meta.yaml", "field 'kind'", "specimen")


def test_repose_has_its_own_default_folder(tmp_path, heap):
    assert run_scoria("analyze", heap, "--cmc-edge-fit", *FAST[2:]).returncode == 0
    analysis = tree(os.path.join(heap, "analysis"))
    res = run_scoria("repose", heap)
    assert res.returncode == 0, res.stderr
    assert tree(os.path.join(heap, "analysis")) == analysis                 # analyze's result untouched
    data = json.load(open(os.path.join(heap, "repose", "analysis.json")))
    assert abs(data["angle_of_repose_deg"] - 31.0) < 1.5
    from scoria.runs import load_observables
    run = load_observables(heap)                        # compare finds the angle in repose/analysis.json
    assert run["values"]["angle_of_repose_deg"] == data["angle_of_repose_deg"]


# ----------------------------------------------------------------------------- 3. inputs


def _spheres_with(folder, line, meta=None):
    c, r = simple_cubic(3)
    write_run(folder, c, r, meta=meta)
    lines = (folder / "spheres.txt").read_text().splitlines()
    lines[2] = line                                      # file line 3
    (folder / "spheres.txt").write_text("\n".join(lines) + "\n")
    return str(folder)


@pytest.mark.parametrize("bad", ["nan", "inf", "-inf"])
def test_non_finite_sphere_refused(tmp_path, bad):
    run = _spheres_with(tmp_path / "bad", f"0.001 {bad} 0.001 0.001")
    check_refused(tmp_path, ["analyze", run, "--out", str(tmp_path / "o")] + FAST,
                  "spheres.txt:3", "non-finite")


def test_coordinate_1e300_without_contacts_is_one_line(tmp_path):
    run = _spheres_with(tmp_path / "bad", "1e300 0.001 0.001 0.001")
    assert not os.path.exists(os.path.join(run, "contacts.csv"))
    check_refused(tmp_path, ["analyze", run, "--out", str(tmp_path / "o")] + FAST,
                  "spheres.txt:3", "1e+300 m", subprocess_=True)


@pytest.mark.parametrize("line, needle", [("0.001 0.001 0.001 1e7", "beyond"),
                                          ("1e5 0.001 0.001 0.001", "span")])
def test_absurd_radius_or_far_sphere_refused(tmp_path, line, needle):
    run = _spheres_with(tmp_path / "bad", line)
    check_refused(tmp_path, ["analyze", run, "--out", str(tmp_path / "o")] + FAST, "spheres.txt:3", needle)


def test_binary_spheres_file_refused(tmp_path):
    run = tmp_path / "bin"
    run.mkdir()
    (run / "spheres.txt").write_bytes(bytes(range(256)) * 8)
    check_refused(tmp_path, ["analyze", str(run), "--out", str(tmp_path / "o")] + FAST,
                  "spheres.txt", "not a text file")


@pytest.mark.parametrize("row, field", [((0, 1, 0, 0, 0, 1, 0, 0, "nan", 0), "'fn'"),
                                        ((0, 1, 0, 0, 0, 1, 0, 0, 1, "inf"), "'fs'"),
                                        ((0, 1, "nan", 0, 0, 1, 0, 0, 1, 0), "'cx'"),
                                        ((0, 1, 1e300, 0, 0, 1, 0, 0, 1, 0), "contact point")])
def test_bad_contact_refused(tmp_path, row, field):
    c, r = simple_cubic(3)
    run = write_run(tmp_path / "bad", c, r, contacts=[row])
    check_refused(tmp_path, ["analyze", str(run), "--out", str(tmp_path / "o")] + FAST,
                  "contacts.csv:2", field)


@pytest.mark.parametrize("edit, needle", [({"format_version": 99}, "'format_version': 99"),
                                          ({"kind": "triaxial"}, "'kind'"),
                                          ({"n_spheres": 5}, "'n_spheres' is 5"),
                                          ({"domain": {"min": [0, 0, 0], "max": [1e300, 1, 1]}}, "'domain'")])
def test_bad_meta_refused(tmp_path, specimen, edit, needle):
    meta = {**SPECIMEN_META, **edit}
    with open(os.path.join(specimen, "meta.yaml"), "w") as fh:
        yaml.safe_dump(meta, fh)
    check_refused(tmp_path, ["analyze", specimen, "--out", str(tmp_path / "o")] + FAST, "meta.yaml", needle)


def test_shipped_measurements_files_are_valid(tmp_path):
    for path in (PAPER, SMOKE_NOISE):
        res = run_scoria("measurements", "check", path)
        assert res.returncode == 0 and "valid" in res.stdout, res.stderr


@pytest.mark.parametrize("entries, version, needles", [
    ([_porosity()], None, ["'format_version' is missing"]),
    ([_porosity()], 2, ["'format_version': 2"]),
    ([_porosity(value=41, sigma=1, units="%")], 1, ["(porosity)", "'units'", "'%'", "'1'"]),
    ([_porosity(value=41)], 1, ["(porosity)", "'value'", "outside the range", "[0, 1]"]),
    ([_porosity(value=float("nan"))], 1, ["(porosity)", "'value'", "not a finite number"]),
    ([_porosity(name="porosty")], 1, ["'name'", "porosty", "known:"]),
    ([_porosity(sample="sample9")], 1, ["'sample'", "sample9", "sample1"]),
    ([{"name": "gsd", "test": "specimen", "sample": "sample1", "x": [2.0, 4.0], "y": [0.0, 100.0],
       "sigma": 2.0, "units": "%", "x_units": "m", "kind": "laboratory", "source": "t"}], 1,
     ["(gsd)", "'x_units'", "'mm'"]),
])
def test_bad_measurements_file_refused(tmp_path, entries, version, needles):
    path = _measurements(tmp_path, entries, version)
    check_refused(tmp_path, ["measurements", "check", path], path, *needles)


def test_compare_with_percent_porosity_refused_before_any_output(tmp_path):
    run = make_run(tmp_path / "runs", "r1", values={"porosity": 0.4294})
    path = _measurements(tmp_path, [_porosity(value=41, sigma=1, units="%")])
    check_refused(tmp_path, ["compare", path, run, "--out", str(tmp_path / "cmp"),
                             "--history", str(tmp_path / "h.jsonl")], "porosity", "'units'")


def test_compare_nan_in_analysis_json_refused(tmp_path):
    run = make_run(tmp_path / "runs", "r1")
    with open(os.path.join(run, "analysis", "analysis.json"), "w") as fh:
        fh.write('{"porosity": NaN}')
    path = _measurements(tmp_path, [_porosity()])
    check_refused(tmp_path, ["compare", path, run, "--out", str(tmp_path / "cmp"), "--no-history"],
                  "analysis.json", "'porosity'", "not a finite number")


@pytest.mark.parametrize("candidate, needle", [
    ("cohesion.strength=-5,100", "outside the effect's range [0, 20000]"),
    ("rolling_resistance.mu_r=0.5,2", "mu_r = 2"),
    ("cohesion.strength=nan,100", "finite"),
    ("cohesion.strenght=1,2", "not a parameter of cohesion"),
    ("rolling_resistance.radius=hexagonal", "not one of yade_min, pfc_effective"),
    ("material.mu_f=0.4@material.mu_f=0.5", "given twice"),
    ("material.mu_f=0.4,inf", "not a finite number"),
    ("cohesion.strength=100,100", "must differ"),
    ("../x.y=1,2", "plain names"),
])
def test_diagnose_candidate_strengths_checked(tmp_path, candidate, needle):
    base = make_run(tmp_path / "runs", "b1", values={"porosity": 0.4})
    path = _measurements(tmp_path, [_porosity()])
    check_refused(tmp_path, ["diagnose", path, "--baseline", base, "--plan", str(tmp_path / "plan"),
                             "--candidate", candidate], f"--candidate {candidate}", needle)


def test_diagnose_library_is_the_effects_own_listing():
    """scoria's copy of the listing is what ``launch.py effects --json`` prints now; the library and
    the ranges diagnose checks come from it (a new or changed effect fails here until refreshed)."""
    from conftest import LAUNCH, SYSTEM_PYTHON
    out = subprocess.run([SYSTEM_PYTHON, LAUNCH, "effects", "--json"], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    fresh = json.loads(out.stdout)
    from scoria import diagnose
    assert diagnose.EFFECTS == fresh, ("analysis/scoria/effects_library.json is stale: run "
                                       "/usr/bin/python3 yade_scripts/launch.py effects --json > "
                                       "analysis/scoria/effects_library.json")
    with_diag = {n for n, e in fresh.items() if e["diagnosis"]}
    assert set(diagnose.LIBRARY) == with_diag == set(diagnose.PARAM_RANGES)
    for name, (param, absent, plan) in diagnose.LIBRARY.items():
        lo, hi = fresh[name]["params"][param]["range"]
        assert diagnose.PARAM_RANGES[name][param] == (lo, hi)
        assert all(lo <= v <= hi for v in plan)


# ----------------------------------------------------------------------------- numeric options


@pytest.mark.parametrize("literal", ["1e3", "1_000", "1000.0", "1E3"])
def test_counts_accept_every_float_literal(tmp_path, specimen, literal):
    out = tmp_path / "o"
    args = ["analyze", specimen, "--out", str(out), "--cmc-edge", "4", "--points", literal,
            "--sensitivity-points", literal, "--no-psd", "--quiet", "--no-figures", "--seed", "1e0"]
    res = run_scoria(*args)
    assert res.returncode == 0, res.stderr
    assert json.load(open(out / "analysis.json"))["porosity_n_points"] == 1000


@pytest.mark.parametrize("args, option", [
    (["analyze", "RUN", "--points", "nan"], "--points"),
    (["analyze", "RUN", "--seed", "inf"], "--seed"),
    (["analyze", "RUN", "--seed", "-1"], "--seed"),
    (["analyze", "RUN", "--cmc-edge", "nan"], "--cmc-edge"),
    (["analyze", "RUN", "--cmc-edge-m", "inf"], "--cmc-edge-m"),
    (["analyze", "RUN", "--cmc-centre", "nan", "0", "0"], "--cmc-centre"),
    (["analyze", "RUN", "--domain", "0", "0", "0", "inf", "1", "1"], "--domain"),
    (["analyze", "RUN", "--contact-tolerance", "nan"], "--contact-tolerance"),
    (["analyze", "RUN", "--psd-points", "-inf"], "--psd-points"),
    (["analyze", "RUN", "--sensitivity-points", "1.5"], "--sensitivity-points"),
    (["psd", "RUN", "--points", "nan"], "--points"),
    (["repose", "RUN", "--sectors", "nan"], "--sectors"),
    (["calibrate", "RUN", "--target", "nan"], "--target"),
    (["calibrate", "RUN", "--sigma", "inf"], "--sigma"),
    (["measurements", "from-runs", "RUN", "--out", "m.yaml", "--seed", "nan"], "--seed"),
    (["diagnose", "M", "--baseline", "RUN", "--plan", "p", "--seeds", "1,nan"], "--seeds"),
])
def test_numeric_options_refuse_nan_inf(tmp_path, specimen, args, option):
    args = [specimen if a == "RUN" else PAPER if a == "M" else a for a in args]
    check_refused(tmp_path, args, f"argument {option}")


# ----------------------------------------------------------------------------- 4. one line, never a traceback


def test_diagnose_seeds_not_a_number(tmp_path, specimen):
    check_refused(tmp_path, ["diagnose", PAPER, "--baseline", specimen, "--plan", "p", "--seeds", "1,x"],
                  "--seeds", "'x'", subprocess_=True)


def test_repose_sectors_zero(tmp_path, heap):
    check_refused(tmp_path, ["repose", heap, "--sectors", "0"], "--sectors", ">= 1", subprocess_=True)


def test_history_on_a_binary_file(tmp_path):
    path = tmp_path / "h.jsonl"
    path.write_bytes(bytes(range(128, 256)) * 20)
    check_refused(tmp_path, ["history", str(path)], str(path), "not a text file", subprocess_=True)


def test_psd_points_1e12_refused_before_allocating(tmp_path, specimen):
    check_refused(tmp_path, ["psd", specimen, "--points", "1e12"], "--points", "1e12", subprocess_=True)


# ----------------------------------------------------------------------------- output files


def test_history_figure_never_overwrites_the_history_or_a_user_file(tmp_path):
    rec = {"label": "bare", "chi2_per_dof": 2.0, "dof": 1, "residuals": {"porosity [specimen sample1]": 1.4}}
    hist = tmp_path / "h.png"                     # default figure = h.png = the history itself
    hist.write_text(json.dumps(rec) + "\n")
    check_refused(tmp_path, ["history", str(hist)], "also an input")
    (tmp_path / "notes.png").write_text("not a figure")
    check_refused(tmp_path, ["history", str(hist), "--figure", str(tmp_path / "notes.png")],
                  "--figure", "not written by this scoria command")


def test_history_with_nan_residual_refused(tmp_path):
    hist = tmp_path / "h.jsonl"
    hist.write_text('{"chi2_per_dof": 1.0, "residuals": {"porosity": NaN}}\n')
    check_refused(tmp_path, ["history", str(hist)], "line 1", "'residuals.porosity'")


def test_diagnose_out_never_overwrites_a_user_file_or_table(tmp_path):
    base = make_run(tmp_path / "runs", "b1", values={"porosity": 0.4})
    path = _measurements(tmp_path, [_porosity()])
    (tmp_path / "notes.json").write_text('{"mine": 1}')
    check_refused(tmp_path, ["diagnose", path, "--baseline", base, "--runs", base,
                             "--out", str(tmp_path / "notes.json")], "--out", "notes.json")
    plan = tmp_path / "plan"
    plan.mkdir()
    (plan / "diagnose_specimen.table").write_text("description sample profile\nmine sample1 smoke\n")
    check_refused(tmp_path, ["diagnose", path, "--baseline", base, "--plan", str(plan)],
                  "diagnose_specimen.table", "not written by this scoria command")


def test_diagnose_rerun_of_another_candidate_or_with_a_plan_is_refused(tmp_path):
    """--rerun must be runs of the diagnosis's best candidate at one strength, with --runs."""
    fx = {"rolling_resistance": {"mu_r": 0.6}}
    base = [make_run(tmp_path / "runs", f"b{s}", values={"porosity": 0.40 + 0.001 * s}, effects=fx, seed=s)
            for s in (1, 2)]
    plan = [make_run(tmp_path / "runs", f"c{k:g}-{s}", values={"porosity": 0.40 + 0.03 * k / 1000 + 0.001 * s},
                     effects={**fx, "cohesion": {"strength": k}}, seed=s) for s in (1, 2) for k in (500.0, 1000.0)]
    walls = [make_run(tmp_path / "runs", f"w{s}", values={"porosity": 0.42}, effects={**fx, "wall_friction":
                                                                                      {"mu_w": 0.35}}, seed=s)
             for s in (1, 2)]
    two = [make_run(tmp_path / "runs", f"r{k:g}", values={"porosity": 0.42},
                    effects={**fx, "cohesion": {"strength": k}}, seed=9) for k in (600.0, 900.0)]
    path = _measurements(tmp_path, [_porosity(value=0.4225, sigma=0.002)])
    args = ["diagnose", path, "--baseline", *base, "--runs", *plan, "--candidate", "cohesion",
            "--out", str(tmp_path / "d.json")]
    check_refused(tmp_path, [*args, "--rerun", *walls], "--rerun", "not a run of cohesion")
    check_refused(tmp_path, [*args, "--rerun", *two], "--rerun", "different strengths")
    check_refused(tmp_path, ["diagnose", path, "--baseline", *base, "--plan", str(tmp_path / "p"),
                             "--rerun", *walls], "--rerun", "not a plan")


def test_from_runs_never_overwrites_an_input_or_a_hand_written_file(tmp_path):
    runs = [make_run(tmp_path / "runs", f"r{k}", values={"porosity": 0.40 + 0.01 * k}, seed=k) for k in range(2)]
    hand = tmp_path / "paper_copy.yaml"
    hand.write_text(open(PAPER).read())
    check_refused(tmp_path, ["measurements", "from-runs", *runs, "--out", str(hand)],
                  "--out", "not written by this scoria command")
    check_refused(tmp_path, ["measurements", "from-runs", *runs, "--out", str(hand), "--noise-from", str(hand)],
                  "--out", "also an input")
    out = tmp_path / "synthetic.yaml"
    for _ in range(2):                                # its own earlier output is replaced
        res = run_scoria("measurements", "from-runs", *runs, "--out", str(out))
        assert res.returncode == 0, res.stderr


def test_from_runs_unknown_observable_refused(tmp_path):
    run = make_run(tmp_path / "runs", "r0", values={"porosity": 0.40})
    check_refused(tmp_path, ["measurements", "from-runs", run, "--out", str(tmp_path / "m.yaml"),
                             "--observables", "porosity,porosty"], "--observables", "'porosty'", "known:")


def test_compare_history_must_be_a_history(tmp_path):
    run = make_run(tmp_path / "runs", "r1", values={"porosity": 0.40})
    path = _measurements(tmp_path, [_porosity()])
    (tmp_path / "h.jsonl").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(200))
    check_refused(tmp_path, ["compare", path, run, "--out", str(tmp_path / "cmp"),
                             "--history", str(tmp_path / "h.jsonl")], "h.jsonl", "not a text file")
    check_refused(tmp_path, ["compare", path, run, "--out", str(tmp_path / "cmp"), "--history", path],
                  "--history", "also an input")
    res = run_scoria("compare", path, run, "--out", str(tmp_path / "cmp"), "--history", str(tmp_path / "ok.jsonl"))
    assert res.returncode == 0, res.stderr
    assert json.load(open(tmp_path / "cmp" / ".scoria-output.json"))["command"] == "compare"
