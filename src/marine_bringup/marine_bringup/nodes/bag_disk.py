"""The recorder's bag and its disk: every write's error owned, and room kept to close the bag.

A disk can fill faster than any check of its free space: another program's
write between two checks. Writing then fails with ``ENOSPC`` (or ``EIO``,
``EDQUOT``, ``EROFS``) inside the MCAP writer, at whatever record it was
writing. The bag owns that error: the write says it failed, recording
stops, and the bag is closed with the room of a ballast file that is let go
first.

The ballast is a file of ``ballast_bytes`` allocated beside the bag when it
opens (``<bag>.ballast``); deleting it gives the close (chunk, summary,
index, metadata.yaml) and the run's report room that no other program took
first. Where it cannot be allocated the bag goes without it, and a close
that fails leaves a bag to recover with ``scripts/plot_run.py BAG
--reindex NEW_BAG``.
"""

from __future__ import annotations

import errno
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rosbags.rosbag2 import StoragePlugin, Writer


@dataclass(frozen=True)
class Stopped:
    """Why and how the recording stopped."""

    reason: str  # what happened, one phrase
    closed: bool  # the bag was closed whole (summary, index, metadata.yaml)
    errno_name: str | None = None  # the write's error (ENOSPC, EIO, ...), None for a reserve reached


class BagOnDisk:
    """One bag being written, with its ballast; ``recording`` until a write fails or it is closed."""

    def __init__(self, output: Path, ballast_bytes: int) -> None:
        self.output = output
        self.writer = Writer(output, version=9, storage_plugin=StoragePlugin.MCAP)
        self.writer.open()
        self.recording = True
        self.stopped: Stopped | None = None
        self.ballast = output.with_name(output.name + ".ballast")
        self.ballast_bytes = self._allocate(ballast_bytes)

    def _allocate(self, size: int) -> int:
        """The ballast's size (bytes): ``size``, or 0 where it cannot be had (then no file is left)."""
        if size <= 0:
            return 0
        try:
            fd = os.open(self.ballast, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        except OSError:
            return 0
        try:
            os.posix_fallocate(fd, 0, size)
        except OSError:
            os.close(fd)
            self._release()
            return 0
        os.close(fd)
        return size

    def _release(self) -> None:
        try:
            self.ballast.unlink()
        except FileNotFoundError:
            pass

    def add_connection(self, topic: str, msgtype: str, typestore: Any) -> Any:
        return self.writer.add_connection(topic, msgtype, typestore=typestore)

    def write(self, conn: Any, t_ns: int, data: bytes) -> bool:
        """Write one message; False when it was not written (not recording, or the write failed)."""
        if not self.recording:
            return False
        try:
            self.writer.write(conn, t_ns, data)
        except OSError as exc:
            name = errno.errorcode.get(exc.errno or 0, "error")
            self.stop(f"a write failed: {name} ({exc.strerror or exc})", name)
            return False
        return True

    def free_bytes(self) -> int:
        """Free bytes on the bag's disk, the ballast's included (it is let go before the close)."""
        return shutil.disk_usage(self.output).free + self.ballast_bytes

    def stop(self, reason: str, errno_name: str | None = None) -> Stopped:
        """Stop recording and close the bag with the ballast's room (once; later calls return the first)."""
        if self.stopped is not None:
            return self.stopped
        self.recording = False
        self._release()
        closed = True
        try:
            self.writer.close()
        except OSError:
            closed = False
            try:
                self.writer.abort()
            except OSError:
                pass
        self.stopped = Stopped(reason, closed, errno_name)
        return self.stopped

    def close(self) -> Stopped:
        """At the end of the run: the bag closed (or how it stopped before)."""
        return self.stop("closed")
