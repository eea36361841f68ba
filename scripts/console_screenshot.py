#!/usr/bin/env python3
"""A screenshot of the console page during a scenario, run in real time with --pilot.

    scripts/console_screenshot.py SCENARIO.yaml --at T [--out PNG]

Runs the scenario in real time for T + 2 s with the pilot path on free
ports, opens the console in headless Chromium with the run's token
(``harness/browser.py``; ``scripts/check_console.sh`` installs it), and
saves the page at sim time T (default out:
docs/figures/console_exercise.png). The scripted pilot of an exercise
commands the ship; the page shows it as an operator would see it.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WAIT_S = 600.0  # wall s the whole run may take at most


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", type=Path)
    parser.add_argument("--at", type=float, required=True, help="sim s of the screenshot")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "console_exercise.png")
    args = parser.parse_args()
    if not args.at > 0:
        parser.error("--at: give a positive sim time")
    sys.path.insert(0, str(ROOT / "test"))
    from graph_helpers import free_port, start_live_run
    from marine_bringup.harness.browser import headless_chromium

    tmp = Path(tempfile.mkdtemp(prefix="console_screenshot_"))
    console_port = free_port()
    _, thread, held = start_live_run(
        tmp, "console_screenshot", args.at + 2.0, True, console_port=console_port, path=args.scenario
    )
    if "orch" not in held:
        print("console_screenshot: the run did not start", file=sys.stderr)
        return 1
    browser = headless_chromium()
    try:
        browser.get(held["orch"].console_url)
        end = time.monotonic() + WAIT_S
        while held.get("t", 0.0) < args.at and thread.is_alive() and time.monotonic() < end:
            time.sleep(0.05)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        browser.save_screenshot(str(args.out))
    finally:
        browser.quit()
    thread.join(timeout=WAIT_S)
    result = held.get("r")
    print(f"console_screenshot: {args.out} at sim {held.get('t', 0.0):.2f} s; run folder {tmp / 'run'}")
    return 0 if result is not None and result.exit_code == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
