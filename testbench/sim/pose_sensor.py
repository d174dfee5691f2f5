"""The virtual T265: base_link pose in a drifting odom frame, sampled every physics step.

Frames (REP-105): odom is the start pose of base_link (x forward at start, y left, z up); the
sensor reports base_link in odom, already converted from the T265's own axes and mount.

Drift model: the position error e (m, odom frame) is a random walk with independent Gaussian
increments driven by the distance travelled. With k the drift rate (drift_per_m plus any
odometry_drift fault's per_m) and B = integral of k ds the "drift budget" (B = k D after D
metres at a constant k), each step adds N(0, (2/pi) ((B + dB)^2 - B^2)) to each axis. The
per-axis variance after D metres is then (2/pi) (k D)^2, and the norm of a 2-D isotropic
Gaussian with that variance has expectation sqrt(pi/2) sqrt(2/pi) k D = k D: the mean
position error after D metres equals drift_per_m x D exactly, while the walk keeps
independent increments. Yaw drifts the same way with B_yaw = yaw_drift_ratio x B (rad) and
1-D variance (pi/2) B_yaw^2, so E|yaw error| = yaw_drift_ratio x k x D. The errors are added
to the true odom pose (position error does not follow from yaw error: a simplification).
Tracking confidence is 3 (high) except during drops (Poisson, confidence_drop_rate_hz) to 1.
"""

from __future__ import annotations

import math

from gcvln.types import Pose2D, PoseStamped, Twist, wrap_angle
from testbench.robot_model import PoseSensorModel
from testbench.scenario.models import PoseConfig
from testbench.sim.faults import FaultSchedule

CONFIDENCE_HIGH = 3
CONFIDENCE_LOW = 1
NORMAL_BLOCK = 3 * 256


class SimPoseSensor:
    """Integrates the drift every physics step; `read()` is the PoseSource port."""

    def __init__(
        self,
        model: PoseSensorModel,
        config: PoseConfig,
        start: Pose2D,
        faults: FaultSchedule,
    ) -> None:
        self.model = model
        self.config = config
        self.start = start  # the odom frame's origin in the world frame
        self._start_inv = start.inverse()
        self._faults = faults
        self._rng = faults.rng("pose")
        self._confidence_rng = faults.rng("pose_confidence")
        self._last_true = start
        self._distance_m = 0.0
        self._budget = 0.0
        self._err_x = self._err_y = self._err_yaw = 0.0
        self._normals: list[float] = []
        self._normals_left = 0
        self._stamp_s = 0.0
        self._twist = Twist()
        self._drop_until_s = -math.inf
        self._next_drop_s = self._draw_next_drop(0.0)
        self._latest: PoseStamped | None = None

    def _draw_next_drop(self, now_s: float) -> float:
        rate = self.model.confidence_drop_rate_hz
        if rate <= 0.0:
            return math.inf
        return now_s + float(self._confidence_rng.exponential(1.0 / rate))

    def _normal(self) -> float:
        # Drawn in blocks: numpy per-call overhead dominates a 240 Hz loop otherwise.
        if self._normals_left == 0:
            self._normals = self._rng.standard_normal(NORMAL_BLOCK).tolist()
            self._normals_left = NORMAL_BLOCK
        self._normals_left -= 1
        return float(self._normals[NORMAL_BLOCK - 1 - self._normals_left])

    def update(self, true_pose: Pose2D, twist: Twist, now_s: float) -> None:
        """Advance the drift to the base's true world pose at now_s (every physics step)."""
        last = self._last_true
        ds = math.hypot(true_pose.x - last.x, true_pose.y - last.y)
        self._last_true = true_pose
        if ds > 0.0:
            self._distance_m += ds
            k = self.config.drift_per_m
            if self._faults.faults:
                k += self._faults.total("odometry_drift", now_s, "per_m")
                self._faults.note("odometry_drift", now_s, "drifting_steps")
            if k > 0.0:
                b0, b1 = self._budget, self._budget + k * ds
                self._budget = b1
                grow = b1 * b1 - b0 * b0
                sd_xy = math.sqrt((2.0 / math.pi) * grow)
                ratio = self.model.yaw_drift_ratio
                sd_yaw = math.sqrt((math.pi / 2.0) * ratio * ratio * grow)
                self._err_x += self._normal() * sd_xy
                self._err_y += self._normal() * sd_xy
                self._err_yaw += self._normal() * sd_yaw
        if now_s >= self._next_drop_s:
            self._drop_until_s = now_s + self.model.confidence_drop_duration_s
            self._next_drop_s = self._draw_next_drop(now_s)
        self._stamp_s = now_s
        self._twist = twist
        self._latest = None
        if self._faults.faults and self._faults.sensor_stopped("pose", now_s):
            self._faults.note("sensor_stop", now_s, "samples_withheld", sensor="pose")

    def _compose(self) -> PoseStamped:
        odom_true = self._start_inv.compose(self._last_true)
        estimate = Pose2D(
            odom_true.x + self._err_x,
            odom_true.y + self._err_y,
            wrap_angle(odom_true.yaw + self._err_yaw),
        )
        confidence = CONFIDENCE_LOW if self._stamp_s < self._drop_until_s else CONFIDENCE_HIGH
        return PoseStamped(estimate, self._stamp_s, confidence, self._twist)

    @property
    def latest(self) -> PoseStamped:
        """The newest sample (odom frame), regardless of faults."""
        if self._latest is None:
            self._latest = self._compose()
        return self._latest

    def read(self) -> PoseStamped | None:
        """The newest pose (odom frame), or None while a sensor_stop fault silences the sensor."""
        if self._faults.faults and self._faults.sensor_stopped("pose", self._stamp_s):
            return None
        return self.latest

    @property
    def estimate(self) -> Pose2D:
        """The current odom-frame estimate, regardless of faults (for the camera's pose)."""
        return self.latest.pose

    @property
    def distance_m(self) -> float:
        """Distance travelled so far (true, metres)."""
        return self._distance_m

    @property
    def position_error_m(self) -> float:
        """Norm of the current position error (m): how far odom is from the truth."""
        return math.hypot(self._err_x, self._err_y)

    @property
    def yaw_error_rad(self) -> float:
        return self._err_yaw
