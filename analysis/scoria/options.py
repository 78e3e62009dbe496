"""Value types of the numeric command-line options, shared by every ``scoria`` command.

Every numeric option accepts every literal Python's ``float()`` accepts (``1e5``, ``1_000``,
``0x`` is not one) and refuses NaN and infinities; whole-number options (counts, seeds) accept
a float literal whose value is whole (``--points 1e5``). A bad value is an
``argparse.ArgumentTypeError``, which the CLI prints as one line and exit status 2.

>>> count("1e5"), count("1_000"), real("-0.5"), seed("7")
(100000, 1000, -0.5, 7)
>>> real("nan")
Traceback (most recent call last):
...
argparse.ArgumentTypeError: not a finite number: 'nan'
"""
import argparse
import math

#: Most Monte Carlo points any option takes: beyond it a run lasts days (1e7 takes seconds).
MAX_MC_POINTS = 10 ** 11


def _number(text):
    """``float(text)``, finite, else ArgumentTypeError naming the text."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def real(text):
    """Any finite number."""
    return _number(text)


def positive(text):
    """A finite number > 0."""
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
    return value


def non_negative(text):
    """A finite number >= 0."""
    value = _number(text)
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return value


def whole(text, lo=None, hi=None, what="a whole number"):
    """A whole number in [lo, hi] (either bound optional), from an int or float literal.

    ``int()`` is tried first so a long integer (a seed of 20 digits) keeps every digit.
    """
    try:
        value = int(text)
    except (TypeError, ValueError):
        value = None
    if value is None:
        f = _number(text)
        if f != int(f):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        value = int(f)
    if lo is not None and value < lo:
        raise argparse.ArgumentTypeError(f"must be {what} >= {lo}, got {text!r}")
    if hi is not None and value > hi:
        raise argparse.ArgumentTypeError(f"must be {what} <= {hi:g}, got {text!r}")
    return value


def count(text):
    """Monte Carlo points: a whole number in [1, MAX_MC_POINTS]."""
    return whole(text, 1, MAX_MC_POINTS)


def seed(text):
    """A random seed: a whole number >= 0 (numpy's generators take no negative seed)."""
    return whole(text, 0, None, "a whole number")


def seed_list(text):
    """Comma-separated seeds, e.g. ``1,2,3`` (at least one)."""
    parts = [p.strip() for p in str(text).split(",") if p.strip()]
    if not parts:
        raise argparse.ArgumentTypeError(f"expected comma-separated seeds such as 1,2,3, got {text!r}")
    out = []
    for p in parts:
        try:
            out.append(seed(p))
        except argparse.ArgumentTypeError as exc:
            raise argparse.ArgumentTypeError(f"seed {p!r} in {text!r}: {exc}") from None
    return out


def bounded_whole(lo, hi, what="a whole number"):
    """An argparse type: a whole number in [lo, hi]."""
    def parse(text):
        return whole(text, lo, hi, what)
    parse.__name__ = "whole number"
    return parse
