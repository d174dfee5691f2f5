"""Reading a run.mcap from Python: every message of the chosen topics, decoded.

    from testbench.recording import read_messages
    for topic, log_time_ns, msg in read_messages("runs/hall-.../run.mcap", ["/robot/pose"]):
        print(topic, log_time_ns / 1e9, msg.pose.position.x)

Foxglove (protobuf) topics decode into protobuf messages through mcap-protobuf-support, JSON
topics (/eval/*, /base/frames, /cmd_vel) into dicts, anything else stays bytes. Log times are
simulated nanoseconds since the episode start.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from testbench.errors import BadInputError

MCAP_MAGIC = b"\x89MCAP0\r\n"


def check_mcap_file(path: Path) -> None:
    """BadInputError unless path is an existing MCAP file (checked by its magic bytes)."""
    if not path.exists():
        raise BadInputError(f"{path}: no such file")
    if not path.is_file():
        raise BadInputError(f"{path}: not a file")
    with path.open("rb") as handle:
        if handle.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            raise BadInputError(f"{path}: not an MCAP file")


def read_messages(
    path: Path | str, topics: Iterable[str] | str | None = None
) -> Iterator[tuple[str, int, Any]]:
    """(topic, log_time_ns, decoded message) for every message on `topics` (all when None), in
    log-time order. Raises BadInputError for a missing file or one that is not MCAP."""
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    path = Path(path)
    check_mcap_file(path)
    wanted = [topics] if isinstance(topics, str) else (None if topics is None else list(topics))
    protobuf = DecoderFactory()
    decoders: dict[int, Callable[[bytes], Any]] = {}
    with path.open("rb") as handle:
        reader = make_reader(handle)
        for schema, channel, message in reader.iter_messages(topics=wanted, log_time_order=True):
            decode = decoders.get(channel.id)
            if decode is None:
                if channel.message_encoding == "json":
                    decode = json.loads
                else:
                    decode = protobuf.decoder_for(channel.message_encoding, schema) or bytes
                decoders[channel.id] = decode
            yield channel.topic, message.log_time, decode(message.data)


__all__ = ["check_mcap_file", "read_messages"]
