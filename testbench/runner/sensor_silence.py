"""The sensor-silence check shared by the simulated and the on-robot control loops."""

from __future__ import annotations


def silent_sensor(
    now_s: float, last_pose_s: float, last_frame_s: float, needs_camera: bool, timeout_s: float
) -> str | None:
    """Why the run must end when a sensor has been silent longer than `timeout_s`, else None.

    Times are on the loop's clock (simulated or wall seconds); the pose sensor is checked
    first, the camera only when the agent needs it."""
    if now_s - last_pose_s > timeout_s:
        return f"pose sensor silent for {now_s - last_pose_s:.1f} s (limit {timeout_s:g} s)"
    if needs_camera and now_s - last_frame_s > timeout_s:
        return f"camera silent for {now_s - last_frame_s:.1f} s (limit {timeout_s:g} s)"
    return None


__all__ = ["silent_sensor"]
