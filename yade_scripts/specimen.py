"""The cubic scoria specimen: gravity deposition of a GSD-sampled cloud into a square box.

Run (headless):  yade -n -x yade_scripts/specimen.py RESOLVED_PARAMS.yaml OUT_DIR
(normally through ``launch.py specimen --sample sample1 --profile smoke --out DIR``), or as a
yade-batch job (no arguments: the row of $YADE_BATCH gives sample, profile and overrides, and
the run folder is runs/<table name>/<description>/).

Steps: sizes sampled by mass from the (profile-truncated) sieve curve for a deposit that settles to
~target_height; a loose cloud just above the floor; settle under gravity to the equilibrium
criterion (scene/protocol.py: deposit, unloading, final settling); measure the top (scene/surface.py); export (scene/export.py).
Exit 0 exported, 2 bad parameters (nothing run), 3 not settled within the hard limit (nothing
exported). Re-running the same command after a kill resumes from OUT_DIR/.checkpoint.
"""
import os
import sys

# under yade, __file__ is /usr/bin/yade: the script path is sys.argv[0]
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

import numpy as np  # noqa: E402
from scene import params as P  # noqa: E402
from scene import cloud, gsd, preparation, script, surface  # noqa: E402
from scene.spec import spec_from_params  # noqa: E402


def build(params, spec):
    """A fresh scene; returns the state carried by checkpoints."""
    from yade import O
    from scene.builder import add_grains, add_walls_box, build_engines, set_time_step, wall_material
    sp = params["specimen"]
    side, height = sp["box_side"], sp["target_height"]
    sieve, passing = P.target_gsd(params)
    sieve_m_scale = sp["size_scale"]
    solid = side * side * height * (1.0 - sp["expected_porosity"])
    diam = gsd.sample_diameters(sieve, passing, solid / sieve_m_scale ** 3, params["seed"]) * sieve_m_scale
    radii = diam / 2.0
    relax = params["preparation"]["method"] == "relax_in_box"
    # relax_in_box: placed at radii shrunk by f0 so that the cloud fills the closed box exactly,
    # then grown back in it (scene/preparation.py)
    f0 = preparation.shrink_factor(params) if relax else 1.0
    centres, cloud_h = cloud.loose_cloud(radii * f0, (0.0, 0.0), (side, side), 0.0,
                                         sp["cloud_porosity"], params["seed"])
    O.reset()
    wall_mat = wall_material(spec, params, float(radii.min()))
    walls = add_walls_box((0.0, 0.0, 0.0), (side, side, 1.2 * cloud_h), wall_mat,
                          thickness=float(diam.max()))
    build_engines(spec, params)
    add_grains(spec, params, centres, radii * f0)
    state = {"walls": {str(k): v for k, v in walls.items()}, "d_min": float(diam.min()),
             "d_max": float(diam.max()), "box_top": 1.2 * cloud_h, "cloud_height": cloud_h}
    if relax:
        from yade import utils
        t = float(diam.max())
        state["lid"] = O.bodies.append(utils.box(center=(side / 2, side / 2, cloud_h + t / 2),
                                                 extents=(side / 2 + t, side / 2 + t, t / 2), fixed=True,
                                                 material=wall_mat, wire=True))
        state["relax"] = {"shrink_factor": f0, "box_height": cloud_h, "box_area": side * side, "stage": 0,
                          "overlap_per_stage": []}
    dt = set_time_step(params)[0]
    print(f"[specimen] {len(radii)} spheres, D {diam.min() * 1e3:.3g}-{diam.max() * 1e3:.3g} mm, "
          f"cloud height {cloud_h:.3g} m in a {side:.3g} m box"
          + (f" closed by a lid (radii x {f0:.4g} until grown in it)" if relax else "")
          + f", dt {dt:.3g} s", flush=True)
    return state


def export_specimen(params, spec, state, eq, out_dir):
    """Measure the top and export the run folder ``out_dir`` (scene/export.py); returns meta."""
    from yade import O
    from yade.wrapper import Sphere
    from scene.export import export_run
    spheres = [b for b in O.bodies if isinstance(b.shape, Sphere)]
    c = np.array([[b.state.pos[0], b.state.pos[1], b.state.pos[2]] for b in spheres])
    r = np.array([b.shape.radius for b in spheres])
    sp = params["specimen"]
    side = sp["box_side"]
    top = surface.top_height(c, r, (0, 0), (side, side), 0.0, column=state["d_max"],
                             percentile=sp["top_percentile"])
    meta = script.common_meta(params, spec, state, eq, n_spheres=len(spheres),
                              domain={"min": [0.0, 0.0, 0.0], "max": [side, side, top]},
                              box={"min": [0.0, 0.0, 0.0], "max": [side, side, state["box_top"]]})
    meta["time_saving"].update(dt_deposit=state["dt_deposit"],
                               # at the real density from the final stage on (a snapshot of
                               # run.snapshot_final_ke_factor is taken inside it)
                               unloaded_to_real_density=("final_equilibrium" in state
                                                         or state.get("stage") == "final")
                               and params["numerics"]["density_scaling"] > 1.0,
                               final_stage=state.get("final_stage"),
                               final_stage_started_at_step=state.get("final_stage_started_at_step"),
                               unload_steps_per_halving=params["numerics"]["unload_steps"],
                               deposit_steps=state["deposit_steps"],
                               steps_after_deposit=int(O.iter) - state["deposit_steps"],
                               cloud_window=state.get("cloud_window"),
                               bed_sleep=state.get("bed_sleep"))
    meta["deposit_equilibrium"] = state["deposit_equilibrium"]
    if "forked_from" in state:      # launch.py specimen --fork (scene/checkpoint.py)
        meta["forked_from"] = state["forked_from"]
    meta["height_rule"] = (f"top = {sp['top_percentile']:g}th percentile of the highest z+r in "
                           f"Dmax x Dmax columns ({state['d_max']:.4g} m)")
    meta["walls"] = {"stiffness": "rigid-wall limit: kn_wall = 2 kn, ks_wall = 2 ks (within "
                                  f"{2.0 / params['walls']['young_factor']:.1g})",
                     "friction": f"min(mu_wall, mu_f) = {min(params['walls']['mu'], params['material']['mu_f']):g}"}
    export_run(out_dir, "specimen", params, meta,
               {int(k): v for k, v in state["walls"].items()})
    perf = meta["performance"]
    print(f"[specimen] exported {len(spheres)} spheres to {out_dir}: top {top:.4g} m, "
          f"{O.iter} steps, {O.time:.4g} s simulated, {meta['wall_time']:.1f} s wall, "
          f"{perf['particle_steps_per_s']:.3g} particle-steps/s", flush=True)
    return meta


#: where run.snapshot_final_ke_factor F puts its snapshot, inside the run folder
EARLY_STOP = "early_stop_f{:g}"


def main():
    params, out_dir, _ = script.start("specimen")
    from scene.checkpoint import exit_if_exported, resume_or_build
    from scene.equilibrium import NotSettled, exit_not_settled
    from scene.protocol import settle
    exit_if_exported(params, out_dir, "specimen")
    print("[specimen] " + P.describe_scaling(params), flush=True)
    spec = spec_from_params(params)
    print(f"[specimen] effects {spec.applied}; time saving {spec.time_saving}", flush=True)
    state, ckpt = resume_or_build(params, out_dir, lambda: build(params, spec), "specimen")

    def snapshot(factor, eq):
        export_specimen(params, spec, state, eq, os.path.join(out_dir, EARLY_STOP.format(factor)))
    try:
        eq = settle(params, state, ckpt, label="specimen", snapshot=snapshot)
    except NotSettled as exc:
        exit_not_settled(exc, ckpt)
    export_specimen(params, spec, state, eq, out_dir)

main()
sys.exit(0)
