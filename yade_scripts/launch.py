#!/usr/bin/env python3
"""Launcher of the yade scripts (runs under /usr/bin/python3, never imports yade).

    launch.py specimen --sample NAME --profile NAME --out DIR [--seed N] [--set KEY=VALUE ...]
                       [--effect NAME] [--no-effect NAME] [--params FILE] [--yade EXE]
    launch.py repose   [--sample NAME] --profile NAME --out DIR [same options; sample1 by default]
    launch.py effects                  list the effects with parameters, defaults, ranges, units
    launch.py batch TABLE [--jobs N]   run a yade-batch table (format: scene/table.py)
    launch.py batch TABLE --slurm [--time T] [--partition P] [--max-parallel N] [--cpus-per-task N]
                      | --status | --wait [--then CMD]
                                       the same table as one SLURM job array (scene/slurm.py,
                                       docs/cluster.md): submit, per-row status, wait and collect
    launch.py COMMAND --help           every option of COMMAND, the profiles and samples

For command X it resolves and VALIDATES everything first (scene/params.py, scene/outdir.py,
scene/table.py: bad input -> one line naming the file/option and field, exit 2, nothing
written), writes the params to a temporary file and runs
``yade -n -x yade_scripts/X.py RESOLVED.yaml DIR``.
"""
import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import textwrap

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from scene import outdir  # noqa: E402
from scene import params as P  # noqa: E402
from scene import table  # noqa: E402

#: The default sample per command: the repose test is calibrated on sample 1 (paper section 3).
DEFAULT_SAMPLE = {"repose": "sample1"}

EXIT_CODES = """\
exit status:
  0    done: exported (or already exported with exactly these params: nothing to do)
  2    bad input, refused before yade starts: one line "error: WHERE: WHAT" naming the file
       (and line) or the option and the field; nothing is written
  3    not settled within the hard limit (equilibrium.max_steps / max_simulated_time):
       nothing exported, a previous export is left as it was
  130  interrupted (Ctrl-C; 143 for SIGTERM): one line says what was kept
  other  yade itself failed (its message is above)"""

RUN_FOLDER = (
    "run folder (--out DIR): a new or empty folder, or a previous run folder of the same command "
    "(meta.yaml of that kind, or .checkpoint/ of a killed run); anything else (a file, a folder of "
    "other files, another command's run folder, a location that cannot be written) is refused, "
    "before yade starts. The export writes spheres.txt, contacts.csv, wall_contacts.csv, "
    "meta.yaml, specimen.vtu and YADE's VTKExporter files specimen-spheres-00000000.vtk and specimen-intrs-00000000.vtk "
    "(members.csv with clumps) and replaces only "
    "these, once the new export is complete; other files in DIR (notes, analysis/) are left alone.",
    "resume: DIR/.checkpoint/ is kept up to date when run.checkpoint_interval_s > 0 "
    "({checkpointed}); after a kill or Ctrl-C the SAME command resumes from it. The same command "
    "after a complete export is a no-op; changed params run again and replace the export at the "
    "end.")


class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line (exit 2), like every other refusal."""

    def error(self, message):
        print(f"error: {self.prog}: {message} (see {self.prog} --help)", file=sys.stderr, flush=True)
        sys.exit(2)


def _fail(msg):
    print(f"error: {msg}", file=sys.stderr, flush=True)
    sys.exit(2)


def _number(text):
    """Any float literal Python accepts ('3', '3.0', '1e0', '1_000'); ValueError otherwise."""
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def _whole(minimum, maximum=None):
    def conv(text):
        try:
            value = _number(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a finite number") from None
        if not value.is_integer():
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number")
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text!r} is below {minimum}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"{text!r} is above {maximum}")
        return int(value)
    conv.__name__ = "whole number"
    return conv


def _first_comment(path):
    """The first comment line of a params file (its one-line description), without '# '."""
    try:
        with open(path, encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("#"):
                    return line.lstrip("#").strip()
                if line.strip():
                    break
    except OSError:
        pass
    return ""


def _checkpointed():
    """'quick 120 s, paper 600 s': the profiles that checkpoint, read from their files."""
    out = []
    for name in P.names("profiles"):
        try:
            data, _ = P.load_yaml(os.path.join(P.PARAMS_DIR, "profiles", f"{name}.yaml"))
        except P.ParamsError:
            continue
        every = P.get(data, "run.checkpoint_interval_s")
        if isinstance(every, (int, float)) and every > 0:
            out.append(f"{name} every {every:g} s")
    return "profiles " + ", ".join(out) if out else "no profile sets it"


def _run_folder_text():
    return "\n".join(textwrap.fill(par.format(checkpointed=_checkpointed()), width=96)
                     for par in RUN_FOLDER)


def _wrap(text, indent=""):
    return textwrap.fill(text, width=96, initial_indent=indent, subsequent_indent=indent + "    ")


def _choices(kind, command=None):
    """One line per sample/profile: its name and the first comment line of its file."""
    lines = []
    for name in P.names(kind):
        text = _first_comment(os.path.join(P.PARAMS_DIR, kind, f"{name}.yaml"))
        extra = os.path.join(P.PARAMS_DIR, command, f"{name}.yaml") if command else None
        if extra and os.path.isfile(extra):      # the command's own layer describes it better
            text = _first_comment(extra) + f" (params/{command}/{name}.yaml)"
        if ". " in text:                       # its first sentence
            text = text[:text.index(". ") + 1]
        if text.lower().startswith(f"{name}:"):
            text = text[len(name) + 1:].strip()
        lines.append(_wrap(f"{name:8s} {text}", "  "))
    return "\n".join(lines) or "  (none)"


def _epilog(command):
    return (f"profiles (params/profiles/):\n{_choices('profiles', command)}\n"
            f"samples (params/samples/):\n{_choices('samples')}\n\n"
            + _wrap("params: params/base.yaml <- samples/<sample>.yaml <- profiles/<profile>.yaml <- "
                    f"{command}/<profile>.yaml <- --params FILE <- --set/--effect/--no-effect "
                    "(docs/contracts.md). Every number must be finite (nan and inf are refused) and "
                    "any float literal Python reads is accepted (2e7, 1_000); a whole-number key "
                    "(seed, max_steps) accepts 3 or 3.0, not 3.5. The container must hold the GSD: "
                    f"specimen.box_side (repose: sqrt(2) x repose.cylinder_radius) >= "
                    f"{P.MIN_WIDTH_DMAX:g} Dmax.") + "\n"
            + _wrap("effects: `launch.py effects` lists them with their parameters, defaults, "
                    "ranges and units.") + "\n\n"
            f"{_run_folder_text()}\n\n{EXIT_CODES}\n\n"
            f"example:\n  launch.py {command} --sample sample1 --profile smoke --out runs/demo "
            "--set mu_r=0.3 --seed 2")


def _run_parser(command):
    ap = _Parser(prog=f"launch.py {command}", formatter_class=argparse.RawDescriptionHelpFormatter,
                 description=f"Run yade_scripts/{command}.py headless in Debian's yade, after "
                             "validating every input.",
                 epilog=_epilog(command))
    default = DEFAULT_SAMPLE.get(command)
    ap.add_argument("--sample", default=default, required=default is None, metavar="NAME",
                    help="the GSD: a file of params/samples/ (listed below)"
                         + (f"; default {default}" if default else ""))
    ap.add_argument("--profile", required=True, metavar="NAME",
                    help="the size/time reduction: a file of params/profiles/ (listed below)")
    ap.add_argument("--out", required=True, metavar="DIR",
                    help="the run folder to write (rules below)")
    ap.add_argument("--seed", type=_whole(0), metavar="N",
                    help="seed of the sizes and the cloud, a whole number 0..2^31-1 "
                         "(default: params 'seed', 1); same seed + params = same run")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a param (repeatable): a dotted key (material.kn=2e7), an alias "
                         f"({', '.join(sorted(P.ALIASES))}) or EFFECT.PARAM (cohesion.strength=800)")
    ap.add_argument("--effect", action="append", default=[], metavar="NAME",
                    help="switch an effect on with its defaults (repeatable; see `launch.py effects`)")
    ap.add_argument("--no-effect", action="append", default=[], metavar="NAME",
                    help="switch an effect off, e.g. rolling_resistance (repeatable)")
    ap.add_argument("--params", metavar="FILE", help="an extra params YAML layer (keys of base.yaml)")
    ap.add_argument("--yade", default=os.environ.get("YADE", "yade"), metavar="EXE",
                    help="the yade executable (default $YADE or yade)")
    ap.add_argument("--threads", type=_whole(1, 64), default=1, metavar="N",
                    help="YADE's OpenMP threads (yade -jN; default 1). Not a param: the physics is the "
                         "same, only the order of the force sums (so the trajectory's rounding) differs; "
                         "2 threads ran a paper-size deposit 1.86 x faster on an idle 2-core machine and "
                         "0.78 x when another job shared the cores (docs/specimen.md)")
    if command == "specimen":
        ap.add_argument("--fork", metavar="RUN",
                        help="start from the final-stage copy of the specimen run folder RUN "
                             "(RUN/.stage_final/, kept by every checkpointed run): the params may "
                             "differ from RUN's only in what acts from the final stage on "
                             "(numerics.final_*, numerics.rattler_quench_every, equilibrium.*, run.*), "
                             "so the two runs share the deposit and the unloading exactly")
    return ap


def _validate_extra(command, params, where):
    """Checks a command's script makes beyond the shared params schema (run before any yade starts,
    for single runs and for every table row): the repose test's geometry and lift speed."""
    if command == "repose" and params["preparation"]["method"] == "relax_in_box":
        _fail(f"{where}: preparation.method relax_in_box is a specimen preparation (a closed box); the "
              "repose column is filled by gravity or fill_then_switch")
    if command == "repose":
        from scene import cylinder
        try:
            cylinder.validate_repose(params, where=where)
        except cylinder.ReposeParamsError as exc:
            _fail(str(exc))


class _Terminated(Exception):
    """SIGTERM reached the launcher."""


def _on_sigterm(signum, frame):
    raise _Terminated()


def _run_child(cmd, kept, cwd=None, own_group=False):
    """Run ``cmd`` and return its exit status; on Ctrl-C / SIGTERM stop it, say what was kept.

    The child ignores SIGINT (the terminal sends Ctrl-C to the whole foreground group, and yade
    would print a KeyboardInterrupt traceback and not stop cleanly): the launcher alone gets it,
    sends the child SIGTERM (its default action ends the process at once, like a kill: the last
    checkpoint, written atomically, is kept) and prints one line. ``own_group``: the child gets
    its own process group and the whole group is stopped (yade-batch and its jobs).
    """
    def preexec():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        if own_group:
            os.setpgid(0, 0)

    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    proc = None
    try:
        try:
            proc = subprocess.Popen(cmd, cwd=cwd, preexec_fn=preexec)
        except OSError as exc:
            print(f"error: cannot start {cmd[0]} ({exc.strerror})", file=sys.stderr, flush=True)
            return 2
        if own_group:
            print(f"process group {proc.pid}: Ctrl-C stops every job (or kill -TERM -- -{proc.pid})",
                  file=sys.stderr, flush=True)
        return proc.wait()
    except (KeyboardInterrupt, _Terminated) as exc:
        signal.signal(signal.SIGINT, signal.SIG_IGN)        # a second Ctrl-C must not interrupt this
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        if proc is not None and proc.poll() is None:
            try:
                if own_group:
                    os.killpg(proc.pid, signal.SIGTERM)
                else:
                    proc.send_signal(signal.SIGTERM)
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                (os.killpg(proc.pid, signal.SIGKILL) if own_group else proc.kill())
                proc.wait()
            except ProcessLookupError:
                pass
        how = "interrupted" if isinstance(exc, KeyboardInterrupt) else "terminated"
        print(f"{how}: {kept()}", file=sys.stderr, flush=True)
        return 130 if isinstance(exc, KeyboardInterrupt) else 143
    finally:
        signal.signal(signal.SIGTERM, previous)


def _meta_stamp(out):
    try:
        return os.stat(os.path.join(out, "meta.yaml")).st_mtime_ns
    except OSError:
        return None


def _kept_single(out, stamp):
    """What an interrupted run kept; ``stamp`` = meta.yaml's mtime before the run (None: none)."""
    ckpt = os.path.join(out, outdir.CHECKPOINT, "scene.yade.gz")
    if os.path.isfile(ckpt):
        return (f"the last checkpoint in {os.path.join(out, outdir.CHECKPOINT)} is kept; rerun the "
                "same command to resume")
    if os.path.isfile(os.path.join(out, "meta.yaml")):
        return (f"nothing new was exported; the previous export in {out} is unchanged"
                if _meta_stamp(out) == stamp else f"the new export in {out} is complete")
    if os.path.isdir(os.path.join(out, outdir.STAGING)):
        return (f"the export into {out} was stopped half-way (no meta.yaml); rerun the same command "
                "to run it again")
    return ("nothing was exported (no checkpoint: run.checkpoint_interval_s = 0; set it > 0 to "
            "make an interrupted run resumable)")


def _run_script(command, argv):
    ap = _run_parser(command)
    a = ap.parse_args(argv)
    script = os.path.join(HERE, f"{command}.py")
    if not os.path.isfile(script):
        _fail(f"no yade script {os.path.relpath(script)} for command '{command}'")
    sets = list(a.set) + ([f"seed={a.seed}"] if a.seed is not None else [])
    try:
        params = P.resolve(command, a.sample, a.profile, params_file=a.params, sets=sets,
                           add_effects=a.effect, no_effects=a.no_effect)
        out = outdir.check(a.out, command)
    except P.ParamsError as exc:
        _fail(str(exc))
    _validate_extra(command, params, "params")
    fork = getattr(a, "fork", None)
    if fork:
        from scene import checkpoint
        if os.path.abspath(fork) == out:
            _fail(f"--fork {fork}: the same folder as --out; a fork needs a folder of its own")
        try:
            changes = checkpoint.fork_changes(fork, params)
        except checkpoint.ForkError as exc:
            _fail(str(exc))
    if (os.path.sep in a.yade and not os.access(a.yade, os.X_OK)) or \
            (os.path.sep not in a.yade and not _which(a.yade)):
        _fail(f"--yade {a.yade}: not found on PATH (./run_all.sh setup installs Debian's yade)")
    stamp = _meta_stamp(out)
    try:
        created = outdir.prepare(out)           # the last check: the folder can really be written
    except outdir.OutDirError as exc:
        _fail(str(exc))
    print(P.describe_scaling(params), file=sys.stderr, flush=True)
    if fork and checkpoint.seed_fork(fork, params, out, changes):
        print(f"fork of {fork} at the start of its final stage; changed: "
              + (", ".join(f"{k} {v[0]!r} -> {v[1]!r}" for k, v in changes.items()) or "nothing"),
              file=sys.stderr, flush=True)
    fd, resolved = tempfile.mkstemp(prefix=f"{command}-params-", suffix=".yaml")
    os.close(fd)
    try:
        P.dump(params, resolved)
        cmd = [a.yade, f"-j{a.threads}", "-n", "-x", script, resolved, out]
        print("running: " + " ".join(cmd), file=sys.stderr, flush=True)
        return _run_child(cmd, lambda: _kept_single(out, stamp))
    finally:
        os.remove(resolved)
        outdir.remove_if_empty(created)         # a folder made for a run that wrote nothing


def _which(exe):
    import shutil
    return shutil.which(exe) is not None


def _batch_parser():
    return _Parser(
        prog="launch.py batch", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run a yade-batch table: one job per row, each into runs/<table>/<description>/.",
        epilog="\n".join(_wrap(par) for par in (
            "table format (scene/table.py): comment lines start with #; `# script: specimen` (or "
            "the file name: specimens_*.table -> specimen.py, repose_*.table -> repose.py); the "
            "first other line names the columns: description (a plain folder name: letters, "
            "digits, _ . , = + -, not starting with . or -, unique in the table), sample and "
            "profile (both required), then any params key, alias or EFFECT.PARAM; each row is "
            "one job, values are Python expressions (quote strings: 'sample1'), * = the default. "
            "Every row (params, run folder) is validated before any job starts; a bad one is "
            "refused naming table:line and the column (exit 2), as is a table without job rows.",
            f"profiles: {', '.join(P.names('profiles'))}; samples: {', '.join(P.names('samples'))} "
            "(`launch.py specimen --help` and `launch.py repose --help` describe them); effects: "
            "`launch.py effects`.",
            "run folders: runs/<table name without .table>/<description>/ ($SCORIA_RUNS replaces "
            "runs/), logs runs/<table>/<script>.py.<description>.log; the run-folder rules of "
            "`launch.py specimen --help` apply to each.",
            "resume: the same command again skips the exported jobs and resumes the killed ones "
            "from their .checkpoint (run.checkpoint_interval_s > 0).",
            "",
            "exit status: 0 every job exported; 2 bad input (nothing started); 3 a job did not "
            "settle (its log says so; the other jobs' exports are kept); 1 a job failed otherwise; "
            "130 interrupted by Ctrl-C (143 SIGTERM): every job is stopped and one line says what "
            "was kept.",
            "SLURM: --slurm 0 submitted (or nothing to do: every row done, pending or running), 2 bad "
            "input or sbatch refused (nothing submitted, nothing written); --status 0; --wait 0 every "
            "row done (then --then CMD's status), 1 a row failed or is missing.")))


def _batch(argv):
    ap = _batch_parser()
    ap.add_argument("table", help="the .table file (e.g. params/batch/specimens_smoke.table)")
    ap.add_argument("--jobs", type=_whole(1), default=None, metavar="N",
                    help="jobs run at the same time, one core each (default 2)")
    ap.add_argument("--job-threads", type=_whole(1, 64), default=None, metavar="N",
                    help="YADE's OpenMP threads per job (yade-batch --job-threads; default 1): --jobs 1 "
                         "--job-threads 2 runs one job on both cores of this machine")
    ap.add_argument("--yade-batch", default=None, metavar="EXE",
                    help="the yade-batch executable (default yade-batch)")
    from scene import slurm
    slurm.add_options(ap, _whole)
    a = ap.parse_args(argv)
    path, command, script, folder, resolved = _checked_table(a.table)
    if slurm.requested(a):
        if a.jobs is not None or a.job_threads is not None or a.yade_batch is not None:
            given = "--jobs" if a.jobs is not None else "--job-threads" if a.job_threads is not None else "--yade-batch"
            _fail(f"{given}: an option of the local run; a SLURM array takes --max-parallel and --cpus-per-task "
                  "(docs/cluster.md)")
        try:
            return slurm.main(a, path, command, folder, resolved)
        except slurm.SlurmInputError as exc:
            _fail(str(exc))
    jobs, job_threads = a.jobs or 2, a.job_threads or 1
    yade_batch = a.yade_batch or "yade-batch"
    if not _which(yade_batch) and not (os.path.sep in yade_batch and os.access(yade_batch, os.X_OK)):
        _fail(f"--yade-batch {yade_batch}: not found on PATH (./run_all.sh setup installs Debian's yade)")
    try:
        created = outdir.prepare(folder, option=f"{a.table}: the runs folder {folder}")
    except outdir.OutDirError as exc:
        _fail(str(exc))
    # --log: yade-batch would put the job logs next to the script (yade_scripts/); keep them with the runs.
    # ($ would expand to the script's full path, so the script's base name is written out.)
    cmd = [yade_batch, "--disable-pynotify", f"-j{jobs * job_threads}", f"--job-threads={job_threads}",
           "--log", os.path.join(folder, table.log_name(command, "@")), path, script]
    print(f"running {len(resolved)} jobs of {command}.py, logs and run folders in "
          f"{os.path.relpath(folder)}: " + " ".join(cmd), file=sys.stderr, flush=True)
    status = _run_child(cmd, lambda: _kept_batch(folder, resolved), cwd=folder, own_group=True)
    outdir.remove_if_empty(created)
    if status != 0:
        return status
    return _batch_summary(folder, command, resolved)


def _checked_table(table_arg):
    """Every row of the table ``table_arg`` validated before any job starts (local or SLURM):
    (absolute path, script name, script path, runs folder, {line: (description, run folder,
    resolved params)}); bad input exits 2 with one line naming table:line and the column."""
    path = os.path.abspath(table_arg)
    if not os.path.isfile(path):
        _fail(f"{table_arg}: no such table file")
    try:
        rows = table.parse_table(path)
        table.check_jobs(rows, table_arg)
    except table.TableError as exc:
        _fail(str(exc))
    command = table.script_of(path)
    script = os.path.join(HERE, f"{command}.py")
    if not os.path.isfile(script):
        _fail(f"{table_arg}: runs script '{command}' but {os.path.relpath(script)} does not exist")
    folder = os.path.dirname(table.run_folder(P.ROOT, path, "x"))
    resolved = {}
    for line, row in rows.items():          # validate every job before starting any
        where = f"{table_arg}:{line}"
        try:
            params = P.resolve(command, None, None, table_row={k: v for k, v in row.items() if v != "*"},
                               table_where=where)
        except P.ParamsError as exc:
            _fail(str(exc))
        _validate_extra(command, params, where)
        run = table.run_folder(P.ROOT, path, row["description"])
        try:
            outdir.check(run, command, option=f"{where}: column 'description'")
        except outdir.OutDirError as exc:
            _fail(str(exc))
        resolved[line] = (row["description"], run, params)
    return path, command, script, folder, resolved


def _kept_batch(folder, resolved):
    done = sum(outdir.exported_with(run, params) for _, run, params in resolved.values())
    ckpt = sum(os.path.isfile(os.path.join(run, outdir.CHECKPOINT, "scene.yade.gz"))
               for _, run, _ in resolved.values())
    return (f"every job stopped; {done} of {len(resolved)} exported run folders in {folder} are "
            f"kept, {ckpt} checkpoints too; rerun the same command to run the rest"
            + (" (resuming the checkpointed ones)" if ckpt else ""))


def _batch_summary(folder, command, resolved):
    """yade-batch exits 0 even when jobs fail: 0 if every job exported, else 3 / 1 (one line)."""
    failed, unsettled = [], 0
    for line, (desc, run, params) in resolved.items():
        if outdir.exported_with(run, params):
            continue
        failed.append(desc)
        log = os.path.join(folder, table.log_name(command, desc))
        try:
            with open(log, encoding="utf-8", errors="replace") as fh:
                unsettled += "NOT settled" in fh.read()
        except OSError:
            pass
    if not failed:
        return 0
    print(f"error: {len(failed)} of {len(resolved)} jobs not exported ({', '.join(failed[:6])}"
          f"{' ...' if len(failed) > 6 else ''}; {unsettled} not settled): see their logs "
          f"{os.path.join(folder, table.log_name(command, '<description>'))}", file=sys.stderr, flush=True)
    return 3 if unsettled == len(failed) else 1


def _top_help():
    return (__doc__ + "\n"
            f"profiles: {', '.join(P.names('profiles'))}; samples: {', '.join(P.names('samples'))} "
            "(described by `launch.py specimen --help`)\n\n" + _run_folder_text() + "\n\n" + EXIT_CODES + "\n")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_top_help())
        return 0
    command, rest = argv[0], argv[1:]
    if command == "effects":
        if rest and rest[0] not in ("-h", "--help", "--json") or len(rest) > 1:
            _fail(f"launch.py effects: takes no arguments but --json, got {' '.join(rest)}")
        import effects
        if rest and rest[0] != "--json":
            print("launch.py effects [--json]: list every physical effect (yade_scripts/effects/*.py) "
                  "with its parameters, defaults, ranges and units (--json: machine-readable, with "
                  "its DIAGNOSIS, the listing analysis/scoria/effects_library.json copies).\nSwitch "
                  "one on with --effect NAME, set a parameter with --set NAME.PARAM=VALUE, switch one "
                  "off with --no-effect NAME.")
            return 0
        if rest:
            import json
            print(json.dumps(effects.listing(), indent=1))
            return 0
        print(effects.describe())
        return 0
    if command == "batch":
        return _batch(rest)
    if command == "slurm-task":             # internal: the call in a SLURM array's batch script
        from scene import slurm
        return slurm.task_main(rest)
    if command.startswith("-") or not os.path.isfile(os.path.join(HERE, f"{command}.py")):
        scripts = sorted(f[:-3] for f in os.listdir(HERE) if f.endswith(".py") and f != "launch.py")
        _fail(f"unknown command '{command}' (commands: {', '.join(scripts)}, effects, batch; "
              "see launch.py --help)")
    return _run_script(command, rest)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:       # Ctrl-C before a yade process was started
        print("interrupted: nothing was started", file=sys.stderr, flush=True)
        sys.exit(130)
