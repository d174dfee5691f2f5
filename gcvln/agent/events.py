"""The events an agent reports to its runner (recorded on /agent/events), for every agent alike.

An event is a dict {t_s, kind, message, fields, level}: t_s in the agent's own (simulated)
seconds, level one of debug | info | warning | error.
"""

from __future__ import annotations

import logging
from typing import Any

log = logging.getLogger(__name__)


class EventLog:
    """Collects an agent's events until the runner drains them; `now_s` stamps new ones.
    `history` keeps every event, drained or not (the runner reads why a run ended from it)."""

    def __init__(self) -> None:
        self.now_s = 0.0
        self._events: list[dict[str, Any]] = []
        self.history: list[dict[str, Any]] = []

    def emit(self, kind: str, message: str, level: str = "info", **fields: Any) -> None:
        event = {
            "t_s": self.now_s,
            "kind": kind,
            "message": message,
            "fields": fields,
            "level": level,
        }
        self._events.append(event)
        self.history.append(event)
        log.debug("%.2f s %s: %s", self.now_s, kind, message)

    def drain(self) -> list[dict[str, Any]]:
        """The events since the last call, oldest first."""
        out, self._events = self._events, []
        return out
