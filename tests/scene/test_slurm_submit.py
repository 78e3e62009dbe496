"""``launch.py batch --slurm`` without a cluster: what is refused, and the sbatch script it writes.

A fake ``sbatch`` / ``squeue`` on PATH record their calls (the real cluster is exercised by
tests/yade/test_slurm_yade.py); nothing here runs yade.
"""
import os
import subprocess

import yaml

from conftest import LAUNCH, ROOT, SYSTEM_PYTHON

FAKE_SBATCH = """#!/bin/sh
echo "$@" >> "$FAKE_DIR/sbatch.calls"
cp "$2" "$FAKE_DIR/submitted.sbatch"
[ -n "$FAKE_REFUSE" ] && { echo "sbatch: error: $FAKE_REFUSE" >&2; exit 1; }
echo 42
"""
FAKE_SQUEUE = """#!/bin/sh
cat "$FAKE_DIR/queue" 2>/dev/null
"""

COLUMNS = "description sample profile mu_r seed"


def _setup(tmp_path, rows):
    tools = tmp_path / "tools"
    tools.mkdir()
    for name, text in (("sbatch", FAKE_SBATCH), ("squeue", FAKE_SQUEUE)):
        (tools / name).write_text(text)
        (tools / name).chmod(0o755)
    table = tmp_path / "specimens_cl.table"
    table.write_text("# script: specimen\n" + COLUMNS + "\n" + "".join(r + "\n" for r in rows))
    env = dict(os.environ, PATH=f"{tools}{os.pathsep}{os.environ['PATH']}", FAKE_DIR=str(tools),
               SCORIA_RUNS=str(tmp_path / "runs"))

    def run(*args, **extra):
        return subprocess.run([SYSTEM_PYTHON, LAUNCH, "batch", str(table), *args], capture_output=True,
                              text=True, cwd=ROOT, env=dict(env, **extra), timeout=60)
    return table, tools, run


def test_bad_row_or_option_submits_nothing_and_writes_nothing(tmp_path):
    table, tools, run = _setup(tmp_path, ["a 'sample1' 'smoke' 0.3 1", "b 'sample1' 'smoke' -1 1"])
    res = run("--slurm")
    assert res.returncode == 2 and f"{table}:4" in res.stderr and "mu_r" in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    table.write_text(table.read_text().replace("-1 1", "0.3 1"))
    for args in (["--slurm", "--time", "2h"], ["--slurm", "--sbatch-arg", "--array=1-3"], ["--time", "10"],
                 ["--then", "true"], ["--slurm", "--job-threads", "2"]):
        res = run(*args)
        assert res.returncode == 2 and args[-2] in res.stderr and len(res.stderr.strip().splitlines()) == 1, \
            (args, res.stderr)
    res = run("--slurm", FAKE_REFUSE="invalid partition specified")
    assert res.returncode == 2 and "sbatch refused the array (sbatch: error: invalid partition" in res.stderr
    assert not (tmp_path / "runs").exists()


def test_options_map_to_one_array_of_the_rows_not_done(tmp_path):
    table, tools, run = _setup(tmp_path, ["a 'sample1' 'smoke' 0.3 1", "b 'sample1' 'smoke' 0.3 2",
                                          "c 'sample1' 'smoke' 0.3 3", "d 'sample2' 'smoke' 0.3 1"])
    res = run("--status")
    assert res.returncode == 0 and res.stdout.count("never submitted") == 4
    assert not (tmp_path / "runs").exists(), "--status writes nothing"
    # row b is exported with its params: skipped, as the local run skips it
    from scene import params as P, table as T
    row = T.parse_table(str(table))[4]
    params = P.resolve("specimen", None, None, table_row=row, table_where="t")
    done = tmp_path / "runs" / "specimens_cl" / "b"
    done.mkdir(parents=True)
    (done / "meta.yaml").write_text(yaml.safe_dump({"kind": "specimen", "params": P.to_plain(params)}))
    res = run("--slurm", "--time", "1-00:00:00", "--partition", "long", "--max-parallel", "2",
              "--cpus-per-task", "4", "--sbatch-arg=--account=geo")
    assert res.returncode == 0, res.stderr
    assert "submitted job array 42: 3 of 4 rows (1 done), at most 2 at a time" in res.stdout
    script = (tools / "submitted.sbatch").read_text()
    for opt in ("--array=3,5-6%2", "--time=1-00:00:00", "--partition=long", "--cpus-per-task=4",
                "--account=geo", "--ntasks=1"):
        assert f"#SBATCH {opt}\n" in script, (opt, script)
    assert "    5) desc=c ;;" in script and "b ;;" not in script
    assert script.rstrip().endswith(f'slurm-task {table} "$SLURM_ARRAY_TASK_ID" "$desc" specimen 4 yade')
    folder = tmp_path / "runs" / "specimens_cl"
    assert (folder / ".slurm" / "42.sbatch").read_text() == script
    assert (folder / ".slurm" / "jobs.tsv").read_text().splitlines()[1].endswith("\t3:a,5:c,6:d")
    # queued rows are not submitted again; a failed one is
    (tools / "queue").write_text("42|3|RUNNING\n42|5|PENDING\n")
    (folder / ".slurm" / "d.started").write_text("job=42_6 host=n1 started=x\n")
    (folder / ".slurm" / "d.exit").write_text("status=3 job=42_6 host=n1 finished=x how=exited\n")
    res = run("--status")
    assert "running  a  line 3: job 42_3 RUNNING" in res.stdout and "pending  c" in res.stdout
    assert "failed   d  line 6: task 42_6 exit 3 (not settled" in res.stdout
    res = run("--slurm")
    assert res.returncode == 0 and "1 of 4 rows (1 done, 2 still queued)" in res.stdout, res.stdout
    assert (tools / "submitted.sbatch").read_text().count("--array=6\n") == 1
    (folder / ".slurm" / "d.exit").unlink()
    (tools / "queue").write_text("42|3|RUNNING\n42|5|PENDING\n")
    res = run("--status")       # started, left the queue, no exit marker: killed outright (kill -9)
    assert "failed   d  line 6: task 42_6 started on n1 and ended without an exit marker" in res.stdout
    (tools / "queue").write_text("42|3|RUNNING\n42|5|PENDING\n42|6|RUNNING\n")
    res = run("--slurm")
    assert res.returncode == 0 and "nothing to do: 1 of 4 rows done, 3 pending or running" in res.stderr
    assert len((tools / "sbatch.calls").read_text().splitlines()) == 2
