"""``wbc view`` in headless Chromium: the robot is drawn, the GUI's toggles and time slider work.

The page is driven like a user would: the "robot" checkbox is clicked, the time slider is
moved with the keyboard (Home: to the start). Screenshots are kept in the test's folder
and in ``build/test-artifacts/``. Without Chromium the test fails and says how to install it.
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from tests.viz.browser import INSTALL_HINT, Browser, chromium_path
from tests.viz.conftest import free_port

ARTIFACTS = Path(__file__).resolve().parents[2] / "build" / "test-artifacts"
WIDTH, HEIGHT = 960, 640
#: A pixel differs between two pictures when a channel moved by more than this [0-255].
CHANGED = 40
ROBOT_MIN_PIXELS = 4000  # the iCub covers ≈ 100 × 230 px at this camera distance
FORCES_MIN_PIXELS = 300  # eight arrows of 0.1 to 0.4 m
ARM_MIN_PIXELS = 100  # the forearm and hand moving 7 cm

CHECKBOX = r"""
(label => {
  for (const box of document.querySelectorAll('input[type=checkbox]')) {
    let row = box;
    for (let i = 0; i < 6 && row; i++) {
      row = row.parentElement;
      if (row && row.innerText && row.innerText.trim()) break;
    }
    if (row && row.innerText.trim() === label) {
      const rect = box.getBoundingClientRect();
      let panel = box;
      while (panel && panel.getBoundingClientRect().width < 280) panel = panel.parentElement;
      return {x: rect.x + rect.width / 2, y: rect.y + rect.height / 2, checked: box.checked,
              panel_left: panel ? panel.getBoundingClientRect().left : null};
    }
  }
  return null;
})
"""


@pytest.fixture
def view_server(standing_run, tmp_path):
    """``wbc view RUN_DIR --port P``: (URL, process); stopped with Ctrl-C (SIGINT) at the end."""
    port = free_port()
    output = tmp_path / "wbc_view.txt"  # a file, not a pipe nobody reads once started
    with open(output, "w") as sink:
        process = subprocess.Popen(
            [sys.executable, "-m", "wbc.cli", "view", str(standing_run), "--port", str(port),
             "--no-browser-hint"],
            stdout=sink, stderr=subprocess.STDOUT, text=True,
        )
    started = ""
    deadline = time.monotonic() + 60.0
    while not started and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.1)
        started = next((line for line in output.read_text().splitlines()
                        if line.startswith("wbc view:")), "")
    assert started, f"wbc view did not start ({process.poll()}): {output.read_text()[-2000:]}"
    assert started.endswith(f":{port}")
    yield f"http://127.0.0.1:{port}/", process
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def settled(browser: Browser, previous: np.ndarray | None = None,
            timeout: float = 60.0) -> tuple[bytes, np.ndarray]:
    """A screenshot once two in a row agree (and differ from ``previous`` if given)."""
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        time.sleep(0.5)
        data, pixels = browser.screenshot()
        if last is not None and np.array_equal(pixels, last[1]):
            if previous is None or not np.array_equal(pixels, previous):
                return data, pixels
        last = (data, pixels)
    raise AssertionError("the page did not settle")


def wait_for_text(browser: Browser, text: str, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if text in (browser.evaluate("document.body ? document.body.innerText : ''") or ""):
            return
        time.sleep(0.25)
    raise AssertionError(f"the page never showed {text!r}")


def changed_pixels(a: np.ndarray, b: np.ndarray, right: int) -> np.ndarray:
    """Mask of the view region's pixels (left of the GUI panel) that differ between a and b."""
    mask = np.any(np.abs(a.astype(int) - b.astype(int)) > CHANGED, axis=-1)
    mask[:, right:] = False
    return mask


def inside(mask: np.ndarray, box: tuple[int, int, int, int], margin: int) -> np.ndarray:
    """``mask`` cleared outside ``box`` (top, bottom, left, right) grown by ``margin`` px.

    Software rendering redraws a few far grid lines differently when the scene's extent
    changes (its shadow map follows it): only changes near the robot count.
    """
    top, bottom, left, right = box
    kept = np.zeros_like(mask)
    kept[max(top - margin, 0):bottom + margin, max(left - margin, 0):right + margin] = True
    return mask & kept


def keep(name: str, data: bytes, folder: Path) -> None:
    (folder / name).write_bytes(data)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(folder / name, ARTIFACTS / name)


def test_page_draws_the_robot_and_follows_the_time_slider(view_server, tmp_path):
    if chromium_path() is None:
        pytest.fail(f"headless Chromium is needed for the viewer's page test: {INSTALL_HINT}")
    url, process = view_server
    with Browser(WIDTH, HEIGHT) as browser:
        browser.open(url)
        wait_for_text(browser, "row 31 / 31")  # playback starts on connection and ends at 0.3 s
        data, end = settled(browser)
        keep("view_end.png", data, tmp_path)

        robot = browser.evaluate(CHECKBOX + "('robot')")
        assert robot is not None and robot["checked"], "no 'robot' toggle in the GUI"
        right = int(robot["panel_left"])
        assert WIDTH / 2 < right < WIDTH
        browser.click(robot["x"], robot["y"])
        data, hidden = settled(browser, previous=end)
        keep("view_end_no_robot.png", data, tmp_path)
        changed = changed_pixels(end, hidden, right)
        assert np.count_nonzero(changed) >= ROBOT_MIN_PIXELS
        # the robot's silhouette is a thick blob; far grid lines that software rendering
        # redraws differently are one or two pixels wide: an opening removes them
        rows, columns = np.nonzero(ndimage.binary_opening(changed, structure=np.ones((5, 5))))
        assert rows.size >= ROBOT_MIN_PIXELS
        top, bottom = np.percentile(rows, [1, 99]).astype(int)
        left, right_side = np.percentile(columns, [1, 99]).astype(int)
        box = (top, bottom, left, right_side)
        print(f"\nrobot: {rows.size} pixels in rows {top}-{bottom}, columns {left}-{right_side}")
        # the camera looks at (0, 0, 0.4 m), the canvas' centre: the robot stands across it, upright
        assert top < HEIGHT / 2 < bottom and left < WIDTH / 2 < right_side
        assert bottom - top > 1.5 * (right_side - left)
        thumb = browser.evaluate("(() => { const t = document.querySelector('[role=slider]');"
                                 " t.focus(); return t.getAttribute('aria-valuenow'); })()")
        assert float(thumb) == pytest.approx(0.3)
        browser.press_key("Home", 36)  # the time slider to its start
        wait_for_text(browser, "row 1 / 31")
        data, start_hidden = settled(browser, previous=hidden)
        keep("view_start_no_robot.png", data, tmp_path)
        # at t = 0 no force has acted yet: the arrows (and the ZMP) are gone, at the robot's feet
        forces = inside(changed_pixels(hidden, start_hidden, right), box, margin=30)
        force_rows, force_columns = np.nonzero(forces)
        print(f"forces: {force_rows.size} pixels, median row {np.median(force_rows):.0f}")
        assert force_rows.size >= FORCES_MIN_PIXELS
        assert np.median(force_rows) > (top + 3 * bottom) / 4  # the robot's lowest quarter: feet
        assert left <= np.median(force_columns) <= right_side

        browser.click(robot["x"], robot["y"])
        data, start = settled(browser, previous=start_hidden)
        keep("view_start.png", data, tmp_path)
        # the robot again, in its pose of t = 0: its right hand 7 cm behind and below the end's
        robot_at_start = changed_pixels(start, start_hidden, right)
        robot_at_end = changed_pixels(end, hidden, right)
        upper_body = (top, (top + bottom) // 2, left, right_side)
        moved = inside(robot_at_start ^ robot_at_end, upper_body, margin=20)
        print(f"pose change: {moved.sum()} pixels of the upper body's outline")
        assert moved.sum() >= ARM_MIN_PIXELS

        play = browser.evaluate("(() => { const b = Array.from(document.querySelectorAll('button'))"
                                ".find(b => b.innerText.trim() === 'Play'); if (!b) return null;"
                                " const r = b.getBoundingClientRect();"
                                " return [r.x + r.width / 2, r.y + r.height / 2]; })()")
        assert play is not None, "no Play button"
        browser.click(*play)
        wait_for_text(browser, "row 31 / 31", timeout=20.0)  # played from the start to the end
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=20) == 0  # Ctrl-C stops the server cleanly
