"""Regression suite of bad inputs on the YADE side (issue 12): every case is refused by the
launcher's validation before any yade process starts, so nothing here runs a simulation.

Each refusal asserts: the exit status (2), ONE line on stderr naming the file/option/row and the
field, no Python traceback, and that no file of the user's tree changed (the tree is hashed
before and after). The launcher runs under Debian's /usr/bin/python3 (as ./run_all.sh runs it)
with a fake ``yade`` / ``yade-batch`` that records being called: a refused case must never reach
it; an accepted case reaches it and must leave the user's files alone.
"""
import hashlib
import json
import os
import signal
import stat
import subprocess
import time

import pytest

from conftest import LAUNCH, ROOT, SYSTEM_PYTHON

FAKE_YADE = r'''#!/usr/bin/python3
import json, os, sys, time
argv = sys.argv[1:]
params = open(argv[-2]).read() if len(argv) > 2 and argv[-2].endswith(".yaml") and os.path.isfile(argv[-2]) else None
with open(os.environ["FAKE_LOG"], "a") as fh:
    fh.write(json.dumps({"argv": argv, "params": params, "pid": os.getpid(),
                         "sigint_ignored": __import__("signal").getsignal(2) == __import__("signal").SIG_IGN}) + "\n")
mode = os.environ.get("FAKE_MODE", "exit")
if mode == "sleep":
    out = argv[-1]
    if os.environ.get("FAKE_CKPT"):
        os.makedirs(os.path.join(out, ".checkpoint"), exist_ok=True)
        open(os.path.join(out, ".checkpoint", "scene.yade.gz"), "w").write("x")
    if os.environ.get("FAKE_SPAWN"):          # like yade-batch: jobs are children (sh -c ...)
        import subprocess
        child = subprocess.Popen(["sleep", "120"])
        open(os.environ["FAKE_SPAWN"], "w").write(str(child.pid))
    open(os.environ["FAKE_READY"], "w").write(str(os.getpid()))
    time.sleep(120)
sys.exit(int(os.environ.get("FAKE_EXIT", "0")))
'''


@pytest.fixture
def env(tmp_path):
    """(tree, run): ``tree`` the user's folder (hashed), ``run(*args)`` runs the launcher in it."""
    tools = tmp_path / "tools"
    tools.mkdir()
    fake = tools / "yade"
    fake.write_text(FAKE_YADE)
    fake.chmod(0o755)
    tree = tmp_path / "tree"
    tree.mkdir()
    log = tools / "calls.jsonl"

    def run(*args, extra_env=None, fake_yade=True, timeout=60):
        cmd = [SYSTEM_PYTHON, LAUNCH, *args]
        if fake_yade and args and args[0] in ("specimen", "repose") and "--help" not in args:
            cmd += ["--yade", str(fake)]
        if fake_yade and args and args[0] == "batch" and "--help" not in args:
            cmd += ["--yade-batch", str(fake)]
        e = dict(os.environ, FAKE_LOG=str(log), SCORIA_RUNS=str(tree / "runs"), **(extra_env or {}))
        res = subprocess.run(cmd, capture_output=True, text=True, cwd=str(tree), env=e, timeout=timeout)
        res.calls = [json.loads(x) for x in log.read_text().splitlines()] if log.exists() else []
        return res

    run.fake = fake
    run.log = log
    return tree, run


def tree_hash(folder):
    """Hash of every path, file type, mode and file content under ``folder``."""
    h = hashlib.sha256()
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames.sort()
        for name in sorted(dirnames + filenames):
            p = os.path.join(dirpath, name)
            st = os.lstat(p)
            h.update(os.path.relpath(p, folder).encode() + b"\0" + oct(st.st_mode).encode())
            if stat.S_ISREG(st.st_mode):
                with open(p, "rb") as fh:
                    h.update(hashlib.sha256(fh.read()).digest())
    return h.hexdigest()


def refused(res, *words):
    """Exit 2, one stderr line 'error: ...' holding every word, no traceback, yade not called."""
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert res.returncode == 2, (res.returncode, res.stdout, res.stderr)
    assert "Traceback" not in res.stderr + res.stdout, res.stderr
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert res.calls == [], "yade was started although the input is bad"
    return lines[0]


SPECIMEN = ["specimen", "--sample", "sample1", "--profile", "smoke"]


def check_refused(tree, run, args, *words, setup=None):
    if setup:
        setup(tree)
    before = tree_hash(tree)
    res = run(*args)
    line = refused(res, *words)
    assert tree_hash(tree) == before, "a refused command changed the user's files"
    return line


# ----------------------------------------------------------------------------- 1. --out


def test_out_is_a_regular_file_is_refused_and_kept(env):
    tree, run = env
    (tree / "results.txt").write_text("my results\n")
    check_refused(tree, run, SPECIMEN + ["--out", "results.txt"], "--out results.txt", "is a file")
    assert (tree / "results.txt").read_text() == "my results\n"
    assert not [p for p in os.listdir(tree) if p.startswith(".")], "nothing hidden beside it"


def test_out_folder_of_user_files_is_refused(env):
    tree, run = env
    (tree / "mine").mkdir()
    (tree / "mine" / "notes.txt").write_text("notes\n")
    check_refused(tree, run, SPECIMEN + ["--out", "mine"], "--out mine", "notes.txt", str(tree / "mine"))


@pytest.mark.parametrize("where", [".", "TREE"])
def test_out_dot_or_a_tree_of_runs_is_refused(env, where):
    tree, run = env
    (tree / "runs" / "a").mkdir(parents=True)
    (tree / "runs" / "a" / "meta.yaml").write_text("kind: specimen\n")
    out = "." if where == "." else str(tree)
    check_refused(tree, run, SPECIMEN + ["--out", out], f"--out {out}", "not a specimen run")


def test_out_of_another_command_is_refused(env):
    tree, run = env
    (tree / "heap").mkdir()
    (tree / "heap" / "meta.yaml").write_text("format_version: 1\nkind: repose\n")
    check_refused(tree, run, SPECIMEN + ["--out", "heap"], "--out heap", "is a repose run folder")


def test_out_with_unreadable_meta_is_not_taken_for_a_run(env):
    tree, run = env
    (tree / "odd").mkdir()
    (tree / "odd" / "meta.yaml").write_bytes(b"\xff\xfe: [\n")
    check_refused(tree, run, SPECIMEN + ["--out", "odd"], "--out odd", "meta.yaml")


def test_out_below_a_file_is_refused(env):
    tree, run = env
    (tree / "afile").write_text("x")
    check_refused(tree, run, SPECIMEN + ["--out", "afile/run"], "afile/run", "is a file, not a folder")


def test_out_that_cannot_be_created_is_refused(env):
    tree, run = env
    # /proc accepts no new folder, even for root: the launcher's probe finds it before yade
    check_refused(tree, run, SPECIMEN + ["--out", "/proc/scoria_no_such/run"], "/proc/scoria_no_such/run",
                  "cannot")


def test_out_in_a_read_only_folder_is_refused(env):
    tree, run = env
    locked = tree / "locked"
    locked.mkdir()
    if os.geteuid() == 0:
        if subprocess.run(["chattr", "+i", str(locked)], capture_output=True).returncode != 0:
            pytest.skip("root and no chattr +i here: cannot make a folder read-only")
        undo = ["chattr", "-i", str(locked)]
    else:
        locked.chmod(0o555)
        undo = ["chmod", "755", str(locked)]
    try:
        check_refused(tree, run, SPECIMEN + ["--out", "locked/run"], "locked/run", "not writable")
        check_refused(tree, run, SPECIMEN + ["--out", "locked"], "--out locked", "not writable")
    finally:
        subprocess.run(undo, check=True)


def test_previous_run_folder_of_the_same_command_is_accepted_and_user_files_kept(env):
    tree, run = env
    out = tree / "run1"
    out.mkdir()
    (out / "meta.yaml").write_text("format_version: 1\nkind: specimen\n")
    (out / "notes.txt").write_text("mine\n")
    (out / "analysis").mkdir()
    (out / "analysis" / "analysis.json").write_text("{}")
    before = tree_hash(tree)
    res = run(*SPECIMEN, "--out", "run1")
    assert res.returncode == 0 and len(res.calls) == 1, res.stderr
    assert res.calls[0]["argv"][-1] == str(out)
    assert tree_hash(tree) == before


@pytest.mark.parametrize("content", ["checkpoint", "other_params", "bare_checkpoint", "empty", "absent"])
def test_killed_run_empty_and_new_folders_are_accepted(env, content):
    tree, run = env
    out = tree / "deep" / "run2" if content == "absent" else tree / "run2"
    if content != "absent":
        out.mkdir()
    if content in ("checkpoint", "other_params"):
        # other_params: a run restarted with other params keeps its old checkpoint aside
        kept = out / (".checkpoint" if content == "checkpoint" else ".checkpoint.other-params")
        kept.mkdir()
        (kept / "params.yaml").write_text("command: specimen\nseed: 1\n")
    if content == "bare_checkpoint":
        (out / ".checkpoint").mkdir()
    before = tree_hash(tree)
    res = run(*SPECIMEN, "--out", str(out))
    assert res.returncode == 0 and len(res.calls) == 1, res.stderr
    # the launcher took back the folders it made for a run that wrote nothing
    assert tree_hash(tree) == before


def test_checkpoint_of_another_command_is_refused(env):
    tree, run = env
    (tree / "r").mkdir()
    (tree / "r" / ".checkpoint").mkdir()
    (tree / "r" / ".checkpoint" / "params.yaml").write_text("command: repose\n")
    check_refused(tree, run, SPECIMEN + ["--out", "r"], "--out r", "repose run folder")


# ----------------------------------------------------------------------------- 2. numbers


@pytest.mark.parametrize("setting, words", [
    ("mu_r=nan", ["--set mu_r=nan", "rolling_resistance.mu_r", "finite"]),
    ("rolling_resistance.mu_r=nan", ["rolling_resistance.mu_r", "finite"]),
    ("cohesion.strength=nan", ["--set cohesion.strength=nan", "cohesion.strength", "finite"]),
    ("cohesion.strength=inf", ["cohesion.strength", "finite"]),
    ("kn=inf", ["--set kn=inf", "material.kn", "finite"]),
    ("material.mu_f=-inf", ["material.mu_f", "finite"]),
    ("mu_f=1e400", ["material.mu_f", "finite"]),
    ("numerics.damping=nan", ["numerics.damping", "finite"]),
    ("seed=3.5", ["--set seed=3.5", "seed", "whole number"]),
    ("equilibrium.max_steps=2.5", ["equilibrium.max_steps", "whole number"]),
    ("mu_r=8", ["rolling_resistance", "mu_r", "out of range"]),
    ("preparation.method=ball_distribute", ["preparation.method", "gravity, fill_then_switch, relax_in_box"]),
    ("preparation.fill_mu_f=-0.1", ["preparation.fill_mu_f", "out of range"]),
    ("preparation.fill_mu_r=2", ["preparation.fill_mu_r", "out of range"]),
    ("preparation.relax_porosity=0.2", ["preparation.relax_porosity", "out of range"]),
    ("preparation.growth_stages=0", ["preparation.growth_stages", "out of range"]),
    ("preparation.growth_stages=2.5", ["preparation.growth_stages", "whole number"]),
    ("preparation.relax_overlap=0", ["preparation.relax_overlap", "out of range"]),
])
def test_non_finite_and_non_whole_numbers_are_refused(env, setting, words):
    tree, run = env
    check_refused(tree, run, SPECIMEN + ["--out", "run", "--set", setting], *words)


@pytest.mark.parametrize("seed", ["3.5", "x", "nan", "-1", "inf"])
def test_bad_seed_option_is_one_line(env, seed):
    tree, run = env
    check_refused(tree, run, SPECIMEN + ["--out", "run", "--seed", seed], "--seed")


@pytest.mark.parametrize("seed, expect", [("3", 3), ("3.0", 3), ("1e0", 1), ("1_0", 10)])
def test_seed_accepts_every_whole_float_literal(env, seed, expect):
    tree, run = env
    res = run(*SPECIMEN, "--out", "run", "--seed", seed)
    assert res.returncode == 0 and len(res.calls) == 1, res.stderr
    assert f"\nseed: {expect}\n" in "\n" + res.calls[0]["params"]


@pytest.mark.parametrize("setting, key, value", [
    ("kn=2e7", "kn", "20000000.0"), ("equilibrium.max_steps=1e6", "max_steps", "1000000"),
    ("mu_r=.5", "mu_r", "0.5"), ("mu_f=5E-1", "mu_f", "0.5")])
def test_float_literals_python_accepts_are_accepted(env, setting, key, value):
    tree, run = env
    res = run(*SPECIMEN, "--out", "run", "--set", setting)
    assert res.returncode == 0 and len(res.calls) == 1, res.stderr
    assert f"{key}: {value}" in res.calls[0]["params"]


@pytest.mark.parametrize("text, words", [
    ("material:\n  mu_f: .nan\n", ["extra.yaml:2", "material.mu_f", "finite"]),
    ("material:\n  kn: .inf\n", ["extra.yaml:2", "material.kn", "finite"]),
    ("effects:\n  cohesion: {strength: .nan}\n", ["extra.yaml:2", "cohesion", "strength", "finite"]),
    ("gsd:\n  sieve_mm: [6.3, .nan, 19.05]\n  passing_percent: [0, 50, 100]\n",
     ["extra.yaml", "gsd.sieve_mm[1]", "finite"]),
    ("equilibrium:\n  max_steps: 2.5\n", ["extra.yaml:2", "equilibrium.max_steps", "whole number"]),
])
def test_non_finite_values_in_a_params_file_name_file_line_and_key(env, text, words):
    tree, run = env
    (tree / "extra.yaml").write_text(text)
    check_refused(tree, run, SPECIMEN + ["--out", "run", "--params", "extra.yaml"], *words)


def test_yaml_strings_that_are_python_float_literals_are_numbers(env):
    """YAML 1.1 reads 2e7 and 1.5e3 (no dot / no exponent sign) as strings: still numbers."""
    tree, run = env
    (tree / "extra.yaml").write_text("material:\n  kn: 2e7\nequilibrium:\n  max_steps: 1.5e3\n")
    res = run(*SPECIMEN, "--out", "run", "--params", "extra.yaml")
    assert res.returncode == 0 and len(res.calls) == 1, res.stderr
    assert "kn: 20000000.0" in res.calls[0]["params"] and "max_steps: 1500\n" in res.calls[0]["params"]


def test_binary_params_file_is_one_line(env):
    tree, run = env
    (tree / "extra.yaml").write_bytes(bytes(range(256)))
    check_refused(tree, run, SPECIMEN + ["--out", "run", "--params", "extra.yaml"], "extra.yaml", "not a text")


# ----------------------------------------------------------------------------- 2. geometry


@pytest.mark.parametrize("sets, words", [
    (["specimen.box_side=0.015"], ["specimen.box_side = 0.015", "Dmax = 19.05 mm", "at least", "0.0381 m"]),
    (["specimen.box_side=0.03"], ["specimen.box_side = 0.03", "0.0381 m"]),
    (["specimen.size_scale=2"], ["specimen.box_side = 0.06", "Dmax = 38.1 mm", "0.0762 m"]),
])
def test_box_that_cannot_hold_the_gsd_is_refused_with_the_minimum(env, sets, words):
    tree, run = env
    args = SPECIMEN + ["--out", "run"] + [x for s in sets for x in ("--set", s)]
    check_refused(tree, run, args, *words)


def test_repose_cylinder_that_cannot_hold_the_gsd_is_refused(env):
    tree, run = env
    check_refused(tree, run, ["repose", "--profile", "smoke", "--out", "heap", "--set",
                              "repose.cylinder_radius=0.02"],
                  "repose.cylinder_radius = 0.02", "Dmax = 19.05 mm", "at least 0.02694 m")


def test_smallest_shipped_geometries_pass(env):
    """The smoke profiles (3.1 Dmax box, 3.0 Dmax repose fill) and the tests' tiny 2.6 Dmax box."""
    tree, run = env
    for args in (SPECIMEN, ["repose", "--profile", "smoke"],
                 SPECIMEN + ["--set", "specimen.box_side=0.05", "--set", "specimen.target_height=0.05"]):
        res = run(*args, "--out", "ok")
        assert res.returncode == 0, res.stderr


# ----------------------------------------------------------------------------- 2. tables


def table_case(tree, text, name="specimens_bad.table"):
    (tree / name).write_text(text)
    return name


@pytest.mark.parametrize("body, words", [
    ("description sample profile\nsame 'sample1' 'smoke'\nsame 'sample2' 'smoke'\n",
     [":4: column 'description'", "'same' repeats line 3"]),
    ("description sample profile\n../../escape 'sample1' 'smoke'\n",
     [":3: column 'description'", "'../../escape' is not a plain folder name"]),
    ("description sample profile\n.. 'sample1' 'smoke'\n", [":3: column 'description'", "'..'"]),
    ("description sample profile\n. 'sample1' 'smoke'\n", [":3: column 'description'", "'.'"]),
    ("description sample profile\n-rf 'sample1' 'smoke'\n", [":3: column 'description'", "'-rf'"]),
    ("description sample profile\na/b 'sample1' 'smoke'\n", [":3: column 'description'", "'a/b'"]),
    ("description sample profile\nx;y 'sample1' 'smoke'\n", [":3: column 'description'", "'x;y'"]),
    ("description profile seed\na 'smoke' 1\n", ["no column 'sample'"]),
    ("description sample seed\na 'sample1' 1\n", ["no column 'profile'"]),
    ("description sample profile\n", ["no job rows"]),
    ("# only a comment\n", ["empty table"]),
    ("description sample profile mu_r\na 'sample1' 'smoke' nan\n",
     [":3: column 'mu_r'", "rolling_resistance.mu_r", "finite"]),
    ("description sample profile cohesion.strength\na 'sample1' 'smoke' inf\n",
     [":3: column 'cohesion.strength'", "finite"]),
    ("description sample profile seed\na 'sample1' 'smoke' 3.5\n", [":3: column 'seed'", "whole number"]),
    ("description sample profile specimen.box_side\na 'sample1' 'smoke' 0.02\n",
     [":3: column 'specimen.box_side'", "cannot hold the GSD"]),
    ("description sample profile\na * 'smoke'\n", [":3", "no sample"]),
])
def test_bad_tables_name_table_line_and_column(env, body, words):
    tree, run = env
    name = table_case(tree, "# script: specimen\n" + body)
    check_refused(tree, run, ["batch", name], name, *words)


def test_binary_table_is_one_line(env):
    tree, run = env
    (tree / "specimens_bin.table").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe" * 10)
    check_refused(tree, run, ["batch", "specimens_bin.table"], "specimens_bin.table", "not a text table")


def test_table_row_whose_run_folder_holds_user_files_is_refused(env):
    tree, run = env
    name = table_case(tree, "# script: specimen\ndescription sample profile\n"
                            "fine 'sample1' 'smoke'\ntaken 'sample2' 'smoke'\n")
    (tree / "runs" / "specimens_bad" / "taken").mkdir(parents=True)
    (tree / "runs" / "specimens_bad" / "taken" / "notes.txt").write_text("mine")
    check_refused(tree, run, ["batch", name], f"{name}:4", "column 'description'", "notes.txt")


def test_table_whose_runs_folder_is_a_file_is_refused(env):
    tree, run = env
    name = table_case(tree, "# script: specimen\ndescription sample profile\nfine 'sample1' 'smoke'\n")
    (tree / "runs").mkdir()
    (tree / "runs" / "specimens_bad").write_text("not a folder")
    check_refused(tree, run, ["batch", name], f"{name}:3", "is a file")


def test_tables_without_description_get_yade_batch_names(env):
    """Without a description column the names are yade-batch's (quotes dropped, repeats get
    __line=N__): plain, unique, and the job then starts."""
    tree, run = env
    name = table_case(tree, "# script: specimen\nsample profile seed\n'sample1' 'smoke' 1\n"
                            "'sample1' 'smoke' 1\n")
    res = run("batch", name, "--jobs", "1")
    assert res.returncode in (0, 1) and len(res.calls) == 1, res.stderr
    assert "Traceback" not in res.stderr


@pytest.mark.parametrize("jobs", ["0", "1.5", "two"])
def test_bad_jobs_option_is_one_line(env, jobs):
    tree, run = env
    name = table_case(tree, "# script: specimen\ndescription sample profile\nfine 'sample1' 'smoke'\n")
    check_refused(tree, run, ["batch", name, "--jobs", jobs], "--jobs")


def test_threads_reach_yade_and_yade_batch(env):
    """--threads N is yade -jN (1 by default); batch --job-threads N gives yade-batch N threads per
    job and N x --jobs cores in all. Not a param: the resolved params are the same either way."""
    tree, run = env
    one = run(*SPECIMEN, "--out", "a")
    two = run(*SPECIMEN, "--out", "b", "--threads", "2")
    assert one.returncode == 0 and two.returncode == 0, two.stderr
    assert one.calls[-1]["argv"][:3] == ["-j1", "-n", "-x"] and two.calls[-1]["argv"][:3] == ["-j2", "-n", "-x"]
    assert one.calls[-1]["params"] == two.calls[-1]["params"] is not None
    name = table_case(tree, "# script: specimen\ndescription sample profile\nfine 'sample1' 'smoke'\n")
    res = run("batch", name, "--jobs", "1", "--job-threads", "2")
    assert res.returncode in (0, 1), res.stderr
    argv = res.calls[-1]["argv"]
    assert "-j2" in argv and "--job-threads=2" in argv


@pytest.mark.parametrize("threads", ["0", "1.5", "two", "65"])
def test_bad_thread_options_are_one_line(env, threads):
    tree, run = env
    check_refused(tree, run, SPECIMEN + ["--out", "run", "--threads", threads], "--threads")
    name = table_case(tree, "# script: specimen\ndescription sample profile\nfine 'sample1' 'smoke'\n")
    check_refused(tree, run, ["batch", name, "--job-threads", threads], "--job-threads")


def test_shipped_tables_pass_the_batch_checks():
    import scene.table as table
    folder = os.path.join(ROOT, "params", "batch")
    for name in sorted(os.listdir(folder)):
        rows = table.parse_table(os.path.join(folder, name))
        table.check_jobs(rows, name)


# ----------------------------------------------------------------------------- 3. one line


@pytest.mark.parametrize("args, words", [
    (["specimen", "--sample", "sample1", "--profile", "smoke"], ["--out"]),
    (["specimen", "--profile", "smoke", "--out", "x"], ["--sample"]),
    (SPECIMEN + ["--out", "x", "--bogus"], ["--bogus"]),
    (["specimen", "--sample", "sample9", "--profile", "smoke", "--out", "x"], ["--sample sample9", "sample1"]),
    (["specimen", "--sample", "sample1", "--profile", "huge", "--out", "x"], ["--profile huge", "smoke"]),
    (SPECIMEN + ["--out", "x", "--effect", "nope"], ["unknown effect 'nope'"]),
    (SPECIMEN + ["--out", "x", "--no-effect", "nope"], ["--no-effect nope"]),
    (SPECIMEN + ["--out", "x", "--params", "missing.yaml"], ["missing.yaml", "cannot read"]),
    (["nonsense"], ["unknown command 'nonsense'"]),
    (["effects", "extra"], ["effects"]),
    (["batch"], ["table"]),
    (["batch", "missing.table"], ["missing.table"]),
])
def test_usage_errors_are_one_line(env, args, words):
    tree, run = env
    check_refused(tree, run, args, *words)


def test_missing_yade_is_one_line(env):
    tree, run = env
    before = tree_hash(tree)
    res = run(*SPECIMEN, "--out", "x", "--yade", "/nonexistent/yade", fake_yade=False)
    refused(res, "--yade /nonexistent/yade", "not found")
    assert tree_hash(tree) == before


# ----------------------------------------------------------------------------- 3. Ctrl-C


def _interrupt(env, args, extra_env, sig=signal.SIGINT):
    tree, run = env
    ready = tree.parent / "tools" / "ready"
    e = dict(os.environ, FAKE_LOG=str(run.log), FAKE_MODE="sleep", FAKE_READY=str(ready),
             SCORIA_RUNS=str(tree / "runs"), **extra_env)
    cmd = [SYSTEM_PYTHON, LAUNCH, *args]
    # as from a terminal: SIGINT at its default even when pytest itself was started with it ignored
    # (a background job of a non-interactive shell is; Python then keeps it ignored in children)
    proc = subprocess.Popen(cmd, cwd=str(tree), env=e, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0 = time.time()
    while not ready.exists() and time.time() - t0 < 30 and proc.poll() is None:
        time.sleep(0.05)
    assert ready.exists(), proc.communicate()
    child = int(ready.read_text())
    os.killpg(proc.pid, sig)        # as the terminal does: the whole foreground group
    out, err = proc.communicate(timeout=60)
    return proc.returncode, out, err, child


def _gone(pid):
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split(")")[-1].split()[0] == "Z"
    except OSError:
        return True


def _gone_soon(*pids, timeout=10.0):
    """Every pid gone within ``timeout`` s: a signalled child may take a moment to die on a busy
    machine (the launcher itself has already returned)."""
    t0 = time.time()
    while not all(_gone(p) for p in pids) and time.time() - t0 < timeout:
        time.sleep(0.05)
    return all(_gone(p) for p in pids)


@pytest.mark.parametrize("kept", ["checkpoint", "nothing", "export"])
def test_ctrl_c_exits_130_with_one_line_saying_what_was_kept(env, kept):
    tree, run = env
    ckpt = kept == "checkpoint"
    if kept == "export":
        (tree / "run").mkdir()
        (tree / "run" / "meta.yaml").write_text("format_version: 1\nkind: specimen\n")
        (tree / "run" / "spheres.txt").write_text("#format x_y_z_r\n0 0 0 1\n")
    before = tree_hash(tree)
    code, out, err, child = _interrupt(env, SPECIMEN + ["--out", "run", "--yade", str(run.fake)],
                                       {"FAKE_CKPT": "1"} if ckpt else {})
    assert code == 130, err
    assert "Traceback" not in err + out and "KeyboardInterrupt" not in err, err
    last = [ln for ln in err.splitlines() if ln.strip()][-1]
    assert last.startswith("interrupted: ")
    if ckpt:
        assert f"{tree / 'run' / '.checkpoint'} is kept" in last and "rerun the same command" in last
        assert (tree / "run" / ".checkpoint" / "scene.yade.gz").exists()
    elif kept == "export":
        assert f"the previous export in {tree / 'run'} is unchanged" in last
        assert tree_hash(tree) == before
    else:
        assert "nothing was exported" in last
        assert not (tree / "run").exists(), "the empty folder the launcher made is taken back"
        assert tree_hash(tree) == before
    assert _gone_soon(child), "yade was stopped"
    # the child ran with SIGINT ignored: yade cannot print a KeyboardInterrupt traceback
    assert json.loads(run.log.read_text().splitlines()[0])["sigint_ignored"] is True


def test_sigterm_stops_the_run_too(env):
    tree, run = env
    code, out, err, child = _interrupt(env, SPECIMEN + ["--out", "run", "--yade", str(run.fake)], {},
                                       sig=signal.SIGTERM)
    assert code == 143 and "Traceback" not in err
    assert [ln for ln in err.splitlines() if ln.strip()][-1].startswith("terminated: ")
    assert _gone_soon(child)


def test_ctrl_c_stops_a_batch_and_its_jobs(env):
    tree, run = env
    name = table_case(tree, "# script: specimen\ndescription sample profile\nfine 'sample1' 'smoke'\n")
    spawn = tree.parent / "tools" / "job.pid"
    code, out, err, child = _interrupt(env, ["batch", name, "--yade-batch", str(run.fake)],
                                       {"FAKE_SPAWN": str(spawn)})
    assert code == 130 and "Traceback" not in err, err
    last = [ln for ln in err.splitlines() if ln.strip()][-1]
    assert last.startswith("interrupted: every job stopped") and "0 of 1" in last
    job = int(spawn.read_text())
    assert _gone_soon(child, job), "yade-batch and its jobs were stopped"


# ----------------------------------------------------------------------------- 4. --help


@pytest.mark.parametrize("command", [None, "specimen", "repose", "batch"])
def test_help_documents_options_profiles_samples_exit_codes_and_resume(env, command):
    tree, run = env
    res = run(*([command] if command else []), "--help")
    assert res.returncode == 0 and "Traceback" not in res.stderr
    text = res.stdout
    for word in ("smoke", "quick", "paper", "sample1", "sample2", "launch.py effects", "resume",
                 "exit status", "130", " 2 ", " 3 "):
        assert word in text, (command, word)
    if command in ("specimen", "repose"):
        for opt in ("--sample", "--profile", "--out", "--seed", "--set", "--effect", "--no-effect",
                    "--params", "--yade", ".checkpoint", "meta.yaml"):
            assert opt in text, (command, opt)
    if command == "batch":
        for opt in ("--jobs", "--yade-batch", "description", "sample", "profile"):
            assert opt in text


def test_effects_list_and_help(env):
    tree, run = env
    res = run("effects")
    assert res.returncode == 0 and "rolling_resistance.mu_r" in res.stdout
    res = run("effects", "--help")
    assert res.returncode == 0 and "--effect NAME" in res.stdout


# ----------------------------------------------------------------------------- 1. the export


def _stage(out, files):
    from scene import outdir
    stage = outdir.begin_export(str(out))
    for name, text in files.items():
        (out / outdir.STAGING / name).write_text(text)
    return stage


def test_export_replaces_only_its_own_files(tmp_path):
    from scene import outdir
    out = tmp_path / "run"
    out.mkdir()
    old = {"spheres.txt": "old", "contacts.csv": "old", "wall_contacts.csv": "old",
           "members.csv": "old clumps", "specimen.vtu": "old", "meta.yaml": "kind: specimen\n"}
    for k, v in old.items():
        (out / k).write_text(v)
    (out / "notes.txt").write_text("user notes")
    (out / "analysis").mkdir()
    (out / "analysis" / "analysis.json").write_text("{}")
    (out / ".checkpoint").mkdir()
    (out / ".checkpoint" / "scene.yade.gz").write_text("ckpt")
    new = {"meta.yaml": "kind: specimen\nsteps: 2\n", "spheres.txt": "new", "contacts.csv": "new",
           "wall_contacts.csv": "new", "specimen.vtu": "new"}
    _stage(out, new)
    # while staged, the old export is intact and the folder is still this command's
    assert (out / "spheres.txt").read_text() == "old" and outdir.owner(str(out)) == "specimen"
    others = outdir.commit_export(str(out))
    assert others == ["analysis", "notes.txt"]
    assert (out / "notes.txt").read_text() == "user notes"
    assert (out / "analysis" / "analysis.json").read_text() == "{}"
    for k, v in new.items():
        assert (out / k).read_text() == v
    assert not (out / "members.csv").exists(), "the previous export's file it no longer writes"
    assert not (out / ".checkpoint").exists() and not (out / outdir.STAGING).exists()
    assert sorted(os.listdir(out)) == sorted(list(new) + ["notes.txt", "analysis"])


def test_interrupted_export_marks_the_folder_and_is_redone(tmp_path):
    from scene import outdir
    out = tmp_path / "run"
    _stage(out, {"meta.yaml": "kind: repose\n", "spheres.txt": "half"})
    (out / "notes.txt").write_text("n")
    assert outdir.owner(str(out)) == "repose"
    assert outdir.check(str(out), "repose") == str(out)
    with pytest.raises(outdir.OutDirError, match="repose run folder"):
        outdir.check(str(out), "specimen")
    stage = outdir.begin_export(str(out))          # the rerun starts a clean staging folder
    assert os.listdir(stage) == []
    assert (out / "notes.txt").read_text() == "n"


def test_folders_created_get_the_users_umask(tmp_path):
    from scene import outdir
    old = os.umask(0o027)
    try:
        created = outdir.prepare(str(tmp_path / "a" / "b"))
        outdir.begin_export(str(tmp_path / "c" / "d"))
    finally:
        os.umask(old)
    assert [os.path.basename(p) for p in created] == ["a", "b"]
    for p in ("a", "a/b", "c", "c/d", "c/d/.export.part"):
        assert stat.S_IMODE(os.stat(tmp_path / p).st_mode) == 0o750, p
    outdir.remove_if_empty(created)
    assert not (tmp_path / "a").exists()


def test_export_module_uses_the_staging_rule():
    """export.py (inside yade) goes through begin_export/commit_export: no rename of DIR itself,
    no hidden sibling of DIR, no rmtree of anything but the staging folder and .checkpoint."""
    text = open(os.path.join(ROOT, "yade_scripts", "scene", "export.py")).read()
    assert "begin_export(out_dir)" in text and "commit_export(out_dir)" in text
    assert "os.replace(out_dir" not in text and ".old-" not in text and "rmtree" not in text


def test_scripts_check_the_run_folder_themselves():
    """A yade-batch job has no launcher in front: the scripts check their run folder first."""
    for script in ("specimen.py", "repose.py"):
        text = open(os.path.join(ROOT, "yade_scripts", script)).read()
        main = text[text.index("def main"):]
        assert main.index("script.start(") < main.index("exit_if_exported")
    shared = open(os.path.join(ROOT, "yade_scripts", "scene", "script.py")).read()
    start = shared[shared.index("def start("):shared.index("def common_meta(")]
    assert start.index("P.validate(") < start.index("outdir.check(") < start.index("sys.exit(2)")


def test_relax_in_box_needs_a_relax_porosity_below_the_cloud_porosity(env):
    tree, run = env
    check_refused(tree, run, SPECIMEN + ["--out", "run", "--set", "preparation.method=relax_in_box",
                                         "--set", "preparation.relax_porosity=0.68"],
                  "preparation.relax_porosity", "specimen.cloud_porosity")


def test_relax_in_box_is_refused_for_the_repose_test(env):
    tree, run = env
    check_refused(tree, run, ["repose", "--profile", "smoke", "--out", "run", "--set",
                              "preparation.method=relax_in_box"], "relax_in_box", "specimen preparation")
