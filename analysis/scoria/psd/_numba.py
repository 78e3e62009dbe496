"""Whether the optional compiled (numba) kernels of the pore size distribution run, and
what they share.

The numpy code is the reference and the fallback. Each compiled kernel sits in the module of
its numpy reference and computes the same thing point by point (one loop per point instead
of arrays over all points): :mod:`scoria.psd._through` (the ball through x, its
certificate, the skip test), :mod:`scoria.psd._enumeration` (the swap step),
:mod:`scoria.psd._geometry` (a pair of tangent balls), :mod:`scoria.psd._solid` (rho and
the k nearest spheres near the packing) and :mod:`scoria.psd._balls` (the vertex-ball
containment). This module holds:

* :data:`AVAILABLE` (numba importable) and :func:`enabled`, the one place that decides which
  path runs: an explicit argument, else numba importable and the environment variable
  ``SCORIA_NO_NUMBA`` unset, empty or "0". Without numba (Debian's python3) everything
  imports and the numpy path runs;
* :func:`_jit`: ``numba.njit(cache=True, nogil=True, error_model="numpy")``, or the function
  itself without numba;
* the arithmetic the kernels share, rounded as numpy rounds it (:func:`_dot3`,
  :func:`_norm3`, :func:`_cross3`, :func:`_fma`).

Same formulas, same order of candidates, same tolerances, and the same rounding where it
decides anything: the sums are taken in numpy's einsum order and the H of the candidates
as OpenBLAS's matmul rounds them (fma), because near a sphere the candidate formulas are
ill-conditioned and the terms tied at a candidate are ranked by rounding (see :func:`_dot3`
and ``_through._hmax``). What still differs from the numpy path: ties broken by the lower
index (numpy's quicksort breaks ties in no fixed order), and the covering test of one point
uses only its own caps (numpy pads a block of points to the block's largest number of caps
with terms that are covered or capless, which change nothing but rounding). So results agree
to rounding, not bitwise in general (measured on 2x10^4 benchmark points: equal to 2e-15
Dmin; see tests/analysis/test_psd_kernels.py and docs/psd.md, "Benchmark, third round").

numba's on-disk cache (``cache=True``) is keyed by each function's own source file: a kernel
in another module keeps its cached machine code when only a primitive of this file changes.
After editing one here, delete the ``__pycache__`` folder of this package.

>>> enabled(False)
False
>>> _dot3(1.0, 2.0, 3.0, 4.0, 5.0, 6.0)        # (1*4 + 3*6) + 2*5
32.0
"""
import math
import os

try:
    import numba
    AVAILABLE = True
except ImportError:                                   # Debian's python3: numpy fallback
    numba = None
    AVAILABLE = False


def enabled(requested=None):
    """Whether the compiled kernels are used: ``requested`` (True / False) if given (True
    without numba is an error), else numba importable and ``SCORIA_NO_NUMBA`` unset / "0"."""
    if requested is not None:
        if requested and not AVAILABLE:
            raise RuntimeError("numba is not installed (pip install .[fast]); use numba=False")
        return bool(requested)
    return AVAILABLE and os.environ.get("SCORIA_NO_NUMBA", "0") in ("", "0")


if AVAILABLE:
    from llvmlite import ir
    from numba.core import cgutils, types
    from numba.extending import intrinsic

    @intrinsic
    def _fma(typingctx, x, y, z):
        """x * y + z rounded once (llvm.fma), as OpenBLAS's dot kernels round."""
        sig = types.float64(types.float64, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            d = ir.DoubleType()
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(d, [d, d, d]),
                                                "llvm.fma.f64")
            return builder.call(fn, args)
        return sig, codegen
else:
    def _fma(x, y, z):
        return x * y + z


def _jit(fn):
    """The compiled kernel of ``fn`` (numba), or ``fn`` itself without numba."""
    if not AVAILABLE:
        return fn
    # error_model="numpy": division by zero gives inf / NaN as in the numpy path
    return numba.njit(cache=True, nogil=True, error_model="numpy")(fn)


@_jit
def _dot3(x0, x1, x2, y0, y1, y2):
    """x . y summed in numpy's einsum order for 3-vectors ((0 + 2) + 1, measured): the
    candidate formulas are ill-conditioned near a sphere (|b| ~ 1e7 H), so the kernels
    round exactly as the numpy path does."""
    return (x0 * y0 + x2 * y2) + x1 * y1


@_jit
def _norm3(x0, x1, x2):
    """|x| as np.linalg.norm(axis=-1) rounds it (sqrt of (0 + 1) + 2)."""
    return math.sqrt((x0 * x0 + x1 * x1) + x2 * x2)


@_jit
def _cross3(x0, x1, x2, y0, y1, y2):
    """x cross y of 3-vectors given by their components (as ``_geometry._cross``)."""
    return x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0
