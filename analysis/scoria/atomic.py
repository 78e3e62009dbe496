"""Write outputs atomically: to a temporary name in the same folder, then rename.

A killed or failing run therefore never leaves a half-written file behind. The file gets the
permissions a plain ``open()`` would give (the user's umask), not mkstemp's private 0600.
"""
import contextlib
import json
import os
import tempfile


def current_umask():
    """The process umask (read by setting it and restoring it at once)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def apply_umask(path, folder=False):
    """Give ``path`` the mode a new file (0666) or folder (0777) gets under the user's umask."""
    os.chmod(path, (0o777 if folder else 0o666) & ~current_umask())


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path next to ``path``; rename it onto ``path`` on success.

    >>> with atomic_path("out.json") as tmp:            # doctest: +SKIP
    ...     open(tmp, "w").write("{}")
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".part", dir=folder)
    os.close(fd)
    try:
        yield tmp
        apply_umask(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.remove(tmp)
        raise


def write_text(path, text):
    """Atomically write ``text`` to ``path``."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)


def jsonable(obj):
    """NaN / inf -> None and numpy scalars -> Python (JSON has no NaN).

    >>> jsonable({"a": float("nan"), "b": [1.0]})
    {'a': None, 'b': [1.0]}
    """
    import math

    import numpy as np
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json(path, obj):
    """Atomically write ``obj`` as indented JSON (NaN is refused: it is not valid JSON)."""
    write_text(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")


def save_figure(fig, path, **kwargs):
    """Atomically save a matplotlib figure (format from the extension of ``path``)."""
    ext = os.path.splitext(os.fspath(path))[1].lstrip(".") or "png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=ext, **kwargs)
