# Hexmove TRIGGER-A: every robot fact in one place. The simulator, the URDF generator and the
# real drivers all read this file. Facts come from docs/hardware.md (vendor sources); values
# marked "assumption" are not published and are listed under `assumptions` as well.
name: hexmove_trigger_a
description: Hexmove TRIGGER-A, three-wheel delta-omni holonomic base with a camera mast
urdf: trigger_a.urdf
model_code: 0x11              # the `type` byte of its CAN ids

kinematics:
  type: delta_omni
  wheel_angles_deg: [60, 180, -60]   # wheel positions around the centre, CCW from +x
  wheel_distance_m: 0.327            # centre to wheel contact (L)
  wheel_radius_m: 0.103
  wheel_width_m: 0.064
  rollers_per_wheel: 16
  roller_radius_m: 0.015
  odometry_width_m: 0.5655           # the vendor driver's w in the odometry formulas

geometry:
  footprint_radius_m: 0.37           # assumption
  body_height_m: 0.35                # assumption
  full_height_m: 1.0                 # assumption (camera mast included)
  wheel_reach_m: 0.36
  body_radius_m: 0.30                # assumption (the wheels stick out to wheel_reach_m)
  ground_clearance_m: 0.04           # assumption: underside of the body above the floor
  mast_radius_m: 0.02                # assumption: camera mast tube

mass:
  body_kg: 17.8
  wheel_kg: 1.6
  body_com_z_m: 0.14
  mast_kg: 0.3                       # assumption
  camera_kg: 0.3                     # assumption (Gemini 336L with bracket)
  pose_sensor_kg: 0.055              # T265 datasheet

limits:
  max_linear_speed_m_s: 0.8          # assumption
  max_angular_speed_rad_s: 1.5       # assumption
  max_linear_accel_m_s2: 1.0         # assumption
  max_angular_accel_rad_s2: 2.0      # assumption

sensors:
  camera:
    model: orbbec_gemini_336l
    link: camera_link
    optical_frame: camera_optical_frame
    mount_xyz_m: [0.12, 0.0, 0.88]   # base_link -> camera_link; height is an assumption
    mount_rpy_deg: [0.0, 0.0, 0.0]
    hfov_deg: 90.0                   # depth FOV 90 x 65 deg, 16:10
    depth_range_m: [0.17, 20.0]
    baseline_m: 0.095
    native_width: 1280
    disparity_sigma_px: 0.25
    depth_noise_sigma_at_2m_m: 0.016 # z^2 * sigma_d / (f * B) at z = 2 m, f = 640 px
    presets:
      sim_default: {width: 320, height: 200, rate_hz: 5}
      sim_fine: {width: 640, height: 400, rate_hz: 5}
      native: {width: 1280, height: 800, rate_hz: 30}
  pose:
    model: realsense_t265
    link: t265_link
    mount_xyz_m: [0.15, 0.0, 0.45]   # assumption
    mount_rpy_deg: [0.0, 0.0, 0.0]
    rate_hz: 200
    drift_per_m: 0.01
    yaw_drift_ratio: 0.2             # assumption: mean |yaw error| per metre = ratio * drift_per_m (rad)
    confidence_drop_rate_hz: 0.005   # assumption: how often tracking confidence drops to low
    confidence_drop_duration_s: 1.0  # assumption

can:
  bitrate: 500000
  device_class: 0x01
  device_type: 0x11
  device_num: 0x01
  speed_rate_hz: 50
  feedback_period_s: 0.02            # assumption
  command_timeout_s: 0.5
  heartbeat_timeout_s: 1.5

serial:
  baud: 460800

assumptions:
  - geometry.footprint_radius_m
  - geometry.body_height_m
  - geometry.full_height_m
  - geometry.body_radius_m
  - geometry.ground_clearance_m
  - geometry.mast_radius_m
  - mass.mast_kg
  - mass.camera_kg
  - limits.max_linear_speed_m_s
  - limits.max_angular_speed_rad_s
  - limits.max_linear_accel_m_s2
  - limits.max_angular_accel_rad_s2
  - sensors.camera.mount_xyz_m
  - sensors.pose.mount_xyz_m
  - sensors.pose.yaw_drift_ratio
  - sensors.pose.confidence_drop_rate_hz
  - sensors.pose.confidence_drop_duration_s
  - can.feedback_period_s
