"""A recording as a person sees it: the Rerun web viewer in headless Chromium, screenshotted.

`rerun --serve-web` serves the `.rrd` file and the web viewer; Playwright drives the system
Chromium (Debian's `chromium`; software WebGL, SwiftShader: no GPU needed, and no browser
download); the viewer opens the recording at its last step, and the page is saved as a PNG
once it settles. The browser test (tests/test_viewer.py) and the screenshots
of docs/recordings.md (tools/recording_screenshots.py) both go through `screenshot`.

Needs: `apt-get install -y chromium` and `pip install playwright` (in the `test` extra).
"""

from __future__ import annotations

import io
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

# The system Chromium, as the tools/rrd-screenshot launches it: headless, software WebGL.
CHROMIUM_ARGS = (
    "--no-sandbox",
    "--disable-gpu-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--disable-background-networking",
    "--disable-dev-shm-usage",
)
SIZE = (1400, 900)
FIELD_VIEW = (0, 60, 930, 880)  # left, top, right, bottom: the field view at SIZE
TOP_BAR, TIME_PANEL = 40, 45  # pixel rows of the viewer's top bar and collapsed time panel
SHADING, TOLERANCE = (0.6, 1.15), 14.0  # how a shaded point's pixels relate to its colour
SETTLED = 0.002  # the fraction of pixels that may still change (the plot's cursor, a hover)
RELOAD_AFTER = 5  # settled screenshots that `ready` rejects before the page is loaded again


class ViewerError(RuntimeError):
    """The viewer could not be started or did not show the recording; the message says why."""


@dataclass(frozen=True)
class Screenshot:
    """What the browser showed: the PNG's path, and its console errors, sorted."""

    path: Path
    errors: list[str]  # console errors other than the two below: a viewer that failed
    expected: list[str]  # the WebGPU fallback (no GPU here) and font requests (no internet here)


def chromium() -> str | None:
    """The system Chromium's executable, or None when it is not installed."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def rerun_program() -> str | None:
    """The `rerun` program beside this Python (a virtualenv's), else the one on PATH."""
    beside = Path(sys.executable).with_name("rerun")
    return str(beside) if beside.is_file() else shutil.which("rerun")


def expected_error(message: str) -> bool:
    """A console error every load here prints: WebGPU is missing (the viewer falls back to
    WebGL) or a request to the internet failed (the viewer's fonts; this machine is offline)."""
    lowered = message.lower()
    return "webgpu" in lowered or "gpuadapter" in lowered or "err_name_not_resolved" in lowered


def screenshot(
    recording: str | Path,
    out: str | Path,
    *,
    size: tuple[int, int] = SIZE,
    timeout: float = 180.0,
    ready: Callable[[np.ndarray], bool] | None = None,
) -> Screenshot:
    """Serve `recording`, open it in headless Chromium at `size`, wait until the picture
    settles (the viewer follows the data to its last step) and, if given, `ready` holds of
    its RGB pixels, and save it to `out`. `ready` tells a loaded recording from a viewer
    that still waits for the data (an empty viewer settles too, and is not blank).

    The step shown is the last: the viewer has no URL or blueprint setting for the current
    time of a file it serves, so a picture of step t is taken of a recording cut at step t."""
    browser_path, rerun = chromium(), rerun_program()
    if browser_path is None:
        raise ViewerError("no Chromium: apt-get install -y chromium")
    if rerun is None:
        raise ViewerError("no rerun program (it ships with rerun-sdk)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        raise ViewerError("no Playwright: pip install playwright (the `test` extra)") from None
    web, grpc = _free_port(), _free_port()
    # Its own process group: the `rerun` entry point starts the viewer binary as a child.
    server = subprocess.Popen(
        [rerun, "--serve-web", "--web-viewer-port", str(web), "--port", str(grpc), str(recording)],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    messages: list[str] = []
    try:
        for port in (web, grpc):  # the page, and the proxy it streams the recording from
            _wait_for_port(port, server, timeout=30.0)
        url = f"http://127.0.0.1:{web}/?url={urllib.parse.quote(f'rerun+http://localhost:{grpc}/proxy', safe='')}"
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=browser_path, headless=True, args=list(CHROMIUM_ARGS))
            try:
                page = browser.new_page(viewport={"width": size[0], "height": size[1]})
                page.on("console", lambda m: messages.append(m.text) if m.type == "error" else None)
                page.goto(url)
                Path(out).write_bytes(_settle(page, timeout, Path(out), ready))
            finally:
                browser.close()
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=10)
    return Screenshot(
        Path(out),
        sorted(m for m in messages if not expected_error(m)),
        sorted(m for m in messages if expected_error(m)),
    )


def _settle(page, timeout: float, out: Path, ready: Callable[[np.ndarray], bool] | None) -> bytes:
    """Wait until two screenshots in a row, 2 s apart, show (nearly: `SETTLED`) the same views
    and are not blank, and `ready` holds of the last; return it. The top bar (its latency
    reading) and the time panel (data still arriving) may change. A viewer that settles
    without the data (`ready` rejects it RELOAD_AFTER times) is loaded again. If it never
    shows the recording, the last screenshot is left at `out`, to see why."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    deadline = time.monotonic() + timeout
    previous, shot, rejected = None, None, 0
    while True:
        time.sleep(2.0)
        # Software WebGL on a busy machine can take longer than Playwright's default 30 s to
        # draw a frame: a screenshot may take what is left of `timeout`.
        left = max(deadline - time.monotonic(), 1.0)
        try:
            shot = page.screenshot(timeout=1000.0 * left)
        except PlaywrightTimeout:
            if shot is not None:
                out.write_bytes(shot)
            raise ViewerError(f"the viewer drew no frame within {timeout:g} s") from None
        pixels = _decode(shot)
        views = pixels[TOP_BAR:-TIME_PANEL]
        settled = previous is not None and np.any(views != previous, axis=-1).mean() < SETTLED
        if settled and not blank(views):
            if ready is None or ready(pixels):
                return shot
            rejected += 1
            if rejected % RELOAD_AFTER == 0:
                page.reload()
        if time.monotonic() > deadline:
            out.write_bytes(shot)
            raise ViewerError(f"the viewer did not show the recording within {timeout:g} s (last screenshot: {out})")
        previous = views


def _decode(png: bytes) -> np.ndarray:
    return load(io.BytesIO(png))


def load(path) -> np.ndarray:
    """A screenshot as RGB bytes (height, width, 3)."""
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def blank(pixels: np.ndarray) -> bool:
    """Whether a screenshot is (nearly) one colour: the page did not draw."""
    flat = pixels.reshape(-1, 3)
    _, counts = np.unique(flat[:: max(1, len(flat) // 20000)], axis=0, return_counts=True)
    return counts.max() > 0.98 * counts.sum()


def showing(colour: tuple[int, int, int], box: tuple[int, int, int, int] = FIELD_VIEW) -> Callable[[np.ndarray], bool]:
    """A `ready` test for `screenshot`: some pixels within `box` show the palette `colour`."""
    return lambda pixels: colour_pixels(pixels, colour, box) > 0


def colour_pixels(
    pixels: np.ndarray, colour: tuple[int, int, int], box: tuple[int, int, int, int] | None = None
) -> int:
    """How many pixels (within `box`: left, top, right, bottom) show the palette `colour`.

    Lines and fills come out in their exact colour; Rerun shades a point like a lit ball, so
    a disc's pixels are its colour scaled by `SHADING` (each channel within `TOLERANCE` of
    the scaled colour), and counted as such."""
    if box is not None:
        left, top, right, bottom = box
        pixels = pixels[top:bottom, left:right]
    rgb, target = pixels.astype(np.float64), np.array(colour, dtype=np.float64)
    scale = rgb @ target / (target @ target)
    near = np.abs(rgb - scale[..., None] * target).max(axis=-1) <= TOLERANCE
    return int((near & (scale >= SHADING[0]) & (scale <= SHADING[1])).sum())


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _wait_for_port(port: int, server: subprocess.Popen, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if server.poll() is not None:
            raise ViewerError(f"rerun --serve-web exited with {server.returncode}")
        with socket.socket() as sock:
            if sock.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise ViewerError(f"rerun --serve-web did not listen on port {port} within {timeout:g} s")
