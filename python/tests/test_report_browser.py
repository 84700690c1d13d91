"""The HTML reports in a real browser: headless Chromium (Debian's `chromium`, software WebGL
through SwiftShader, no network) opens the pages `rbd-sim compare/run/sweep --report` and
`rbd.Report` write, and the test checks what a reader would see: no uncaught exception and no
console.error (the page writes its status into <pre id="status">, which --dump-dom prints), a
screenshot (read with matplotlib) whose 3-D view shows the robot (coloured pixels inside the canvas), and different
pictures at two instants (#t=0.2&paused, #t=1.5&paused).

Where CI is set a missing browser fails the test (`.ci/run` installs it); elsewhere it skips.
RBD_CHROMIUM names another binary."""

import html
import json
import os
import pathlib
import re
import shutil
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import rbd
from conftest import ROOT, SCENARIOS, rbd_sim_binary

FLAGS = [
    "--headless", "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-gpu-sandbox", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--virtual-time-budget=5000",
]
WINDOW = (1280, 900)
# the replay's background, #f3f4f6
BACKGROUND = np.array([243, 244, 246])


def chromium():
    """The browser: `RBD_CHROMIUM`, else chromium on PATH. Where `RBD_CHROMIUM` or `CI` is set
    a missing browser fails the test; elsewhere it skips."""
    path = os.environ.get("RBD_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    if pathlib.Path(path).is_file():
        return path
    if "RBD_CHROMIUM" in os.environ:
        pytest.fail(f"RBD_CHROMIUM={path} names no file")
    if os.environ.get("CI"):
        pytest.fail("no chromium: CI installs Debian's chromium (.ci/run); this does not skip")
    pytest.skip("no chromium (apt-get install chromium, or set RBD_CHROMIUM)")


def browse(page, fragment, *args):
    """Runs headless Chromium on file `page` at `#fragment` with `args`, in a fresh profile."""
    with tempfile.TemporaryDirectory() as profile:
        url = page.resolve().as_uri() + ("#" + fragment if fragment else "")
        done = subprocess.run(
            [chromium(), *FLAGS, f"--user-data-dir={profile}", *args, url],
            capture_output=True, text=True, timeout=180,
        )
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def open_page(page, fragment, png=None):
    """The page's #status at `#fragment` and, with `png`, its screenshot's pixels: one browser
    run does both (--dump-dom with --screenshot), as each run costs seconds of start-up."""
    args = ["--dump-dom"]
    if png:
        args += [f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--screenshot={png}"]
    dom = browse(page, fragment, *args)
    found = re.search(r'<pre id="status">(.*?)</pre>', dom, re.S)
    assert found, f"{page.name}: no #status in the DOM"
    return html.unescape(found.group(1)), (png_pixels(png) if png else None)


def png_pixels(path):
    """A PNG as an (h, w, 3) array of 0…255 integers (matplotlib, which CI's venv has, reads
    it)."""
    import matplotlib.image

    image = matplotlib.image.imread(path)
    return np.round(image[:, :, :3] * 255).astype(np.int32)


def canvas(*screenshots):
    """The 3-D view's pixels in each screenshot of one page: the bounding box of the replay's
    background colour in any of them (the page's layout is the same at every instant)."""
    mask = np.any([np.all(p == BACKGROUND, axis=2) for p in screenshots], axis=0)
    ys, xs = np.nonzero(mask)
    assert len(ys) > 10_000, "no 3-D view in the screenshot"
    return [p[ys.min():ys.max() + 1, xs.min():xs.max() + 1] for p in screenshots]


def robot_pixels(view):
    """Coloured pixels (the robots and traces: the grid and the path are grey)."""
    return (view.max(axis=2) - view.min(axis=2)) > 60


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    """Every page under test, written once: the paper's comparison (a run that completes and
    one that diverges), the 6 s iiwa-limits run, a robot of every visual shape kind, a small
    sweep, the rerun of the sweep's worst run, and rbd.Report of a comparison."""
    out = tmp_path_factory.mktemp("reports")
    binary = str(rbd_sim_binary())
    pages = {}

    def cli(*args):
        done = subprocess.run([binary, *args], capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        return done

    pages["paper"] = out / "paper.html"
    # two methods (the page of all eight is 3.9 MB, mostly their figures: slower to open)
    cli("compare", "--scenario", str(SCENARIOS / "paper.json"), "--out", str(out), "--no-csv",
        "--methods", "minimum-norm", "--methods", "norm-switching", "--report", str(pages["paper"]))
    pages["iiwa"] = out / "iiwa.html"
    cli("run", "--scenario", str(SCENARIOS / "iiwa-limits.json"), "--out", str(out), "--no-csv",
        "--report", str(pages["iiwa"]))
    spec = out / "sweep.json"
    spec.write_text(json.dumps({
        "name": "browser-sweep",
        "scenario": str(SCENARIOS / "paper.json"),
        "methods": ["minimum-norm", "stability-switching"],
        "samples": 3, "seed": 7,
        "q0": {"around_deg": [180, -90, 0], "spread_deg": 20},
    }))
    pages["sweep"] = out / "sweep.html"
    cli("sweep", "--spec", str(spec), "--out", str(out / "sweep"), "--threads", "1",
        "--report", str(pages["sweep"]))
    # the first rerun command of the worst-runs table, as printed
    command = re.search(r'<td class="command">(rbd-sim sweep [^<]*)</td>',
                        pages["sweep"].read_text())
    assert command, "the sweep report has no rerun command"
    words = html.unescape(command.group(1)).split()
    cli(*words[1:])
    pages["rerun"] = pathlib.Path(words[words.index("--report") + 1])
    # a robot of every shape kind with STL (ASCII and binary) and OBJ meshes, one of them
    # behind a package:// name
    fixture = ROOT / "tests" / "fixtures" / "urdf"
    urdf = (fixture / "visuals.urdf").read_text().replace(
        "meshes/tetra.obj", "package://fixture_meshes/tetra.obj")
    (out / "meshes").mkdir()
    for mesh in ("tetra_ascii.stl", "tetra_binary.stl"):
        shutil.copy(fixture / "meshes" / mesh, out / "meshes" / mesh)
    (out / "visuals.urdf").write_text(urdf)
    model = rbd.Model.from_urdf(out / "visuals.urdf")
    q0 = [0.3, 0.8, 0.5]
    start, _ = rbd.frame_placement(model, model.create_data(), np.array(q0), "tool")
    (out / "visuals.json").write_text(json.dumps({
        "name": "visuals", "urdf": "visuals.urdf", "tip_frame": "tool", "task": "position",
        "methods": ["minimum-norm"], "step": 0.002, "gains": {"kp": 256, "kv": 32}, "q0": q0,
        "trajectory": {"type": "bang-bang-line", "end": (start + [0.2, 0, -0.1]).tolist(),
                       "duration": 2.0},
    }))
    pages["visuals"] = out / "visuals.html"
    cli("compare", "--scenario", str(out / "visuals.json"), "--out", str(out), "--no-csv",
        "--report", str(pages["visuals"]),
        "--package-path", f"fixture_meshes={fixture / 'meshes'}")
    runs = rbd.compare(SCENARIOS / "paper.json", methods=["minimum-norm", "stability-switching"])
    pages["python"] = out / "python.html"
    rbd.Report(runs).write(pages["python"])
    return pages


@pytest.fixture(scope="module")
def browsed(reports):
    """Chromium's answers, three browsers at a time: every page's status at 0.2 s paused
    (the Python page's without a fragment: playing), and screenshots of the comparison, the
    iiwa run and the visuals robot at 0.2 s and 1.5 s."""
    shots = reports["paper"].parent
    jobs = {name: (reports[name], "t=0.2&paused", None) for name in ("sweep", "rerun")}
    jobs["python"] = (reports["python"], "", None)
    for name in ("paper", "iiwa", "visuals"):
        for t in ("0.2", "1.5"):
            jobs[(name, t)] = (reports[name], f"t={t}&paused", shots / f"{name}-{t}.png")
    chromium()
    with ThreadPoolExecutor(max_workers=3) as pool:
        futures = {key: pool.submit(open_page, *job) for key, job in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


@pytest.mark.parametrize("key", [("paper", "0.2"), ("paper", "1.5"), ("iiwa", "0.2"),
                                 ("iiwa", "1.5"), ("visuals", "0.2"), ("visuals", "1.5"),
                                 "sweep", "rerun"])
def test_pages_load_without_errors(browsed, key):
    text = browsed[key][0]
    assert text.startswith("ok"), f"{key}: {text}"
    if key != "sweep":
        # the fragment held the replay at that instant, paused
        t = key[1] if isinstance(key, tuple) else "0.2"
        assert f"t={float(t):.3f} paused" in text, text


def test_meshes_and_shapes_are_drawn(browsed):
    # the fixture's seven shapes, three of them meshes parsed by three.js's loaders
    assert "7 shapes, 0 capsules" in browsed[("visuals", "0.2")][0]


def test_the_python_page_plays_when_opened(browsed):
    text = browsed["python"][0]
    assert text.startswith("ok: 2 runs") and "paused" not in text, text


@pytest.mark.parametrize("name", ["paper", "iiwa", "visuals"])
def test_screenshots_show_the_robot_moving(browsed, name):
    early, late = canvas(*(browsed[(name, t)][1] for t in ("0.2", "1.5")))
    a, b = robot_pixels(early), robot_pixels(late)
    # the robot is drawn (a few thousand coloured pixels of ~640k), and it moved between 0.2 s
    # and 1.5 s: its pixels are not the same
    assert a.sum() > 2000 and b.sum() > 2000, (a.sum(), b.sum())
    assert (a ^ b).sum() > 1000, (a ^ b).sum()


def test_pages_hold_everything_they_need(reports):
    for name in ("paper", "iiwa", "rerun", "python"):
        text = reports[name].read_text()
        # three.js inlined: no script or stylesheet is fetched from anywhere
        assert not re.search(r'<script[^>]+src=|<link[^>]+href=', text), name
        assert '"three":"data:text/javascript;base64,' in text, name
