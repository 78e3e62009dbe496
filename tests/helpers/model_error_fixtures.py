"""Synthetic run folders (meta.yaml + analysis/analysis.json) for the model-error tests.

``make_run(root, name, kind, sample, values, effects, seed, params)`` writes one run whose analysis
JSON holds ``values`` (scalars, ``<key>_ci95`` lists, or curve dicts), so compare/diagnose can be
checked against values known in advance.
"""
import contextlib
import io
import json
import os
import types

import yaml


def make_run(root, name, kind="specimen", sample="sample1", values=None, effects=None, seed=1,
             params=None):
    """Write ``root/name`` as a run folder and return its path."""
    d = os.path.join(str(root), name)
    os.makedirs(os.path.join(d, "analysis"), exist_ok=True)
    meta = {"format_version": 1, "kind": kind, "name": name, "sample": sample, "profile": "smoke",
            "seed": seed, "params": params or {"material": {"Gs": 1.78}, "walls": {"mu": 0.7}},
            "effects": effects if effects is not None else {"rolling_resistance": {"mu_r": 0.6}}}
    with open(os.path.join(d, "meta.yaml"), "w") as fh:
        yaml.safe_dump(meta, fh)
    with open(os.path.join(d, "analysis", "analysis.json"), "w") as fh:
        json.dump(values or {}, fh)
    return d


def run_scoria(*args, cwd=None):
    """Run the scoria CLI in-process (fast); returns an object with returncode, stdout, stderr."""
    from scoria.cli import main
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    try:
        if cwd:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(list(args))
    finally:
        os.chdir(old)
    return types.SimpleNamespace(returncode=code, stdout=out.getvalue(), stderr=err.getvalue())


def plan_rows_resolved(path):
    """Resolve every row of a ``--plan`` table with the yade side's params resolver
    (yade_scripts/scene/params.py, pure Python): [(table line, resolved params)]; skips the test
    when the scene package is not importable."""
    import sys
    import pytest
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sys.path.insert(0, os.path.join(root, "yade_scripts"))
    try:
        from scene import params as P, table
    except ImportError:
        pytest.skip("yade_scripts/scene not available")
    assert table.script_of(path) in ("specimen", "repose")
    return [(line, P.resolve(table.script_of(path), None, None,
                             table_row={k: v for k, v in row.items() if v != "*"}, table_where=f"{path}:{line}"))
            for line, row in table.parse_table(path).items()]
