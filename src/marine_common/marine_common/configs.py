"""Core configurations as frozen dataclasses, to and from plain parameter mappings.

Each core keeps its parameters and their defaults in one dataclass (vectors
as tuples); nodes and scripts hold them as ROS parameters (vectors as lists).
Each field is a :func:`param`: its default and its description, written there
once. The node's parameter specs read both, and its YAML file is written
from them (:func:`parameter_yaml`).
"""

from __future__ import annotations

import json
import textwrap
from dataclasses import Field, asdict, field, fields, is_dataclass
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


def param(default: Any, description: str, part: str = "") -> Any:
    """A config field: its default and its description as a parameter (the one place it is written);
    ``part``: the part of the core it configures, which a change of it rebuilds (``fields_of_part``)."""
    if not description:
        raise ValueError("a parameter needs a description")
    return field(default=default, metadata={"description": description, "part": part})


def fields_of_part(cls: type, part: str) -> tuple[str, ...]:
    """The names of the fields of ``cls`` that configure ``part``, in their order."""
    return tuple(f.name for f in fields(cls) if f.metadata.get("part") == part)


def changed_fields(old: Any, new: Any) -> set[str]:
    """The names of the fields whose values differ between two configs of one class."""
    return {f.name for f in fields(new) if getattr(old, f.name) != getattr(new, f.name)}


def described_fields(cls: type) -> dict[str, Field]:
    """The fields of a config class by name; ValueError for one without a description (not a param)."""
    out = {f.name: f for f in fields(cls)}
    missing = [name for name, f in out.items() if "description" not in f.metadata]
    if missing:
        raise ValueError(f"{cls.__name__}: no description for {', '.join(missing)} (write them with param())")
    return out


# The generated YAML files: descriptions as comments wrapped to this width (columns).
YAML_WIDTH = 100


def _yaml_value(value: Any) -> str:
    """One parameter value in YAML flow style, as rcl and PyYAML read it back."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = repr(value)
        mantissa, e, exponent = text.partition("e")
        # "1e-09" is a string to YAML 1.1 readers: a float needs a point in its mantissa.
        return f"{mantissa}.0e{exponent}" if e and "." not in mantissa else text
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    if isinstance(value, int | str):
        return json.dumps(value)
    raise TypeError(f"no YAML form for {type(value).__name__} {value!r}")


def parameter_yaml(config: type, writer: str) -> str:
    """The parameter file of a node whose config class is ``config``: each parameter with its default,
    its description above it as a comment; ``writer`` names what writes it (the files are generated)."""
    title = (config.__doc__ or config.__name__).strip().splitlines()[0]
    lines = [f"# {title}", f"# Written by {writer} from {config.__module__}.{config.__name__}: edit it there."]
    lines += ["/**:", "  ros__parameters:"]
    described = described_fields(config)
    inherited = {f.name for base in config.__mro__[1:] if is_dataclass(base) for f in fields(base)}
    values = as_parameters(config())
    for name in sorted(values, key=lambda n: n in inherited):  # its own first, a base's (stable) after
        value = values[name]
        comment = textwrap.wrap(described[name].metadata["description"], YAML_WIDTH - 6)
        lines += [f"    # {line}" for line in comment]
        lines.append(f"    {name}: {_yaml_value(value)}")
    return "\n".join(lines) + "\n"
