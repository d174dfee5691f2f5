"""Mixin for device drivers streaming through a vendor SDK's pipeline (Orbbec, RealSense)."""

from __future__ import annotations

from typing import Any

from testbench.errors import DriverError


class SdkPipelineDevice:
    """Holds the SDK pipeline that the driver's _open started; stops it in _close.

    `device_name` is how messages name the device ("the T265 is not open").
    """

    device_name: str = "device"
    _pipeline: Any = None

    def _close(self) -> None:
        if self._pipeline is not None:
            try:
                self._pipeline.stop()
            finally:
                self._pipeline = None

    def _running_pipeline(self) -> Any:
        """The started pipeline; DriverError when the device is not open."""
        if self._pipeline is None:
            raise DriverError(f"the {self.device_name} is not open")
        return self._pipeline


__all__ = ["SdkPipelineDevice"]
