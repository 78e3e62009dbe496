"""Run folders: which folders a command may write, checked before any work starts (pure Python).

Definition (docs/contracts.md, "Run folders"): ``--out DIR`` of ``launch.py specimen|repose`` (and
the run folder ``runs/<table>/<description>/`` of a yade-batch row) must be

* absent (it is created, with the parents it needs, under the user's umask), or
* an empty folder, or
* a previous run folder of the SAME command: ``meta.yaml`` whose ``kind`` is the command (a
  complete export), ``.checkpoint/params.yaml`` whose ``command`` is the command (a killed run), or
  ``.export.part/meta.yaml`` of that kind (an export that was interrupted half-way), or
  ``.checkpoint.other-params[-N]/params.yaml`` of that command (a checkpoint kept aside); a folder
  holding nothing but ``.checkpoint`` / ``.export.part`` (a run killed before it wrote either
  file) counts as one too.

Anything else is refused with one line naming the folder (exit 2): a regular file, a folder of
someone else's files, another command's run folder, a location that cannot be written. A run
folder may hold other files too (``notes.txt``, ``analysis/`` of ``scoria analyze``): the export
replaces only the files it writes itself (OWN_FILES) and leaves every other file alone.

Example
-------
>>> import tempfile, os
>>> d = tempfile.mkdtemp()
>>> check(os.path.join(d, "new_run"), "specimen") == os.path.join(d, "new_run")
True
>>> open(os.path.join(d, "notes.txt"), "w").close()
>>> check(d, "specimen")                                           # doctest: +ELLIPSIS
Traceback (most recent call last):
...
scene.outdir.OutDirError: --out ...: the folder ... holds files that are not a specimen run (notes.txt); ...
"""
import os
import re
import shutil

import yaml

from .params import ParamsError

#: The files an export writes (and the only ones it ever replaces or removes). heap.png was
#: written by repose exports until scoria took over the figure (scoria repose RUN writes
#: RUN/repose/heap.png): kept here so that a new export removes an old export's stale one.
#: yade.export.VTKExporter's files for ParaView (scene/export.py): the base name it is given and
#: the names it writes for snapshot 0 (spheres; sphere-sphere interactions).
VTK_BASE = "specimen"
VTK_SPHERES = VTK_BASE + "-spheres-00000000.vtk"
VTK_INTERACTIONS = VTK_BASE + "-intrs-00000000.vtk"
OWN_FILES = ("spheres.txt", "contacts.csv", "wall_contacts.csv", "members.csv", "specimen.vtu",
             VTK_SPHERES, VTK_INTERACTIONS, "heap.png", "meta.yaml")
CHECKPOINT = ".checkpoint"      # a running/killed run's checkpoint (scene/checkpoint.py)
STAGING = ".export.part"        # the export being written (scene/export.py)
OTHER_PARAMS = ".checkpoint.other-params"   # checkpoints of other params (-2, -3, ...: more of them),
                                            # kept when a run restarted (scene/checkpoint.py)


def kept_checkpoints(folder):
    """Names of the checkpoints kept aside in ``folder`` (OTHER_PARAMS, OTHER_PARAMS-2, ...), sorted.

    >>> import tempfile; d = tempfile.mkdtemp()
    >>> for n in (".checkpoint.other-params-2", ".checkpoint.other-params", "notes"): os.mkdir(os.path.join(d, n))
    >>> kept_checkpoints(d)
    ['.checkpoint.other-params', '.checkpoint.other-params-2']
    """
    try:
        names = os.listdir(folder)
    except OSError:
        return []
    pattern = re.compile(re.escape(OTHER_PARAMS) + r"(-[0-9]+)?")
    return sorted((n for n in names if pattern.fullmatch(n)), key=lambda n: (len(n), n))


class OutDirError(ParamsError):
    """The output folder cannot be used; the message is one line naming it."""


def _yaml_field(path, key):
    try:
        with open(path, encoding="utf-8") as fh:
            data = yaml.safe_load(fh)
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return None
    return data.get(key) if isinstance(data, dict) else None


def owner(folder):
    """The command whose run folder ``folder`` is ('specimen', 'repose', ...), or None.

    Read from meta.yaml ``kind`` (an export), .checkpoint/params.yaml ``command`` (a killed run),
    .export.part/meta.yaml ``kind`` (an interrupted export) or a kept checkpoint's params.yaml
    ``command`` (``kept_checkpoints``: a run restarted with other params, killed before its new
    checkpoint), in this order.
    """
    for rel, key in (("meta.yaml", "kind"), (os.path.join(CHECKPOINT, "params.yaml"), "command"),
                     (os.path.join(STAGING, "meta.yaml"), "kind"),
                     *((os.path.join(k, "params.yaml"), "command") for k in kept_checkpoints(folder))):
        value = _yaml_field(os.path.join(folder, rel), key)
        if isinstance(value, str) and value:
            return value
    return None


def _writable(folder):
    """True when files can be created in the existing folder ``folder`` (access + read-only fs)."""
    if not os.access(folder, os.W_OK | os.X_OK):
        return False
    try:
        return not os.statvfs(folder).f_flag & os.ST_RDONLY
    except OSError:
        return True


def _list(entries, n=4):
    shown = ", ".join(sorted(entries)[:n])
    return shown + (f" and {len(entries) - n} more" if len(entries) > n else "")


def check(out, command, option="--out"):
    """The absolute path of ``out`` if ``command`` may write its run folder there, else OutDirError.

    Writes nothing. ``option`` names the source in the message (``--out DIR`` or a table row).
    """
    if not isinstance(out, str) or not out.strip():
        raise OutDirError(f"{option}: empty folder name")
    path = os.path.abspath(out)
    shown = f"{option} {out}" if option == "--out" else option
    if os.path.lexists(path) and not os.path.isdir(path):
        what = "a symbolic link to nothing" if os.path.islink(path) and not os.path.exists(path) else \
            "a file" if os.path.isfile(path) else "not a folder"
        raise OutDirError(f"{shown}: {path} is {what}; the run folder must be a new or empty folder "
                          f"or a previous {command} run folder")
    if os.path.isdir(path):
        if not _writable(path):
            raise OutDirError(f"{shown}: the folder {path} is not writable")
        try:
            entries = os.listdir(path)
        except OSError as exc:
            raise OutDirError(f"{shown}: cannot list the folder {path} ({exc.strerror})") from None
        if not entries:
            return path
        kind = owner(path)
        if kind == command:
            return path
        if kind is None and set(entries) <= {CHECKPOINT, STAGING, CHECKPOINT + ".part"}:
            return path     # only the names a run makes first: killed before it wrote a marker
        if kind is not None:
            raise OutDirError(f"{shown}: {path} is a {kind} run folder, not a {command} one; "
                              f"give another --out")
        raise OutDirError(f"{shown}: the folder {path} holds files that are not a {command} run "
                          f"({_list(entries)}); give a new or empty folder (nothing is deleted)")
    # absent: the nearest existing ancestor must be a writable folder
    parent = os.path.dirname(path)
    while not os.path.lexists(parent) and os.path.dirname(parent) != parent:
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise OutDirError(f"{shown}: cannot create {path}: {parent} is a file, not a folder")
    if not _writable(parent):
        raise OutDirError(f"{shown}: cannot create {path}: the folder {parent} is not writable")
    return path


def exported_with(run, params):
    """True when the run folder ``run`` holds a complete export (meta.yaml) made with exactly the
    resolved ``params``: the rule by which a batch (local or SLURM) skips a finished row."""
    from .params import to_plain
    return _yaml_field(os.path.join(run, "meta.yaml"), "params") == to_plain(params)


def prepare(path, option="--out"):
    """Create ``path`` (and missing parents) and prove it writable with a probe file.

    Returns the folders created (outermost first) so that ``remove_if_empty`` can take them back;
    OutDirError (after removing what it created) when the folder cannot be made or written.
    """
    created, cur = [], path
    while not os.path.lexists(cur):
        created.insert(0, cur)
        cur = os.path.dirname(cur)
    shown = f"{option} {path}" if option == "--out" else option
    try:
        for folder in created:
            os.mkdir(folder)            # mode 0o777 & ~umask, like every folder a command creates
        probe = os.path.join(path, f".write-test-{os.getpid()}")
        with open(probe, "w"):
            pass
        os.remove(probe)
    except OSError as exc:
        remove_if_empty(created)
        raise OutDirError(f"{shown}: cannot write the run folder ({exc.strerror})") from None
    return created


def remove_if_empty(created):
    """Remove the folders of ``created`` (innermost first) that are still empty."""
    for folder in reversed(created):
        try:
            os.rmdir(folder)
        except OSError:
            break


def begin_export(out_dir):
    """Create ``out_dir`` if needed and an empty staging folder in it; return the staging path.

    The export writes every file (meta.yaml first: it marks the folder) into the staging folder,
    then calls ``commit_export``. A stale staging folder (an interrupted export) is removed.
    """
    os.makedirs(out_dir, exist_ok=True)             # mode 0o777 & ~umask
    stage = os.path.join(out_dir, STAGING)
    shutil.rmtree(stage, ignore_errors=True)
    os.mkdir(stage)
    return stage


def commit_export(out_dir):
    """Replace the export in ``out_dir`` by the complete one in its staging folder.

    Removes the previous meta.yaml, renames the new files in one by one (each rename is atomic),
    removes the previous export's files the new one does not have, renames meta.yaml in last,
    removes the staging folder and the run's .checkpoint. Touches no name outside OWN_FILES,
    STAGING and CHECKPOINT; returns the sorted other entries of ``out_dir`` (left as they are).
    """
    stage = os.path.join(out_dir, STAGING)
    written = set(os.listdir(stage))
    stray = written - set(OWN_FILES)
    if stray or "meta.yaml" not in written:
        raise RuntimeError(f"commit_export: staging holds {sorted(written)}; expected meta.yaml "
                           "and names of scene.outdir.OWN_FILES only")
    meta = os.path.join(out_dir, "meta.yaml")
    if os.path.lexists(meta):
        os.remove(meta)                 # from here on the folder claims no complete export
    for fname in OWN_FILES:
        if fname == "meta.yaml":
            continue
        target = os.path.join(out_dir, fname)
        if fname in written:
            os.replace(os.path.join(stage, fname), target)
        elif os.path.isfile(target) or os.path.islink(target):
            os.remove(target)           # the previous export's, not part of this one
    os.replace(os.path.join(stage, "meta.yaml"), meta)
    os.rmdir(stage)
    shutil.rmtree(os.path.join(out_dir, CHECKPOINT), ignore_errors=True)
    return sorted(set(os.listdir(out_dir)) - set(OWN_FILES))
