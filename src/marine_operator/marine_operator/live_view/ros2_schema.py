"""The ``ros2msg`` schema of a message type, from the installed interface definitions.

Foxglove (and any MCAP ROS 2 reader) decodes CDR by this text: the type's
own ``.msg`` file, then each type it uses, once, after a line of 80 ``=``
and ``MSG: pkg/msg/Type`` (the layout rosbag2 writes into MCAP schemas).
The files are read from the packages' share directories (the ament index),
parsed for their field types by rosbags' ``.msg`` parser.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from pathlib import Path

from rosbags.typesys import get_types_from_msg
from rosbags.typesys.base import Nodetype

SEPARATOR = "=" * 80


def _share_dir(package: str) -> Path:
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory(package))


def definition_path(type_name: str, share_dir: Callable[[str], Path] = _share_dir) -> Path:
    """share/<pkg>/msg/<Type>.msg of 'pkg/msg/Type'."""
    package, kind, name = type_name.split("/")
    return share_dir(package) / kind / f"{name}.msg"


def _used_types(type_name: str, text: str) -> list[str]:
    """The message types the fields of ``text`` use, in field order (arrays and sequences included)."""
    _, fields = get_types_from_msg(text, type_name)[type_name]
    used = []
    for _, (kind, detail) in fields:
        while kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):  # (element, size)
            kind, detail = detail[0]
        if kind == Nodetype.NAME:
            used.append(detail)
    return used


@cache
def ros2msg_schema(type_name: str) -> str:
    """The ros2msg schema text of 'pkg/msg/Type' (raises FileNotFoundError for a type not installed)."""
    texts: list[str] = []
    seen = {type_name}
    pending = [type_name]
    while pending:
        name = pending.pop(0)
        text = definition_path(name).read_text(encoding="utf-8")
        texts.append(text.rstrip("\n") if name == type_name else f"{SEPARATOR}\nMSG: {name}\n{text.rstrip()}")
        for used in _used_types(name, text):
            if used not in seen:
                seen.add(used)
                pending.append(used)
    return "\n".join(texts) + "\n"
