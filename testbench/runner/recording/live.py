"""Live view: an episode's recording channels served over the Foxglove WebSocket protocol.

The server shares the recorder's foxglove.Context, so it streams exactly the topics and schemas
run.mcap holds, as they are logged; it advertises the Time capability and broadcasts simulated
time, which Foxglove shows as the clock. Bound to 127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import logging
import socket
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from testbench.errors import BadInputError

log = logging.getLogger(__name__)

DEFAULT_LIVE_HOST = "127.0.0.1"
DEFAULT_LIVE_PORT = 8765


@dataclass(frozen=True)
class LiveConfig:
    """Where to serve the live view; announce(url) is called once the server listens."""

    host: str = DEFAULT_LIVE_HOST
    port: int = DEFAULT_LIVE_PORT
    announce: Callable[[str], None] | None = None


def check_port_free(host: str, port: int) -> None:
    """BadInputError when host:port cannot be listened on (in use, or not an address here)."""
    if not 0 <= port <= 65535:
        raise BadInputError(f"--live-port {port}: not a TCP port (0..65535)")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except OSError as exc:
        raise BadInputError(
            f"--live-host {host!r}: not an address of this machine ({exc})"
        ) from exc
    family, kind, proto, _, address = infos[0]
    probe = socket.socket(family, kind, proto)
    try:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the server binds
        probe.bind(address)
    except OSError as exc:
        raise BadInputError(f"cannot serve the live view on {host}:{port}: {exc.strerror}") from exc
    finally:
        probe.close()


class LiveServer:
    """A Foxglove WebSocket server on `context` (the recorder's); stop() ends it."""

    def __init__(self, context: Any, options: LiveConfig, name: str = "testbench") -> None:
        import foxglove
        from foxglove.websocket import Capability

        check_port_free(options.host, options.port)
        try:
            self._server = foxglove.start_server(
                name=name,
                host=options.host,
                port=options.port,
                capabilities=[Capability.Time],
                context=context,
            )
        except RuntimeError as exc:  # the port was taken between the check and the bind
            raise BadInputError(
                f"cannot serve the live view on {options.host}:{options.port}: {exc}"
            ) from exc
        self.url = f"ws://{options.host}:{self._server.port}"
        log.info("live view on %s", self.url)
        if options.announce is not None:
            options.announce(self.url)
        self._stopped = False

    @property
    def port(self) -> int:
        return int(self._server.port)

    def broadcast_time(self, log_time_ns: int) -> None:
        """Tell clients the current simulated time (nanoseconds since the episode start)."""
        if not self._stopped:
            self._server.broadcast_time(int(log_time_ns))

    def stop(self) -> None:
        """Close the server and its connections. Idempotent."""
        if not self._stopped:
            self._stopped = True
            self._server.stop()


__all__ = ["DEFAULT_LIVE_HOST", "DEFAULT_LIVE_PORT", "LiveConfig", "LiveServer", "check_port_free"]
