"""Every module's docstring examples stay true: collected from the packages, not a hand-kept list.

The analysis package ``scoria`` (every module), and the pure-Python modules of the YADE side
(``scene`` modules that do not import yade, the effects, the studies that import no yade):
their examples run here without yade; the YADE-only ones mark theirs ``+SKIP``.
"""
import doctest
import importlib
import os
import pkgutil
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
sys.path.insert(0, os.path.join(ROOT, "studies"))          # the studies import each other by name

import scoria  # noqa: E402

#: YADE-side modules that import yade at module level (their examples cannot run here).
NEEDS_YADE = {"scene.builder", "scene.bed_sleep", "scene.cloud_window", "scene.equilibrium", "scene.protocol", "scene.export",
              "scene.cylinder", "scene.rolling_radius"}


def _modules():
    names = [m.name for m in pkgutil.walk_packages(scoria.__path__, "scoria.")]
    names += ["scene." + m.name for m in pkgutil.iter_modules([os.path.join(ROOT, "yade_scripts", "scene")])]
    names += ["effects." + m.name for m in pkgutil.iter_modules([os.path.join(ROOT, "yade_scripts", "effects")])]
    names += ["effects"]
    # the studies (plain scripts, not a package; all run without yade: they call launch.py and the CLI)
    names += [m.name for m in pkgutil.iter_modules([os.path.join(ROOT, "studies")])]
    return sorted(n for n in names if n not in NEEDS_YADE and not n.endswith("__main__"))


@pytest.mark.parametrize("module", _modules())
def test_docstring_examples(module):
    """The tiny examples in the docstrings must stay true."""
    mod = importlib.import_module(module)
    result = doctest.testmod(mod, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0, f"{module}: {result.failed} of {result.attempted} examples failed"
