"""Context-manager mixins for things with an explicit close() (and open()): `with` closes them."""

from __future__ import annotations

import abc
from types import TracebackType
from typing import TypeVar

_T = TypeVar("_T", bound="ClosesOnExit")
_O = TypeVar("_O", bound="OpensOnEnter")


class ClosesOnExit(abc.ABC):
    """`with x:` gives x itself (already open) and calls x.close() on leaving, also on errors."""

    @abc.abstractmethod
    def close(self) -> None: ...

    def __enter__(self: _T) -> _T:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


class OpensOnEnter(ClosesOnExit):
    """As ClosesOnExit, and `with x:` calls x.open() first."""

    @abc.abstractmethod
    def open(self) -> None: ...

    def __enter__(self: _O) -> _O:
        self.open()
        return self


__all__ = ["ClosesOnExit", "OpensOnEnter"]
