"""What the studies run under YADE on saved scenes share: check every path first, then load each
scene and print one JSON line of what it measured.

>>> import contextlib, io
>>> with contextlib.redirect_stderr(io.StringIO()) as err:
...     try:
...         each_scene("probe", ["no/such.yade.gz"], dict)
...     except SystemExit as stop:
...         print(stop.code, err.getvalue().strip())
2 probe: no/such.yade.gz: no such scene file
"""
import json
import os
import sys


def each_scene(name, paths, measure):
    """For each scene file of ``paths``: ``O.load`` it, then print ``{"scene": path, "step": ...,
    **measure()}`` as one JSON line. Exit 2 with one line naming the first missing file (or asking
    for one) before loading any."""
    missing = [p for p in paths if not os.path.isfile(p)]
    if not paths or missing:
        print(f"{name}: {missing[0] if missing else 'give SCENE.yade.gz'}: no such scene file", file=sys.stderr)
        sys.exit(2)
    from yade import O
    for path in paths:
        O.load(path)
        print(json.dumps({"scene": path, "step": int(O.iter), **measure()}), flush=True)
