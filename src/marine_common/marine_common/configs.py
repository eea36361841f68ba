"""Core configurations as frozen dataclasses, to and from plain parameter mappings.

Each core keeps its parameters and their defaults in one dataclass (vectors
as tuples); nodes and scripts hold them as ROS parameters (vectors as lists).
"""

from __future__ import annotations

from dataclasses import asdict, fields
from typing import Any, TypeVar

C = TypeVar("C")

PAPER_STEP_S = 0.01  # s, the fixed step of the plant and the allocator (one /tau per step)


def from_mapping(cls: type[C], values: dict[str, Any]) -> C:
    """The config of a parameter mapping (unknown keys ignored, missing ones defaulted)."""
    names = {f.name for f in fields(cls)}
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items() if k in names})


def as_parameters(config: Any) -> dict[str, Any]:
    """Plain values of a config (lists for vectors), as ROS parameters take them."""
    return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(config).items()}
