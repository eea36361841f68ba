"""Exclusive use of one ROS_DOMAIN_ID on this machine, so that parallel runs never share one."""

from __future__ import annotations

import fcntl
import random
import tempfile
from pathlib import Path

# ROS_DOMAIN_ID values whose DDS ports are valid on every platform (0-101 and 215-232 are the
# portable range; Linux allows up to 232 with the default port mapping).
VALID_DOMAINS = range(0, 233)
RUN_DOMAINS = range(101, 201)  # the pool runs draw from when no id is given


class DomainError(RuntimeError):
    """The wanted domain id is invalid or in use, or none is free."""


class DomainLock:
    """A lock file per id in the temporary folder; released by :meth:`release` (or process exit)."""

    def __init__(self, wanted: int | None, pool: range = RUN_DOMAINS) -> None:
        self.domain_id: int | None = None
        self._file = None
        if wanted is not None and wanted not in VALID_DOMAINS:
            raise DomainError(
                f"ROS_DOMAIN_ID {wanted} is out of range: use {VALID_DOMAINS.start}-{VALID_DOMAINS.stop - 1}"
            )
        candidates = [wanted] if wanted is not None else random.sample(list(pool), len(pool))
        for domain in candidates:
            handle = open(Path(tempfile.gettempdir()) / f"marine-ros-domain-{domain}.lock", "w")
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                handle.close()
                continue
            self.domain_id, self._file = domain, handle
            return
        raise DomainError(
            f"ROS_DOMAIN_ID {wanted} is in use by another run" if wanted is not None else "no free ROS_DOMAIN_ID"
        )

    def release(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> DomainLock:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.release()
