"""Study: how far the contact moments go against their caps in a settled specimen (issue 15).

Why: with rolling resistance on and no twisting_resistance effect, YADE's contact has an elastic
twist spring with no cap (CohFrictMat etaTwist < 0). Whether capping it (the effect at
eta_twist) can change anything depends on how large the twist moments get. This reads a saved
scene and prints, over the grain-grain contacts with a normal force, the percentiles of

    |M_twist| / (min(R1, R2) Fn)     (the effect's cap is eta_twist in these units)
    |M_roll|  / (min(R1, R2) Fn)     (YADE's rolling cap is mu_r in these units)

and the share of contacts above a few eta_twist levels.

Run under YADE (it loads the scene), on a run made with a final-stage copy, e.g.
    python3 yade_scripts/launch.py specimen --sample sample1 --profile smoke --seed 1 \
        --set run.checkpoint_interval_s=0.5 --out runs/twist_mob/seed1
    yade -n -x studies/twist_mobilisation.py runs/twist_mob/seed1/.stage_final/scene.yade.gz [...]
(``.stage_final`` is the scene at the start of the final stage: unloaded to the real density,
nearly at rest.) Exit 2 with one line when a scene file is missing. Pure functions testable
without YADE:

>>> summary([0.1, 0.2, 0.3, 1.0], [0.5, 0.6, 0.6, 0.6], levels=(0.25, 0.75))["twist_above"]
{'0.25': 0.5, '0.75': 0.25}
"""
import os
import sys

import numpy as np

# under `yade -x` __file__ is yade's own launcher and sys.argv[0] the script; imported, __file__
sys.path[:0] = [os.path.dirname(os.path.abspath(p)) for p in (sys.argv[0], __file__)]

from scene_files import each_scene  # noqa: E402

PERCENTILES = (50, 90, 99, 100)
LEVELS = (0.1, 0.25, 0.5, 0.75)


def summary(twist, roll, levels=LEVELS):
    """Percentiles of the two normalised moments and the share of contacts with twist above
    each level (dimensionless: moments over min(R1, R2) Fn)."""
    twist, roll = np.asarray(twist, float), np.asarray(roll, float)
    return {"contacts": int(twist.size),
            "twist_percentiles": dict(zip(map(str, PERCENTILES), np.percentile(twist, PERCENTILES).round(4).tolist())),
            "roll_percentiles": dict(zip(map(str, PERCENTILES), np.percentile(roll, PERCENTILES).round(4).tolist())),
            "twist_above": {f"{c:g}": round(float(np.mean(twist > c)), 4) for c in levels}}


def scene_moments():
    """(twist, roll) normalised moments of the loaded scene's grain-grain contacts."""
    from yade import O
    from yade.wrapper import Sphere
    twist, roll = [], []
    for i in O.interactions:
        b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
        if not (i.isReal and isinstance(b1.shape, Sphere) and isinstance(b2.shape, Sphere)):
            continue
        fn = i.phys.normalForce.norm()
        if fn > 0:
            r = min(b1.shape.radius, b2.shape.radius)
            twist.append(i.phys.moment_twist.norm() / (r * fn))
            roll.append(i.phys.moment_bending.norm() / (r * fn))
    return twist, roll


def main(paths):
    each_scene("twist_mobilisation", paths, lambda: summary(*scene_moments()))


if __name__ == "__main__":
    main(sys.argv[1:])
