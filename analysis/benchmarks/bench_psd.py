"""Benchmark of the exact pore size distribution (issue 6): speed, memory, voxel ratio.

Packing: ~90,000 non-overlapping spheres in a 30 cm cube, radii 0.425-9.5 mm drawn from a
truncated power law n(r) ~ r^-2 (solid fraction ~0.27), placed by batched random
sequential addition, largest first (each candidate is checked against the placed spheres
with a k-d tree and against the rest of its batch). Then:

1. build the opening structure (regular triangulation, Apollonius vertex balls), timed
   apart from the points (``build_s``; ``triangulation_s`` is the qhull part of it);
2. P(x) for N void points (default 10^6) uniform in the central 24 cm cube: points/s, total
   time build + 10^6 points (measured when N = 10^6, else extrapolated from the rate and
   labelled so), peak memory (target: total < 60 s, < 4 GiB). With ``--workers 2`` the
   single-core rate is measured first on the first ``--single-points`` points (same
   results required) so both are reported;
3. voxel local thickness (scipy EDT, one radius per h/2) on the central 2 cm cube at h = Dmin/2,
   Dmin/3, Dmin/4, each against the exact P of the same points: the mean |P_vox - P| is fitted
   as err = k h^alpha and the voxel time as t ~ h^-4 (voxels x radii), which gives the
   EXTRAPOLATED voxel time and memory at the h where its mean error would equal the exact
   method's stated tolerance (1e-3 Dmin); the exact time on the sub-cube counts its share
   of the build (by point count, as the build is shared by all points).

Progress lines with ETA on stderr; the JSON result is written only at the end (atomically):
Ctrl-C leaves no partial output. Run:
    .venv/bin/python analysis/benchmarks/bench_psd.py [--points N] [--spheres N] [--workers W]
        [--compare-skip N] [--no-numba] [--compare-numba N]
        [--no-voxel] [--json OUT.json]
With numba installed (pip install .[fast]) the compiled kernels run (``numba`` in the JSON);
``--no-numba`` runs the numpy path, ``--compare-numba N`` times both on N points.
"""
import argparse
import json
import os
import resource
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
from scoria.atomic import write_json  # noqa: E402
from scoria.domain import Box  # noqa: E402
from scoria.progress import Progress  # noqa: E402
from scoria.psd import Opening, SolidDistance, VoxelOpening, regular_simplices, sample_void_points  # noqa: E402


def power_law_radii(n, r_min, r_max, q, rng):
    u = rng.uniform(size=n)
    a = 1.0 - q
    return (r_min ** a + u * (r_max ** a - r_min ** a)) ** (1.0 / a)


def rsa(n, edge, r_min, r_max, q=2.0, seed=0, batch=4000, tries=40):
    """Batched random sequential addition of ~n spheres in [0, edge]^3 (largest first)."""
    rng = np.random.default_rng(seed)
    radii = np.sort(power_law_radii(int(n * 1.02), r_min, r_max, q, rng))[::-1]
    C = np.empty((0, 3))
    R = np.empty(0)
    prog = Progress(len(radii), "packing (RSA)", unit="spheres")
    for s0 in range(0, len(radii), batch):
        pending = radii[s0:s0 + batch]
        tree = cKDTree(C) if len(C) else None
        for _ in range(tries):
            if not pending.size:
                break
            x = rng.uniform(pending[:, None], edge - pending[:, None], (len(pending), 3))
            ok = np.ones(len(pending), bool)
            if tree is not None:
                # every placed sphere that could touch: centres within r + r_max_placed
                hits = tree.query_ball_point(x, pending + R.max())
                for i, h in enumerate(hits):
                    if h and np.any(np.linalg.norm(C[h] - x[i], axis=1) < R[h] + pending[i]):
                        ok[i] = False
            tb = cKDTree(x)
            pairs = tb.query_pairs(2 * pending.max(), output_type="ndarray")
            if len(pairs):
                d = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
                bad = pairs[d < pending[pairs[:, 0]] + pending[pairs[:, 1]]]
                ok[bad.max(axis=1)] = False
            C = np.vstack([C, x[ok]])
            R = np.concatenate([R, pending[ok]])
            pending = pending[~ok]
            tree = cKDTree(C)
        prog.update(min(batch, len(radii) - s0))
    prog.done()
    return C[:n], R[:n]


def peak_gib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2 ** 20


#: the exact method's stated tolerance for the voxel comparison, in units of Dmin
TOLERANCE_DMIN = 1e-3


def timed_diameters(op, pts, label):
    t = time.monotonic()
    prog = Progress(len(pts), label, unit="points")
    P = op.diameters(pts, progress=prog)[0]
    prog.done()
    return P, time.monotonic() - t


def voxel_comparison(op, C, R, centre, seed, build_share_s):
    """Voxel local thickness against the exact P on a 2 cm sub-cube (see module doc, 3.)."""
    lo, hi = np.full(3, centre - 0.01), np.full(3, centre + 0.01)
    xs, _, _ = sample_void_points(op.solid, Box(lo, hi), 10000, seed=seed + 1)
    t = time.monotonic()
    Ps = op.diameters(xs)[0]
    t_exact = time.monotonic() - t + build_share_s * len(xs)
    dmin = 2 * R.min()
    rows = []
    for div in (2, 3, 4):
        h = dmin / div
        t = time.monotonic()
        vo = VoxelOpening(C, R, lo, hi, h=h, pad=float(Ps.max()) / 2 + h)
        Pv = vo.diameters(xs)
        tv = time.monotonic() - t
        err = float(np.mean(np.abs(Pv - Ps)))
        rows.append({"h": h, "voxels": vo.n_voxels, "time_s": tv, "mean_abs_error_over_dmin": err / dmin,
                     "ratio_voxel_over_exact": tv / t_exact})
        print(f"voxel h = Dmin/{div}: {vo.n_voxels:.3g} voxels, {tv:.1f} s vs exact {t_exact:.2f} s "
              f"(ratio {tv / t_exact:.1f}); mean |P_vox - P| = {err / dmin:.3f} Dmin", file=sys.stderr)
    hs = np.log([r["h"] for r in rows])
    errs = np.log([r["mean_abs_error_over_dmin"] for r in rows])
    alpha, logk = np.polyfit(hs, errs, 1)
    out = {"exact_time_s": t_exact, "exact_points": len(xs), "rows": rows, "error_fit_alpha": float(alpha)}
    if alpha > 0:
        h_eq = float(np.exp((np.log(TOLERANCE_DMIN) - logk) / alpha))
        last = rows[-1]
        scale = last["h"] / h_eq
        out.update(h_equal_accuracy=h_eq, extrapolated=True,
                   voxel_time_equal_accuracy_s=last["time_s"] * scale ** 4,
                   voxel_memory_equal_accuracy_gib=last["voxels"] * scale ** 3 * 3 * 8 / 2 ** 30,
                   ratio_equal_accuracy=last["time_s"] * scale ** 4 / t_exact)
        print(f"voxel at equal accuracy ({TOLERANCE_DMIN:g} Dmin), EXTRAPOLATED from err ~ h^{alpha:.2f} "
              f"and time ~ h^-4: h = {h_eq * 1e6:.3g} um, ~{out['voxel_time_equal_accuracy_s']:.2g} s, "
              f"~{out['voxel_memory_equal_accuracy_gib']:.2g} GiB, ratio voxel/exact "
              f"~{out['ratio_equal_accuracy']:.2g}", file=sys.stderr)
    else:
        out.update(extrapolated=False)
        print("voxel error does not fall with h here: no equal-accuracy extrapolation", file=sys.stderr)
    return out


def alternated(op, pts, dmin, attr, labels, reps=3):
    """P(x) with ``op.<attr>`` False and True, alternated ``reps`` times on the same points,
    single-threaded: CPU times (process_time; robust to the machine's load only in this
    form), their ratios off / on, and how P differs (on - off, in Dmin)."""
    keep = getattr(op, attr), op.workers
    op.workers = 1
    times = {False: [], True: []}
    P = {}
    skipped = {}
    try:
        for _ in range(reps):
            for on in (False, True):
                setattr(op, attr, on)
                op.n_skipped = op.n_points = 0
                t = time.process_time()
                P[on] = op.diameters(pts)[0]
                times[on].append(time.process_time() - t)
                skipped[on] = op.n_skipped / op.n_points
    finally:
        setattr(op, attr, keep[0])
        op.workers = keep[1]
    ratios = [a / b for a, b in zip(times[False], times[True])]
    d = (P[True] - P[False]) / dmin
    out = {"points": len(pts), f"cpu_{labels[0]}_s": times[False], f"cpu_{labels[1]}_s": times[True],
           "speedup": ratios, "skipped_fraction": skipped, "n_lower": int(np.sum(d < -1e-9)),
           "n_higher": int(np.sum(d > 1e-9)), "max_lower_dmin": float(max(0.0, -d.min())),
           "max_higher_dmin": float(max(0.0, d.max())), "max_abs_diff_dmin": float(np.abs(d).max())}
    print(f"{labels[1]} vs {labels[0]} on {len(pts)} points: speed-up {min(ratios):.2f}-{max(ratios):.2f} "
          f"(CPU, alternated x{reps}), skipped {skipped[False]:.1%} / {skipped[True]:.1%}, P lower at "
          f"{out['n_lower']} points (max {out['max_lower_dmin']:.3g} Dmin), higher at {out['n_higher']}, "
          f"max |dP| {out['max_abs_diff_dmin']:.3g} Dmin", file=sys.stderr)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=float, default=1e6)
    ap.add_argument("--spheres", type=int, default=90_000)
    ap.add_argument("--workers", type=int, default=1, help="threads (1 = single core)")
    ap.add_argument("--single-points", type=float, default=1e5,
                    help="points for the single-core rate when --workers > 1")
    ap.add_argument("--no-voxel", action="store_true")
    ap.add_argument("--compare-skip", type=float, default=0,
                    help="on this many points, time the path with and without the skip, alternated")
    ap.add_argument("--no-numba", action="store_true",
                    help="the numpy path even where numba is installed (scoria.psd._numba)")
    ap.add_argument("--compare-numba", type=float, default=0,
                    help="on this many points, time the numpy and the numba path, alternated")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    edge = 0.30 * (a.spheres / 90_000) ** (1 / 3)             # same solid fraction
    out = {"spheres_asked": a.spheres, "edge_m": edge, "workers": a.workers,
           "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()), "load_avg_start": os.getloadavg()}
    t = time.monotonic()
    C, R = rsa(a.spheres, edge, 0.425e-3, 9.5e-3, seed=a.seed)
    out.update(n_spheres=len(R), solid_fraction=float((4 / 3 * np.pi * R ** 3).sum() / edge ** 3),
               packing_s=time.monotonic() - t)
    print(f"packing: {len(R)} spheres, solid fraction {out['solid_fraction']:.3f}, "
          f"{out['packing_s']:.1f} s", file=sys.stderr)
    t = time.monotonic()
    regular_simplices(SolidDistance(C, R))
    out["triangulation_s"] = time.monotonic() - t
    t = time.monotonic()
    op = Opening(C, R, progress_stream=sys.stderr, workers=a.workers, numba=False if a.no_numba else None)
    out["build_s"] = time.monotonic() - t
    out["numba"] = op.fast
    if op.fast:
        import numba
        out["numba_version"] = numba.__version__
    out["n_vertex_balls"] = len(op.vertex_radii)
    out["build_info"] = op.build_info
    how = f"{op.build_info['n_apollonius']} Apollonius vertices enumerated"
    print(f"opening structure ({'numba' if op.fast else 'numpy'} path): {len(op.vertex_radii)} "
          f"vertex balls in {out['build_s']:.1f} s "
          f"(of which the regular triangulation ~{out['triangulation_s']:.1f} s; {how})",
          file=sys.stderr)
    cmc = Box([0.1 * edge] * 3, [0.9 * edge] * 3)
    n = int(a.points)
    pts, tried, found = sample_void_points(op.solid, cmc, n, seed=a.seed)
    if a.workers > 1:
        m = min(n, int(a.single_points))
        op.workers = 1
        P1, dt1 = timed_diameters(op, pts[:m], "P(x) single core")
        op.workers = a.workers
        out.update(single_core_points=m, single_core_points_per_s=m / dt1)
    P, dt = timed_diameters(op, pts, f"P(x) {a.workers} thread(s)")
    out["skipped_fraction"] = op.n_skipped / max(op.n_points, 1)
    if a.workers > 1:
        out["threads_equal_single_core"] = bool(np.array_equal(P1, P[:len(P1)]))
    rate = len(pts) / dt
    total_1e6 = out["build_s"] + 1e6 / rate
    out.update(n_points=len(pts), points_s=dt, points_per_s=rate, total_1e6_s=total_1e6,
               total_1e6_extrapolated=len(pts) != 1_000_000, peak_memory_gib=peak_gib(),
               mean_P_over_dmax=float(P.mean() / (2 * R.max())))
    how = "extrapolated from the rate" if out["total_1e6_extrapolated"] else "measured"
    print(f"P(x): {len(pts)} points in {dt:.1f} s = {rate:.0f} points/s"
          + (f" ({a.workers} threads; single core {out['single_core_points_per_s']:.0f}/s)" if a.workers > 1 else "")
          + f"; build + 1e6 points {total_1e6:.1f} s ({how}; target 60 s); peak memory "
          f"{out['peak_memory_gib']:.2f} GiB (target 4)", file=sys.stderr)
    if a.compare_skip:
        out["skip_comparison"] = alternated(op, pts[:int(a.compare_skip)], 2 * R.min(), "skip_through",
                                            ("no_skip", "skip"))
    if a.compare_numba:
        out["numba_comparison"] = alternated(op, pts[:int(a.compare_numba)], 2 * R.min(), "fast",
                                             ("numpy", "numba"))
    if not a.no_voxel:
        out["voxel"] = voxel_comparison(op, C, R, edge / 2, a.seed, out["build_s"] / len(pts))
    out["peak_memory_gib"] = peak_gib()
    out["load_avg_end"] = os.getloadavg()
    print(json.dumps(out, indent=1))
    if a.json:
        write_json(a.json, out)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("bench_psd: interrupted; nothing written", file=sys.stderr)
        sys.exit(130)
