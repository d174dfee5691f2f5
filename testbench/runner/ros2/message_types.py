"""ROS 2 message types for bag export: a rosbags type store per distro, with can_msgs added, and
a builder that gives every field a message does not set its ROS default (zero, empty)."""

from __future__ import annotations

from typing import Any

import numpy as np

from testbench.errors import BadInputError

DEFAULT_DISTRO = "jazzy"
DISTROS = ("humble", "jazzy")

# can_msgs/msg/Frame (ros2_canopen, ros2_socketcan): not in the stock type stores.
CAN_FRAME_TYPE = "can_msgs/msg/Frame"
CAN_FRAME_MSG = """\
std_msgs/Header header
uint32 id
bool is_rtr
bool is_extended
bool is_error
uint8 dlc
uint8[8] data
"""

_NUMPY_DTYPES = {
    "bool": np.bool_,
    "byte": np.uint8,
    "octet": np.uint8,
    "char": np.uint8,
    "int8": np.int8,
    "uint8": np.uint8,
    "int16": np.int16,
    "uint16": np.uint16,
    "int32": np.int32,
    "uint32": np.uint32,
    "int64": np.int64,
    "uint64": np.uint64,
    "float32": np.float32,
    "float64": np.float64,
}


def typestore(distro: str = DEFAULT_DISTRO) -> Any:
    """The message definitions of a ROS 2 distro (humble or jazzy) plus can_msgs/msg/Frame."""
    from rosbags.typesys import Stores, get_types_from_msg
    from rosbags.typesys import get_typestore as _get

    stores = {"humble": Stores.ROS2_HUMBLE, "jazzy": Stores.ROS2_JAZZY}
    if distro not in stores:
        raise BadInputError(f"unknown ROS 2 distro {distro!r} (one of {', '.join(DISTROS)})")
    store = _get(stores[distro])
    store.register(get_types_from_msg(CAN_FRAME_MSG, CAN_FRAME_TYPE))
    return store


class MessageBuilder:
    """build(typename, **fields): a message of the store's type; unset fields take ROS defaults
    (0, False, "", empty sequences, zero-filled fixed arrays, default sub-messages)."""

    def __init__(self, store: Any) -> None:
        self.store = store

    def __call__(self, typename: str, **fields: Any) -> Any:
        _, fielddefs = self.store.fielddefs[typename]
        names = {name for name, _ in fielddefs}
        unknown = set(fields) - names
        if unknown:
            raise TypeError(f"{typename} has no field {', '.join(sorted(unknown))}")
        values = {
            name: fields[name] if name in fields else self._default(desc)
            for name, desc in fielddefs
        }
        return self.store.types[typename](**values)

    def _default(self, desc: tuple[Any, Any]) -> Any:
        kind, detail = desc
        kind = int(kind)
        if kind == 1:  # BASE: (type, string bound)
            return _base_default(detail[0])
        if kind == 2:  # NAME: a sub-message
            return self(detail)
        (item_kind, item_detail), length = detail
        if int(item_kind) == 1 and item_detail[0] in _NUMPY_DTYPES:
            size = length if kind == 3 else 0  # 3 ARRAY (fixed length), 4 SEQUENCE
            return np.zeros(size, dtype=_NUMPY_DTYPES[item_detail[0]])
        if kind == 3:
            return [self._default((item_kind, item_detail)) for _ in range(length)]
        return []


def _base_default(type_name: str) -> Any:
    if type_name in ("string", "wstring"):
        return ""
    if type_name == "bool":
        return False
    if type_name.startswith("float"):
        return 0.0
    return 0


__all__ = [
    "CAN_FRAME_MSG",
    "CAN_FRAME_TYPE",
    "DEFAULT_DISTRO",
    "DISTROS",
    "MessageBuilder",
    "typestore",
]
