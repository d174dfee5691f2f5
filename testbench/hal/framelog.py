"""A log of raw bus frames (timestamp, direction, id, data) for recordings and tests."""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from typing import IO


@dataclass(frozen=True)
class FrameRecord:
    """One frame: stamp_s on the Clock port, direction 'tx' or 'rx' seen from the log's owner,
    29-bit id, payload as lower-case hex."""

    stamp_s: float
    direction: str
    id: int
    data: str

    def to_json(self) -> str:
        return json.dumps(asdict(self), separators=(",", ":"))

    @property
    def func(self) -> int:
        return self.id & 0xFF

    @property
    def payload(self) -> bytes:
        return bytes.fromhex(self.data)


class FrameLog:
    """Frames in order; bounded by `max_records` (oldest dropped); optionally mirrored as JSONL."""

    def __init__(self, max_records: int | None = 200_000, sink: IO[str] | None = None) -> None:
        self._records: deque[FrameRecord] = deque(maxlen=max_records)
        self._sink = sink

    def add(self, stamp_s: float, direction: str, arbitration_id: int, payload: bytes) -> None:
        record = FrameRecord(stamp_s, direction, arbitration_id, payload.hex())
        self._records.append(record)
        if self._sink is not None:
            self._sink.write(record.to_json() + "\n")
            self._sink.flush()

    def __iter__(self) -> Iterator[FrameRecord]:
        return iter(list(self._records))

    def __len__(self) -> int:
        return len(self._records)

    def drain(self) -> list[FrameRecord]:
        """Return and forget the records so far (for a recorder that writes them out)."""
        out = list(self._records)
        self._records.clear()
        return out


def read_jsonl(path: str) -> list[FrameRecord]:
    """Records written by a FrameLog sink."""
    out = []
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            if line.strip():
                out.append(FrameRecord(**json.loads(line)))
    return out
