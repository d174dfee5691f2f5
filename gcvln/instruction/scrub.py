"""Removing secrets (API keys, URL credentials, Authorization values) from text shown to users.

Every message the LLM decomposer raises or logs passes through Scrubber.scrub(); it runs in
time linear in the text (plain substring replacement, regexes with bounded repetition only).
The HTTP libraries' own log records (httpcore logs response headers at debug level, which a
server can fill with an echo of the key) are scrubbed by a logging filter.
"""

from __future__ import annotations

import base64
import logging
import re
import weakref
from collections.abc import Iterable
from urllib.parse import unquote

MASK = "***"

# Header-like echoes: `Authorization: Bearer x`, `"api_key": "x"`, `X-Api-Key=x`, ...
_LABELLED_SECRET = re.compile(
    r"(?i)((?:proxy-)?authorization|x-api-key|api[-_ ]?key|access[-_]token|password)"
    r"([\"']?\s{0,4}[:=]\s{0,4}[\"']?)"
    r"[^\"'\r\n,;}&]{1,400}"
)
# HTTP auth schemes followed by a credential, wherever they appear.
_SCHEME_TOKEN = re.compile(r"\b(Bearer|Basic|bearer)(\s{1,4})[A-Za-z0-9._~+/=-]{8,400}")
# user:password@ (or token@) in any URL.
_URL_USERINFO = re.compile(r"(?i)\b([a-z][a-z0-9+.-]{0,15}://)[^/\s@?#\"']{1,256}@")


class Scrubber:
    """Masks the given secrets, and anything that looks like a credential, in a text."""

    def __init__(self, secrets: Iterable[str] = ()) -> None:
        unique = {s for s in secrets if s}
        # longest first, so a secret that contains another is masked whole
        self._secrets = sorted(unique, key=len, reverse=True)

    def scrub(self, text: object, max_chars: int | None = None) -> str:
        """str(text) with secrets masked, then cut to max_chars (with "...") when given."""
        out = str(text)
        for secret in self._secrets:
            out = out.replace(secret, MASK)
        if max_chars is not None and len(out) > 4 * max_chars:
            out = out[: 4 * max_chars]  # the patterns below then only see a bounded window
        out = _LABELLED_SECRET.sub(lambda m: f"{m.group(1)}{m.group(2)}{MASK}", out)
        out = _SCHEME_TOKEN.sub(lambda m: f"{m.group(1)}{m.group(2)}{MASK}", out)
        out = _URL_USERINFO.sub(lambda m: f"{m.group(1)}{MASK}@", out)
        if max_chars is not None and len(out) > max_chars:
            out = out[:max_chars] + "..."
        return out

    def contains_secret(self, text: str) -> bool:
        """True when text holds one of the given secrets verbatim."""
        return any(secret in text for secret in self._secrets)


# the loggers of httpx and httpcore (a filter on a parent logger does not see its children)
HTTP_LIBRARY_LOGGERS = (
    "httpx",
    "httpcore.connection",
    "httpcore.http11",
    "httpcore.http2",
    "httpcore.proxy",
    "httpcore.socks",
)
_ACTIVE_SCRUBBERS: weakref.WeakSet[Scrubber] = weakref.WeakSet()


class _ScrubbingFilter(logging.Filter):
    """Rewrites each record's message with every live scrubber applied."""

    def filter(self, record: logging.LogRecord) -> bool:
        scrubbers = list(_ACTIVE_SCRUBBERS)
        if scrubbers:
            try:
                message = record.getMessage()
            except (TypeError, ValueError):  # a malformed record: show its template only
                message = str(record.msg)
            for scrubber in scrubbers:
                message = scrubber.scrub(message)
            record.msg, record.args = message, ()
        return True


_LOG_FILTER = _ScrubbingFilter()


def scrub_library_logs(scrubber: Scrubber) -> None:
    """Apply scrubber to the HTTP libraries' log records for as long as it is alive."""
    _ACTIVE_SCRUBBERS.add(scrubber)
    for name in HTTP_LIBRARY_LOGGERS:
        logging.getLogger(name).addFilter(_LOG_FILTER)  # adding twice is a no-op


def _url_userinfo(url: str) -> tuple[str, int, int]:
    """(user:password as written, its start, its end) in url; ("", -1, -1) when there is none.

    A plain scan rather than urllib, which raises on malformed URLs."""
    scheme_end = url.find("://")
    if scheme_end < 0:
        return "", -1, -1
    start = scheme_end + 3
    end = len(url)
    for stop in "/?#":
        found = url.find(stop, start)
        if 0 <= found < end:
            end = found
    at = url.rfind("@", start, end)
    if at < 0:
        return "", -1, -1
    return url[start:at], start, at


def split_url_credentials(url: str) -> tuple[str, str, str]:
    """(url without user:password@, user, password); user and password percent-decoded."""
    userinfo, start, at = _url_userinfo(url)
    if start < 0:
        return url, "", ""
    user, _, password = userinfo.partition(":")
    return url[:start] + url[at + 1 :], unquote(user), unquote(password)


def credential_forms(api_key: str, url: str) -> list[str]:
    """Every spelling of the credentials that may come back in an echo: the key, the URL's
    password as written and decoded, and the Basic header value. The user name counts only
    when it is the whole credential (`https://TOKEN@host`), so a name like "u" does not mask
    every "u" in a message."""
    forms = [api_key]
    userinfo, start, _ = _url_userinfo(url)
    if start >= 0:
        raw_user, _, raw_password = userinfo.partition(":")
        user, password = unquote(raw_user), unquote(raw_password)
        basic = base64.b64encode(f"{user}:{password}".encode()).decode("ascii")
        forms += [userinfo, raw_password, password, f"{user}:{password}", basic]
        if not password:
            forms += [raw_user, user]
    return [f for f in forms if f and f != ":"]
