"""A recorded bag served to Foxglove (``scripts/plot_run.py BAG --foxglove``): seek, play, a cut bag;
and the live view's refusals at the front door (docs/usage.md, "Live view").

Lockstep runs only: these tests need no wall-clock pacing and stay off the real-time group.
"""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from graph_helpers import ROOT, by_stamp, free_port, scenario

pytestmark = [pytest.mark.graph]


def _serve(bag: Path, port: int) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(ROOT / "scripts" / "plot_run.py"), str(bag), "--foxglove", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def _seek_and_take(bag: Path, seek_s: float, reference: dict[int, bytes]) -> tuple[dict, bytes]:
    """Serve ``bag``, seek to ``seek_s`` paused, then play at 2x for a moment; (serverInfo, the /odom
    sent for the seek time)."""
    from marine_bringup.harness.foxglove_client import PAUSE, PLAY, FoxgloveClient, playback_request

    port = free_port()
    server = _serve(bag, port)
    try:
        client = FoxgloveClient(f"ws://127.0.0.1:{port}", ["/odom", "/foxglove/transforms"]).start()
        assert client.wait_for(lambda: len(client._subscriptions) == 2, 30.0), client.error
        seek_ns = int(seek_s * 1e9)
        client.send(playback_request(PAUSE, 1.0, seek_ns))
        near = seek_ns - 1_000_000_000  # the /odom of the seek time is in its last second (100 Hz)
        assert client.wait_for(lambda: any(ns >= near for ns, _ in client.messages["/odom"]), 10.0)
        time.sleep(0.3)  # paused: nothing more comes
        after_seek = [m for m in client.messages["/odom"] if m[0] >= near]
        client.send(playback_request(PLAY, 2.0))
        played = client.wait_for(lambda: client.messages["/odom"][-1][0] >= seek_ns + 200_000_000, 10.0)
        client.close()
    finally:
        server.terminate()
        out, _ = server.communicate(timeout=10.0)
    assert server.returncode == 0, out
    assert len(after_seek) == 1, f"{len(after_seek)} /odom after a paused seek"
    assert played, "no /odom of the 0.2 s after the seek once playing"
    return client.server_info, after_seek[0]


def test_a_bag_is_served_with_seek_also_when_cut(tmp_path):
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    port = free_port()
    run = run_scenario(
        RunOptions(
            scenario(tmp_path, duration=105.0), out_dir=tmp_path / "run", foxglove=str(port), plots=False, quiet=True
        )
    )
    assert run.exit_code == 0, run.reason  # lockstep with the live view on and no client
    bag = run.out_dir / "bag"
    reference = by_stamp(bag, "/odom")
    info, (log_ns, payload) = _seek_and_take(bag, 100.0, reference)
    assert "playbackControl" in info["capabilities"]
    assert info["dataEndTime"]["sec"] >= 104
    at = max(ns for ns in reference if ns <= 100_000_000_000)  # the /odom of t = 100 s
    assert payload == reference[at] and log_ns <= 100_000_000_000

    cut = tmp_path / "cut"
    shutil.copytree(bag, cut)
    (cut / "metadata.yaml").unlink()
    (mcap,) = cut.glob("*.mcap")
    with open(mcap, "r+b") as f:
        f.truncate(int(mcap.stat().st_size * 0.6))
    info, (_, payload) = _seek_and_take(cut, 50.0, reference)
    assert info["dataEndTime"]["sec"] < 100  # what the cut file still holds
    assert payload == reference[max(ns for ns in reference if ns <= 50_000_000_000)]


def test_a_taken_port_stops_the_run_at_start_up_and_a_bad_address_before(tmp_path):
    from marine_bringup.run.orchestrator import EXIT_STARTUP, RunOptions, run_scenario

    with pytest.raises(ValueError, match="PORT"):
        run_scenario(RunOptions(scenario(tmp_path, duration=1.0), out_dir=tmp_path / "bad", foxglove="host:port"))
    assert not (tmp_path / "bad").exists()  # refused before anything was made
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        run = run_scenario(
            RunOptions(scenario(tmp_path, duration=5.0), out_dir=tmp_path / "run", foxglove=str(port), quiet=True)
        )
    assert run.exit_code == EXIT_STARTUP, run.reason
    assert "live view exited" in run.reason and "during start-up" in run.reason
    assert f"cannot serve on 127.0.0.1:{port}" in (run.out_dir / "logs" / "live_view.log").read_text()
