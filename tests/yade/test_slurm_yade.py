"""A table as a SLURM job array on a REAL private cluster (Debian's slurm and munge, as root).

The module's fixture starts a single-node cluster in a temporary folder (tests/helpers/
slurm_cluster.py: private config via SLURM_CONF, munge on a private socket, the three daemons
started here with pid files) and stops exactly those daemons at the end. ``./run_all.sh test``
installs the packages when they are missing (ensure_slurm); in CI (CI=true) a cluster that cannot
be installed or started FAILS these tests, elsewhere they skip.

The rows are tiny smoke specimens (165 spheres, ~15 s each), run one at a time (--max-parallel 1:
one simulation at a time on the 2 cores). Nothing here depends on a DEM trajectory: only on
exports, exit statuses, markers, logs and the queue.
"""
import os
import shutil
import subprocess
import tempfile
import time

import pytest
import yaml

from conftest import LAUNCH, ROOT, SYSTEM_PYTHON, need_yade
import slurm_cluster

pytestmark = [pytest.mark.yade, pytest.mark.slurm]

#: The tiny specimen of every row (the batch test's): 165 spheres of sample 1, smoke profile.
TINY = "'sample1' 'smoke' 0.3 0.05 0.05 6.3"
COLUMNS = ("description sample profile mu_r specimen.box_side specimen.target_height "
           "specimen.truncate_below_mm equilibrium.max_steps run.checkpoint_interval_s")


def _unavailable(reason):
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI must run the SLURM tests against a real cluster: {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def cluster():
    need_yade()
    if os.geteuid() != 0:
        _unavailable("the private cluster's daemons run as root")
    missing = slurm_cluster.missing_programs()
    if missing:
        _unavailable(f"not installed: {', '.join(missing)} (./run_all.sh test installs "
                     f"{' '.join(slurm_cluster.DEBS)})")
    folder = tempfile.mkdtemp(prefix="scoria-slurm-")
    c = slurm_cluster.Cluster(folder)
    try:
        try:
            c.start()
        except (slurm_cluster.ClusterError, OSError, subprocess.SubprocessError) as exc:
            logs = ""
            for name in sorted(os.listdir(c.path("log"))) if os.path.isdir(c.path("log")) else []:
                with open(c.path("log", name), errors="replace") as fh:
                    logs += f"\n--- {name}\n" + fh.read()[-1500:]
            _unavailable(f"the private cluster did not start: {exc}{logs}")
        yield c
    finally:
        c.stop()
        shutil.rmtree(folder, ignore_errors=True)


def _batch(cluster, tmp_path, *args, timeout=300, extra_env=None):
    env = dict(cluster.env, SCORIA_RUNS=str(tmp_path / "runs"), **(extra_env or {}))
    return subprocess.run([SYSTEM_PYTHON, LAUNCH, "batch", *args], capture_output=True, text=True,
                          env=env, cwd=ROOT, timeout=timeout)


def _queue(cluster):
    return cluster._client("squeue", "-h", "-r", "-o", "%i %T").stdout.split("\n")


def _queued_tasks(cluster):
    """The task ids in the queue, whatever their state (the time-limited task of the fixture
    may start while a test runs: CI saw it go from PENDING to RUNNING between two reads)."""
    return sorted(x.split()[0] for x in _queue(cluster) if x.strip())


def _states(res):
    """{description: state} from a --status / --wait listing."""
    out = {}
    for line in res.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0] in ("done", "pending", "running", "failed", "missing", "unknown"):
            out[parts[1]] = parts[0]
    return out


def _jobs(folder):
    with open(folder / ".slurm" / "jobs.tsv") as fh:
        return [line.rstrip("\n").split("\t") for line in fh][1:]


def _fake_done_row(table, line, run):
    """An export of row ``line`` with exactly the params the table resolves to (meta.yaml is all
    the skip reads): the row that is already done when the array is submitted."""
    from scene import params as P, table as T
    row = T.parse_table(str(table))[line]
    params = P.resolve("specimen", None, None, table_row={k: v for k, v in row.items() if v != "*"},
                       table_where=f"{table}:{line}")
    os.makedirs(run)
    with open(os.path.join(run, "meta.yaml"), "w") as fh:
        yaml.safe_dump({"format_version": 1, "kind": "specimen", "name": row["description"],
                        "params": P.to_plain(params)}, fh)


#: A yade that ignores SIGTERM (as a process stuck in a long step would): slurm's SIGKILL after
#: KillWait ends it and the task wrapper. Which of the two slurm kills first differs between
#: machines (no cgroups here); the wrapper records the SIGTERM (143) before waiting, so the row
#: reads the same either way.
STUBBORN_YADE = """#!/bin/sh
trap '' TERM
echo "stubborn yade $*"
sleep 600
"""


@pytest.fixture(scope="module")
def time_limited(cluster, tmp_path_factory):
    """A one-row array with a 1-minute time limit and a yade that ignores SIGTERM, submitted when
    the module starts (slurm checks limits about every 30 s: it ends 60-95 s later, while the
    other tests run on the node's other CPU). Returns (tmp folder, table, job id)."""
    tmp = tmp_path_factory.mktemp("time_limit")
    fake = tmp / "yade"
    fake.write_text(STUBBORN_YADE)
    fake.chmod(0o755)
    table = tmp / "specimens_tl.table"
    table.write_text(f"# script: specimen\n{COLUMNS}\nforever {TINY} * *\n")
    res = _batch(cluster, tmp, str(table), "--slurm", "--time", "1", extra_env={"YADE": str(fake)})
    assert res.returncode == 0, res.stdout + res.stderr
    (job, _, rows), = _jobs(tmp / "runs" / "specimens_tl")
    assert rows == "3:forever"
    return tmp, table, job


def test_bad_input_is_refused_before_anything_is_submitted(cluster, tmp_path, time_limited):
    table = tmp_path / "specimens_bad.table"
    table.write_text(f"# script: specimen\n{COLUMNS}\n"
                     f"fine {TINY} * *\n"
                     f"negative {TINY} -5 *\n")
    before = _queued_tasks(cluster)
    res = _batch(cluster, tmp_path, str(table), "--slurm")
    assert res.returncode == 2, res.stdout + res.stderr
    assert f"{table}:4" in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
    table.write_text(f"# script: specimen\n{COLUMNS}\nfine {TINY} * *\n")
    for args, word in ((["--time", "soon"], "--time"), (["--partition", "a b"], "--partition"),
                       (["--max-parallel", "0"], "--max-parallel"), (["--jobs", "2"], "--jobs"),
                       (["--cpus-per-task", "2"], "--cpus-per-task")):     # the last: without --slurm
        res = _batch(cluster, tmp_path, str(table), *(["--slurm"] if word != "--cpus-per-task" else []), *args)
        assert res.returncode == 2 and word in res.stderr, (args, res.stderr)
        assert len(res.stderr.strip().splitlines()) == 1, res.stderr
    # a partition the cluster does not have: sbatch refuses, nothing is left behind
    res = _batch(cluster, tmp_path, str(table), "--slurm", "--partition", "nosuchpartition")
    assert res.returncode == 2 and "sbatch refused" in res.stderr, res.stderr
    assert not (tmp_path / "runs").exists(), "nothing written"
    assert set(_queued_tasks(cluster)) <= set(before), "nothing submitted (no new task in the queue)"


def test_array_runs_rows_as_the_local_batch_does_and_resubmits_only_what_failed(cluster, tmp_path):
    t0 = time.monotonic()
    table = tmp_path / "specimens_ci.table"
    # killed: checkpoints every second, cancelled (SIGTERM, then SIGKILL after KillWait: what a
    # time limit does) once it has one; unsettled: a hard limit of 300 steps -> exit 3 (fails on
    # purpose at run time: the table is valid); done: exported with these params before.
    table.write_text(f"# script: specimen\n# Collect: echo collected\n{COLUMNS}\n"
                     f"killed {TINY} * 1\n"
                     f"ok {TINY} * *\n"
                     f"unsettled {TINY} 300 *\n"
                     f"done {TINY} * *\n")
    folder = tmp_path / "runs" / "specimens_ci"
    _fake_done_row(table, 7, str(folder / "done"))
    res = _batch(cluster, tmp_path, str(table), "--slurm", "--max-parallel", "1")
    assert res.returncode == 0, res.stdout + res.stderr
    (job, _, rows), = _jobs(folder)
    assert f"submitted job array {job}: 3 of 4 rows (1 done)" in res.stdout
    assert rows == "4:killed,5:ok,6:unsettled", "one task per row not done; index = table line"
    assert "--status" in res.stdout and f"squeue -j {job}" in res.stdout
    sbatch = (folder / ".slurm" / f"{job}.sbatch").read_text()
    assert "#SBATCH --array=4-6%1" in sbatch and "#SBATCH --cpus-per-task=1" in sbatch
    assert "/usr/bin/python3" in sbatch.splitlines()[-1]

    ckpt = folder / "killed" / ".checkpoint" / "scene.yade.gz"
    end = time.monotonic() + 120
    while not ckpt.exists() and time.monotonic() < end:
        time.sleep(0.5)
    assert ckpt.exists(), "the first row checkpoints within 2 minutes"
    states = _states(_batch(cluster, tmp_path, str(table), "--status"))
    assert states == {"killed": "running", "ok": "pending", "unsettled": "pending", "done": "done"}
    cluster._client("scancel", f"{job}_4")

    res = _batch(cluster, tmp_path, str(table), "--wait", "--poll", "1")
    assert res.returncode == 1, res.stdout + res.stderr
    assert _states(res) == {"killed": "failed", "ok": "done", "unsettled": "failed", "done": "done"}
    assert "exit 3 (not settled" in res.stdout and "exit 143" in res.stdout and "resumes from its checkpoint" in res.stdout
    assert "resubmit" in res.stderr
    # markers, logs (where the local yade-batch puts them), slurm's own output
    for desc, status in (("killed", "143"), ("ok", "0"), ("unsettled", "3")):
        started = (folder / ".slurm" / f"{desc}.started").read_text()
        ended = (folder / ".slurm" / f"{desc}.exit").read_text()
        assert f"job={job}_" in started and f"status={status} " in ended, (desc, started, ended)
        log = (folder / f"specimen.py.{desc}.log").read_text()
        assert "[specimen" in log and "JOB SUMMARY" in log and f"status  : {status} " in log, log[-1500:]
    assert "NOT settled" in (folder / "specimen.py.unsettled.log").read_text()
    assert "terminated by SIGTERM" in (folder / "specimen.py.killed.log").read_text()
    assert (folder / "ok" / "meta.yaml").exists() and ckpt.exists()
    assert (folder / ".slurm" / f"{job}_5.out").exists()

    # resubmit: only the failed rows; the killed one resumes from its checkpoint
    res = _batch(cluster, tmp_path, str(table), "--slurm", "--max-parallel", "1", "--wait", "--poll", "1")
    assert res.returncode == 1, res.stdout + res.stderr
    job2, _, rows2 = _jobs(folder)[-1]
    assert job2 != job and rows2 == "4:killed,6:unsettled"
    assert _states(res) == {"killed": "done", "ok": "done", "unsettled": "failed", "done": "done"}
    assert "resuming from checkpoint" in (folder / "specimen.py.killed.log").read_text()
    assert not (folder / "done" / ".checkpoint").exists() and not (folder / "done" / "spheres.txt").exists(), \
        "the done row was never run"

    # without the failing row every row is done: a resubmission says so and submits nothing
    table.write_text("\n".join(x for x in table.read_text().splitlines() if not x.startswith("unsettled")) + "\n")
    res = _batch(cluster, tmp_path, str(table), "--slurm")
    assert res.returncode == 0 and "nothing to do: 3 of 3 rows done" in res.stderr, res.stdout + res.stderr
    assert len(_jobs(folder)) == 2 and not [x for x in _queue(cluster) if x.startswith((f"{job}_", f"{job2}_"))]
    res = _batch(cluster, tmp_path, str(table), "--wait", "--poll", "1")
    assert res.returncode == 0 and "the step that follows: echo collected" in res.stdout, res.stdout + res.stderr
    res = _batch(cluster, tmp_path, str(table), "--wait", "--then", f"echo collected > {tmp_path / 'then.txt'}")
    assert res.returncode == 0 and (tmp_path / "then.txt").read_text() == "collected\n", res.stderr
    print(f"slurm array scenario: {time.monotonic() - t0:.0f} s")


def test_time_limit_kill_leaves_a_failed_row_to_resubmit(cluster, time_limited):
    """SIGTERM at the limit, SIGKILL after KillWait: the row is failed, exit 143 (time limit)."""
    tmp, table, job = time_limited
    res = _batch(cluster, tmp, str(table), "--wait", "--poll", "2", timeout=240)
    assert res.returncode == 1 and _states(res) == {"forever": "failed"}, res.stdout + res.stderr
    assert f"task {job}_3 exit 143 (SIGTERM: time limit or scancel)" in res.stdout, res.stdout
    folder = tmp / "runs" / "specimens_tl"
    assert "DUE TO TIME LIMIT" in (folder / ".slurm" / f"{job}_3.out").read_text()
    assert (folder / ".slurm" / "forever.started").exists()
    assert (folder / ".slurm" / "forever.exit").read_text().startswith(f"status=143 job={job}_3 ")
    assert "stubborn yade -j1 -n -x" in (folder / "specimen.py.forever.log").read_text()
