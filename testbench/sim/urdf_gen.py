"""Generate a delta-omni robot's URDF from its robot.yaml (`python -m testbench.sim.urdf_gen`).

Frames (REP-103): base_link on the floor below the robot's centre, x forward, y left, z up.
The body's mass, collision and visual shapes belong to base_link itself (PyBullet gives an
inertia-less link a default mass of 1 kg, so no massless root link is used). Wheels are
continuous joints about the inward radial axis, so a positive joint speed is a positive rim
speed along the counter-clockwise tangent, as in the inverse kinematics of docs/hardware.md
(omega_i = v_i / r).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from testbench.robot_model import RobotModel, find_robot

DEFAULT_ROBOT = "hexmove_trigger_a"


def _f(value: float) -> str:
    """Fixed formatting so the generated file is byte-stable."""
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _v(*values: float) -> str:
    return " ".join(_f(v) for v in values)


def cylinder_inertia(
    mass_kg: float, radius_m: float, length_m: float
) -> tuple[float, float, float]:
    """Solid cylinder about its centre, axis along z: (ixx, iyy, izz) in kg m^2."""
    side = mass_kg * (3.0 * radius_m**2 + length_m**2) / 12.0
    return side, side, 0.5 * mass_kg * radius_m**2


def box_inertia(mass_kg: float, sx: float, sy: float, sz: float) -> tuple[float, float, float]:
    """Solid box about its centre: (ixx, iyy, izz) in kg m^2."""
    return (
        mass_kg * (sy**2 + sz**2) / 12.0,
        mass_kg * (sx**2 + sz**2) / 12.0,
        mass_kg * (sx**2 + sy**2) / 12.0,
    )


def _inertial(mass_kg: float, xyz: tuple[float, float, float], diag: tuple[float, ...]) -> str:
    ixx, iyy, izz = diag
    return (
        "    <inertial>\n"
        f'      <origin xyz="{_v(*xyz)}" rpy="0 0 0"/>\n'
        f'      <mass value="{_f(mass_kg)}"/>\n'
        f'      <inertia ixx="{_f(ixx)}" ixy="0" ixz="0" iyy="{_f(iyy)}" iyz="0"'
        f' izz="{_f(izz)}"/>\n'
        "    </inertial>\n"
    )


def _shape(
    kind: str, geometry: str, xyz: tuple[float, ...], rpy: tuple[float, ...], material: str = ""
) -> str:
    mat = f'      <material name="{material}"/>\n' if material and kind == "visual" else ""
    return (
        f"    <{kind}>\n"
        f'      <origin xyz="{_v(*xyz)}" rpy="{_v(*rpy)}"/>\n'
        f"      <geometry>{geometry}</geometry>\n"
        f"{mat}"
        f"    </{kind}>\n"
    )


def _fixed_joint(
    name: str, parent: str, child: str, xyz: tuple[float, ...], rpy: tuple[float, ...]
) -> str:
    return (
        f'  <joint name="{name}" type="fixed">\n'
        f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{_v(*xyz)}" rpy="{_v(*rpy)}"/>\n'
        "  </joint>\n"
    )


def generate_urdf(robot: RobotModel) -> str:
    """The URDF text for a delta-omni robot described by `robot`."""
    if robot.kinematics.type != "delta_omni":
        raise ValueError(f"urdf_gen supports delta_omni bases, not '{robot.kinematics.type}'")
    kin, geo, mass = robot.kinematics, robot.geometry, robot.mass
    cam, pose = robot.sensors.camera, robot.sensors.pose
    out: list[str] = [
        '<?xml version="1.0"?>\n',
        f"<!-- Generated from robots/{robot.directory.name}/robot.yaml by "
        "`python -m testbench.sim.urdf_gen`; do not edit by hand. -->\n",
        f'<robot name="{robot.name}">\n',
        '  <material name="body_grey"><color rgba="0.25 0.27 0.30 1"/></material>\n',
        '  <material name="wheel_black"><color rgba="0.08 0.08 0.08 1"/></material>\n',
        '  <material name="marker_orange"><color rgba="0.95 0.45 0.10 1"/></material>\n',
        '  <material name="mast_silver"><color rgba="0.70 0.72 0.75 1"/></material>\n',
        '  <material name="sensor_black"><color rgba="0.05 0.05 0.06 1"/></material>\n',
    ]

    body_len = geo.body_height_m - geo.ground_clearance_m
    body_z = geo.ground_clearance_m + body_len / 2.0
    body_geom = f'<cylinder radius="{_f(geo.body_radius_m)}" length="{_f(body_len)}"/>'
    out.append('  <link name="base_link">\n')
    out.append(
        _inertial(
            mass.body_kg,
            (0.0, 0.0, mass.body_com_z_m),
            cylinder_inertia(mass.body_kg, geo.body_radius_m, body_len),
        )
    )
    out.append(_shape("visual", body_geom, (0, 0, body_z), (0, 0, 0), "body_grey"))
    # A nose marker so the heading is visible in the GUI and in camera images of other robots.
    nose = f'<box size="{_v(0.06, 0.12, 0.01)}"/>'
    out.append(
        _shape(
            "visual",
            nose,
            (geo.body_radius_m - 0.05, 0, geo.body_height_m + 0.005),
            (0, 0, 0),
            "marker_orange",
        )
    )
    out.append(_shape("collision", body_geom, (0, 0, body_z), (0, 0, 0)))
    out.append("  </link>\n")

    wheel_geom = f'<cylinder radius="{_f(kin.wheel_radius_m)}" length="{_f(kin.wheel_width_m)}"/>'
    # The wheel link's x axis points outward along the wheel's radius; cylinders are built along
    # z, hence the pi/2 pitch of the shapes.
    wheel_ixx, wheel_side, _ = cylinder_inertia(
        mass.wheel_kg, kin.wheel_radius_m, kin.wheel_width_m
    )[::-1]
    for i, angle_deg in enumerate(kin.wheel_angles_deg):
        angle = math.radians(angle_deg)
        link = f"wheel_{i}_link"
        out.append(f'  <link name="{link}">\n')
        out.append(_inertial(mass.wheel_kg, (0, 0, 0), (wheel_ixx, wheel_side, wheel_side)))
        out.append(_shape("visual", wheel_geom, (0, 0, 0), (0, math.pi / 2, 0), "wheel_black"))
        stripe = f'<box size="{_v(kin.wheel_width_m + 0.004, 0.02, kin.wheel_radius_m * 1.6)}"/>'
        out.append(_shape("visual", stripe, (0, 0, 0), (0, 0, 0), "marker_orange"))
        out.append(_shape("collision", wheel_geom, (0, 0, 0), (0, math.pi / 2, 0)))
        out.append("  </link>\n")
        wx = kin.wheel_distance_m * math.cos(angle)
        wy = kin.wheel_distance_m * math.sin(angle)
        out.append(
            f'  <joint name="wheel_{i}_joint" type="continuous">\n'
            f'    <parent link="base_link"/>\n    <child link="{link}"/>\n'
            f'    <origin xyz="{_v(wx, wy, kin.wheel_radius_m)}"'
            f' rpy="{_v(0, 0, angle)}"/>\n'
            # Inward axis: positive speed rolls the robot along the CCW tangent (rim speed v_i > 0).
            '    <axis xyz="-1 0 0"/>\n'
            '    <dynamics damping="0" friction="0"/>\n'
            "  </joint>\n"
        )

    cam_x, _, cam_z = cam.mount_xyz_m
    mast_x = cam_x - 0.04
    mast_len = cam_z - 0.02 - geo.body_height_m
    mast_geom = f'<cylinder radius="{_f(geo.mast_radius_m)}" length="{_f(mast_len)}"/>'
    out.append('  <link name="mast_link">\n')
    out.append(
        _inertial(
            mass.mast_kg,
            (0, 0, mast_len / 2),
            cylinder_inertia(mass.mast_kg, geo.mast_radius_m, mast_len),
        )
    )
    out.append(_shape("visual", mast_geom, (0, 0, mast_len / 2), (0, 0, 0), "mast_silver"))
    out.append(_shape("collision", mast_geom, (0, 0, mast_len / 2), (0, 0, 0)))
    out.append("  </link>\n")
    out.append(
        _fixed_joint(
            "mast_joint", "base_link", "mast_link", (mast_x, 0, geo.body_height_m), (0, 0, 0)
        )
    )

    cam_box = (0.03, 0.12, 0.03)  # assumed housing size, x forward
    out.append(f'  <link name="{cam.link}">\n')
    out.append(_inertial(mass.camera_kg, (0, 0, 0), box_inertia(mass.camera_kg, *cam_box)))
    out.append(
        _shape("visual", f'<box size="{_v(*cam_box)}"/>', (0, 0, 0), (0, 0, 0), "sensor_black")
    )
    out.append("  </link>\n")
    out.append(
        _fixed_joint(
            f"{cam.link}_joint",
            "base_link",
            cam.link,
            cam.mount_xyz_m,
            tuple(math.radians(a) for a in cam.mount_rpy_deg),
        )
    )
    # Optical frame: z forward, x right, y down (REP-103 _optical). A tiny mass keeps PyBullet
    # from inventing its 1 kg default for an empty link.
    out.append(f'  <link name="{cam.optical_frame}">\n')
    out.append(_inertial(1e-4, (0, 0, 0), (1e-8, 1e-8, 1e-8)))
    out.append("  </link>\n")
    out.append(
        _fixed_joint(
            f"{cam.optical_frame}_joint",
            cam.link,
            cam.optical_frame,
            (0, 0, 0),
            (-math.pi / 2, 0, -math.pi / 2),
        )
    )

    t265_box = (0.0125, 0.108, 0.0245)  # T265 housing (datasheet), x forward
    out.append(f'  <link name="{pose.link}">\n')
    out.append(
        _inertial(mass.pose_sensor_kg, (0, 0, 0), box_inertia(mass.pose_sensor_kg, *t265_box))
    )
    out.append(
        _shape("visual", f'<box size="{_v(*t265_box)}"/>', (0, 0, 0), (0, 0, 0), "sensor_black")
    )
    out.append("  </link>\n")
    out.append(
        _fixed_joint(
            f"{pose.link}_joint",
            "base_link",
            pose.link,
            pose.mount_xyz_m,
            tuple(math.radians(a) for a in pose.mount_rpy_deg),
        )
    )
    out.append("</robot>\n")
    return "".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Write a robot's URDF from its robot.yaml.")
    parser.add_argument(
        "--robot", default=DEFAULT_ROBOT, help="robot.yaml `name` (default %(default)s)"
    )
    parser.add_argument("--check", action="store_true", help="exit 1 if the file on disk is stale")
    args = parser.parse_args(argv)
    robot = find_robot(args.robot)
    text = generate_urdf(robot)
    path: Path = robot.urdf_path
    if args.check:
        current = path.read_text() if path.exists() else ""
        if current != text:
            print(f"{path} is out of date: run python -m testbench.sim.urdf_gen", file=sys.stderr)
            return 1
        return 0
    path.write_text(text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
