"""Recordings read back with rerun: entities, static parts, series equal to the result JSON."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from stairs.planning.plan_result import Plan
from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.request import parse_request
from stairs.planning.result_document import result_document
from stairs.service.cli import main, viewer_command
from stairs.service.recording import ANIMATION_RATE_HZ, JOINT_NAMES, build_recording

REQUEST = {"id": "req-42", "stairs": {"steps": 1}, "rate_hz": 200}


@pytest.fixture(scope="module")
def small_plan() -> Plan:
    return plan(parse_request(REQUEST).to_config())


@pytest.fixture(scope="module")
def rrd(small_plan: Plan, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("rrd") / "plan.rrd"
    path.write_bytes(build_recording(small_plan, "req-42"))
    return path


@pytest.fixture(scope="module")
def chunks(rrd: Path) -> dict[str, list]:
    by_path: dict[str, list] = {}
    for chunk in RrdReader(rrd).store().stream().to_chunks():
        by_path.setdefault(str(chunk.entity_path), []).append(chunk)
    return by_path


def _column(chunks: list, name: str) -> list:
    values: list = []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        if name in batch.schema.names:
            values += batch.column(name).to_pylist()
    return values


def _times(chunks: list) -> np.ndarray:
    """The t timeline of the chunks, in [s]."""
    batches = [c.to_record_batch() for c in chunks if not c.is_static]
    parts = [b.column("t").to_numpy().astype("timedelta64[ns]").astype(np.int64) for b in batches]
    return np.concatenate(parts) * 1e-9


def test_entities_and_recording_id(rrd: Path, small_plan: Plan) -> None:
    reader = RrdReader(rrd)
    (entry,) = reader.recordings()
    assert entry.recording_id == "req-42"
    paths = set(reader.store().schema().entity_paths())
    assert {"/stairs", "/metrics"} <= paths
    for name in small_plan.plans:
        wanted = {f"/{name}/robot/{p}" for p in ("torso", "leg1", "leg2")}
        wanted |= {f"/{name}/joints/{k}" for k in ("angle", "velocity", "acceleration", "jerk")}
        wanted |= {
            f"/{name}/hip/height",
            f"/{name}/zmp/x",
            f"/{name}/zmp/point",
            f"/{name}/zmp/multibody_x",
            f"/{name}/zmp/multibody_point",
            f"/{name}/support/edges",
            f"/{name}/events",
        }
        wanted |= {f"/{name}/paths/{p}" for p in ("hip", "ankle1", "ankle2", "toe1", "toe2")}
        wanted |= {f"/{name}/urdf_joints/{j}" for j in JOINT_NAMES}
        assert wanted <= paths, wanted - paths
        # The robot's geometry from the URDF: every link with a visual.
        for link in ("torso", "thigh1", "shank1", "foot1", "toe1", "thigh2", "shank2", "foot2", "toe2"):
            assert f"/{name}/paper_toe_foot/visual_geometries/{link}/visual_0" in paths


def test_static_parts_and_series_equal_the_result_json(chunks: dict[str, list], small_plan: Plan) -> None:
    assert all(c.is_static for c in chunks["/stairs"])
    assert all(c.is_static for c in chunks["/metrics"])
    doc = result_document(parse_request(REQUEST), small_plan)
    for name, sp in small_plan.plans.items():
        assert all(c.is_static for c in chunks[f"/{name}/paths/hip"])
        angles = np.array(_column(chunks[f"/{name}/joints/angle"], "Scalars:scalars"))
        json_joints = np.stack([doc["plans"][name]["joints"][f"theta{i}"] for i in range(1, 5)], axis=1)
        np.testing.assert_array_equal(angles, json_joints)
        np.testing.assert_allclose(_times(chunks[f"/{name}/joints/angle"]), doc["plans"][name]["t"], atol=1e-9)
        # Animated entities at the animation rate, one row per frame.
        frames = int(np.ceil(sp.t.size / round(200 / ANIMATION_RATE_HZ)))
        assert _times(chunks[f"/{name}/robot/leg1"]).size == frames
        assert _times(chunks[f"/{name}/urdf_joints/K1"]).size == frames
        # Both ZMPs: the multibody one as the plan has it, on its ground plane.
        step = round(200 / ANIMATION_RATE_HZ)
        multibody = np.array(_column(chunks[f"/{name}/zmp/multibody_x"], "Scalars:scalars")).ravel()
        np.testing.assert_array_equal(multibody, sp.zmp_x_multibody[::step])
        points = np.array(_column(chunks[f"/{name}/zmp/multibody_point"], "Points3D:positions")).reshape(-1, 3)
        np.testing.assert_array_equal(points[:, 0], sp.zmp_x_multibody[::step].astype(np.float32))  # rerun's positions
        np.testing.assert_array_equal(points[:, 2], sp.zmp_plane_z[::step].astype(np.float32))
        texts = [row[0] for row in _column(chunks[f"/{name}/events"], "TextLog:text")]
        assert texts == [f"leg {e.leg}: {e.name}" for e in sp.events]  # the strategy's own (a refit moves its cycloids)


def test_metrics_document_names_every_strategy(chunks: dict[str, list], small_plan: Plan) -> None:
    ((text,),) = _column(chunks["/metrics"], "TextDocument:text")
    for name, sp in small_plan.plans.items():
        assert f"| {name} | {sp.metrics.initial_hip_height:.3f} (" in text


def test_rerun_verifies_the_file(rrd: Path) -> None:
    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    run = subprocess.run(
        [exe, "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120, check=False,
        env={**os.environ, "CI": "1"},
    )  # fmt: skip
    assert run.returncode == 0, run.stderr


def test_default_recording_fits_five_megabytes() -> None:
    data = build_recording(plan(PlannerConfig()))
    assert len(data) < 5_000_000


def test_view_opens_the_matching_viewer(rrd: Path, capsys: pytest.CaptureFixture[str]) -> None:
    command = viewer_command(rrd)
    assert command[-1] == str(rrd)
    assert Path(command[0]).name == "rerun"
    assert main(["view", "/nonexistent.rrd"]) == 2
    assert capsys.readouterr().err == "stairs: error: file: /nonexistent.rrd does not exist or is not a file\n"


def test_urdf_joints_follow_the_planned_angles(chunks: dict[str, list], small_plan: Plan) -> None:
    step = round(200 / ANIMATION_RATE_HZ)
    for name, sp in small_plan.plans.items():
        (root,) = chunks[f"/{name}/urdf_root"]
        batch = root.to_record_batch()
        assert batch.column("Transform3D:parent_frame").to_pylist() == [["tf#/"]]
        assert batch.column("Transform3D:child_frame").to_pylist() == [[f"{name}/world"]]
        planar = small_plan.robot.planar
        q = planar.configuration(sp.points["H"][::step], sp.joints[::step])[:, list(planar.columns)]
        for i, joint in enumerate(JOINT_NAMES):
            if joint in ("base_x", "H"):
                continue  # prismatic joints: a translation, checked below
            quats = np.array(
                [row[0] for row in _column(chunks[f"/{name}/urdf_joints/{joint}"], "Transform3D:quaternion")]
            )
            # Every revolute joint turns about +y from an identity origin: q = (0, sin a/2, 0, cos a/2).
            np.testing.assert_allclose(quats[:, [0, 2]], 0.0, atol=1e-6)
            angle = 2.0 * np.arctan2(quats[:, 1], quats[:, 3])
            np.testing.assert_allclose(np.remainder(angle - q[:, i] + np.pi, 2 * np.pi) - np.pi, 0.0, atol=1e-5)
        slide = np.array([row[0] for row in _column(chunks[f"/{name}/urdf_joints/H"], "Transform3D:translation")])
        np.testing.assert_allclose(slide[:, 2], q[:, 1], atol=1e-6)


def test_a_real_robot_shows_with_its_package_meshes_where_its_links_are(tmp_path: Path) -> None:
    import pinocchio as pin

    from stairs.robot.real_robot import RealRobot

    real = plan(
        parse_request({"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 100}).to_config()
    )
    path = tmp_path / "talos.rrd"
    path.write_bytes(build_recording(real))
    by_path: dict[str, list] = {}
    for chunk in RrdReader(path).store().stream().to_chunks():
        by_path.setdefault(str(chunk.entity_path), []).append(chunk)
    robot = RealRobot.load("talos_legs")
    visual = robot.visual.geometryObjects
    meshes = [p for p in by_path if p.startswith("/circular/talos_legs/") and p.endswith("/mesh")]
    assert sorted(meshes) == sorted(f"/circular/talos_legs/{o.name}/mesh" for o in visual)
    for obj in visual:
        blob = _column(by_path[f"/circular/talos_legs/{obj.name}/mesh"], "Asset3D:blob")
        assert bytes(blob[0][0]) == Path(obj.meshPath).read_bytes()  # the package's own file
    # The foot mesh moves where Pinocchio puts the foot link, frame by frame.
    sp = real.plans["circular"]
    assert sp.configuration is not None
    step = max(1, round(100 / ANIMATION_RATE_HZ))
    k = next(i for i, o in enumerate(visual) if o.parentJoint == robot.model.getJointId("leg_left_6_joint"))
    entity = by_path[f"/circular/talos_legs/{visual[k].name}"]
    logged = np.array([row[0] for row in _column(entity, "Transform3D:translation")])
    data, vdata = robot.model.createData(), robot.visual.createData()
    expected = []
    for q in sp.configuration[::step]:
        pin.updateGeometryPlacements(robot.model, data, robot.visual, vdata, q)
        expected.append(vdata.oMg[k].translation.copy())
    np.testing.assert_allclose(logged, np.array(expected), atol=1e-6)
    assert np.ptp(logged[:, 0]) > 0.5  # it walks down the stairs
    verify = subprocess.run(
        [str(Path(sys.executable).with_name("rerun")), "rrd", "verify", str(path)],
        capture_output=True, text=True, timeout=120, check=False, env={**os.environ, "CI": "1"},
    )  # fmt: skip
    assert verify.returncode == 0, verify.stderr


def test_meshes_rerun_cannot_open_are_listed_not_dropped() -> None:
    import rerun as rr

    from stairs.robot.real_robot import RealRobot
    from stairs.service.robot_meshes import log_robot_meshes

    robot = RealRobot.load("romeo")  # Collada meshes: Rerun's Asset3D does not read them
    rec = rr.RecordingStream("test-skipped", send_properties=False)
    stream = rr.binary_stream(recording=rec)
    q = np.tile(robot.neutral(), (2, 1))
    skipped = log_robot_meshes(rec, "/romeo", robot, q, np.array([0.0, 0.1]))
    assert skipped == [o.name for o in robot.visual.geometryObjects]
    rec.flush()
    assert stream.read() is not None


def test_a_urdf_robot_shows_through_its_own_urdf_on_a_moving_base(box_biped_plan: Plan, tmp_path: Path) -> None:
    path = tmp_path / "box.rrd"
    path.write_bytes(build_recording(box_biped_plan))
    by_path: dict[str, list] = {}
    for chunk in RrdReader(path).store().stream().to_chunks():
        by_path.setdefault(str(chunk.entity_path), []).append(chunk)
    model = box_biped_plan.robot.full_model
    step = max(1, round(200 / ANIMATION_RATE_HZ))
    for name, sp in box_biped_plan.plans.items():
        assert sp.configuration is not None
        q = sp.configuration[::step]
        # The URDF's links under its <robot name>, the geometry of its own file (boxes, cylinders).
        assert f"/{name}/box_biped/visual_geometries/left_foot/visual_0" in by_path
        # The free-flying base moves the URDF's root frame as the plan moves the base.
        root = by_path[f"/{name}/urdf_root"]
        translation = np.array([row[0] for row in _column(root, "Transform3D:translation")])
        np.testing.assert_allclose(translation, q[:, 0:3], atol=1e-6)
        np.testing.assert_allclose(np.array([row[0] for row in _column(root, "Transform3D:quaternion")]), q[:, 3:7])
        assert np.ptp(translation[:, 0]) > 0.5  # it walks down the stairs
        # Each pitch joint turns about +y by its planned angle.
        for joint in ("left_hip_pitch", "left_knee", "right_ankle_pitch"):
            angle = q[:, model.joints[model.getJointId(joint)].idx_q]
            quats = np.array(
                [row[0] for row in _column(by_path[f"/{name}/urdf_joints/{joint}"], "Transform3D:quaternion")]
            )
            np.testing.assert_allclose(quats[:, [0, 2]], 0.0, atol=1e-6)
            np.testing.assert_allclose(2.0 * np.arctan2(quats[:, 1], quats[:, 3]), angle, atol=1e-5)
