"""`scoria report`: one HTML + Markdown page in the paper's order, every number with its run and
profile, missing inputs named with their command, bad inputs refused before anything is written,
and figures whose legends hide no data point."""
import json
import os
import re

import pytest

from model_error_fixtures import run_scoria


@pytest.fixture(scope="module")
def inputs(report_inputs):
    return report_inputs


@pytest.fixture(scope="module")
def full_report(inputs, tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "report"
    diag = tmp_path_factory.mktemp("diag") / "diagnosis.json"
    diag.write_text(json.dumps({"verdict": "match", "message": "rolling_resistance explains the misfit",
                                "baseline": {"chi2_per_dof": 24.1, "p_value": 1e-15},
                                "candidates": [{"candidate": "rolling_resistance", "param": "mu_r", "strength": 0.86,
                                                "strength_sigma": 0.34, "interval": [0.22, 0.91],
                                                "interval_95": [0.1, 1.0], "chi2_per_dof": 0.33, "p_value": 0.72,
                                                "fixes": ["porosity"], "worsens": []}]}))
    res = run_scoria("report", inputs["sample1"], os.path.join(inputs["sample2"], "analysis"), "--out", str(out),
                     "--calibration", inputs["calibration"], "--compare", inputs["compare"],
                     "--diagnose", str(diag), "--history", inputs["history"])
    assert res.returncode == 0, res.stderr
    return out, res


def test_page_in_the_papers_order_with_profiles(full_report):
    out, res = full_report
    assert res.stdout.strip().splitlines()[-1] == os.path.join(str(out), "report.html")
    page = (out / "report.html").read_text()
    md = (out / "report.md").read_text()
    order = ["Table 1 / Figures 1 and 8", "Figures 6-7", "Table 2 / Figures 9-11", "Section 4.3", "Section 4.4",
             "Model-error loop"]
    assert [page.index(t) for t in order] == sorted(page.index(t) for t in order)
    assert [md.index(t) for t in order] == sorted(md.index(t) for t in order)
    # no paper-scale run among the inputs: the warning banner, and a badge on every row of ours
    assert "no paper-scale run is included" in page and "no paper-scale run is included" in md
    assert page.count('class="badge badge-smoke"') >= 20 and md.count("**[smoke]**") >= 20
    # the paper's values, read from paper.yaml / samples / paper_reference.yaml
    for text in ("0.39", "3.83", "4.27", "70,000", "90,000", "2.98", "5.21", "31", "0.15", "0.012"):
        assert text in page, text
    # Table 2 has one row per sample, with an uncertainty on ours
    table2 = re.search(r'<table id="table2-table">(.*?)</table>', page, re.S).group(1)
    rows = re.findall(r"<tr>(.*?)</tr>", table2, re.S)
    assert len(rows) == 3 and "sample1" in rows[1] and "sample2" in rows[2]
    assert "(95 % CI)" in rows[1] and "1 s.e." in rows[1]
    for name in ("fig08_gsd.png", "fig09_porosity_vs_cmc.png", "fig13_gamma_alpha.png", "fig14_psd.png",
                 "calibration_figure7_ar_vs_mu_r.png", "calibration_map.png", "residuals.png", "history.png"):
        assert f'src="{name}"' in page and f"]({name})" in md and (out / name).is_file(), name
    assert "match" in page and "rolling_resistance" in page            # the diagnosis
    assert "Against paper.yaml" in page                                  # the comparison's measurements
    assert "http://" not in page and "https://" not in page
    # every Markdown link and image names a file beside the page or one of its anchors
    anchors = set(re.findall(r'<a id="([^"]+)"></a>', md))
    for target in re.findall(r"\]\(([^)]+)\)", md):
        assert (target[1:] in anchors) if target.startswith("#") else (out / target).is_file(), target


def test_missing_inputs_name_the_command(inputs, tmp_path):
    out = tmp_path / "rep"
    res = run_scoria("report", os.path.join(inputs["sample1"], "analysis"), "--out", str(out))
    assert res.returncode == 0, res.stderr
    page = (out / "report.html").read_text()
    assert "No calibration folder was given" in page and "scoria calibrate runs/repose_sweep_reduced" in page
    assert "No comparison was given" in page and "scoria compare params/measurements/paper.yaml" in page
    assert "No history file was given" in page
    # sample 2 was not given: its Table 2 row says so instead of vanishing
    assert "no run" in re.search(r'<table id="table2-table">(.*?)</table>', page, re.S).group(1)


def test_a_run_folder_not_analysed_is_listed_with_its_command(tmp_path):
    from packings import simple_cubic, write_run
    c, r = simple_cubic(3)
    run = write_run(tmp_path / "raw", c, r, meta={"kind": "specimen", "sample": "sample1", "profile": "paper",
                                                  "name": "raw"})
    res = run_scoria("report", str(run), "--out", str(tmp_path / "rep"))
    assert res.returncode == 0, res.stderr
    page = (tmp_path / "rep" / "report.html").read_text()
    assert f"scoria analyze {run} --cmc-edge-fit" in page and "No specimen analysis was given" in page
    assert "no paper-scale run is included" not in page and "badge-paper" in page


@pytest.mark.parametrize("make, message", [
    (lambda d: d.mkdir(), "not a run folder (no meta.yaml) nor an analysis folder (no analysis.json)"),
    (lambda d: d.write_text("x"), "not a run folder, an analysis folder or an analysis.json"),
    (lambda d: None, "not found"),
])
def test_bad_input_is_one_line_exit_2_nothing_written(inputs, tmp_path, make, message):
    bad = tmp_path / "notes"
    make(bad)
    out = tmp_path / "rep"
    res = run_scoria("report", inputs["sample1"], str(bad), "--out", str(out))
    assert res.returncode == 2
    err = res.stderr.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0] and message in err[0], err
    assert not out.exists() and not [p for p in os.listdir(tmp_path) if p.startswith(".rep")]


def test_bad_optional_inputs_are_refused_before_writing(inputs, tmp_path):
    out = tmp_path / "rep"
    for option, value, message in (("--calibration", inputs["sample1"], "no calibration.json"),
                                   ("--compare", inputs["sample1"], "no compare.json"),
                                   ("--history", os.path.join(inputs["sample1"], "meta.yaml"), "line 1"),
                                   ("--diagnose", str(tmp_path / "none.json"), "not found")):
        res = run_scoria("report", inputs["sample1"], "--out", str(out), option, value)
        assert res.returncode == 2 and message in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
        assert not out.exists()


def test_paper_reference_values_are_numbers_with_a_source():
    from scoria.paper import load_paper
    paper = load_paper()
    assert not paper["missing"]

    def entries(node):
        if isinstance(node, dict) and "value" in node:
            yield node
        elif isinstance(node, dict):
            for v in node.values():
                yield from entries(v)
    found = list(entries(paper["reference"]))
    assert len(found) >= 10
    for e in found:
        assert e.get("source"), e
        if "units" in e:       # YAML 1.1 reads 6.93e4 as text: every value with units must be a number
            vals = e["value"] if isinstance(e["value"], list) else [e["value"]]
            assert all(isinstance(v, (int, float)) for v in vals), e


def _hidden_by_legends(monkeypatch):
    """Patch save_figure so that every figure saved is checked with figures.hidden_points first."""
    import scoria.atomic
    import scoria.figures
    from scoria.figures import hidden_points
    found, real = [], scoria.atomic.save_figure

    def check_then_save(fig, path, **kw):
        found.extend((os.path.basename(str(path)),) + h for h in hidden_points(fig))
        return real(fig, path, **kw)
    monkeypatch.setattr(scoria.atomic, "save_figure", check_then_save)
    monkeypatch.setattr(scoria.figures, "save_figure", check_then_save)
    return found


def test_residual_figure_legend_hides_no_point(monkeypatch, tmp_path):
    """The baseline of docs/figures/model_error_loop_smoke: its third point (r = +6.03) lay under
    the legend at the frame's edge."""
    from scoria.compare import residual_figure
    found = _hidden_by_legends(monkeypatch)
    rows = [{"observable": f"{n} [specimen sample1]", "residual": r} for n, r in
            (("porosity", -2.05), ("coordination_number", 5.62), ("coordination_number_all", 6.03))]
    result = {"rows": rows, "effects": {}, "chi2_per_dof": 24.1, "p_value": 1.4e-15,
              "runs": ["bare-s1", "bare-s2", "baseline-s3", "baseline-s4"]}
    residual_figure(result, tmp_path / "residuals.png", title="meas_hidden.yaml vs simulation")
    assert found == []


def test_report_figures_hide_no_point(inputs, monkeypatch, tmp_path):
    found = _hidden_by_legends(monkeypatch)
    res = run_scoria("report", inputs["sample1"], inputs["sample2"], "--out", str(tmp_path / "rep"),
                     "--compare", inputs["compare"], "--history", inputs["history"])
    assert res.returncode == 0, res.stderr
    saved = {f for f in os.listdir(tmp_path / "rep") if f.endswith(".png")}
    res = run_scoria("calibrate", os.path.dirname(inputs["calibration"]), "--out", str(tmp_path / "cal"))
    assert res.returncode == 0, res.stderr
    assert len(saved) >= 8 and found == [], found
