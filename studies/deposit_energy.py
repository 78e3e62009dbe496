"""Study: which grains hold a deposit's kinetic energy when it will not settle (issue 14).

Why: the paper build's deposit tail (the all-grain ratio falling ~2 x per 10,000 steps at 3-5
steps/s, hours before the 1e-5 criterion) is either the skeleton creeping or a few grains still
flying. This reads a saved scene and prints, per number of contacts (walls included) of a
grain, the grains and their share of the kinetic energy (translation + rotation, J), the share
held by the most energetic 1, 10, 100 and 1000 grains, and the 10 most energetic ones (position,
radius, speed).

Run under YADE (it loads the scene), e.g. on a running paper build's checkpoint:
    yade -j1 -n -x studies/deposit_energy.py runs/specimens_paper/sample1_paper/.checkpoint/scene.yade.gz
Exit 2 with one line when a scene file is missing. Pure function testable without YADE:

>>> s = summary([1.0, 1.0, 8.0, 90.0], [2, 3, 1, 0])
>>> s["share_by_contacts"]["0"], s["share_by_contacts"][">=2"], s["top_share"]["1"]
(0.9, 0.02, 0.9)
"""
import os
import sys

import numpy as np

# under `yade -x` __file__ is yade's own launcher and sys.argv[0] the script; imported, __file__
sys.path[:0] = [os.path.dirname(os.path.abspath(p)) for p in (sys.argv[0], __file__)]

from scene_files import each_scene  # noqa: E402

TOPS = (1, 10, 100, 1000)


def summary(energy, contacts):
    """Shares of the total kinetic energy by contact count (0, 1, >= 2) and held by the most
    energetic grains (dimensionless), with the grain counts."""
    e, nc = np.asarray(energy, float), np.asarray(contacts, int)
    total = e.sum()
    groups = {"0": nc == 0, "1": nc == 1, ">=2": nc >= 2}
    top = np.sort(e)[::-1].cumsum() / total
    return {"grains": int(e.size), "kinetic_energy_J": float(total),
            "grains_by_contacts": {k: int(m.sum()) for k, m in groups.items()},
            "share_by_contacts": {k: round(float(e[m].sum() / total), 4) for k, m in groups.items()},
            "top_share": {str(k): round(float(top[min(k, e.size) - 1]), 4) for k in TOPS}}


def scene_grains():
    """(energy, contacts, rows) of the loaded scene's dynamic spheres; rows: the 10 most energetic."""
    from yade import O
    from yade.wrapper import Sphere
    energy, contacts, rows = [], [], []
    for b in O.bodies:
        if not (isinstance(b.shape, Sphere) and b.dynamic):
            continue
        v, w, inertia = b.state.vel, b.state.angVel, b.state.inertia
        e = 0.5 * b.state.mass * v.squaredNorm() + 0.5 * sum(inertia[k] * w[k] ** 2 for k in range(3))
        n = sum(1 for i in b.intrs() if i.isReal)
        energy.append(e)
        contacts.append(n)
        rows.append((e, b.id, tuple(round(float(x), 4) for x in b.state.pos), float(b.shape.radius), n, float(v.norm())))
    rows.sort(reverse=True)
    top = [{"id": r[1], "energy_J": r[0], "pos_m": r[2], "radius_m": r[3], "contacts": r[4], "speed_m_s": round(r[5], 3)}
           for r in rows[:10]]
    return energy, contacts, top


def main(paths):
    def measure():
        energy, contacts, top = scene_grains()
        return {**summary(energy, contacts), "most_energetic": top}
    each_scene("deposit_energy", paths, measure)


if __name__ == "__main__":
    main(sys.argv[1:])
