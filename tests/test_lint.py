"""The linter (ruff, configured in pyproject.toml) finds nothing in the code of both halves.

Unused imports and variables, undefined names, syntax and whitespace errors: what a reader would
otherwise trip over. Skipped (not failed) only when ruff is not installed, e.g. under Debian's
python3; ``run_all.sh`` installs it with the test extra, so CI runs it.
"""
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _ruff():
    exe = os.path.join(os.path.dirname(sys.executable), "ruff")
    return exe if os.path.exists(exe) else shutil.which("ruff")


def test_ruff_finds_nothing():
    ruff = _ruff()
    if ruff is None:
        pytest.skip("ruff is not installed (pip install -e .[test])")
    res = subprocess.run([ruff, "check", "analysis", "yade_scripts", "studies", "tests"], cwd=ROOT,
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stdout[-4000:] + res.stderr[-2000:]
