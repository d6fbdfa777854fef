"""The bench report in headless Chromium: it loads from file:// without console errors, the comparer switches
images, and the live SVGF panel (onnxruntime-web in the page) gives what Python onnxruntime gives for the same step.

The page's screenshots go to a temporary folder; ``RTDENOISE_REPORT_SHOTS=docs/img/report pytest tests/test_report.py``
refreshes the ones docs/BENCHMARKS.md shows (a plain test run leaves the working tree as it was)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import torch

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
NODE = shutil.which("node")
# stated tolerance: page (wasm, fp32) vs Python onnxruntime (native CPU, fp32), max abs on tonemapped output
LIVE_TOLERANCE = 1e-4
SLIDERS_MOVED = {"sigma_l": 40.0, "sigma_n": 32.0, "alpha_color": 0.3, "levels": 2}

pytestmark = pytest.mark.skipif(CHROMIUM is None or NODE is None or shutil.which("npm") is None,
                                reason="needs Debian chromium (/usr/bin/chromium), node and npm (CI installs them)")

DRIVER = r"""
const { chromium } = require(process.env.PLAYWRIGHT_CORE);
const [url, shots, moved] = [process.argv[2], process.argv[3], JSON.parse(process.argv[4])];
(async () => {
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM, headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
           "--disable-component-update", "--disable-sync"] });
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const errors = [], requests = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => requests.push(r.url()));
  await page.goto(url);
  try {
    await page.waitForFunction(() => window.LIVE_RESULT && (window.LIVE_RESULT.runs >= 1 || window.LIVE_RESULT.error),
                               null, { timeout: 300000 });
    const r = await page.evaluate(() => window.LIVE_RESULT);
    if (r.error) throw new Error(r.error);
  } catch (e) {
    const status = await page.$eval("#live-status", (el) => el.textContent).catch(() => "?");
    throw new Error(`live panel did not run: status ${JSON.stringify(status)}, errors ${JSON.stringify(errors)}`);
  }
  const first = await page.evaluate(() => window.LIVE_RESULT);
  // comparer: switch the right method and the frame; the images must change and load
  const loaded = (id) => page.evaluate((i) => { const im = document.getElementById(i);
    return im.complete && im.naturalWidth > 0 ? im.getAttribute("src") : null; }, id);
  await page.waitForFunction(() => document.getElementById("cmp-img-right").naturalWidth > 0);
  const before = await loaded("cmp-img-right");
  const methods = await page.$$eval("#cmp-right option", (o) => o.map((x) => x.value));
  const other = methods.includes("reference") && !before.includes("/reference/") ? "reference"
    : methods.find((m) => !before.includes(`/${m}/`));
  await page.selectOption("#cmp-right", other);
  await page.$eval("#cmp-frame", (el) => { el.value = el.max; el.dispatchEvent(new Event("input")); });
  await page.waitForFunction(() => document.getElementById("cmp-img-right").naturalWidth > 0 &&
                                   document.getElementById("cmp-img-right").complete);
  const after = await loaded("cmp-img-right");
  await page.locator("#cmp-view").scrollIntoViewIfNeeded();
  const box = await page.locator("#cmp-view").boundingBox();
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  const split = await page.$eval("#cmp-view", (el) => el.dataset.split);
  await page.screenshot({ path: `${shots}/report.png`, fullPage: true });
  await page.locator("#comparer").screenshot({ path: `${shots}/comparer.png` });
  // live panel: move every slider, wait for the run with those values
  const runs = first.runs;
  const set = {};  // what the sliders took (a range input snaps to its step)
  for (const [k, v] of Object.entries(moved))
    set[k] = await page.$eval(`#live-${k}`, (el, x) => { el.value = String(x); el.dispatchEvent(new Event("input"));
                                                          return +el.value; }, v);
  await page.waitForFunction((m) => { const r = window.LIVE_RESULT;
    return r && r.levels === m.levels && Object.keys(m).every((k) => r.params[k] === m[k]); }, set, { timeout: 240000 });
  const second = await page.evaluate(() => window.LIVE_RESULT);
  await page.locator("#live").screenshot({ path: `${shots}/live.png` });
  console.log(JSON.stringify({ errors, requests: requests.filter((u) => !u.startsWith("file:") && !u.startsWith("blob:") && !u.startsWith("data:")),
                               first, second, before, after, split, set, runs_before: runs }));
  await browser.close();
})().catch((e) => { console.log(JSON.stringify({ fatal: String(e && e.stack || e) })); process.exit(1); });
"""


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory) -> Path:
    """A tiny real bench (smoke_x1: noisy, bilateral, svgf, svgf+taa) whose report the page tests open (a '+' in a
    method name travels through file names and the page's selectors)."""
    from rtdenoise.app.bench import BenchConfig, bench

    torch.set_num_threads(1)
    out = tmp_path_factory.mktemp("bench")
    cfg = BenchConfig(sequences=[ROOT / "out/data/smoke/smoke_x1"],
                      renders=[{"config": ROOT / "configs/data/smoke.yaml", "out": ROOT / "out/data/smoke"}],
                      methods=[{"name": "noisy", "method": "noisy"}, {"name": "bilateral", "method": "bilateral"},
                               {"name": "svgf", "method": "svgf"},
                               {"name": "svgf+taa", "method": "svgf", "taa": True}], repeats=1, flip=False, memory=False,
                      live_levels=[2, 3, 4])  # contiguous, holding the default (4) and the moved value (2)
    bench(cfg, out)
    return out


@pytest.fixture(scope="module")
def shots(tmp_path_factory) -> Path:
    """Where the screenshots go: ``RTDENOISE_REPORT_SHOTS`` (relative to the repository root), else a temporary folder."""
    chosen = os.environ.get("RTDENOISE_REPORT_SHOTS")
    path = ROOT / chosen if chosen else tmp_path_factory.mktemp("report_shots")
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="module")
def page_run(report_dir, shots) -> dict:
    from rtdenoise.app.report import node_modules

    playwright = node_modules("playwright-core")
    driver = report_dir / "drive.cjs"
    driver.write_text(DRIVER)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(report_dir), "CHROMIUM": CHROMIUM,
           "PLAYWRIGHT_CORE": str(playwright)}
    r = subprocess.run([NODE, str(driver), (report_dir / "report.html").as_uri(), str(shots),
                        json.dumps(SLIDERS_MOVED)], capture_output=True, text=True, env=env, timeout=900)
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("{")]
    assert r.returncode == 0 and lines, (r.stdout[-3000:], r.stderr[-3000:])
    return json.loads(lines[-1])


def live_data(report_dir: Path) -> dict:
    text = (report_dir / "report_assets" / "live_data.js").read_text()
    return json.loads(text[text.index("=") + 1:].strip().rstrip(";"))


def python_live_output(live: dict, levels: int, params: dict) -> np.ndarray:
    """The page's recurrence with Python onnxruntime on the very graph and inputs embedded in the page."""
    import base64

    import onnxruntime as ort

    from rtdenoise.app.report import decode_frames

    sess = ort.InferenceSession(base64.b64decode(live["models"][str(levels)]), providers=["CPUExecutionProvider"])
    dims = {"B": 1, "H": live["height"], "W": live["width"]}
    state = {k: np.zeros([dims.get(d, d) for d in s["shape"]], s["dtype"]) for k, s in live["state_layout"].items()}
    names = [o.name for o in sess.get_outputs()]
    out = None
    for f in decode_frames(live["frames"]):
        feed = {**f, **state, **{k: np.array(v, np.float32) for k, v in live["all_knobs"].items()},
                **{k["knob"]: np.array(params[label], np.float32) for label, k in live["knobs"].items()}}
        res = dict(zip(names, sess.run(None, feed)))
        state = {i: res[o] for i, o in live["state_map"].items()}
        out = res["output"]
    return out


def _tonemapped(x) -> np.ndarray:
    from rtdenoise.metrics import tonemap

    return tonemap(torch.as_tensor(np.asarray(x, np.float32))).numpy()


def test_report_page_loads_from_file_url_without_console_errors_or_network(page_run, report_dir, shots):
    assert page_run["errors"] == []
    assert page_run["requests"] == []  # nothing but file:, blob: and data: URLs
    html = (report_dir / "report.html").read_text()
    assert "http://" not in html and "https://" not in html
    for name in ("report.png", "comparer.png", "live.png"):
        assert (shots / name).stat().st_size > 10_000


def test_comparer_switches_method_and_frame_images(page_run):
    before, after = page_run["before"].split("/"), page_run["after"].split("/")
    assert before[-2] != after[-2]  # another method
    assert before[-1] == "0000.png" and after[-1] != "0000.png"  # another frame (the last one)
    assert abs(float(page_run["split"]) - 0.3) < 0.05  # the split followed the drag


def test_live_panel_matches_python_onnxruntime_for_default_and_moved_sliders(page_run, report_dir):
    live = live_data(report_dir)
    n = 3 * live["width"] * live["height"]
    for run in (page_run["first"], page_run["second"]):
        page = np.asarray(run["output"], np.float32).reshape(1, 3, live["height"], live["width"])
        assert page.size == n and np.isfinite(page).all()
        ref = python_live_output(live, run["levels"], run["params"])
        err = np.abs(_tonemapped(page) - _tonemapped(ref)).max()
        assert err <= LIVE_TOLERANCE, (run["levels"], run["params"], err)
    # the sliders really changed the result
    a = _tonemapped(np.asarray(page_run["first"]["output"]))
    b = _tonemapped(np.asarray(page_run["second"]["output"]))
    assert np.abs(a - b).max() > 1e-2
