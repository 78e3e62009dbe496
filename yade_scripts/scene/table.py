"""yade-batch parameter tables: parsing (pure Python) and reading the current row (inside yade).

Format (yade.utils.TableParamReader): comment lines start with #; the first other line holds the
column names (``description``, ``sample``, ``profile`` and dotted params keys or aliases, e.g.
``mu_r``, ``material.kn``, ``rolling_resistance.mu_r``); each following line is one job, values
are Python expressions (strings quoted: 'sample1'), ``*`` = the default. The script a table runs
is named by a comment line ``# script: <name>`` (e.g. ``# script: specimen``) or, failing that,
by the table file name: the part before the first ``_`` with a trailing ``s`` removed
(``specimens_quick.table`` -> ``specimen.py``, ``repose_sweep.table`` -> ``repose.py``).
Run folders: ``runs/<table file name without .table>/<description>/`` (``$SCORIA_RUNS`` replaces
``runs/`` when set, e.g. by the tests). So a description must be a plain folder name (PLAIN_NAME:
letters, digits and ``_ . , = + -``, not starting with ``.`` or ``-``, at most 200 characters) and
unique in its table (two rows would write one folder); without a ``description`` column it is
built as yade-batch does (``col=value,...`` without quotes, ``__line=N__`` appended to repeats).
A table needs at least one job row and the columns ``sample`` and ``profile`` (check_jobs).

Example
-------
>>> rows = parse_table_text("description sample\\nsmoke1 'sample1'\\n")
>>> rows[2]["sample"]
'sample1'
"""
import math
import os
import re


class TableError(ValueError):
    """Bad table: the message names the file and line."""


#: A description that is a plain folder name (see the module docstring).
PLAIN_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.,=+-]{0,199}\Z")

#: Columns every job row needs (the yade scripts have no default sample or profile in a table).
REQUIRED_COLUMNS = ("sample", "profile")


def _split(line):
    return line.split("#", 1)[0].split()


def parse_table_text(text, name="table"):
    """{line number (1-based): {column: value}} with values evaluated like yade does."""
    heads, rows, seen = None, {}, set()
    for lineno, line in enumerate(text.splitlines(), start=1):
        cols = _split(line)
        if not cols:
            continue
        if heads is None:
            heads = cols
            continue
        if len(cols) != len(heads):
            raise TableError(f"{name}:{lineno}: {len(cols)} values for {len(heads)} columns "
                             f"({' '.join(heads)})")
        row = {}
        for h, v in zip(heads, cols):
            if h == "description" or v == "*":
                row[h] = v if h == "description" else "*"
                continue
            try:
                row[h] = eval(v, dict(math.__dict__))      # same rule as yade.utils.readParamsFromTable
            except Exception as exc:                        # noqa: BLE001 - report any bad value
                raise TableError(f"{name}:{lineno}: column '{h}': bad value {v!r} ({exc}; quote "
                                 f"strings, e.g. 'sample1')") from None
        if "description" not in row:     # as yade.utils.TableParamReader builds it
            desc = ",".join(f"{h}={v}" for h, v in zip(heads, cols)).replace("'", "").replace('"', "")
            if desc in seen:
                desc += f"__line={lineno}__"
            seen.add(desc)
            row["description"] = desc
        rows[lineno] = row
    if heads is None:
        raise TableError(f"{name}: empty table (no column names)")
    return rows


def check_jobs(rows, name="table"):
    """TableError (one line naming table:line and the column) unless ``rows`` are runnable jobs.

    At least one row; columns ``sample`` and ``profile``; every description a plain folder name
    (PLAIN_NAME) and unique in the table.
    """
    if not rows:
        raise TableError(f"{name}: no job rows (only the column names): nothing to run")
    first = rows[min(rows)]
    for col in REQUIRED_COLUMNS:
        if col not in first:
            raise TableError(f"{name}: no column '{col}' (every job needs a {col}; columns: "
                             f"{' '.join(first)})")
    seen = {}
    for line, row in rows.items():
        desc = row.get("description")
        if not isinstance(desc, str) or not PLAIN_NAME.match(desc):
            raise TableError(f"{name}:{line}: column 'description': {desc!r} is not a plain folder "
                             "name (letters, digits, _ . , = + -; not starting with . or -; at most "
                             "200 characters): it names the run folder runs/<table>/<description>/")
        if desc in seen:
            raise TableError(f"{name}:{line}: column 'description': {desc!r} repeats line "
                             f"{seen[desc]} (both jobs would write the same run folder)")
        seen[desc] = line


def read_text(path, error=ValueError, what="text file"):
    """The UTF-8 text of ``path``; ``error`` (one line naming the file) if it cannot be read as
    text. Shared by the table and params readers."""
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except UnicodeDecodeError as exc:
        raise error(f"{path}: not a {what} ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise error(f"{path}: cannot read ({exc.strerror})") from None


def parse_table(path):
    """parse_table_text of the file ``path``; TableError if it cannot be read as text."""
    return parse_table_text(read_text(path, TableError, "text table"), name=path)


def script_of(path):
    """The yade script name (without .py) a table runs (see the module docstring)."""
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            m = re.match(r"\s*#\s*script:\s*([A-Za-z0-9_]+)", line)
            if m:
                return m.group(1).removesuffix(".py") if hasattr(str, "removesuffix") else m.group(1)
    stem = os.path.basename(path).split(".")[0].split("_")[0]
    return stem[:-1] if stem.endswith("s") else stem


def run_folder(root, table_path, description):
    """runs/<table name>/<description>/ under ``root`` ($SCORIA_RUNS replaces root/runs)."""
    stem = os.path.basename(table_path)
    stem = stem[:-6] if stem.endswith(".table") else stem
    runs = os.environ.get("SCORIA_RUNS") or os.path.join(root, "runs")
    return os.path.join(runs, stem, description)


def log_name(script, description):
    """The file name of a row's log beside its run folders, as the local yade-batch writes it
    (``--log <script>.py.@.log``) and a SLURM array task too.

    >>> log_name("specimen", "sample1_smoke")
    'specimen.py.sample1_smoke.log'
    """
    return f"{script}.py.{description}.log"


def current_row():
    """Inside a yade-batch job: (row dict without '*' columns, 'table:line', table path).

    Uses yade.utils.readParamsFromTable (unknownOk=True: the columns are validated by the params
    resolver, which names the table line). Returns (None, None, None) outside yade-batch.
    """
    if not os.environ.get("YADE_BATCH"):
        return None, None, None
    from yade import utils
    import yade.params
    spec = os.environ["YADE_BATCH"]
    path, line = spec.rsplit(":", 1)
    table = parse_table(path)
    check_jobs(table, path)
    raw = table[int(line)]
    # yade replaces a '*' by the default passed for its column (a KeyError without one): 'None',
    # never read, since the params resolver takes the default of a '*' column itself
    defaults = {k: "None" for k, v in raw.items() if v == "*" and k != "description"}
    try:
        utils.readParamsFromTable(noTableOk=False, unknownOk=True, **defaults)
    except Exception as exc:                               # noqa: BLE001
        raise TableError(f"{path}:{line}: {exc}") from None
    values = {k: getattr(yade.params.table, k) for k in raw if k != "description" and raw[k] != "*"}
    from yade import O
    try:
        values["description"] = O.tags["description"]
    except (KeyError, IndexError):
        values["description"] = raw["description"]
    if not PLAIN_NAME.match(str(values["description"])):
        raise TableError(f"{path}:{line}: column 'description': {values['description']!r} is not a "
                         "plain folder name")
    return values, f"{path}:{line}", path
