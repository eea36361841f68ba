"""Where the dynamic runs go: a Dask cluster when one is given, else a local process pool.

Never the loop's processes: the pool's processes are the analysis node's
children (spawned, so no state of the node's ROS context is copied into
them). A task's failure is never a verdict: a worker killed mid-run breaks
a local pool, which is made anew for the next update (``broken``), and on
Dask the scheduler runs the task again on another worker or gives up
(``KilledWorker``); either way that update has no verdict.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from marine_bringup.consequence.config import ConsequenceConfig


class AnalysisPool:
    """``submit`` a function and its arguments; ``failed(future)`` says why a finished one gave nothing."""

    def __init__(self, workers: int, scheduler: str = ConsequenceConfig.scheduler) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.scheduler = scheduler
        self._client: Any = None
        self._executor: ProcessPoolExecutor | None = None
        self.recreated = 0
        self._current: set[Future] = set()  # the futures of the local pool in use
        self._warming: list[Future] = []  # the local workers' imports
        if scheduler:
            from distributed import Client

            self._client = Client(scheduler, timeout="10s")
        else:
            self._executor = self._new_executor()

    def _new_executor(self) -> ProcessPoolExecutor:
        executor = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"))
        # each worker imports the cores now, not at the first cut
        self._warming = [executor.submit(warm_up) for _ in range(self.workers)]
        return executor

    @property
    def ready(self) -> bool:
        """The workers have imported what a run needs (on Dask: the client is connected)."""
        return all(f.done() for f in self._warming)

    @property
    def where(self) -> str:
        return f"Dask at {self.scheduler}" if self._client is not None else f"{self.workers} local processes"

    def submit(self, function: Any, *args: Any) -> Any:
        if self._client is not None:
            return self._client.submit(function, *args, pure=False)
        try:
            future = self._executor.submit(function, *args)
        except BrokenProcessPool:
            self.renew()
            future = self._executor.submit(function, *args)
        self._current.add(future)
        return future

    def failed(self, future: Any) -> str | None:
        """None when ``future`` (done) has a result; else why not. A broken local pool is renewed."""
        if isinstance(future, Future):
            exc = future.exception()
            if exc is None:
                return None
            if isinstance(exc, BrokenProcessPool):
                if future in self._current:  # the pool in use broke: once anew, for all its futures
                    self.renew()
                return f"a worker process died ({exc}); the pool was made anew"
            return f"{type(exc).__name__}: {exc}"
        if future.status == "finished":
            return None
        try:
            future.result(timeout=0)
        except Exception as exc:  # KilledWorker, a task's own error, a lost scheduler
            return f"{type(exc).__name__}: {exc}"
        return None

    def renew(self) -> None:
        self._current = set()
        if self._executor is not None:
            self._executor.shutdown(wait=False, cancel_futures=True)
            self._executor = self._new_executor()
            self.recreated += 1

    def worker_pids(self) -> list[int]:
        """The local pool's process ids (for a test that kills one); [] on Dask."""
        if self._executor is None:
            return []
        return [p.pid for p in getattr(self._executor, "_processes", {}).values()]

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
        if self._executor is not None:
            self._executor.shutdown(wait=False, cancel_futures=True)


def warm_up() -> None:
    """Import what a dynamic run needs (seconds, in a fresh process)."""
    import marine_bringup.consequence.dynamic_check  # noqa: F401
    import marine_sim.sim_loop  # noqa: F401
    import ship_controller.control_loop  # noqa: F401
    import thrust_allocator.allocation_loop  # noqa: F401
