"""Export a settled scene as a run folder (docs/contracts.md), written atomically.

Files: spheres.txt (``#format x_y_z_r``, sphere k = line k after the header, readable by
ymport.text), contacts.csv, wall_contacts.csv, meta.yaml, specimen.vtu, members.csv (only when
spheres are clump members), and the ParaView files of YADE's own ``yade.export.VTKExporter``
(``scene.outdir.VTK_SPHERES``: points with ``radius``, ``id`` (YADE body id), ``velocity``,
``angular_velocity``; ``VTK_INTERACTIONS``: one line cell per sphere-sphere contact with
``normal_force``, ``shear_force`` (N vectors), ``fn``, ``fs`` (N); absent when there is no contact).
The VTKExporter files are what YADE users open in ParaView (legacy .vtk, 6 significant digits);
specimen.vtu (XML, 9 digits, radius only) is kept beside them for readers of earlier runs.
Cost, measured (yade 2023.02a, quick sample 1 spheres, 4,645 spheres): VTKExporter's spheres
0.13 s against 0.02 s for specimen.vtu, nothing beside a run of minutes to hours: no reason
against YADE's own exporter. Only bodies whose shape is a Sphere are exported (clump bodies are
skipped); contacts between members of one clump are not exported.

Replacement rule (docs/contracts.md, "Run folders"): every file is first written completely into
``out_dir/.export.part/``; only then the previous export's meta.yaml is removed, the new files
are renamed into ``out_dir`` one by one (same file system: each rename is atomic), a file of the
previous export that the new one does not have (e.g. members.csv) is removed, and meta.yaml
comes last: a folder with meta.yaml holds one complete export. Only the export's own file names
(scene.outdir.OWN_FILES), the staging folder and the run's .checkpoint are ever touched; any
other file in ``out_dir`` (notes.txt, analysis/) is left as it is. Folders are created under
the user's umask. A run interrupted during the renames leaves .export.part (which marks the folder
as this command's) and no meta.yaml: the same command runs again and completes it.

Example (inside yade)
---------------------
>>> export_run("runs/demo", "specimen", params, {"walls_by_id": {0: "floor"}})   # doctest: +SKIP
"""
import os

import yaml
from yade import O
from yade.wrapper import Sphere

from .outdir import VTK_BASE, begin_export, commit_export
from .params import to_plain

SPHERES_HEADER = "#format x_y_z_r"
CONTACTS_HEADER = "id1,id2,cx,cy,cz,nx,ny,nz,fn,fs"
WALL_CONTACTS_HEADER = "id1,wall,cx,cy,cz,nx,ny,nz,fn,fs"
MEMBERS_HEADER = "sphere_id,grain_id"


def sphere_index():
    """{body id: 0-based line index} over the bodies whose shape is a Sphere, in id order."""
    ids = [b.id for b in O.bodies if b is not None and isinstance(b.shape, Sphere)]
    return {bid: k for k, bid in enumerate(ids)}


def _fmt(values):
    return ",".join(f"{v:.9g}" if isinstance(v, float) else str(v) for v in values)


def _spheres_text(index):
    lines = [SPHERES_HEADER]
    for bid in index:
        b = O.bodies[bid]
        p = b.state.pos
        lines.append(f"{p[0]:.12g} {p[1]:.12g} {p[2]:.12g} {b.shape.radius:.12g}")
    return "\n".join(lines) + "\n"


def _same_clump(a, b):
    """True when bodies ``a`` and ``b`` are members of one clump (their contact is not exported)."""
    ba, bb = O.bodies[a], O.bodies[b]
    return bool(ba.isClumpMember and bb.isClumpMember and ba.clumpId == bb.clumpId)


def _contacts(index, walls_by_id):
    sph, wal = [CONTACTS_HEADER], [WALL_CONTACTS_HEADER]
    for i in O.interactions:
        if not i.isReal:
            continue
        a, b = i.id1, i.id2
        cp = i.geom.contactPoint
        n = i.geom.normal
        fn = i.phys.normalForce.norm()
        fs = i.phys.shearForce.norm()
        if a in index and b in index:
            if _same_clump(a, b):
                continue
            ia, ib = index[a], index[b]
            # ScGeom normal points from body 1 towards body 2; keep id1 < id2
            sign = 1.0 if ia < ib else -1.0
            row = [min(ia, ib), max(ia, ib), cp[0], cp[1], cp[2],
                   sign * n[0], sign * n[1], sign * n[2], fn, fs]
            sph.append(_fmt(row))
        else:
            s, w = (a, b) if a in index else (b, a)
            if s not in index or w not in walls_by_id:
                continue
            centre = O.bodies[s].state.pos
            # orient the normal from the sphere centre towards the wall
            sign = 1.0 if (cp - centre).dot(n) >= 0 else -1.0
            row = [index[s], walls_by_id[w], cp[0], cp[1], cp[2],
                   sign * n[0], sign * n[1], sign * n[2], fn, fs]
            wal.append(_fmt(row))
    return "\n".join(sph) + "\n", "\n".join(wal) + "\n"


def _members(index):
    if not any(O.bodies[bid].isClumpMember for bid in index):
        return None
    grain_of, lines = {}, [MEMBERS_HEADER]
    for bid, k in index.items():
        b = O.bodies[bid]
        key = ("clump", b.clumpId) if b.isClumpMember else ("sphere", bid)
        grain_of.setdefault(key, len(grain_of))
        lines.append(f"{k},{grain_of[key]}")
    return "\n".join(lines) + "\n"


def _vtu(index):
    pts, rad = [], []
    for bid in index:
        b = O.bodies[bid]
        p = b.state.pos
        pts.append(f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}")
        rad.append(f"{b.shape.radius:.9g}")
    n = len(pts)
    return (
        '<?xml version="1.0"?>\n'
        '<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n'
        '<UnstructuredGrid>\n'
        f'<Piece NumberOfPoints="{n}" NumberOfCells="{n}">\n'
        '<PointData Scalars="radius">\n'
        '<DataArray type="Float64" Name="radius" format="ascii">\n' + "\n".join(rad) + '\n</DataArray>\n'
        '</PointData>\n'
        '<Points>\n<DataArray type="Float64" NumberOfComponents="3" format="ascii">\n'
        + "\n".join(pts) + '\n</DataArray>\n</Points>\n'
        '<Cells>\n'
        '<DataArray type="Int64" Name="connectivity" format="ascii">\n'
        + " ".join(str(k) for k in range(n)) + '\n</DataArray>\n'
        '<DataArray type="Int64" Name="offsets" format="ascii">\n'
        + " ".join(str(k + 1) for k in range(n)) + '\n</DataArray>\n'
        '<DataArray type="UInt8" Name="types" format="ascii">\n' + " ".join(["1"] * n)
        + '\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n'
    )


def _sphere_pairs(index):
    """(id1, id2) body ids of the real sphere-sphere interactions, members of one clump left out."""
    pairs = []
    for i in O.interactions:
        if not i.isReal or i.id1 not in index or i.id2 not in index:
            continue
        if not _same_clump(i.id1, i.id2):
            pairs.append((i.id1, i.id2))
    return pairs


def _vtk_exporter(folder, index):
    """Write ``outdir.VTK_SPHERES`` and ``VTK_INTERACTIONS`` into ``folder`` with YADE's own
    ``yade.export.VTKExporter`` (the interactions file only when there is a contact)."""
    from yade.export import VTKExporter
    vtk = VTKExporter(os.path.join(folder, VTK_BASE))
    vtk.exportSpheres(ids=list(index), what={"id": "b.id", "velocity": "b.state.vel",
                                             "angular_velocity": "b.state.angVel"},
                      comment="scoria export: spheres (m), radius (m), YADE body id, velocity (m/s), "
                              "angular velocity (rad/s)")
    pairs = _sphere_pairs(index)
    if pairs:
        vtk.exportInteractions(ids=pairs, what={"normal_force": "i.phys.normalForce",
                                                "shear_force": "i.phys.shearForce",
                                                "fn": "i.phys.normalForce.norm()",
                                                "fs": "i.phys.shearForce.norm()"},
                               comment="scoria export: sphere-sphere contacts, forces (N)")


def _write(folder, name, text):
    with open(os.path.join(folder, name), "w") as fh:
        fh.write(text)


def export_run(out_dir, kind, params, extra_meta, walls_by_id):
    """Write the run folder ``out_dir`` (replacement rule in the module docstring); return its path.

    ``extra_meta`` is merged into meta.yaml after the standard keys (format_version, kind, name,
    sample, profile, seed, params, yade_version, steps, simulated_time, n_spheres); the caller
    supplies effects, gsd_target, size_scale, domain, box, gravity, wall_time, equilibrium,
    time_saving (and kind-specific keys). ``walls_by_id`` = {body id: wall name}.
    """
    out_dir = os.path.abspath(out_dir)
    name = os.path.basename(out_dir)
    stage = begin_export(out_dir)
    index = sphere_index()
    import yade.config
    meta = {
        "format_version": 1, "kind": kind, "name": name,
        "sample": params.get("sample"), "profile": params.get("profile"),
        "seed": params.get("seed"), "params": params,
        "yade_version": str(yade.config.version),
        "steps": int(O.iter), "simulated_time": float(O.time), "n_spheres": len(index),
    }
    meta.update(extra_meta)
    # meta.yaml first into the staging folder: it marks the folder as this command's while the
    # rest is written; in out_dir it comes last
    with open(os.path.join(stage, "meta.yaml"), "w") as fh:
        yaml.safe_dump(to_plain(meta), fh, sort_keys=False)
    _write(stage, "spheres.txt", _spheres_text(index))
    contacts, wall_contacts = _contacts(index, walls_by_id)
    _write(stage, "contacts.csv", contacts)
    _write(stage, "wall_contacts.csv", wall_contacts)
    members = _members(index)
    if members:
        _write(stage, "members.csv", members)
    _write(stage, "specimen.vtu", _vtu(index))
    _vtk_exporter(stage, index)
    others = commit_export(out_dir)           # the new export is complete: replace the old one
    if others:
        print(f"[export] {out_dir} also holds {', '.join(others[:6])}"
              f"{' ...' if len(others) > 6 else ''}: left as they are (they may describe an "
              "earlier export)", flush=True)
    return out_dir
