"""Cylinder-lift angle-of-repose test (paper section 3): fill, settle, lift, heap at rest, export.

Run (headless):  yade -n -x yade_scripts/repose.py RESOLVED_PARAMS.yaml OUT_DIR
(normally ``./run_all.sh repose --sample sample1 --profile smoke --out DIR [--set mu_r=0.3]``), or
as a yade-batch job (no arguments: the row of $YADE_BATCH gives the overrides; the run folder is
runs/<table name>/<description>/). Physics and geometry: scene/cylinder.py, docs/repose.md.

Stages (progress lines on stdout; a kill resumes from OUT_DIR/.checkpoint when
run.checkpoint_interval_s > 0):
  fill  grains of the sample's GSD (by mass, after the profile's truncation / size_scale) fall as
        a loose cloud into the facet cylinder standing on the floor and settle (equilibrium),
        with the fill contact law of preparation.method fill_then_switch, which is then switched
        to the study values and the column settles again (scene/preparation.py);
  lift  the cylinder rises at repose.lift_speed until its bottom edge is one Dmax above the
        highest grain;
  heap  the grains run out and the heap comes to rest (the same criterion, within
        repose.max_settle_time of simulated time);
then export: spheres.txt, contacts.csv, wall_contacts.csv, meta.yaml (``repose`` block),
specimen.vtu and the VTKExporter files (scene/export.py; the side view heap.png is drawn by
`scoria repose RUN`).
Exit 0 exported, 2 bad parameters (checked before any scene is built), 3 not settled (nothing
exported).
"""
import os
import sys

# under yade, __file__ is /usr/bin/yade: the script path is sys.argv[0]
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

import numpy as np  # noqa: E402
from scene import params as P  # noqa: E402
from scene import cloud, cylinder, gsd, preparation, script  # noqa: E402


def build(params, spec, rep):
    """A fresh scene (floor, cylinder, lift engine, grains); returns the checkpointed state."""
    from yade import O
    from scene.builder import add_grains, build_engines, set_time_step, wall_material
    sp = params["specimen"]
    sieve, passing = P.target_gsd(params)
    scale = sp["size_scale"]
    solid = cylinder.fill_solid_volume(rep, sp["expected_porosity"])
    diam = gsd.sample_diameters(sieve, passing, solid / scale ** 3, params["seed"]) * scale
    radii = diam / 2.0
    half = cylinder.cloud_square_half_side(rep["cylinder_radius"])
    centres, cloud_h = cloud.loose_cloud(radii, (-half, -half), (half, half), 0.0,
                                         sp["cloud_porosity"], params["seed"])
    O.reset()
    build_engines(spec, params)
    wall_mat = wall_material(spec, params, float(radii.min()))
    floor_id = cylinder.add_floor(wall_mat, rep["floor_half_size"])
    cyl_height = cloud_h + 2.0 * float(diam.max())
    cyl_ids = cylinder.add_cylinder(wall_mat, rep["cylinder_radius"], cyl_height, rep["segments"])
    O.engines = O.engines + [cylinder.lift_engine(cyl_ids, rep["lift_speed"]),
                             cylinder.prune_engine(rep["floor_half_size"])]
    grain_ids = add_grains(spec, params, centres, radii)
    if rep["stiffness_model"] == "young":
        mat = O.materials[cylinder.young_grain_material(spec, params)]
        for b in cylinder.grain_spheres():
            b.material = mat
    dt = set_time_step(params)[0]
    print(f"[repose] {len(radii)} grains, D {diam.min() * 1e3:.3g}-{diam.max() * 1e3:.3g} mm, cloud "
          f"height {cloud_h:.3g} m in a cylinder of radius {rep['cylinder_radius']:.3g} m and height "
          f"{cyl_height:.3g} m, dt {dt:.3g} s", flush=True)
    walls = {floor_id: "floor", **{i: "cylinder" for i in cyl_ids}}
    return {"stage": "fill", "walls": {str(k): v for k, v in walls.items()}, "cyl_ids": list(cyl_ids),
            "n_grains": len(grain_ids), "d_min": float(diam.min()), "d_max": float(diam.max()),
            "cylinder_height": cyl_height, "cloud_height": cloud_h}


def grain_top():
    return max(b.state.pos[2] + b.shape.radius for b in cylinder.grain_spheres())


#: The lift is cut into this many equal parts of its distance for the vessel's drag profile.
LIFT_DRAG_BINS = 10


def lift(params, rep, state, ckpt):
    """Raise the cylinder by state['lift_distance'] at the lift speed (progress, checkpoints)."""
    from yade import O
    from scene.builder import GRAVITY
    from scene.runner import StageRunner
    engine = [e for e in O.engines if e.label == "lift"][0]
    engine.dead = False
    z0, dist, speed = state["z_cyl0"], state["lift_distance"], rep["lift_speed"]
    cyl0 = state["cyl_ids"][0]
    runner = StageRunner(params, state, ckpt, "repose lift")

    def progress():
        done = (O.bodies[cyl0].state.pos[2] - z0) / dist
        left = (1.0 - done) * dist / speed / O.dt / max(runner.steps_per_s(), 1e-9)
        return (f"{100 * done:.0f} % lifted, step {O.iter}, t = {O.time:.4g} s, "
                f"{runner.steps_per_s():.0f} steps/s, ~{left:.0f} s left")
    # The vessel's drag: the grains' vertical force on the rising cylinder (friction on its wall,
    # a load cell's reading), sampled every 50 steps and averaged per tenth of the lift; the
    # wall friction acts there at its limit (the wall slides past the grains), unlike in a
    # settled deposit, where it is mobilised only as far as the packing happened to settle.
    drag = state.setdefault("lift_drag", {"bins": LIFT_DRAG_BINS, "sum_n": [0.0] * LIFT_DRAG_BINS,
                                          "samples": [0] * LIFT_DRAG_BINS,
                                          "weight_n": cylinder.grain_mass() * abs(GRAVITY[2])})
    while O.bodies[cyl0].state.pos[2] - z0 < dist:
        runner.run(50)
        k = min(int(LIFT_DRAG_BINS * (O.bodies[cyl0].state.pos[2] - z0) / dist), LIFT_DRAG_BINS - 1)
        drag["sum_n"][k] -= sum(O.forces.f(i)[2] for i in state["cyl_ids"])   # down on the cylinder: > 0
        drag["samples"][k] += 1
        runner.progress_if_due(progress)
        runner.checkpoint_if_due()
    engine.dead = True
    for i in state["cyl_ids"]:
        O.bodies[i].state.vel = (0, 0, 0)


def main():
    params, out_dir, rep = script.start(
        "repose", check=lambda params, source: cylinder.validate_repose(params, where=source),
        errors=(cylinder.ReposeParamsError,))
    from yade import O
    from scene.checkpoint import exit_if_exported, resume_or_build
    from scene.equilibrium import NotSettled, exit_not_settled, run_to_equilibrium
    from scene.export import export_run
    from scene.protocol import install_twist_quench
    from scene.spec import spec_from_params
    exit_if_exported(params, out_dir, "repose")
    print("[repose] " + P.describe_scaling(params), flush=True)
    print(f"[repose] lift speed {rep['lift_speed']} m/s; floor: smooth fixed box with wall friction "
          f"atan({params['walls']['mu']:g}) and the grains' rolling resistance; stiffness model "
          f"'{rep['stiffness_model']}'", flush=True)
    spec = spec_from_params(params)
    print(f"[repose] effects {spec.applied}; time saving {spec.time_saving}", flush=True)
    state, ckpt_dir = resume_or_build(params, out_dir, lambda: build(params, spec, rep), "repose")
    # a contact law without a twisting moment (the bare contact, eta_twist = 0) leaves a grain
    # spinning on its one contact forever: a twist-free smoke heap held Ek ratio 1.5e-4 in grains
    # at 22 rad/s on the floor until the hard limit (docs/repose.md); as in the specimen's deposit
    if install_twist_quench(params):
        print(f"[repose] twist quench on: nothing resists a spin about a contact normal, so every "
              f"{params['numerics']['rattler_quench_every']} steps a grain on one contact loses it", flush=True)
    if "resumed_at_step" in state:
        print(f"[repose] continuing stage '{state['stage']}'", flush=True)
    try:
        if state["stage"] == "fill":
            fill = preparation.begin_fill(params)      # idempotent: a resumed fill re-applies it
            if fill:
                print(f"[repose] preparation {params['preparation']['method']}: {fill}", flush=True)
            state["fill_equilibrium"] = run_to_equilibrium(params, state["d_min"], state=state,
                                                           checkpoint_dir=ckpt_dir, label="repose fill")
            state["stage"] = "switch" if params["preparation"]["method"] == "fill_then_switch" else "filled"
            state["consecutive"] = 0
        if state["stage"] == "switch":
            # the study contact law on the filled column, which settles again before the lift
            # (as the specimen's, scene/preparation.py); a resumed stage re-applies it (idempotent)
            switch = preparation.end_fill(params)
            state.setdefault("preparation_switch", switch)
            print(f"[repose] preparation: {switch}", flush=True)
            state["switch_equilibrium"] = run_to_equilibrium(params, state["d_min"], state=state,
                                                             checkpoint_dir=ckpt_dir,
                                                             label="repose after the switch")
            state["stage"] = "filled"
        if state["stage"] == "filled":
            state["fill_top"] = grain_top()
            state["z_cyl0"] = O.bodies[state["cyl_ids"][0]].state.pos[2]
            state["lift_distance"] = state["fill_top"] + state["d_max"]
            state["lift_t0"] = O.time
            state["stage"] = "lift"
            print(f"[repose] fill settled, top {state['fill_top']:.4g} m; lifting the cylinder "
                  f"{state['lift_distance']:.4g} m at {rep['lift_speed']} m/s "
                  f"({state['lift_distance'] / rep['lift_speed']:.3g} s simulated)", flush=True)
        if state["stage"] == "lift":
            lift(params, rep, state, ckpt_dir)
            state["lift_time"] = O.time - state["lift_t0"]
            state["settle_t0"] = O.time
            state["consecutive"] = 0
            state["stage"] = "heap"
        settle = dict(params, equilibrium=dict(
            params["equilibrium"], max_simulated_time=state["settle_t0"] + rep["max_settle_time"],
            max_steps=O.iter + params["equilibrium"]["max_steps"]))
        heap_eq = run_to_equilibrium(settle, state["d_min"], state=state,
                                     checkpoint_dir=ckpt_dir, label="repose heap")
    except NotSettled as exc:
        exit_not_settled(exc, ckpt_dir)

    spheres = cylinder.grain_spheres()           # minus the grains that ran off the floor
    n_lost, mass_lost = cylinder.lost_grains()
    pos = np.array([[b.state.pos[k] for k in range(3)] for b in spheres])
    rad = np.array([b.shape.radius for b in spheres])
    lo, hi = (pos - rad[:, None]).min(axis=0), (pos + rad[:, None]).max(axis=0)
    mat = params["material"]
    half = rep["floor_half_size"]
    meta = script.common_meta(
        params, spec, state, heap_eq, n_spheres=len(spheres),
        domain={"min": [float(lo[0]), float(lo[1]), 0.0], "max": [float(hi[0]), float(hi[1]), float(hi[2])]},
        box={"min": [-half, -half, 0.0], "max": [half, half, float(state["cylinder_height"])]})
    meta.update({
        "repose": {
            "cylinder_radius": rep["cylinder_radius"], "cylinder_height": float(state["cylinder_height"]),
            "segments": rep["segments"], "fill_height_target": rep["fill_height"],
            "fill_top": float(state["fill_top"]), "lift_speed": rep["lift_speed"],
            "lift_distance": float(state["lift_distance"]), "lift_time": float(state["lift_time"]),
            "lift_drag": state.get("lift_drag"),
            "settle_time": float(O.time - state["settle_t0"]),
            "floor": "smooth fixed box, top face z = 0, wall material: friction atan(walls.mu), "
                     "rolling resistance as the grains (rolling_resistance effect)",
            "floor_z": 0.0, "axis_xy": [0.0, 0.0],
            "stiffness_model": rep["stiffness_model"],
            "stiffness": ({"kn": mat["kn"], "ks": mat["ks"]} if rep["stiffness_model"] == "constant" else
                          {"E_c": mat["E_c"], "kn": "2 E_c R1 R2 / (R1 + R2)", "ks_over_kn": mat["ks"] / mat["kn"]}),
            "fill_equilibrium": state["fill_equilibrium"],
            "switch_equilibrium": state.get("switch_equilibrium"),
            "lost_grains": {"n": n_lost, "mass_fraction": float(mass_lost / (mass_lost + cylinder.grain_mass())),
                "rule": f"grains whose centre left the floor square |x|, |y| <= {half:g} m were removed"},
            "at_rest": heap_eq["met"], "rest_criterion": heap_eq["criterion"],
            "mu_f": mat["mu_f"], "mu_r": spec.applied.get("rolling_resistance", {}).get("mu_r", 0.0),
        },
    })
    # the side view (heap.png) is drawn by the analysis: scoria repose RUN -> RUN/repose/heap.png
    export_run(out_dir, "repose", params, meta, {int(k): v for k, v in state["walls"].items()})
    print(f"[repose] exported {len(spheres)} spheres to {out_dir}: {O.iter} steps, {O.time:.4g} s "
          f"simulated, {meta['wall_time']:.1f} s wall, "
          f"{meta['performance']['particle_steps_per_s']:.3g} particle-steps/s", flush=True)


main()
sys.exit(0)
