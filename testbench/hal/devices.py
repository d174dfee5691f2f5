"""Abstract RGB-D camera and pose sensor drivers (context managers with explicit open/close)."""

from __future__ import annotations

import abc

from gcvln.types import PoseStamped, RgbdFrame
from testbench.lifetime import OpensOnEnter


class _Device(OpensOnEnter):
    kind: str = "abstract"

    def __init__(self) -> None:
        self._opened = False

    def open(self) -> None:
        self._open()
        self._opened = True

    def close(self) -> None:
        if self._opened:
            self._opened = False
            self._close()

    @property
    def is_open(self) -> bool:
        return self._opened

    @abc.abstractmethod
    def _open(self) -> None: ...

    @abc.abstractmethod
    def _close(self) -> None: ...


class RgbdCamera(_Device):
    """An RGB-D camera: RgbdSource.read() -> the newest frame, or None if none arrived."""

    @abc.abstractmethod
    def read(self) -> RgbdFrame | None: ...


class PoseSensor(_Device):
    """A pose sensor: PoseSource.read() -> the newest pose (odom frame), or None when silent."""

    @abc.abstractmethod
    def read(self) -> PoseStamped | None: ...
