"""The TRIGGER-A URDF: generated from robot.yaml, valid, and what PyBullet loads."""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pybullet as p
import pytest

from testbench.sim.transforms import rpy_matrix
from testbench.sim.urdf_gen import generate_urdf

from .helpers import robot


def test_committed_urdf_is_up_to_date() -> None:
    model = robot()
    assert model.urdf_path.read_text() == generate_urdf(model), (
        "robots/hexmove_urdf/trigger_a.urdf is stale: run python -m testbench.sim.urdf_gen"
    )


@pytest.mark.skipif(shutil.which("check_urdf") is None, reason="liburdfdom-tools not installed")
def test_check_urdf_passes() -> None:
    out = subprocess.run(
        ["check_urdf", str(robot().urdf_path)], capture_output=True, text=True, check=False
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "root Link: base_link has 6 child(ren)" in out.stdout


def test_pybullet_loads_masses_and_frames() -> None:
    model = robot()
    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(model.urdf_path), physicsClientId=cid)
        links = {}
        for j in range(p.getNumJoints(body, physicsClientId=cid)):
            info = p.getJointInfo(body, j, physicsClientId=cid)
            links[info[12].decode()] = (j, info[2])
        wheels = [n for n in links if n.startswith("wheel_")]
        assert len(wheels) == 3
        assert all(links[n][1] == p.JOINT_REVOLUTE for n in wheels)
        masses = {
            n: p.getDynamicsInfo(body, j, physicsClientId=cid)[0] for n, (j, _) in links.items()
        }
        assert masses["wheel_0_link"] == pytest.approx(model.mass.wheel_kg)
        body_info = p.getDynamicsInfo(body, -1, physicsClientId=cid)
        assert body_info[0] == pytest.approx(model.mass.body_kg)
        assert body_info[3][2] == pytest.approx(model.mass.body_com_z_m, abs=1e-6)
        # Wheel centres at 60, 180, -60 degrees, L from the centre, one radius up.
        for i, angle in enumerate(model.kinematics.wheel_angles_deg):
            pos = p.getLinkState(body, links[f"wheel_{i}_link"][0], physicsClientId=cid)[4]
            a = math.radians(angle)
            L = model.kinematics.wheel_distance_m
            assert pos == pytest.approx(
                (L * math.cos(a), L * math.sin(a), model.kinematics.wheel_radius_m), abs=1e-6
            )
        # Optical frame: z forward (= base x), x right (= -base y), y down (= -base z).
        state = p.getLinkState(body, links["camera_optical_frame"][0], physicsClientId=cid)
        rot = np.array(p.getMatrixFromQuaternion(state[5], physicsClientId=cid)).reshape(3, 3)
        assert rot[:, 2] == pytest.approx([1, 0, 0], abs=1e-6)
        assert rot[:, 0] == pytest.approx([0, -1, 0], abs=1e-6)
        assert rot[:, 1] == pytest.approx([0, 0, -1], abs=1e-6)
        assert state[4] == pytest.approx(model.sensors.camera.mount_xyz_m, abs=1e-6)
        assert np.allclose(rpy_matrix(-math.pi / 2, 0, -math.pi / 2)[:3, :3], rot, atol=1e-6)
    finally:
        p.disconnect(physicsClientId=cid)


def test_urdf_gen_check_flags_a_stale_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from testbench.sim import urdf_gen

    model = robot()
    stale = tmp_path / "trigger_a.urdf"
    stale.write_text("<robot/>")
    moved = model.model_copy(update={"directory": tmp_path})
    monkeypatch.setattr(urdf_gen, "find_robot", lambda name: moved)
    assert urdf_gen.main(["--check"]) == 1
    assert urdf_gen.main([]) == 0
    assert urdf_gen.main(["--check"]) == 0
    assert stale.read_text() == generate_urdf(moved)
