"""A Dask cluster started from outside, as a user starts one: a scheduler and workers on 127.0.0.1,
each its own process (``python -m distributed.cli.dask_scheduler``, ``dask_worker``).

For the consequence analysis's benchmark and its test of a killed worker:
``nanny`` False starts each worker without a nanny, so the process started
is the worker itself and one killed stays dead.
"""

from __future__ import annotations

import socket
import subprocess
import sys
import tempfile
from pathlib import Path

from marine_operator.live_view.server import LOOPBACK

HOST = LOOPBACK[0]  # IPv4 loopback: the cluster reaches no other host


class LocalDaskCluster:
    """A scheduler at ``address``; ``add_worker`` starts one single-threaded worker more."""

    def __init__(self, nanny: bool = True) -> None:
        self.nanny = nanny
        self._folder = tempfile.TemporaryDirectory()  # the workers' scratch space
        with socket.socket() as s:
            s.bind((HOST, 0))
            port = s.getsockname()[1]
        self.address = f"tcp://{HOST}:{port}"
        self._processes = [self._start("dask_scheduler", "--host", HOST, "--port", str(port))]

    def _start(self, program: str, *args: str) -> subprocess.Popen:
        return subprocess.Popen(
            [sys.executable, "-m", f"distributed.cli.{program}", *args, "--no-dashboard"],
            cwd=Path(self._folder.name),
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )

    def add_worker(self) -> None:
        self._processes.append(
            self._start("dask_worker", self.address, "--nthreads", "1", *(() if self.nanny else ("--no-nanny",)))
        )

    def close(self) -> None:
        for p in reversed(self._processes):  # the workers, then the scheduler
            p.terminate()
            p.wait(timeout=30)
        self._folder.cleanup()

    def __enter__(self) -> LocalDaskCluster:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()
