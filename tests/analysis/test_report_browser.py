"""The report opened in a real headless browser (Debian's chromium, installed by ``./run_all.sh test``).

Checked: every image of the page loads (a copy of the page with a small inline script writes each
image's ``naturalWidth`` into the DOM, read back with ``--dump-dom``), no link or source is broken
(every ``href``/``src`` is a file beside the page or one of its anchors; nothing is loaded from the
network), the Table 2 rows of both samples are in the rendered DOM; a screenshot is kept as the
test's artefact (``runs/test_artifacts/report_browser.png``, git-ignored; its path is printed).

Without chromium the test skips, except under CI (``CI=true``), where it fails: CI must run it.
Chromium runs as root here, hence ``--no-sandbox``.
"""
import html.parser
import json
import os
import re
import shutil
import subprocess
import time

import pytest

from model_error_fixtures import run_scoria

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ARTEFACTS = os.path.join(ROOT, "runs", "test_artifacts")
CHECK_SCRIPT = """<script>
window.addEventListener("load", function () {
  var out = [];
  document.querySelectorAll("img").forEach(function (im) {
    out.push({src: im.getAttribute("src"), complete: im.complete, width: im.naturalWidth});
  });
  var pre = document.createElement("pre");
  pre.id = "scoria-image-check";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>"""


def chromium():
    """Path of Debian's chromium; skip without it (fail under CI=true)."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("chromium is not installed, and CI must run the browser test (./run_all.sh test installs it)")
        pytest.skip("chromium is not installed (./run_all.sh test installs it with apt-get)")
    return exe


def headless(exe, *args, timeout=120):
    """Run chromium headless (as root it needs --no-sandbox); CompletedProcess with text output."""
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
           "--hide-scrollbars", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


class Links(html.parser.HTMLParser):
    """Every href/src and every id of an HTML page."""

    def __init__(self):
        super().__init__()
        self.refs, self.ids, self.images, self.scripts = [], set(), 0, 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        self.images += tag == "img"
        self.scripts += tag == "script"
        self.refs += [(tag, k, v) for k, v in attrs if k in ("href", "src")]


@pytest.fixture(scope="module")
def page(report_inputs, tmp_path_factory):
    out = tmp_path_factory.mktemp("browser") / "report"
    res = run_scoria("report", report_inputs["sample1"], report_inputs["sample2"], "--out", str(out),
                     "--calibration", report_inputs["calibration"], "--compare", report_inputs["compare"],
                     "--history", report_inputs["history"])
    assert res.returncode == 0, res.stderr
    return out


def test_report_in_a_real_browser(page, tmp_path, capsys):
    exe = chromium()
    html_path = page / "report.html"
    text = html_path.read_text()
    links = Links()
    links.feed(text)
    assert links.scripts == 0 and links.images >= 8
    for tag, attr, ref in links.refs:
        assert not re.match(r"^[a-z]+:", ref), f"<{tag} {attr}={ref}>: the page must load nothing from elsewhere"
        if ref.startswith("#"):
            assert ref[1:] in links.ids, f"broken anchor {ref}"
        else:
            assert (page / ref).is_file(), f"broken link <{tag} {attr}={ref}>"

    # a test copy of the page (same folder, so the same relative links) with the image check
    probe = page / "browser_probe.html"
    probe.write_text(text.replace("</body>", CHECK_SCRIPT + "</body>"))
    t0 = time.time()
    res = headless(exe, "--virtual-time-budget=10000", "--dump-dom", probe.as_uri())
    dom_seconds = time.time() - t0
    probe.unlink()
    assert res.returncode == 0, res.stderr[-2000:]
    m = re.search(r'<pre id="scoria-image-check">(.*?)</pre>', res.stdout, re.S)
    assert m, "the check script did not run: " + res.stdout[-1000:]
    images = json.loads(html.unescape(m.group(1)))
    assert len(images) == links.images
    broken = [i["src"] for i in images if not (i["complete"] and i["width"] > 0)]
    assert not broken, f"images that did not load: {broken}"

    table2 = re.search(r'<table id="table2-table">(.*?)</table>', res.stdout, re.S)
    assert table2, "Table 2 is not in the rendered page"
    rows = re.findall(r"<tr>(.*?)</tr>", table2.group(1), re.S)
    assert [re.search(r"<td>(.*?)</td>", r).group(1) for r in rows[1:]] == ["sample1", "sample2"]

    shot = tmp_path / "report_browser.png"
    t0 = time.time()
    res = headless(exe, "--window-size=1280,8000", f"--screenshot={shot}", html_path.as_uri())
    shot_seconds = time.time() - t0
    assert res.returncode == 0 and shot.stat().st_size > 20_000, res.stderr[-2000:]
    os.makedirs(ARTEFACTS, exist_ok=True)
    kept = os.path.join(ARTEFACTS, "report_browser.png")
    shutil.copyfile(shot, kept)
    with capsys.disabled():
        print(f"\nbrowser test: DOM {dom_seconds:.1f} s, screenshot {shot_seconds:.1f} s; screenshot kept at {kept}")
