"""A yade-batch table as one SLURM job array: submit, status, wait, and the task run on the node.

Pure Python under YADE's ``/usr/bin/python3`` (never imports yade or scoria); ``launch.py batch
TABLE --slurm | --status | --wait`` calls ``main`` after it has validated every row exactly as for
the local run. One array task runs one row with the local run's semantics: the same run folder
``runs/<table>/<description>/``, the same log ``runs/<table>/<script>.py.<description>.log``, the
same ``YADE_BATCH=table:line`` the script reads its row from, so the same resume from the
row's ``.checkpoint/`` and the same skip of a row exported with equal params. The array index
is the row's line in the table (``squeue`` shows ``JOB_LINE``). docs/cluster.md has the options'
sbatch equivalents and what the cluster must offer (yade on the nodes, ``runs/`` shared).

Files written (all below the table's runs folder, which the nodes must share with the submitter):

=================================  ====================================================================
``.slurm/jobs.tsv``                one line per submission: job id, time, the ``line:description`` rows
``.slurm/<job>.sbatch``            the batch script submitted (its ``#SBATCH`` lines are the options)
``.slurm/<job>_<line>.out``        slurm's output of the task (the wrapper's lines; yade's are in the log)
``.slurm/<description>.started``   marker: the task started (job, host, time)
``.slurm/<description>.exit``      marker: the task ended: its exit status (job, time, how)
``<script>.py.<description>.log``  yade's output, written anew by each attempt as yade-batch does,
                                   with yade-batch's JOB SUMMARY block appended
=================================  ====================================================================

A row's state (``row_states``), without sacct/slurmdbd: ``done`` = exported with the params the
table resolves to now; else the row's latest submission decides: ``pending`` / ``running``
while ``squeue`` lists its task; then the markers of that job: an exit status other than 0,
or a start without an exit (a SIGKILL with no SIGTERM before it, a node failure), or neither
(cancelled before it started) is ``failed``; never submitted, or exit 0 without an export with these
params, is ``missing``. A resubmission runs the failed and missing rows only; a row killed at
its time limit resumes from its checkpoint (slurm sends SIGTERM, then SIGKILL after KillWait:
yade dies at once and the atomically written checkpoint stays).

>>> array_spec([3, 4, 5, 9, 11, 12], max_parallel=2)
'3-5,9,11-12%2'
>>> check_time("1-12:00:00"), check_time("90")
('1-12:00:00', '90')
>>> parse_squeue("17|4|PENDING\\n17|5|RUNNING\\n18|N/A|RUNNING\\n")
{('17', 4): 'PENDING', ('17', 5): 'RUNNING'}
"""
import datetime
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time

from . import outdir, table
from .params import ROOT

#: yade_scripts/: the launcher (launch.py) and the scripts a table runs.
SCRIPTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The Python the array task runs under on the node (YADE's, Debian's): no environment of its own.
TASK_PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

#: The folder of the SLURM files in the table's runs folder (a description never starts with '.').
SLURM_DIR = ".slurm"

#: squeue states of a task that is still queued; every other listed state counts as running.
PENDING_STATES = ("PENDING", "REQUEUED", "REQUEUE_HOLD", "REQUEUE_FED", "RESV_DEL_HOLD")

#: slurm's time formats: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
TIME_FORMAT = re.compile(r"(\d+-\d{1,2}(:\d{1,2}){0,2}|\d+(:\d{1,2}){0,2})\Z")

#: A partition name (or a comma-separated list of them).
PARTITION = re.compile(r"[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*\Z")

#: slurm's default MaxArraySize: array indices (here table line numbers) must be below it.
DEFAULT_MAX_ARRAY_SIZE = 1001


class SlurmInputError(ValueError):
    """A bad SLURM option or a table the array cannot carry: one line naming the option."""


class QueueError(RuntimeError):
    """squeue is missing or failed: the queue state is unknown."""


# ------------------------------------------------------------------ options of launch.py batch

def add_options(ap, whole):
    """The SLURM options of ``launch.py batch`` (``whole``: launch.py's whole-number type)."""
    g = ap.add_argument_group(
        "SLURM (docs/cluster.md)",
        "--slurm submits one job array, one task per row not yet exported with these params "
        "(the array index is the row's table line); --status lists every row as done, pending, "
        "running, failed or missing with its log; --wait polls squeue until no row is pending or "
        "running, prints the status and the table's '# Collect:' line, then runs --then CMD when "
        "every row is done. Each task runs its row as the local run does (same run folder, log, "
        "resume and skip) under /usr/bin/python3 and yade on the node; runs/ must be on a "
        "filesystem the nodes share.")
    g.add_argument("--slurm", action="store_true", help="submit the rows not yet done as one sbatch job array")
    g.add_argument("--status", action="store_true", help="per row: done / pending / running / failed / missing, with the log")
    g.add_argument("--wait", action="store_true", help="poll squeue until no row is pending or running (after --slurm or alone)")
    g.add_argument("--then", metavar="CMD", help="with --wait: run CMD (bash, in the project folder) when every row is done")
    g.add_argument("--poll", type=whole(1, 3600), default=30, metavar="S", help="seconds between polls of --wait (default 30)")
    g.add_argument("--time", metavar="HH:MM:SS", help="time limit of each task (sbatch --time; slurm formats)")
    g.add_argument("--partition", metavar="P", help="sbatch --partition")
    g.add_argument("--max-parallel", type=whole(1), metavar="N", help="tasks running at once (sbatch --array=...%%N)")
    g.add_argument("--cpus-per-task", type=whole(1, 64), default=1, metavar="N",
                   help="cores per task (sbatch --cpus-per-task) = YADE's threads (yade -jN); default 1")
    g.add_argument("--sbatch-arg", action="append", default=[], metavar="--OPT=VALUE",
                   help="another sbatch option, e.g. --sbatch-arg=--account=geo (repeatable)")


def requested(a):
    """True when any SLURM option was given (the local run takes none of them)."""
    return bool(a.slurm or a.status or a.wait or a.then or a.time or a.partition or a.max_parallel
                or a.cpus_per_task != 1 or a.sbatch_arg or a.poll != 30)


def check_time(text):
    """``text`` if it is one of slurm's time formats, else SlurmInputError."""
    if not TIME_FORMAT.match(text or ""):
        raise SlurmInputError(f"--time {text}: not a slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)")
    return text


def _check_options(a):
    if a.time is not None:
        check_time(a.time)
    if a.partition is not None and not PARTITION.match(a.partition):
        raise SlurmInputError(f"--partition {a.partition}: not a partition name (letters, digits, _ . -)")
    for arg in a.sbatch_arg:
        if not re.match(r"--[a-z][a-z-]*(=\S.*)?\Z", arg) or arg.split("=")[0] in (
                "--array", "--output", "--error", "--chdir", "--cpus-per-task", "--job-name", "--wrap"):
            raise SlurmInputError(f"--sbatch-arg {arg}: one long sbatch option --NAME[=VALUE], not one this "
                                  "command sets itself (--array, --output, --chdir, --cpus-per-task, ...)")
    if not a.slurm:
        for given, what in ((a.time, "--time"), (a.partition, "--partition"), (a.max_parallel, "--max-parallel"),
                            (a.cpus_per_task != 1, "--cpus-per-task"), (a.sbatch_arg, "--sbatch-arg")):
            if given:
                raise SlurmInputError(f"{what}: an option of the submission; give it with --slurm")
    if a.then and not a.wait:
        raise SlurmInputError("--then: runs after --wait; give --wait too")
    if a.poll != 30 and not a.wait:
        raise SlurmInputError("--poll: the interval of --wait; give --wait too")


# ------------------------------------------------------------------ pure helpers

def array_spec(lines, max_parallel=None):
    """sbatch's --array value for the indices ``lines`` (ranges joined), ``%N`` appended."""
    lines, parts, i = sorted(lines), [], 0
    while i < len(lines):
        j = i
        while j + 1 < len(lines) and lines[j + 1] == lines[j] + 1:
            j += 1
        parts.append(str(lines[i]) if i == j else f"{lines[i]}-{lines[j]}")
        i = j + 1
    return ",".join(parts) + (f"%{max_parallel}" if max_parallel else "")


def parse_squeue(text):
    """{(array job id, task id): state} from ``squeue -h -r -o '%F|%K|%T'`` lines (non-array jobs
    are left out)."""
    out = {}
    for line in text.splitlines():
        parts = line.strip().split("|")
        if len(parts) == 3 and parts[1].isdigit():
            out[(parts[0], int(parts[1]))] = parts[2]
    return out


def batch_script(*, table_path, folder, command, tasks, cpus, options, runs_env=None, yade="yade"):
    """The sbatch script of one array: ``#SBATCH`` lines (``options``, a list of ``--opt=value``),
    then a case from the array index (the table line) to the row's description, then the task
    wrapper ``launch.py slurm-task`` under TASK_PYTHON. ``tasks``: {line: description}."""
    launch = os.path.join(SCRIPTS, "launch.py")
    lines = ["#!/bin/bash",
             f"# scoria: the rows of {table_path} as one SLURM job array (written by launch.py batch --slurm);",
             "# one task = one row, array index = the row's table line; docs/cluster.md",
             *(f"#SBATCH {opt}" for opt in options),
             "set -u"]
    if runs_env:
        lines.append(f"export SCORIA_RUNS={shlex.quote(runs_env)}")
    lines += [f"cd {shlex.quote(folder)} || exit 2",
              'case "$SLURM_ARRAY_TASK_ID" in',
              *(f"    {line}) desc={shlex.quote(desc)} ;;" for line, desc in sorted(tasks.items())),
              '    *) echo "no row of this array at line $SLURM_ARRAY_TASK_ID" >&2; exit 2 ;;',
              "esac",
              " ".join(["exec", shlex.quote(TASK_PYTHON), shlex.quote(launch), "slurm-task",
                        shlex.quote(table_path), '"$SLURM_ARRAY_TASK_ID"', '"$desc"', command, str(cpus),
                        shlex.quote(yade)])]
    return "\n".join(lines) + "\n"


def _now():
    return datetime.datetime.now().astimezone().isoformat(timespec="seconds")


def _write_atomic(path, text):
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
    os.replace(tmp, path)


def _read_fields(path):
    """key=value fields of a marker file ({} if it is absent or unreadable)."""
    try:
        with open(path, encoding="utf-8") as fh:
            return dict(f.split("=", 1) for f in fh.read().split() if "=" in f)
    except OSError:
        return {}


def marker(folder, description, kind):
    """Path of a row's marker (``kind`` 'started' or 'exit')."""
    return os.path.join(folder, SLURM_DIR, f"{description}.{kind}")


def read_jobs(folder):
    """{description: (job id, line)} of each row's latest submission, from .slurm/jobs.tsv."""
    latest = {}
    try:
        with open(os.path.join(folder, SLURM_DIR, "jobs.tsv"), encoding="utf-8") as fh:
            for entry in fh:
                parts = entry.rstrip("\n").split("\t")
                if len(parts) < 3 or parts[0] == "job":
                    continue
                for item in parts[2].split(","):
                    line, _, desc = item.partition(":")
                    if line.isdigit() and desc:
                        latest[desc] = (parts[0], int(line))
    except OSError:
        pass
    return latest


def queue(job_ids):
    """squeue's states of the tasks of ``job_ids`` (QueueError if squeue is missing or fails)."""
    if not job_ids:
        return {}
    try:
        res = subprocess.run(["squeue", "-h", "-r", "-o", "%F|%K|%T"], capture_output=True, text=True,
                             timeout=60)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise QueueError(f"squeue: {getattr(exc, 'strerror', None) or exc}") from None
    if res.returncode != 0:
        raise QueueError(f"squeue: {(res.stderr or res.stdout).strip().splitlines()[-1:] or res.returncode}")
    return {k: v for k, v in parse_squeue(res.stdout).items() if k[0] in job_ids}


EXIT_MEANING = {2: "bad input", 3: "not settled within the hard limit", 130: "interrupted",
                137: "SIGKILL", 143: "SIGTERM: time limit or scancel"}


def row_states(folder, command, resolved, queued=None):
    """[(line, description, state, detail, log)] for every row (module docstring: the rules).

    ``queued``: parse_squeue's dict of the rows' jobs, or a QueueError when squeue could not be
    read (a row submitted and not ended is then 'unknown')."""
    latest = read_jobs(folder)
    out = []
    for line, (desc, run, params) in sorted(resolved.items()):
        log = os.path.join(folder, table.log_name(command, desc))
        ckpt = os.path.isfile(os.path.join(run, outdir.CHECKPOINT, "scene.yade.gz"))
        resume = "; resumes from its checkpoint" if ckpt else ""
        job = latest.get(desc)
        started = _read_fields(marker(folder, desc, "started"))
        ended = _read_fields(marker(folder, desc, "exit"))
        if outdir.exported_with(run, params):
            state, detail = "done", "exported with these params"
        elif job is None:
            other = os.path.isfile(os.path.join(run, "meta.yaml"))
            state, detail = "missing", "never submitted" + (
                "; exported with other params (a run replaces that export)" if other else "") + resume
        elif isinstance(queued, QueueError):
            state, detail = "unknown", f"job {job[0]}_{job[1]}: {queued}"
        elif (job[0], job[1]) in (queued or {}):
            st = queued[(job[0], job[1])]
            state = "pending" if st in PENDING_STATES else "running"
            detail = f"job {job[0]}_{job[1]} {st}"
        else:
            task = f"{job[0]}_{job[1]}"
            if ended.get("job") == task:
                code = int(ended.get("status", "1")) if ended.get("status", "").lstrip("-").isdigit() else 1
                if code == 0:
                    state, detail = "missing", f"task {task} exited 0 but no export with these params"
                else:
                    state = "failed"
                    detail = f"task {task} exit {code}" + (f" ({EXIT_MEANING[code]})" if code in EXIT_MEANING else "")
            elif started.get("job") == task:
                state, detail = "failed", (f"task {task} started on {started.get('host', '?')} and ended "
                                           "without an exit marker (SIGKILL: kill -9, node failure)")
            else:
                state, detail = "failed", f"task {task} left the queue without starting (cancelled?)"
            detail += resume
        out.append((line, desc, state, detail, log))
    return out


def format_states(states, folder):
    """The status listing: one line a row, then the counts."""
    counts = {}
    lines = []
    for line, desc, state, detail, log in states:
        counts[state] = counts.get(state, 0) + 1
        lines.append(f"  {state:8s} {desc}  line {line}: {detail}; log {os.path.relpath(log)}")
    order = ("done", "running", "pending", "failed", "missing", "unknown")
    summary = ", ".join(f"{counts[s]} {s}" for s in order if counts.get(s))
    return f"{os.path.relpath(folder)}: {summary}\n" + "\n".join(lines)


def collect_line(table_path):
    """The table's '# Collect: CMD' comment (the analysis step that follows it), or None."""
    try:
        with open(table_path, encoding="utf-8") as fh:
            for text in fh:
                m = re.match(r"\s*#\s*Collect:\s*(.+?)\s*\Z", text)
                if m:
                    return m.group(1)
    except OSError:
        pass
    return None


# ------------------------------------------------------------------ commands

def _say(msg):
    print(msg, file=sys.stderr, flush=True)


def _which(exe):
    import shutil
    return shutil.which(exe)


def _max_array_size():
    try:
        res = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, timeout=60)
        m = re.search(r"^MaxArraySize\s*=\s*(\d+)", res.stdout, re.M)
        return int(m.group(1)) if m else DEFAULT_MAX_ARRAY_SIZE
    except (OSError, subprocess.TimeoutExpired):
        return DEFAULT_MAX_ARRAY_SIZE


def _current_states(folder, command, resolved):
    jobs = {j for j, _ in read_jobs(folder).values()}
    try:
        queued = queue(jobs)
    except QueueError as exc:
        queued = exc
    return row_states(folder, command, resolved, queued)


def submit(a, path, command, folder, resolved):
    """Submit the failed and missing rows as one array; 0 (also when there is nothing to do)."""
    states = _current_states(folder, command, resolved)
    unknown = [s for s in states if s[2] == "unknown"]
    if unknown:
        _say(f"error: cannot read the queue ({unknown[0][3]}); nothing submitted")
        return 1
    todo = {line: desc for line, desc, state, _, _ in states if state in ("failed", "missing")}
    busy = [f"{desc} ({detail})" for _, desc, state, detail, _ in states if state in ("pending", "running")]
    done = sum(s[2] == "done" for s in states)
    if not todo:
        _say(f"nothing to do: {done} of {len(states)} rows done"
             + (f", {len(busy)} pending or running: {', '.join(busy[:6])}" if busy else "")
             + "; nothing submitted")
        return 0
    if _which("sbatch") is None:
        raise SlurmInputError("--slurm: sbatch not found on PATH (the SLURM client commands are needed "
                              "where you submit; docs/cluster.md)")
    biggest = max(todo)
    if biggest >= DEFAULT_MAX_ARRAY_SIZE and biggest >= _max_array_size():
        raise SlurmInputError(f"{path}:{biggest}: the array index is the table line, and the cluster's "
                              f"MaxArraySize is {_max_array_size()}: split the table")
    try:
        created = outdir.prepare(os.path.join(folder, SLURM_DIR), option=f"{path}: the runs folder {folder}")
    except outdir.OutDirError as exc:
        raise SlurmInputError(str(exc)) from None
    sdir = os.path.join(folder, SLURM_DIR)
    name = os.path.basename(folder)
    options = [f"--job-name=scoria-{name}", f"--array={array_spec(todo, a.max_parallel)}",
               "--ntasks=1", "--nodes=1", f"--cpus-per-task={a.cpus_per_task}",
               f"--output={os.path.join(sdir, '%A_%a.out')}", "--open-mode=append", f"--chdir={folder}"]
    options += [f"--time={a.time}"] if a.time else []
    options += [f"--partition={a.partition}"] if a.partition else []
    options += list(a.sbatch_arg)
    text = batch_script(table_path=path, folder=folder, command=command, tasks=todo, cpus=a.cpus_per_task,
                        options=options, runs_env=os.environ.get("SCORIA_RUNS"),
                        yade=os.environ.get("YADE", "yade"))
    script = os.path.join(sdir, f"submit-{os.getpid()}.sbatch")
    _write_atomic(script, text)
    try:
        res = subprocess.run(["sbatch", "--parsable", script], capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        res = subprocess.CompletedProcess([], 1, "", str(exc))
    job = res.stdout.strip().split(";")[0]
    if res.returncode != 0 or not job.isdigit():
        os.remove(script)
        outdir.remove_if_empty(created)
        why = " ".join((res.stderr or res.stdout).split()) or f"exit {res.returncode}"
        raise SlurmInputError(f"sbatch refused the array ({why}); nothing submitted")
    os.replace(script, os.path.join(sdir, f"{job}.sbatch"))
    jobs_tsv = os.path.join(sdir, "jobs.tsv")
    new = not os.path.exists(jobs_tsv)
    with open(jobs_tsv, "a", encoding="utf-8") as fh:
        if new:
            fh.write("job\tsubmitted\trows (line:description)\n")
        fh.write(f"{job}\t{_now()}\t{','.join(f'{k}:{v}' for k, v in sorted(todo.items()))}\n")
    rel = os.path.relpath(folder)
    table_rel = os.path.relpath(path)
    print(f"submitted job array {job}: {len(todo)} of {len(states)} rows ({done} done"
          + (f", {len(busy)} still queued" if busy else "") + ")"
          + (f", at most {a.max_parallel} at a time" if a.max_parallel else ""), flush=True)
    print(f"follow it:  ./run_all.sh batch {table_rel} --status   (or --wait; squeue -j {job})\n"
          f"logs:       {rel}/{table.log_name(command, '<description>')}; markers and slurm output in "
          f"{rel}/{SLURM_DIR}/", flush=True)
    return 0


def wait(a, path, command, folder, resolved):
    """Poll squeue until no row is pending or running; print the status; run --then if all done."""
    last = None
    try:
        while True:
            states = _current_states(folder, command, resolved)
            active = [s for s in states if s[2] in ("pending", "running")]
            summary = format_states(states, folder).splitlines()[0]
            if summary != last:
                _say(f"[{datetime.datetime.now():%H:%M:%S}] {summary}")
                last = summary
            if not active:
                break
            time.sleep(a.poll)
    except KeyboardInterrupt:
        _say("stopped waiting; the jobs go on (./run_all.sh batch TABLE --status)")
        return 130
    print(format_states(states, folder), flush=True)
    if any(s[2] == "unknown" for s in states):
        return 1
    bad = [s for s in states if s[2] != "done"]
    follow = collect_line(path)
    if bad:
        _say(f"{len(bad)} rows not done: resubmit them with ./run_all.sh batch {os.path.relpath(path)} --slurm")
        return 1
    if a.then:
        _say(f"every row done; running: {a.then}")
        return subprocess.run(["bash", "-c", a.then], cwd=ROOT).returncode
    if follow:
        print(f"every row done; the step that follows: {follow}", flush=True)
    return 0


def main(a, path, command, folder, resolved):
    """``launch.py batch`` with SLURM options, after every row was validated (SlurmInputError: exit 2)."""
    _check_options(a)
    if a.slurm:
        status = submit(a, path, command, folder, resolved)
        if status != 0 or not a.wait:
            return status
    if a.wait:
        return wait(a, path, command, folder, resolved)
    print(format_states(_current_states(folder, command, resolved), folder), flush=True)
    return 0


# ------------------------------------------------------------------ the array task (on the node)

class _Stopped(Exception):
    pass


def run_task(table_path, line, description, command, threads, yade="yade"):
    """One array task: the row at ``line`` of ``table_path`` as yade-batch runs a job; its exit status.

    Writes the ``started`` marker, checks the row still has ``description``, runs ``yade -jN -n -x
    SCRIPT`` with ``YADE_BATCH=table:line`` in the runs folder, output to the row's log (anew, as
    yade-batch does), appends yade-batch's JOB SUMMARY, writes the ``exit`` marker. SIGTERM (a
    time limit, scancel) is recorded at once as status 143, then passed to yade (slurm signals
    it too); a SIGKILL without a SIGTERM before it (kill -9, a node failure) leaves the started
    marker alone, which row_states reads as a failure.
    """
    folder = os.path.dirname(table.run_folder(ROOT, table_path, "x"))
    task = f"{os.environ.get('SLURM_ARRAY_JOB_ID', '?')}_{line}"
    host = socket.gethostname().split(".")[0]
    os.makedirs(os.path.join(folder, SLURM_DIR), exist_ok=True)
    _write_atomic(marker(folder, description, "started"), f"job={task} host={host} started={_now()}\n")
    try:
        os.remove(marker(folder, description, "exit"))
    except FileNotFoundError:
        pass
    log = os.path.join(folder, table.log_name(command, description))
    script = os.path.join(SCRIPTS, f"{command}.py")
    cmd = [yade, f"-j{threads}", "-n", "-x", script]
    env = dict(os.environ, YADE_BATCH=f"{table_path}:{line}", DISPLAY="")
    t0, how = time.time(), "exited"

    def exit_marker(status, how):
        _write_atomic(marker(folder, description, "exit"),
                      f"status={status} job={task} host={host} finished={_now()} how={how.split()[0]}\n")
    try:
        row = table.parse_table(table_path).get(int(line), {})
    except table.TableError as exc:
        row = {"description": f"(unreadable table: {exc})"}
    if row.get("description") != description:
        with open(log, "w", encoding="utf-8") as fh:
            fh.write(f"error: {table_path}:{line}: the row is no longer {description!r} (the table changed "
                     f"after the submission; now {row.get('description')!r}): resubmit\n")
        status = 2
    else:
        def stop(signum, frame):
            raise _Stopped()
        signal.signal(signal.SIGTERM, stop)
        proc = None
        try:
            with open(log, "w", encoding="utf-8") as fh:
                proc = subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT, cwd=folder, env=env)
                status = proc.wait()
        except _Stopped:
            signal.signal(signal.SIGTERM, signal.SIG_IGN)
            how = "terminated by SIGTERM (time limit or scancel)"
            # Recorded before waiting for yade: a yade that outlives KillWait takes this wrapper
            # down with it when SIGKILL comes, and the order in which slurm kills the two (no
            # cgroups) differs between machines; the row must read "exit 143" either way.
            exit_marker(143, how)
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                proc.wait()
            status = 143
        except OSError as exc:
            with open(log, "a", encoding="utf-8") as fh:
                fh.write(f"error: cannot start {yade} ({exc.strerror})\n")
            status = 2
        if status < 0:
            status = 128 - status
        if status == 143:           # yade got slurm's SIGTERM first, or the wrapper did
            how = "terminated by SIGTERM (time limit or scancel)"
    t1 = time.time()
    with open(log, "a", encoding="utf-8") as fh:
        fh.write("\n=================== JOB SUMMARY ================\n"
                 f"id      : {description}\n"
                 f"status  : {status} ({'OK' if status == 0 else 'FAILED'})\n"
                 f"duration: {datetime.timedelta(seconds=int(t1 - t0))}\n"
                 f"command : YADE_BATCH={table_path}:{line} DISPLAY= {' '.join(cmd)} > {log} 2>&1\n"
                 f"started : {time.ctime(t0)}\n"
                 f"finished: {time.ctime(t1)}\n"
                 f"slurm   : task {task} on {host}, {how}\n")
    exit_marker(status, how)
    print(f"[slurm-task] {description} (line {line}): status {status}, {how}; log {log}", flush=True)
    return status


def task_main(argv):
    """``launch.py slurm-task TABLE LINE DESCRIPTION SCRIPT THREADS [YADE]`` (the batch script's call)."""
    if len(argv) not in (5, 6) or not argv[1].isdigit() or not argv[4].isdigit():
        print("usage: launch.py slurm-task TABLE LINE DESCRIPTION SCRIPT THREADS [YADE] (written by "
              "launch.py batch --slurm into the array's batch script)", file=sys.stderr)
        return 2
    return run_task(argv[0], int(argv[1]), argv[2], argv[3], int(argv[4]), *argv[5:])
