"""One JSON POST with an overall deadline (connect, headers and body) and a reply size cap.

httpx's timeouts apply to each socket operation, so a server that sends a byte a second never
trips them. Here a watchdog timer shuts the connection's socket down when the deadline
passes, which wakes a blocked read at once; the body is read in chunks, up to a byte cap.
Name resolution is left to the system resolver and is not covered by the deadline.
"""

from __future__ import annotations

import contextlib
import socket
import threading
import time
from dataclasses import dataclass
from typing import Any

WATCHDOG_THREAD_NAME = "gcvln-http-deadline"


@dataclass(frozen=True)
class HttpReply:
    """The status and the first bytes of the body; complete is False when reading stopped at
    the cap."""

    status: int
    body: bytes
    complete: bool


class RequestFailed(Exception):
    """No reply: the server is unreachable, broke the connection, or missed the deadline."""

    def __init__(self, reason: str, timed_out: bool = False) -> None:
        super().__init__(reason)
        self.timed_out = timed_out


class DeadlineHttpClient:
    """POSTs JSON; each request ends within its budget (seconds) whatever the server does.

    Connections are not kept alive: each request opens its own, so the watchdog always
    knows the socket to shut down. Compressed replies are refused (identity is asked for),
    so the size cap bounds memory too.
    """

    def __init__(
        self,
        headers: dict[str, str],
        auth: tuple[str, str] | None = None,
        trust_env: bool = True,
    ) -> None:
        import httpx  # the caller has checked that the optional dependency is installed

        self._httpx = httpx
        self._client = httpx.Client(
            headers={**headers, "Accept-Encoding": "identity"},
            auth=auth,
            trust_env=trust_env,
            follow_redirects=False,
            limits=httpx.Limits(max_keepalive_connections=0),
        )

    def close(self) -> None:
        self._client.close()

    def post_json(self, url: str, body: Any, budget_s: float, max_bytes: int) -> HttpReply:
        """The reply to POST url, read within budget_s seconds and up to max_bytes bytes.

        RequestFailed (timed_out=True past the budget) when there is no reply."""
        httpx = self._httpx
        deadline = time.monotonic() + budget_s
        too_late = f"no answer within {budget_s:g} s"
        watchdog = _SocketWatchdog()
        timer = threading.Timer(budget_s, watchdog.fire)
        timer.name = WATCHDOG_THREAD_NAME
        timer.daemon = True
        timer.start()
        try:
            with self._client.stream(
                "POST",
                url,
                json=body,
                timeout=httpx.Timeout(budget_s),
                extensions={"trace": watchdog.trace},
            ) as response:
                encoding = response.headers.get("content-encoding", "identity").strip().lower()
                if encoding not in ("", "identity"):
                    raise RequestFailed(
                        f"the server sent a compressed reply ({encoding[:20]});"
                        " an uncompressed one was asked for"
                    )
                chunks: list[bytes] = []
                size = 0
                for chunk in response.iter_raw():
                    if time.monotonic() > deadline:
                        raise RequestFailed(too_late, timed_out=True)
                    room = max_bytes - size
                    if len(chunk) > room:
                        chunks.append(chunk[:room])
                        return HttpReply(response.status_code, b"".join(chunks), complete=False)
                    chunks.append(chunk)
                    size += len(chunk)
                return HttpReply(response.status_code, b"".join(chunks), complete=True)
        except httpx.TimeoutException:
            raise RequestFailed(too_late, timed_out=True) from None
        except (httpx.HTTPError, httpx.InvalidURL, httpx.StreamError) as exc:
            if watchdog.fired:
                raise RequestFailed(too_late, timed_out=True) from None
            raise RequestFailed(f"{type(exc).__name__}: {exc}") from None
        finally:
            timer.cancel()
            timer.join()
            watchdog.release()


class _SocketWatchdog:
    """Holds a duplicate of the request's socket (taken when it connects) to shut it down."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._sockets: list[socket.socket] = []
        self.fired = False

    def trace(self, event: str, info: dict[str, Any]) -> None:
        """httpcore's trace hook: called on the requesting thread at each step."""
        if not event.endswith("connect_tcp.complete"):
            return
        get_extra_info = getattr(info.get("return_value"), "get_extra_info", None)
        sock = get_extra_info("socket") if get_extra_info is not None else None
        if not isinstance(sock, socket.socket):
            return
        # a duplicate, because TLS detaches the original object; shutdown acts on the
        # connection itself, shared by both
        duplicate = sock.dup()
        with self._lock:
            self._sockets.append(duplicate)
            if self.fired:
                _shut_down(duplicate)

    def fire(self) -> None:
        """Deadline passed: end the connection, so any blocked read returns now."""
        with self._lock:
            self.fired = True
            for sock in self._sockets:
                _shut_down(sock)

    def release(self) -> None:
        with self._lock:
            for sock in self._sockets:
                sock.close()
            self._sockets.clear()


def _shut_down(sock: socket.socket) -> None:
    with contextlib.suppress(OSError):  # already closed by the other side
        sock.shutdown(socket.SHUT_RDWR)
