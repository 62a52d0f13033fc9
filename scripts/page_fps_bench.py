"""Frames per second of a real page, with the robot's shadow and without.

    python scripts/page_fps_bench.py [--seconds 8] [--width 1280 --height 800]

Starts ``guidesim serve``'s web app on the default scenario (no environment map, as the
tests run it), opens one page in headless Chromium (Debian's, software WebGL), and for each
setting of the View folder's Shadows box counts the page's animation frames over
``--seconds`` and reads the CPU the Chromium processes used in that time. The numbers are
this machine's: software WebGL draws on the CPU, so they scale with its cores and speed.
"""

from __future__ import annotations

import argparse
import os
import time


def chromium_cpu_s() -> float:
    """CPU seconds (user + system) of every running Chromium process."""
    from app.classroom.bench import process_cpu_s

    total = 0.0
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if b"chrom" in f.read():
                    total += process_cpu_s(int(pid))
        except OSError:
            continue  # the process ended meanwhile
    return total


COUNT_FRAMES = (
    "() => { window.__frames = 0; if (!window.__counting) { window.__counting = true;"
    " const f = () => { window.__frames++; requestAnimationFrame(f); };"
    " requestAnimationFrame(f); } }"
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=800)
    args = ap.parse_args()

    from playwright.sync_api import sync_playwright

    from app.scenario import load_scenario
    from app.web.bench_serve import _free_port
    from app.web.browser import CHROMIUM_ARGS, find_chromium
    from app.web.server import WebApp

    chromium = find_chromium()
    if chromium is None:
        raise SystemExit("page_fps_bench: no Chromium found (set GUIDESIM_CHROMIUM)")
    app = WebApp(load_scenario("helix-cvf"), port=_free_port(), env_map=False, shadows=True)
    app.start()
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": args.width, "height": args.height})
            page.goto(app.url)
            page.get_by_role("button", name="Play", exact=True).wait_for(timeout=120_000)
            time.sleep(5.0)  # the page's first frames: shaders compile, meshes upload
            box = page.get_by_label("Shadows", exact=True)
            for on in (True, False, True):
                box.set_checked(on)
                time.sleep(3.0)
                page.evaluate(COUNT_FRAMES)
                cpu0, t0 = chromium_cpu_s(), time.perf_counter()
                time.sleep(args.seconds)
                frames = page.evaluate("() => window.__frames")
                span = time.perf_counter() - t0
                cpu = (chromium_cpu_s() - cpu0) / span
                print(
                    f"shadows {'on ' if on else 'off'}: {frames / span:5.1f} frames/s, "
                    f"Chromium {cpu:.2f} cores ({args.width}x{args.height}, {os.cpu_count()} "
                    "cores here)",
                    flush=True,
                )
            browser.close()
    finally:
        app.stop()


if __name__ == "__main__":
    main()
