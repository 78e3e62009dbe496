"""``./run_all.sh paper``: the paper-scale job's wiring, run on a two-row smoke table.

The paper's own table takes hours; the same job with ``--table`` on smoke rows must build both
specimens (yade-batch, resumable), analyse them (here with few Monte Carlo points), copy what a
reader needs into the results folder (meta.yaml, the packing gzipped, the analysis), compare with
the paper's values and write the report. Bad options stop it before any work.
"""
import gzip
import os
import subprocess

from conftest import ROOT, need_yade

RUN_ALL = os.path.join(ROOT, "run_all.sh")


def _paper(tmp_path, *args, timeout=900):
    env = dict(os.environ, SCORIA_RUNS=str(tmp_path / "runs"))
    return subprocess.run(["bash", RUN_ALL, "paper", *args], capture_output=True, text=True, cwd=ROOT,
                          env=env, timeout=timeout)


def test_bad_options_stop_the_paper_job_before_any_work(tmp_path):
    res = _paper(tmp_path, "--tabel", "x")
    assert res.returncode == 2 and "--tabel" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    res = _paper(tmp_path, "--table", str(tmp_path / "none.table"))
    assert res.returncode == 2 and "none.table" in res.stderr
    assert not (tmp_path / "runs").exists()
    # a results folder holding a file the job did not write is refused before any work
    table = tmp_path / "specimens_x.table"
    table.write_text("# script: specimen\ndescription sample profile\ns1 'sample1' 'smoke'\n")
    (tmp_path / "results" / "s1").mkdir(parents=True)
    (tmp_path / "results" / "s1" / "notes.txt").write_text("mine")
    res = _paper(tmp_path, "--table", str(table), "--results", str(tmp_path / "results"))
    assert res.returncode == 2 and "notes.txt" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert (tmp_path / "results" / "s1" / "notes.txt").read_text() == "mine"
    assert not (tmp_path / "runs").exists()


def test_the_paper_job_builds_analyses_and_reports_every_row_of_its_table(tmp_path):
    need_yade()
    table = tmp_path / "specimens_paperjob.table"
    table.write_text("# script: specimen\n"
                     "description  sample     profile  seed numerics.cloud_window_every\n"
                     "s1           'sample1'  'smoke'  2    50\n"
                     "s2           'sample2'  'smoke'  2    50\n")
    results = tmp_path / "results"
    status = _paper(tmp_path, "--table", str(table), "--status")
    assert status.returncode == 0 and status.stdout.count("not started") == 2, status.stdout + status.stderr
    res = _paper(tmp_path, "--table", str(table), "--results", str(results), "--points", "2e5",
                 "--psd-points", "2e4", "--cmc-edge-fit")
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    for name in ("s1", "s2"):
        run = tmp_path / "runs" / "specimens_paperjob" / name
        with gzip.open(results / name / "spheres.txt.gz", "rt") as fh:
            assert fh.read() == (run / "spheres.txt").read_text()
        assert (results / name / "meta.yaml").read_text() == (run / "meta.yaml").read_text()
        assert (results / name / "analysis" / "analysis.json").is_file()
    assert (results / "compare" / "compare.json").is_file()
    page = (results / "report" / "report.html").read_text()
    assert "s1" in page and "s2" in page
    assert f"{results}/report/report.html" in res.stderr
    status = _paper(tmp_path, "--table", str(table), "--status")
    assert status.stdout.count("exported") == 2, status.stdout
