"""What a ``scoria`` command may write: output folders it owns, output files it wrote.

No command deletes, replaces or hides a file it did not write (docs/contracts.md, "Output
folders and files"). Every check runs before any input is loaded, and again just before the
final rename (the folder may have changed during a long run).

Output folders (``analyze``, ``psd``, ``report``, ``repose``, ``calibrate``, ``compare``)
---------------------------------------------------------------------------------------
* The output is built in a hidden sibling ``.OUT.XXXX.part`` and renamed onto ``OUT`` only when
  complete; an interrupted or failing run leaves the old ``OUT`` as it was.
* The folder holds an ownership marker :data:`MARKER` (``.scoria-output.json``:
  ``format_version``, ``command``, ``scoria_version``, ``files``).
* An existing ``OUT`` is replaced (whole) only when it is

  - an empty folder, or
  - a previous output of the **same** command (its marker) holding nothing the marker does not
    list, or
  - a *legacy* output written before markers existed: it holds the command's main file
    (:data:`MAIN_FILES`, e.g. ``analysis.json``) and nothing but ``.json``, ``.png``, ``.svg``,
    ``.pdf`` and ``.csv`` files, no sub-folder and no hidden file.

  Anything else is refused: a regular file, a symbolic link, another command's output, a folder
  holding a file the command did not write.
* ``OUT`` must not be an input of the command nor contain one; a sub-folder of an input folder is
  allowed (the rule above then decides), so the default ``RUN/analysis`` is fine.
* New folders and files get the user's umask (``mkdtemp`` / ``mkstemp`` make 0700 / 0600).

Output files (``diagnose --out`` / ``--plan``, ``measurements from-runs --out``, ``history --figure``)
-------------------------------------------------------------------------------------------------
An existing file is replaced only when its content shows it is this command's output (see
:func:`check_file` and the ``owned`` tests below); it must not be an input, a folder or a link.

>>> import tempfile, os
>>> root = tempfile.mkdtemp()
>>> with staged_folder(os.path.join(root, "out"), "analyze") as tmp:
...     _ = open(os.path.join(tmp, "analysis.json"), "w").write("{}")
>>> sorted(os.listdir(os.path.join(root, "out")))
['.scoria-output.json', 'analysis.json']
"""
import contextlib
import json
import os
import shutil
import tempfile

from .atomic import apply_umask, write_json
from .errors import ScoriaInputError

MARKER = ".scoria-output.json"
MARKER_FORMAT = 1
#: The file whose presence identifies a legacy (pre-marker) output folder of each command.
MAIN_FILES = {"analyze": "analysis.json", "psd": "analysis.json", "repose": "analysis.json",
              "report": "fig13_gamma_alpha.png", "calibrate": "calibration.json",
              "compare": "compare.json"}
LEGACY_EXTENSIONS = (".json", ".png", ".svg", ".pdf", ".csv")

#: Default output of each command, named for what it holds: inside the input folder for a command
#: on one run or sweep (``RUN/analysis``), in the working directory for one over several
#: (``./compare``); ``report`` and ``measurements from-runs`` take an explicit ``--out``.
DEFAULT_OUTPUT = {"analyze": "analysis", "psd": "psd", "repose": "repose", "calibrate": "calibration",
                  "compare": "compare", "diagnose": "diagnosis.json"}


def default_output(command, input_dir=None):
    """Where ``command`` writes when ``--out`` is not given (:data:`DEFAULT_OUTPUT`).

    >>> default_output("analyze", "runs/sample1"), default_output("compare")
    ('runs/sample1/analysis', 'compare')
    """
    name = DEFAULT_OUTPUT[command]
    return os.path.join(input_dir, name) if input_dir is not None else name


def _inside(path, folder):
    """True when ``path`` is ``folder`` or lies below it (both real paths)."""
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def _check_parent(path, where):
    """The nearest existing ancestor of ``path`` must be a writable folder."""
    parent = os.path.dirname(path)
    while parent and not os.path.lexists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise ScoriaInputError(f"{where}: cannot be created: {parent} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ScoriaInputError(f"{where}: cannot be written: {parent} is not writable")


def _check_inputs(out, inputs, where, kind):
    """Refuse an output that is an input or contains one (a sub-folder of an input is fine)."""
    real_out = os.path.realpath(out)
    for inp in inputs:
        real_in = os.path.realpath(os.fspath(inp))
        if real_in == real_out:
            raise ScoriaInputError(f"{where}: is also an input of the command ({inp}); "
                                   f"reading and writing the same {kind} is refused")
        if kind == "folder" and _inside(real_in, real_out):
            raise ScoriaInputError(f"{where}: contains the input {inp}; replacing it would delete "
                                   "the input: give an output folder of its own")


def _listing(folder):
    """Relative paths (posix) of every file and sub-folder (trailing '/') below ``folder``."""
    out = []
    for root, dirs, files in os.walk(folder):
        rel = os.path.relpath(root, folder)
        prefix = "" if rel == "." else rel.replace(os.sep, "/") + "/"
        out.extend(prefix + d + "/" for d in dirs)
        out.extend(prefix + f for f in files)
    return sorted(out)


def _read_marker(path):
    try:
        with open(path, encoding="utf-8") as fh:
            marker = json.load(fh)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    return marker if isinstance(marker, dict) else None


def owner(folder):
    """The command that owns an existing output ``folder`` (its marker), or None."""
    marker = _read_marker(os.path.join(folder, MARKER))
    return marker.get("command") if marker else None


def check_folder(out_dir, command, inputs=(), option="--out"):
    """Refuse, before any work, an output folder ``command`` may not (re)place; return its absolute path.

    Parameters
    ----------
    out_dir : the output folder as the user gave it (named so in messages).
    command : the ``scoria`` sub-command writing it (``analyze``, ``psd``, ...).
    inputs : the files and folders the command reads.
    option : the option that named it (for messages).

    Raises ScoriaInputError (one line naming the folder) for every case of the module rules.
    """
    out_dir = os.fspath(out_dir)
    out = os.path.abspath(out_dir)
    where = f"{option} {out_dir}"
    if os.path.islink(out):
        raise ScoriaInputError(f"{where}: is a symbolic link; give the folder itself (a link is never replaced)")
    if os.path.lexists(out) and not os.path.isdir(out):
        raise ScoriaInputError(f"{where}: exists and is not a folder; scoria writes an output folder "
                               "there and never replaces a file it did not write")
    _check_inputs(out, inputs, where, "folder")
    _check_parent(out, where)
    if not os.path.isdir(out):
        return out
    if not os.access(out, os.W_OK | os.X_OK):
        raise ScoriaInputError(f"{where}: is not writable")
    present = _listing(out)
    if not present:
        return out
    marker_path = os.path.join(out, MARKER)
    if os.path.lexists(marker_path):
        marker = _read_marker(marker_path)
        if marker is None or not isinstance(marker.get("files"), list):
            raise ScoriaInputError(f"{where}: its {MARKER} is not a scoria ownership marker; "
                                   "the folder is left alone: give another output folder")
        if marker.get("format_version") != MARKER_FORMAT:
            raise ScoriaInputError(f"{where}: {MARKER} has format_version "
                                   f"{marker.get('format_version')!r} (this scoria writes {MARKER_FORMAT})")
        if marker.get("command") != command:
            raise ScoriaInputError(f"{where}: holds the output of 'scoria {marker.get('command')}', "
                                   f"not of 'scoria {command}'; give another output folder")
        listed = set(marker["files"])
        extra = [p for p in present if p != MARKER and p not in listed]
        if extra:
            raise ScoriaInputError(f"{where}: holds {extra[0]}, which 'scoria {command}' did not write; "
                                   "move it away or give another output folder")
        return out
    main = MAIN_FILES.get(command)
    other = [p for p in present if p.endswith("/") or p.startswith(".") or "/" in p
             or not p.lower().endswith(LEGACY_EXTENSIONS)]
    if main not in present or other:
        why = (f"holds {other[0]}" if other else f"has no {main}")
        raise ScoriaInputError(f"{where}: exists, is not empty and is not an output of 'scoria {command}' "
                               f"({why}; no {MARKER}); give a new or empty folder")
    return out


def _replace_folder(tmp, out):
    """Rename ``tmp`` onto ``out``; the old ``out`` (already checked to be ours) is removed last."""
    old = None
    if os.path.isdir(out):
        old = tmp + ".old"
        os.replace(out, old)
    try:
        os.replace(tmp, out)
    except BaseException:
        if old:
            os.replace(old, out)
        raise
    if old:
        shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def staged_folder(out_dir, command, inputs=(), option="--out"):
    """Yield a temporary folder next to ``out_dir``; on success it becomes ``out_dir``.

    The folder is checked with :func:`check_folder` first and again before the rename; the
    marker listing every file written is added last; permissions follow the user's umask.
    On any exception (or Ctrl-C) the temporary folder is removed and ``out_dir`` is untouched.
    """
    from . import __version__
    out = check_folder(out_dir, command, inputs, option)
    parent = os.path.dirname(out)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="." + os.path.basename(out) + ".", suffix=".part", dir=parent)
    try:
        yield tmp
        write_json(os.path.join(tmp, MARKER), {
            "format_version": MARKER_FORMAT, "command": command, "scoria_version": __version__,
            "files": [p for p in _listing(tmp) if p != MARKER]})
        apply_umask(tmp, folder=True)
        check_folder(out_dir, command, inputs, option)
        _replace_folder(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


# ----------------------------------------------------------------------------- output files


def json_with_keys(*keys):
    """``owned`` test: the file is a JSON object holding every key in ``keys``."""
    def owned(path):
        try:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
        except (OSError, UnicodeDecodeError, ValueError):
            return False
        return isinstance(doc, dict) and all(k in doc for k in keys)
    return owned


def text_starting(*lines):
    """``owned`` test: the file's first lines start with ``lines`` (in order)."""
    def owned(path):
        try:
            with open(path, encoding="utf-8") as fh:
                head = [fh.readline() for _ in lines]
        except (OSError, UnicodeDecodeError):
            return False
        return all(h.startswith(s) for h, s in zip(head, lines))
    return owned


def matplotlib_figure(path):
    """``owned`` test: a figure file saved by scoria (matplotlib names itself in the file)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096)
            fh.seek(max(0, os.path.getsize(path) - 4096))
            tail = fh.read()
    except OSError:
        return False
    return b"Matplotlib" in head or b"Matplotlib" in tail


def check_file(path, inputs=(), option="--out", owned=None, what="output file"):
    """Refuse, before any work, an output file the command may not write; return its absolute path.

    Refused: a folder or a symbolic link at ``path``; one of the command's ``inputs`` (or a file
    inside an input folder that is itself an input file); an existing file for which
    ``owned(path)`` is false (not a previous output of this command); a parent that cannot be
    created or written.
    """
    path = os.fspath(path)
    full = os.path.abspath(path)
    where = f"{option} {path}"
    if os.path.islink(full):
        raise ScoriaInputError(f"{where}: is a symbolic link; give the file itself (a link is never replaced)")
    if os.path.isdir(full):
        raise ScoriaInputError(f"{where}: is a folder; give the {what} name")
    _check_inputs(full, inputs, where, "file")
    _check_parent(full, where)
    if os.path.lexists(full):
        if owned is None or not owned(full):
            raise ScoriaInputError(f"{where}: exists and was not written by this scoria command; "
                                   "it is left alone: give a new file name")
        if not os.access(full, os.W_OK) or not os.access(os.path.dirname(full), os.W_OK):
            raise ScoriaInputError(f"{where}: is not writable")
    return full
