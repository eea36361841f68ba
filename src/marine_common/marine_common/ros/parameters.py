"""Declared, validated ROS parameters.

Each node lists its parameters as :class:`ParamSpec` entries. Values are
checked at start-up (an invalid parameter file stops the node with a reason)
and on every run-time update (an invalid update is refused with a reason and
the old value stays). Numeric parameters accept integers and floats alike
(YAML ``15`` and ``15.0``), so the declared type is checked here rather than
by rclpy's strict typing.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from marine_common.configs import as_parameters, described_fields, from_mapping


class ConfigurationError(ValueError):
    """The node's parameters are invalid; the message lists every reason."""


Check = Callable[[Any], Any]  # returns the normalized value or raises ValueError


@dataclass(frozen=True)
class ParamSpec:
    name: str
    default: Any
    description: str
    check: Check
    read_only: bool = False


def spec_maker(config: type) -> Callable[..., ParamSpec]:
    """``spec(name, check, read_only=False)``: the ParamSpec of a field of ``config``, its default and
    its description read from the config class (``marine_common.configs.param``), written there once."""
    described = described_fields(config)
    defaults = as_parameters(config())

    def spec(name: str, check: Check, read_only: bool = False) -> ParamSpec:
        return ParamSpec(name, defaults[name], described[name].metadata["description"], check, read_only)

    return spec


# --- checks -------------------------------------------------------------------


def _number(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"expected a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"must be finite, got {value}")
    return value


def real(minimum: float | None = None, maximum: float | None = None, *, strict_min: bool = False) -> Check:
    """A finite number, optionally bounded (``strict_min``: value > minimum)."""

    def check(value: Any) -> float:
        value = _number(value)
        if minimum is not None and (value <= minimum if strict_min else value < minimum):
            raise ValueError(f"must be {'>' if strict_min else '>='} {minimum}, got {value}")
        if maximum is not None and value > maximum:
            raise ValueError(f"must be <= {maximum}, got {value}")
        return value

    return check


def positive() -> Check:
    return real(0.0, strict_min=True)


def non_negative() -> Check:
    return real(0.0)


def integer(minimum: int | None = None, maximum: int | None = None) -> Check:
    def check(value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"expected an integer, got {value!r}")
        if minimum is not None and value < minimum:
            raise ValueError(f"must be >= {minimum}, got {value}")
        if maximum is not None and value > maximum:
            raise ValueError(f"must be <= {maximum}, got {value}")
        return value

    return check


def vector(length: int | None, element: Check | None = None) -> Check:
    """A list of ``length`` finite numbers (any length if None), each passing ``element``."""
    element = element or real()

    def check(value: Any) -> list[float]:
        if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
            raise ValueError(f"expected a list of numbers, got {value!r}")
        if length is not None and len(value) != length:
            raise ValueError(f"expected {length} values, got {len(value)}")
        if length is None and len(value) == 0:
            raise ValueError("expected a non-empty list")
        out = []
        for i, item in enumerate(value):
            try:
                out.append(element(item))
            except ValueError as exc:
                raise ValueError(f"element {i}: {exc}") from None
        return out

    return check


def one_of(*choices: str) -> Check:
    def check(value: Any) -> str:
        if value not in choices:
            raise ValueError(f"must be one of {', '.join(choices)}; got {value!r}")
        return value

    return check


def boolean() -> Check:
    def check(value: Any) -> bool:
        if not isinstance(value, bool):
            raise ValueError(f"expected true or false, got {value!r}")
        return value

    return check


def text() -> Check:
    def check(value: Any) -> str:
        if not isinstance(value, str):
            raise ValueError(f"expected a string, got {value!r}")
        return value

    return check


# --- declaring and updating --------------------------------------------------

EXECUTOR_SPEC = ParamSpec(
    "executor",
    "events",
    "Executor of the node's own process: events (rclpy EventsExecutor) or single_threaded; "
    "a composed graph has one executor for all its nodes, chosen by the container",
    one_of("events", "single_threaded"),
    read_only=True,
)


class ParameterSet:
    """The validated parameters of one node, and the node's config made from them (``config_class``).

    ``on_change(config)`` is called with the config of an accepted update (the
    values with the update, turned into ``config_class`` here, the one place a
    node's parameters become its config); it may refuse the update by raising
    ValueError with a reason.
    """

    def __init__(self, node: Node, specs: Sequence[ParamSpec], config_class: type | None = None) -> None:
        self._node = node
        self._specs = {s.name: s for s in (*specs, EXECUTOR_SPEC)}
        self._config_class = config_class
        self.values: dict[str, Any] = {}
        self.on_change: Callable[[Any], None] | None = None
        errors = []
        for spec in self._specs.values():
            descriptor = ParameterDescriptor(
                description=spec.description, read_only=spec.read_only, dynamic_typing=True
            )
            raw = node.declare_parameter(spec.name, spec.default, descriptor).value
            try:
                self.values[spec.name] = spec.check(raw)
            except ValueError as exc:
                errors.append(f"{spec.name}: {exc}")
        if errors:
            raise ConfigurationError("invalid parameters: " + "; ".join(errors))
        self.config = self._config_of(self.values)
        node.add_on_set_parameters_callback(self._on_set)

    def _config_of(self, values: dict[str, Any]) -> Any:
        return None if self._config_class is None else from_mapping(self._config_class, values)

    def __getitem__(self, name: str) -> Any:
        return self.values[name]

    def _on_set(self, params: list[Parameter]) -> SetParametersResult:
        changes: dict[str, Any] = {}
        for param in params:
            spec = self._specs.get(param.name)
            if spec is None:
                if param.name == "use_sim_time":
                    continue
                return self._refuse(f"unknown parameter '{param.name}'")
            if spec.read_only:
                return self._refuse(f"'{param.name}' is read-only")
            try:
                changes[param.name] = spec.check(param.value)
            except ValueError as exc:
                return self._refuse(f"{param.name}: {exc}")
        if not changes:
            return SetParametersResult(successful=True)
        candidate = {**self.values, **changes}
        config = self._config_of(candidate)
        if self.on_change is not None:
            try:
                self.on_change(config)
            except ValueError as exc:
                return self._refuse(str(exc))
        self.values, self.config = candidate, config
        self._node.get_logger().info("parameters updated: " + ", ".join(f"{k}={_brief(v)}" for k, v in changes.items()))
        return SetParametersResult(successful=True)

    def _refuse(self, reason: str) -> SetParametersResult:
        self._node.get_logger().warning(f"parameter update rejected: {reason}")
        return SetParametersResult(successful=False, reason=reason)


def _brief(value: Any) -> str:
    text_value = repr(value)
    return text_value if len(text_value) <= 60 else text_value[:57] + "..."
