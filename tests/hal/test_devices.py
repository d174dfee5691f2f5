"""Camera and pose drivers: unit conversions, T265 axes, missing SDKs as one-line errors."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from testbench.errors import MissingDependencyError
from testbench.hal import open_camera, open_pose
from testbench.hal.clock import ManualClock
from testbench.hal.orbbec_camera import color_to_rgb, depth_to_metres
from testbench.hal.realsense_pose import t265_to_body


def test_t265_forward_motion_and_yaw_become_rep103() -> None:
    # moving forward is -z in the T265 frame; a turn to the left is +rotation about its y (up)
    theta = math.radians(30)
    q = (0.0, math.sin(theta / 2), 0.0, math.cos(theta / 2))
    pose, twist = t265_to_body(
        (0.5, 1.2, -2.0), q, velocity=(0.0, 0.0, -0.4), angular_velocity=(0.0, 0.2, 0.0)
    )
    assert (pose.x, pose.y) == pytest.approx((2.0, -0.5))
    assert pose.yaw == pytest.approx(theta)
    # odom-frame velocity (0.4, 0) seen from a body yawed by 30 degrees
    assert (twist.vx, twist.vy) == pytest.approx((0.4 * math.cos(theta), -0.4 * math.sin(theta)))
    assert twist.wz == pytest.approx(0.2)


def test_depth_scale_and_colour_formats() -> None:
    raw = np.array([[0, 1000], [2500, 65535]], dtype=np.uint16)
    depth = depth_to_metres(raw.view(np.uint8), 2, 2, 1.0)
    assert depth.dtype == np.float32
    assert depth.ravel().tolist() == pytest.approx([0.0, 1.0, 2.5, 65.535])
    assert depth_to_metres(raw, 2, 2, 0.1)[0, 1] == pytest.approx(0.1)
    bgr = np.array([[[1, 2, 3]]], dtype=np.uint8)
    assert color_to_rgb(bgr, 1, 1, "OBFormat.BGR").tolist() == [[[3, 2, 1]]]
    assert color_to_rgb(bgr, 1, 1, "OBFormat.RGB").tolist() == [[[1, 2, 3]]]


@pytest.mark.skipif("pyorbbecsdk" in sys.modules, reason="the SDK is installed")
def test_missing_orbbec_sdk_names_the_extra() -> None:
    with pytest.raises(
        MissingDependencyError, match=r"pip install 'gcvln-testbench\[orbbec\]'"
    ) as e:
        open_camera("orbbec", clock=ManualClock())
    assert e.value.exit_code == 2 and "\n" not in str(e.value)


@pytest.mark.skipif(sys.version_info < (3, 11), reason="the T265 SDK may exist here")
def test_realsense_on_new_python_says_why() -> None:
    with pytest.raises(MissingDependencyError, match=r"only for Python <= 3.10"):
        open_pose("realsense", clock=ManualClock())
