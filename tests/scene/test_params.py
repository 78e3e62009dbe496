"""Params layering, overrides, validation and the launcher's bad-input behaviour (no yade needed)."""
import os

import pytest

from conftest import launch
from scene import params as P
from scene import table


def test_layering_profile_over_base_and_aliases():
    p = P.resolve("specimen", "sample1", "smoke")
    smoke, _ = P.load_yaml(os.path.join(P.PARAMS_DIR, "profiles", "smoke.yaml"))
    base, _ = P.load_yaml(os.path.join(P.PARAMS_DIR, "base.yaml"))
    assert smoke["specimen"]["box_side"] != base["specimen"]["box_side"]
    assert p["specimen"]["box_side"] == smoke["specimen"]["box_side"]     # profile wins over base
    assert p["material"]["kn"] == 1.0e7                 # base kept
    assert p["gsd"]["Cu"] == 2.98                       # sample layer
    assert p["effects"] == {"rolling_resistance": {"mu_r": 0.6}}    # default effect
    q = P.resolve("specimen", "sample1", "smoke", sets=["mu_r=0.3", "kn=2e7", "seed=5",
                                                         "material.mu_f=0.5"])
    assert q["effects"]["rolling_resistance"]["mu_r"] == 0.3
    assert q["material"]["kn"] == 2e7 and q["seed"] == 5 and q["material"]["mu_f"] == 0.5


def test_effect_switches():
    p = P.resolve("specimen", "sample1", "smoke", no_effects=["rolling_resistance"])
    assert p["effects"] == {}
    q = P.resolve("specimen", "sample1", "smoke", sets=["rolling_resistance.mu_r=0.9"])
    assert q["effects"]["rolling_resistance"]["mu_r"] == 0.9
    from scene.spec import spec_from_params
    spec = spec_from_params(q)
    assert spec.grain_material["etaRoll"] == 0.9 and spec.grain_material["momentRotationLaw"]
    assert spec.wall_material["momentRotationLaw"] and spec.law["always_use_moment_law"]
    bare = spec_from_params(p)
    assert bare.grain_material["momentRotationLaw"] is False and bare.applied == {}


def test_params_file_layer(tmp_path):
    f = tmp_path / "extra.yaml"
    f.write_text("material:\n  mu_f: 0.4\n")
    assert P.resolve("specimen", "sample2", "smoke", params_file=str(f))["material"]["mu_f"] == 0.4


@pytest.mark.parametrize("kwargs, pattern", [
    (dict(sets=["kn=-1"]), r"--set kn=-1: material.kn = -1.0 is out of range"),
    (dict(sets=["material.ks=0"]), r"--set material.ks=0: material.ks = 0.0 is out of range"),
    (dict(sets=["material.alpha_ktw=-0.5"]), r"--set material.alpha_ktw=-0.5: material.alpha_ktw = -0.5 is out of range"),
    (dict(sets=["nonsense.key=1"]), r"unknown parameter 'nonsense.key'"),
    (dict(sets=["mu_f=abc"]), r"material.mu_f must be float"),
    (dict(sets=["mu_r=7"]), r"effect rolling_resistance: mu_r = 7 is out of range"),
    (dict(add_effects=["no_such_effect"]), r"unknown effect 'no_such_effect'"),
    (dict(sets=["rolling_resistance.bogus=1"]), r"unknown parameter\(s\) bogus"),
    (dict(sets=["novalue"]), r"expected KEY=VALUE"),
])
def test_bad_overrides_name_the_field(kwargs, pattern):
    with pytest.raises(P.ParamsError, match=pattern):
        P.resolve("specimen", "sample1", "smoke", **kwargs)


def test_unknown_profile_and_sample():
    with pytest.raises(P.ParamsError, match=r"--profile huge: unknown profile .*smoke"):
        P.resolve("specimen", "sample1", "huge")
    with pytest.raises(P.ParamsError, match=r"--sample sample9: unknown sample"):
        P.resolve("specimen", "sample9", "smoke")


@pytest.mark.parametrize("text, pattern", [
    ("material:\n  kn: [1, 2\n", r"extra.yaml:\d+: malformed YAML"),
    ("material:\n  kn: -5.0\n", r"extra.yaml:2: material.kn = -5.0 is out of range"),
    ("materal:\n  kn: 1.0\n", r"extra.yaml:2: unknown parameter 'materal.kn'"),
    ("gsd:\n  sieve_mm: [1, 2, 3]\n  passing_percent: [0, 70, 60]\n",
     r"extra.yaml:3: gsd.passing_percent: not monotone"),
    ("gsd:\n  sieve_mm: [1, 2, 3]\n  passing_percent: [10, 70, 100]\n",
     r"extra.yaml:3: gsd.passing_percent: no Dmin"),
    ("gsd:\n  sieve_mm: [1, 2, 3]\n  passing_percent: [0, 70, 95]\n", r"no Dmax"),
])
def test_bad_params_file_names_file_line_and_field(tmp_path, text, pattern):
    f = tmp_path / "extra.yaml"
    f.write_text(text)
    with pytest.raises(P.ParamsError, match=pattern):
        P.resolve("specimen", "sample1", "smoke", params_file=str(f))


@pytest.mark.parametrize("args, pattern", [
    (["--profile", "huge"], "unknown profile"),
    (["--profile", "smoke", "--set", "kn=-1"], "material.kn"),
    (["--profile", "smoke", "--params", "BADFILE"], "malformed YAML"),
])
def test_launcher_bad_input_exits_2_one_line_nothing_written(tmp_path, args, pattern):
    bad = tmp_path / "bad.yaml"
    bad.write_text("seed: [\n")
    out = tmp_path / "out"
    args = [str(bad) if a == "BADFILE" else a for a in args]
    res = launch("specimen", "--sample", "sample1", *args, "--out", str(out), timeout=60)
    assert res.returncode == 2
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and pattern in lines[0]
    assert not out.exists()


def test_launcher_lists_effects():
    res = launch("effects", timeout=60)
    assert res.returncode == 0
    assert "rolling_resistance.mu_r: default 0.6" in res.stdout and "range 0.0-1.5" in res.stdout


def test_table_rows_and_script(tmp_path):
    t = tmp_path / "specimens_demo.table"
    t.write_text("# two jobs\ndescription sample profile mu_r\ns1 'sample1' 'smoke' 0.3\n"
                 "s2 'sample2' 'smoke' *\n")
    rows = table.parse_table(str(t))
    assert sorted(rows) == [3, 4] and rows[3]["mu_r"] == 0.3 and rows[4]["mu_r"] == "*"
    assert table.script_of(str(t)) == "specimen"
    p = P.resolve("specimen", None, None, table_row={k: v for k, v in rows[3].items() if v != "*"},
                  table_where=f"{t}:3")
    assert p["sample"] == "sample1" and p["effects"]["rolling_resistance"]["mu_r"] == 0.3
    assert table.run_folder("/r", str(t), "s1").endswith(os.path.join("specimens_demo", "s1"))
    t.write_text("# script: repose\ndescription sample\nx 'sample1'\n")
    assert table.script_of(str(t)) == "repose"


def test_bad_table_rows(tmp_path):
    t = tmp_path / "specimens_bad.table"
    t.write_text("description sample profile kn\ns1 'sample1' 'smoke' -3\n")
    res = launch("batch", str(t), timeout=60)
    assert res.returncode == 2 and "specimens_bad.table:2: column 'kn'" in res.stderr
    t.write_text("description sample profile\ns1 sample1 'smoke'\n")
    with pytest.raises(table.TableError, match=r":2: column 'sample': bad value"):
        table.parse_table(str(t))
    t.write_text("description sample profile\ns1 'sample1'\n")
    with pytest.raises(table.TableError, match=r":2: 2 values for 3 columns"):
        table.parse_table(str(t))


def test_shipped_batch_tables_validate():
    folder = os.path.join(P.ROOT, "params", "batch")
    tables = [f for f in os.listdir(folder) if f.startswith("specimens_") and f.endswith(".table")]
    assert {"specimens_quick.table", "specimens_smoke.table"} <= set(tables)
    for name in tables:
        rows = table.parse_table(os.path.join(folder, name))
        samples = set()
        for line, row in rows.items():
            p = P.resolve(table.script_of(os.path.join(folder, name)), None, None,
                          table_row={k: v for k, v in row.items() if v != "*"},
                          table_where=f"{name}:{line}")
            samples.add(p["sample"])
        assert samples == {"sample1", "sample2"}


def test_same_seed_same_cloud_and_scaling_is_printed():
    import numpy as np
    from scene import cloud, gsd
    p = P.resolve("specimen", "sample1", "smoke")
    sieve, passing = P.target_gsd(p)
    d = gsd.sample_diameters(sieve, passing, 5e-5, p["seed"])
    c1, h1 = cloud.loose_cloud(d / 2, (0, 0), (0.05, 0.05), 0.0, 0.65, p["seed"])
    c2, h2 = cloud.loose_cloud(d / 2, (0, 0), (0.05, 0.05), 0.0, 0.65, p["seed"])
    assert np.array_equal(c1, c2) and h1 == h2
    # non-overlapping, inside the box
    from scipy.spatial.distance import pdist, squareform
    dist = squareform(pdist(c1)) + np.eye(len(d)) * 1e9
    assert np.all(dist >= (d[:, None] + d[None, :]) / 2 * (1 - 1e-12))
    assert np.all(c1[:, :2] >= d[:, None] / 2 - 1e-12) and np.all(c1[:, :2] <= 0.05 - d[:, None] / 2 + 1e-12)
    line = P.describe_scaling(p)
    sp, num = p["specimen"], p["numerics"]
    assert f"GSD truncated below {sp['truncate_below_mm']:g} mm" in line
    assert f"density scaling x {num['density_scaling']:g}" in line and f"box side {sp['box_side']:g} m" in line


def test_snapshot_factors_must_be_distinct_numbers_above_one():
    """run.snapshot_final_ke_factor: null, a number > 1 or a list of distinct numbers > 1."""
    ok = P.resolve("specimen", "sample1", "smoke", sets=["run.snapshot_final_ke_factor=[10, 3]"])
    assert ok["run"]["snapshot_final_ke_factor"] == [10, 3]
    for bad in ("[10, 10]", "[1]", "0.5", "[]", "x", "[3, true]"):
        with pytest.raises(P.ParamsError, match="run.snapshot_final_ke_factor"):
            P.resolve("specimen", "sample1", "smoke", sets=[f"run.snapshot_final_ke_factor={bad}"])
