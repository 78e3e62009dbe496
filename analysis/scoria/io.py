"""Read an exported specimen folder (docs/contracts.md) into a :class:`Packing`.

A folder needs only ``spheres.txt`` (``#format x_y_z_r``, metres, line k after the header
is sphere id k). ``contacts.csv``, ``wall_contacts.csv`` and ``meta.yaml`` are used when
present; otherwise contacts are inferred from geometry (relative gap tolerance, default
:data:`scoria.contacts.DEFAULT_CONTACT_TOLERANCE` = 0.01) and the domain is the given one
or the spheres' bounding box.

>>> p = load_packing("runs/sample1_quick")                     # doctest: +SKIP
>>> p.centres.shape, p.dmax, len(p.contacts)               # doctest: +SKIP
"""
import csv
import os

import numpy as np
import yaml

from .contacts import DEFAULT_CONTACT_TOLERANCE, ContactSet, infer_contacts
from .domain import Box
from .errors import ScoriaInputError

__all__ = ["read_spheres", "read_contacts", "read_wall_contacts", "read_meta", "load_packing",
           "Packing", "ContactSet", "DEFAULT_CONTACT_TOLERANCE"]

#: meta.yaml ``format_version`` values this scoria reads (docs/contracts.md); a missing one is
#: read as 1 (synthetic and early folders have none), any other is refused.
META_FORMAT_VERSIONS = (1,)
#: meta.yaml ``kind`` values (docs/contracts.md).
RUN_KINDS = ("specimen", "repose")
#: Largest |coordinate| and radius accepted (m): no specimen or heap is 1000 km across; beyond
#: it the squared distances of the analysis lose every digit (1e300 m overflows to inf).
MAX_COORDINATE = 1.0e6
#: Largest extent of a packing (bounding box edge) in minimum diameters: a lone sphere far from
#: the others makes the bounding-box domain and its central cube empty space (a confident wrong
#: porosity), and real specimens span a few hundred Dmin (the paper's: ~400).
MAX_EXTENT_OVER_DMIN = 1.0e6


def read_spheres(path):
    """Read a YADE ``export.text`` sphere file.

    Parameters
    ----------
    path : file path. First line ``#format x_y_z_r`` (a header is optional; extra columns
        after r, as in ``x_y_z_r_matId``, are ignored), then ``x y z r`` per line (m).

    Returns ``(centres (N, 3), radii (N,))`` in metres.
    Raises ScoriaInputError naming the file and 1-based line for a missing file, a
    non-numeric or short line, a non-finite value, a radius <= 0, a coordinate or radius
    beyond :data:`MAX_COORDINATE`, or a sphere so far from the others that the packing spans
    more than :data:`MAX_EXTENT_OVER_DMIN` minimum diameters.

    >>> import tempfile, os
    >>> f = os.path.join(tempfile.mkdtemp(), "s.txt")
    >>> _ = open(f, "w").write("#format x_y_z_r\\n0 0 0 0.001\\n")
    >>> read_spheres(f)[1].tolist()
    [0.001]
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ScoriaInputError(f"{path}: sphere file not found")
    rows = []
    linenos = []
    if _is_binary(path):
        raise ScoriaInputError(f"{path}: not a text file (expected '#format x_y_z_r' and one sphere a line)")
    with open(path, encoding="utf-8", errors="replace") as fh:
        for lineno, line in enumerate(fh, start=1):
            text = line.strip()
            if not text:
                continue
            if text.startswith("#"):
                if text.lower().startswith("#format") and lineno == 1:
                    fmt = text[len("#format"):].strip()
                    if not fmt.startswith("x_y_z_r"):
                        raise ScoriaInputError(
                            f"{path}:1: unsupported format '{fmt}' (expected '#format x_y_z_r')")
                continue
            fields = text.replace(",", " ").split()
            if len(fields) < 4:
                raise ScoriaInputError(
                    f"{path}:{lineno}: expected 4 numbers 'x y z r', got {len(fields)}: {text[:80]!r}")
            try:
                rows.append([float(v) for v in fields[:4]])
            except ValueError:
                raise ScoriaInputError(
                    f"{path}:{lineno}: not a number in {text[:80]!r}") from None
            linenos.append(lineno)
    if not rows:
        raise ScoriaInputError(f"{path}: no spheres in the file")
    data = np.asarray(rows, dtype=float)
    bad = ~np.all(np.isfinite(data), axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise ScoriaInputError(f"{path}:{linenos[k]}: non-finite value (NaN or inf) in a sphere")
    bad = data[:, 3] <= 0
    if bad.any():
        k = int(np.argmax(bad))
        raise ScoriaInputError(f"{path}:{linenos[k]}: radius must be > 0, got {data[k, 3]!r}")
    bad = np.abs(data[:, :4]).max(axis=1) > MAX_COORDINATE
    if bad.any():
        k = int(np.argmax(bad))
        raise ScoriaInputError(f"{path}:{linenos[k]}: coordinate or radius {np.abs(data[k, :4]).max():g} m "
                               f"is beyond {MAX_COORDINATE:g} m (lengths are metres; no specimen is that large)")
    lo = (data[:, :3] - data[:, 3:4]).min(axis=0)
    hi = (data[:, :3] + data[:, 3:4]).max(axis=0)
    dmin = 2.0 * float(data[:, 3].min())
    extent = float((hi - lo).max())
    if extent > MAX_EXTENT_OVER_DMIN * dmin:
        far = np.abs(data[:, :3] - np.median(data[:, :3], axis=0)).max(axis=1)
        k = int(np.argmax(far))
        raise ScoriaInputError(f"{path}:{linenos[k]}: the spheres span {extent:.3g} m = {extent / dmin:.3g} Dmin "
                               f"(more than {MAX_EXTENT_OVER_DMIN:g}); this sphere lies farthest from the others")
    return data[:, :3].copy(), data[:, 3].copy()


def _is_binary(path):
    """True when the file's start holds a NUL byte (a binary file, not an export text file)."""
    with open(path, "rb") as fh:
        return b"\0" in fh.read(8192)


def _read_csv_rows(path, expected_header):
    if _is_binary(path):
        raise ScoriaInputError(f"{path}: not a text file (expected CSV with header {','.join(expected_header)})")
    with open(path, newline="", encoding="utf-8", errors="replace") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ScoriaInputError(f"{path}: empty file (expected header {','.join(expected_header)})") from None
        missing = [h for h in expected_header if h not in header]
        if missing:
            raise ScoriaInputError(f"{path}:1: header lacks column(s) {', '.join(missing)} "
                                   f"(expected {','.join(expected_header)})")
        cols = [header.index(h) for h in expected_header]
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not v.strip() for v in row):
                continue
            if len(row) < len(header):
                raise ScoriaInputError(f"{path}:{lineno}: expected {len(header)} fields, got {len(row)}")
            yield lineno, [row[c].strip() for c in cols]


def _float(path, lineno, name, text):
    try:
        value = float(text)
    except ValueError:
        raise ScoriaInputError(f"{path}:{lineno}: field '{name}' is not a number: {text!r}") from None
    return value


def _sphere_id(path, lineno, name, text, n_spheres):
    try:
        value = int(text)
    except ValueError:
        raise ScoriaInputError(f"{path}:{lineno}: field '{name}' is not an integer: {text!r}") from None
    if not 0 <= value < n_spheres:
        raise ScoriaInputError(f"{path}:{lineno}: {name} = {value} names no sphere "
                               f"(spheres.txt has ids 0..{n_spheres - 1})")
    return value


def _contact_arrays(path, rows, n_spheres, second):
    id1, id2, wall, pts, nrm, fn, fs = [], [], [], [], [], [], []
    for lineno, f in rows:
        a = _sphere_id(path, lineno, "id1", f[0], n_spheres)
        if second == "id2":
            b = _sphere_id(path, lineno, "id2", f[1], n_spheres)
            if b == a:
                raise ScoriaInputError(f"{path}:{lineno}: contact of sphere {a} with itself")
        else:
            b = -1
            wall.append(f[1])
        names = ["cx", "cy", "cz", "nx", "ny", "nz", "fn", "fs"]
        v = [_float(path, lineno, nm, t) for nm, t in zip(names, f[2:])]
        for nm, x in zip(names, v):
            if not np.isfinite(x):
                raise ScoriaInputError(f"{path}:{lineno}: field '{nm}' is not a finite number: {x!r}")
        if max(abs(x) for x in v[:3]) > MAX_COORDINATE:
            raise ScoriaInputError(f"{path}:{lineno}: contact point beyond {MAX_COORDINATE:g} m "
                                   "(lengths are metres)")
        norm = float(np.linalg.norm(v[3:6]))
        if not norm > 0:
            raise ScoriaInputError(f"{path}:{lineno}: zero contact normal")
        id1.append(a)
        id2.append(b)
        pts.append(v[0:3])
        nrm.append(np.asarray(v[3:6]) / norm)
        fn.append(v[6])
        fs.append(v[7])
    m = len(id1)
    return ContactSet(id1, id2, np.reshape(pts, (m, 3)), np.reshape(nrm, (m, 3)), fn, fs,
                      wall if second == "wall" else None)


def read_contacts(path, n_spheres):
    """Read ``contacts.csv`` (header ``id1,id2,cx,cy,cz,nx,ny,nz,fn,fs``) into a ContactSet.

    Ids must name rows of spheres.txt (``0 <= id < n_spheres``); normals are re-normalised.
    Errors name the file, line and field.
    """
    header = ["id1", "id2", "cx", "cy", "cz", "nx", "ny", "nz", "fn", "fs"]
    return _contact_arrays(path, _read_csv_rows(path, header), n_spheres, "id2")


def read_wall_contacts(path, n_spheres):
    """Read ``wall_contacts.csv`` (``id1,wall,cx,...``): ``id2`` is -1, names in ``.wall``."""
    header = ["id1", "wall", "cx", "cy", "cz", "nx", "ny", "nz", "fn", "fs"]
    return _contact_arrays(path, _read_csv_rows(path, header), n_spheres, "wall")


def read_meta(path):
    """``meta.yaml`` as a dict ({} when the file does not exist)."""
    if not os.path.isfile(path):
        return {}
    try:
        with open(path, encoding="utf-8") as fh:
            meta = yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        raise ScoriaInputError(f"{path}: not valid YAML: {exc}".replace("\n", " ")) from None
    except UnicodeDecodeError:
        raise ScoriaInputError(f"{path}: not a text file (expected the YAML meta data of an export)") from None
    if meta is None:
        return {}
    if not isinstance(meta, dict):
        raise ScoriaInputError(f"{path}: expected a mapping of keys, got {type(meta).__name__}")
    check_meta(meta, path)
    return meta


def check_meta(meta, path):
    """The meta.yaml keys scoria relies on: known ``format_version`` and ``kind``, and
    ``n_spheres`` a whole number (compared with spheres.txt by :func:`load_packing`)."""
    version = meta.get("format_version", 1)
    if isinstance(version, bool) or version not in META_FORMAT_VERSIONS:
        raise ScoriaInputError(f"{path}: field 'format_version': {version!r} is not supported (this scoria "
                               f"reads {', '.join(map(str, META_FORMAT_VERSIONS))})")
    kind = meta.get("kind")
    if kind is not None and kind not in RUN_KINDS:
        raise ScoriaInputError(f"{path}: field 'kind': {kind!r} is not one of {', '.join(RUN_KINDS)}")
    n = meta.get("n_spheres")
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
        raise ScoriaInputError(f"{path}: field 'n_spheres': {n!r} is not a positive whole number")


def _meta_domain(path, meta):
    d = meta.get("domain")
    if d is None:
        return None
    try:
        box = Box(d["min"], d["max"])
    except (KeyError, TypeError, ValueError) as exc:
        raise ScoriaInputError(f"{path}: field 'domain' must be {{min: [x,y,z], max: [x,y,z]}} "
                               f"with min < max: {exc}") from None
    check_box(box, f"{path}: field 'domain'")
    return box


def check_box(box, where):
    """Refuse a domain with a bound beyond :data:`MAX_COORDINATE` (``where`` names it)."""
    if max(np.abs(box.lo).max(), np.abs(box.hi).max()) > MAX_COORDINATE:
        raise ScoriaInputError(f"{where}: bound beyond {MAX_COORDINATE:g} m (lengths are metres)")


class Packing:
    """A sphere packing read from a run folder.

    Attributes
    ----------
    centres : (N, 3) m.  radii : (N,) m.  dmin, dmax : 2 min(r), 2 max(r) (m).
    name : run name (meta ``name`` or the folder name).  sample : meta ``sample`` or None.
    path : the folder.  meta : dict ({} without meta.yaml).
    domain : Box: meta ``domain``, else the domain given to :func:`load_packing`, else the
        spheres' bounding box (extent of the spheres, centre +- radius); ``domain_source``
        says which ("meta.yaml", "given", "bounding box").
    contacts : ContactSet of sphere-sphere contacts (contacts.csv, else inferred).
    contacts_inferred : bool.  contact_tolerance : tolerance used when inferred (else None).
    wall_contacts : ContactSet or None (wall_contacts.csv).
    """

    def __init__(self, centres, radii, domain=None, contacts=None, wall_contacts=None,
                 name="packing", sample=None, path=None, meta=None,
                 contact_tolerance=None):
        self.centres = np.asarray(centres, dtype=float).reshape(-1, 3)
        self.radii = np.asarray(radii, dtype=float).reshape(-1)
        if self.radii.size != self.centres.shape[0] or self.radii.size == 0:
            raise ValueError("centres and radii must describe the same, non-zero number of spheres")
        self.name = name
        self.sample = sample
        self.path = path
        self.meta = {} if meta is None else meta
        self.domain_source = "given" if domain is not None else "bounding box"
        self.domain = domain if domain is not None else Box(
            (self.centres - self.radii[:, None]).min(axis=0),
            (self.centres + self.radii[:, None]).max(axis=0))
        if contacts is None:
            tol = DEFAULT_CONTACT_TOLERANCE if contact_tolerance is None else float(contact_tolerance)
            contacts = infer_contacts(self.centres, self.radii, tol)
            self.contacts_inferred = True
            self.contact_tolerance = tol
        else:
            self.contacts_inferred = False
            self.contact_tolerance = None
        self.contacts = contacts
        self.wall_contacts = wall_contacts

    @property
    def n_spheres(self):
        return int(self.radii.size)

    @property
    def dmin(self):
        return 2.0 * float(self.radii.min())

    @property
    def dmax(self):
        return 2.0 * float(self.radii.max())


def load_packing(run_dir, domain=None, contact_tolerance=None, infer=False):
    """Load an export folder into a :class:`Packing`.

    Parameters
    ----------
    run_dir : folder holding ``spheres.txt`` (required) and optionally ``contacts.csv``,
        ``wall_contacts.csv``, ``meta.yaml``.
    domain : Box, optional: the specimen domain when meta.yaml has none.
    contact_tolerance : float, optional: relative gap tolerance for inferring contacts when
        there is no contacts.csv (default 0.01); given together with contacts.csv, the file
        wins and the tolerance is ignored.
    infer : bool: infer the sphere contacts from the geometry even when contacts.csv exists
        (another reading of the same packing, :mod:`scoria.readings`); the wall contacts are
        still wall_contacts.csv's.
    """
    run_dir = os.fspath(run_dir)
    if not os.path.isdir(run_dir):
        raise ScoriaInputError(f"{run_dir}: run folder not found")
    spheres = os.path.join(run_dir, "spheres.txt")
    centres, radii = read_spheres(spheres)
    meta_path = os.path.join(run_dir, "meta.yaml")
    meta = read_meta(meta_path)
    if meta.get("n_spheres") is not None and meta["n_spheres"] != radii.size:
        raise ScoriaInputError(f"{meta_path}: field 'n_spheres' is {meta['n_spheres']} but {spheres} holds "
                               f"{radii.size} spheres (a truncated or mixed-up export)")
    meta_domain = _meta_domain(meta_path, meta)
    if contact_tolerance is not None and not float(contact_tolerance) >= 0:
        raise ScoriaInputError(f"--contact-tolerance must be >= 0, got {contact_tolerance!r}")
    cpath = os.path.join(run_dir, "contacts.csv")
    contacts = read_contacts(cpath, radii.size) if os.path.isfile(cpath) and not infer else None
    wpath = os.path.join(run_dir, "wall_contacts.csv")
    walls = read_wall_contacts(wpath, radii.size) if os.path.isfile(wpath) else None
    name = meta.get("name") or os.path.basename(os.path.normpath(os.path.abspath(run_dir)))
    packing = Packing(centres, radii, domain=meta_domain if meta_domain is not None else domain,
                      contacts=contacts, wall_contacts=walls, name=str(name),
                      sample=meta.get("sample"), path=run_dir, meta=meta,
                      contact_tolerance=contact_tolerance)
    if meta_domain is not None:
        packing.domain_source = "meta.yaml"
    return packing
