"""Hardware abstraction layer: one driver interface per device role, backends chosen by name.

`open_base(kind, **options)` returns a base driver (a VelocitySink with state() and close());
`open_camera` and `open_pose` do the same for RGB-D cameras and pose sensors. Backends are
imported only when chosen, so a missing optional extra costs nothing until used.
"""

from testbench.hal.registry import BACKENDS, open_base, open_camera, open_pose

__all__ = ["BACKENDS", "open_base", "open_camera", "open_pose"]
