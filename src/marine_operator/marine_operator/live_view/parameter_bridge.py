"""The graph nodes' ROS parameters as Foxglove parameters, named as foxglove_bridge names them.

A ROS parameter ``k_c`` of node ``ship_controller`` is ``/ship_controller.k_c``
to a Foxglove client. A value set from a client is turned into the node's
own type for that parameter (a JSON 15 for a double stays a double, for an
integer an integer), so that the node's checks, not the transport, decide.
"""

from __future__ import annotations

from typing import Any

from foxglove.websocket import Parameter, ParameterValue
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.msg import ParameterValue as RosValue

ARRAYS = {
    ParameterType.PARAMETER_BOOL_ARRAY: ("bool_array_value", bool),
    ParameterType.PARAMETER_INTEGER_ARRAY: ("integer_array_value", int),
    ParameterType.PARAMETER_DOUBLE_ARRAY: ("double_array_value", float),
    ParameterType.PARAMETER_STRING_ARRAY: ("string_array_value", str),
}
SCALARS = {
    ParameterType.PARAMETER_BOOL: ("bool_value", bool),
    ParameterType.PARAMETER_INTEGER: ("integer_value", int),
    ParameterType.PARAMETER_DOUBLE: ("double_value", float),
    ParameterType.PARAMETER_STRING: ("string_value", str),
}


def foxglove_name(node: str, name: str) -> str:
    return f"/{node}.{name}"


def split_name(full: str) -> tuple[str, str]:
    """'/node.param' -> (node, param); ValueError for another shape."""
    node, dot, name = full.removeprefix("/").partition(".")
    if not (full.startswith("/") and dot and node and name):
        raise ValueError(f"parameter {full!r}: expected '/node.name'")
    return node, name


def _fox(value: Any) -> ParameterValue:
    if isinstance(value, bool):
        return ParameterValue.Bool(value)
    if isinstance(value, int):
        return ParameterValue.Integer(value)
    if isinstance(value, float):
        return ParameterValue.Float64(value)
    return ParameterValue.String(str(value))


def to_foxglove(full: str, value: RosValue) -> Parameter | None:
    """A ROS value as a Foxglove parameter (None for a type not carried: byte arrays, unset)."""
    if value.type in SCALARS:
        return Parameter(full, value=_fox(getattr(value, SCALARS[value.type][0])))
    if value.type in ARRAYS:
        items = list(getattr(value, ARRAYS[value.type][0]))
        return Parameter(full, value=ParameterValue.Array([_fox(v) for v in items]))
    return None


def to_ros(parameter: Parameter, ros_type: int) -> RosValue:
    """A client's parameter value in the node's ``ros_type``; ValueError when it cannot be."""
    plain = parameter.get_value()
    out = RosValue(type=ros_type)
    try:
        if ros_type in SCALARS:
            field, kind = SCALARS[ros_type]
            if isinstance(plain, list) or (kind is int and isinstance(plain, float) and not plain.is_integer()):
                raise ValueError
            setattr(out, field, kind(plain))
        elif ros_type in ARRAYS:
            field, kind = ARRAYS[ros_type]
            if not isinstance(plain, list):
                raise ValueError
            setattr(out, field, [kind(v) for v in plain])
        else:
            raise ValueError
    except (TypeError, ValueError):
        raise ValueError(f"value {plain!r} does not fit the parameter's type") from None
    return out
