"""rbd.Report: the HTML page of rbd-sim compare --report from Python results (the browser opens
it in test_report_browser.py)."""

import html
import json
import re

import pytest

import rbd
from conftest import SCENARIOS, rbd_sim_binary

PAPER = SCENARIOS / "paper.json"


def scene(page):
    found = re.search(r'<script type="application/json" id="scene">(.*?)</script>', page, re.S)
    return json.loads(found.group(1))


def test_a_comparison_reports_every_run_in_order(tmp_path):
    runs = rbd.compare(PAPER, methods=["minimum-norm", "stability-switching"])
    report = rbd.Report(runs)
    data = scene(report.html)
    assert [r["method"] for r in data["runs"]] == list(runs)
    assert [r["status"] for r in data["runs"]] == [r.summary["status"] for r in runs.values()]
    # 2.8 s at up to 60 frames per second
    assert all(150 <= r["frames"] <= 170 for r in data["runs"])
    assert report.warnings == []
    path = tmp_path / "paper.html"
    report.write(path)
    assert path.read_text() == report.html
    # one run, or a list, as well
    assert len(scene(rbd.Report(runs["minimum-norm"]).html)["runs"]) == 1
    assert len(scene(rbd.Report(list(runs.values())).html)["runs"]) == 2


def test_the_page_is_the_cli_page(tmp_path):
    """rbd.Report of rbd.compare and rbd-sim compare --report replay the same frames."""
    runs = rbd.compare(PAPER, methods=["minimum-norm"])
    ours = scene(rbd.Report(runs).html)
    import subprocess

    page = tmp_path / "cli.html"
    done = subprocess.run(
        [str(rbd_sim_binary()), "compare", "--scenario", str(PAPER), "--methods", "minimum-norm",
         "--out", str(tmp_path), "--no-csv", "--report", str(page)],
        capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    theirs = scene(page.read_text())
    assert ours["runs"][0]["poses"] == theirs["runs"][0]["poses"]
    assert ours["segments"] == theirs["segments"]


def test_jupyter_shows_the_page_in_an_isolated_frame():
    report = rbd.Report(rbd.simulate(PAPER, duration=0.2))
    shown = report._repr_html_()
    assert shown.startswith("<iframe srcdoc=\"") and "sandbox=\"allow-scripts\"" in shown
    srcdoc = re.match(r'<iframe srcdoc="(.*?)" style', shown, re.S).group(1)
    assert html.unescape(srcdoc) == report.html


def test_what_cannot_be_reported_is_refused_by_name():
    simulation = rbd.Simulation(PAPER, duration=0.1)
    simulation.step(10)
    with pytest.raises(ValueError, match=r"runs\[0\]: finished by rbd.Simulation"):
        rbd.Report(simulation.finish())
    a = rbd.simulate(PAPER, duration=0.2)
    b = rbd.simulate(PAPER, duration=0.3)
    with pytest.raises(ValueError, match=r"runs\[1\]: a run of another scenario"):
        rbd.Report([a, b])
    with pytest.raises(ValueError, match="no run"):
        rbd.Report([])
    with pytest.raises(TypeError, match=r"runs\[0\]: a SimResult"):
        rbd.Report([1])
