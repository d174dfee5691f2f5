"""Hardware abstraction layer: one driver interface per device role, backends chosen by name.

`open_base(kind, **options)` returns a base driver (a VelocitySink with state() and close());
backends are imported only when chosen, so a missing optional extra costs nothing until used.
"""

from testbench.hal.registry import open_base

__all__ = ["open_base"]
