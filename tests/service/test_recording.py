"""Recordings read back with rerun: entities, static parts, series equal to the result JSON."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import uuid
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from stairs.planning.plan_result import Plan
from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.request import parse_request
from stairs.planning.result_document import PAPER_TABLE_IV, result_document
from stairs.service.cli import main, viewer_command
from stairs.service.recording import ANIMATION_RATE_HZ, JOINT_NAMES, build_recording
from stairs.service.recording_layout import LANE_WIDTH, lane_offset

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


def test_metrics_document_is_a_row_per_metric_and_a_column_per_strategy(
    chunks: dict[str, list], small_plan: Plan
) -> None:
    """A narrow panel shows every metric: the table runs down, not across (it showed 2 of its
    15 columns as a row per strategy)."""
    ((text,),) = _column(chunks["/metrics"], "TextDocument:text")
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    assert rows[0] == "| metric | " + " | ".join(small_plan.plans) + " |"
    metrics = {name: sp.metrics for name, sp in small_plan.plans.items()}
    assert len(rows) == 2 + 14  # the header, its rule, every metric of the comparison table
    paper = {name: values["initial_hip_height"] for name, values in PAPER_TABLE_IV.items()}
    height = next(r for r in rows if r.startswith("| initial hip height [m] |"))
    cells = [f"{m.initial_hip_height:.3f} ({paper[n]:.3f})" for n, m in metrics.items()]
    assert height == "| initial hip height [m] | " + " | ".join(cells) + " |"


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
        assert batch.column("Transform3D:parent_frame").to_pylist() == [[f"tf#/{name}"]]  # its lane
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


@pytest.fixture(scope="module")
def talos() -> tuple[Plan, dict[str, list], bytes]:
    """TALOS, two strategies, read back: (plan, chunks by entity path, the recording)."""
    request = {"robot": {"name": "talos_legs"}, "stairs": {"steps": 1}, "rate_hz": 100, "balance": "lipm",
               "strategies": ["circular", "virtual_slope"]}  # fmt: skip
    real = plan(parse_request(request).to_config())
    data = build_recording(real)
    return real, _by_path(data), data


def _by_path(data: bytes) -> dict[str, list]:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "plan.rrd"
        path.write_bytes(data)
        by_path: dict[str, list] = {}
        for chunk in RrdReader(path).store().stream().to_chunks():
            by_path.setdefault(str(chunk.entity_path), []).append(chunk)
    return by_path


def test_a_real_robots_meshes_are_stored_once_and_drawn_where_each_strategy_puts_its_links(talos: tuple) -> None:
    import pinocchio as pin

    from stairs.robot.real_robot import RealRobot

    real, by_path, _ = talos
    robot = RealRobot.load("talos_legs")
    visual = robot.visual.geometryObjects
    meshes = [p for p, chunks in by_path.items() if any("Asset3D:blob" in c.to_record_batch().schema.names
                                                        for c in chunks)]  # fmt: skip
    assert sorted(meshes) == sorted(f"/robot/{o.name}" for o in visual)
    for obj in visual:
        blobs = _column(by_path[f"/robot/{obj.name}"], "Asset3D:blob")
        assert len(blobs) == 1  # once, not once per strategy
        assert bytes(blobs[0][0]) == Path(obj.meshPath).read_bytes()  # the package's own file
    # Each frame holds one pose per strategy: where Pinocchio puts the link, in the strategy's lane.
    step = max(1, round(100 / ANIMATION_RATE_HZ))
    k = next(i for i, o in enumerate(visual) if o.parentJoint == robot.model.getJointId("leg_left_6_joint"))
    entity = by_path[f"/robot/{visual[k].name}"]
    poses = np.array(_column(entity, "InstancePoses3D:translations"))
    assert poses.shape[1:] == (2, 3)
    data, vdata = robot.model.createData(), robot.visual.createData()
    for lane, sp in enumerate(real.plans.values()):
        assert sp.configuration is not None
        expected = []
        for q in sp.configuration[::step]:
            pin.updateGeometryPlacements(robot.model, data, robot.visual, vdata, q)
            expected.append(vdata.oMg[k].translation + np.array(lane_offset(lane)))
        np.testing.assert_allclose(poses[:, lane], np.array(expected), atol=1e-6)
        assert np.ptp(poses[:, lane, 0]) > 0.25  # it walks down the stairs
    # The rotations too: Rerun's (x, y, z, w) against Pinocchio's, up to the quaternion's sign.
    quaternions = np.array(_column(entity, "InstancePoses3D:quaternions"))
    for lane, sp in enumerate(real.plans.values()):
        assert sp.configuration is not None
        for row, q in zip(quaternions[:, lane], sp.configuration[::step], strict=True):
            pin.updateGeometryPlacements(robot.model, data, robot.visual, vdata, q)
            expected_q = pin.Quaternion(vdata.oMg[k].rotation).coeffs()  # (x, y, z, w)
            assert min(np.abs(row - expected_q).max(), np.abs(row + expected_q).max()) < 1e-6
    scales = np.array(_column(entity, "InstancePoses3D:scales"))
    np.testing.assert_allclose(scales, np.broadcast_to(visual[k].meshScale, scales.shape))


def test_a_real_robots_joint_plots_are_its_own_joints(talos: tuple) -> None:
    """Named as its model names them, the configuration's own columns (not the planar theta1-4)."""
    real, by_path, _ = talos
    names = [name for leg in real.robot.description.legs for name in leg.joints]
    columns = [q for _, q in real.robot.leg_joints]
    for name, sp in real.plans.items():
        assert sp.configuration is not None
        (lines,) = [c for c in by_path[f"/{name}/joints/angle"] if c.is_static]
        assert lines.to_record_batch().column("SeriesLines:names").to_pylist() == [names]
        angles = np.array(_column(by_path[f"/{name}/joints/angle"], "Scalars:scalars"))
        np.testing.assert_array_equal(angles, sp.configuration[:, columns])


def test_rerun_verifies_a_real_robots_recording(talos: tuple, tmp_path: Path) -> None:
    """Meshes, instance poses and URDF-less joints of a real robot: a file Rerun itself accepts."""
    path = tmp_path / "talos.rrd"
    path.write_bytes(talos[2])
    test_rerun_verifies_the_file(path)


def test_a_mesh_warning_sits_beside_each_strategys_phases(talos: tuple, monkeypatch: pytest.MonkeyPatch) -> None:
    """A robot whose meshes Rerun cannot open still shows every phase: the warning is one more
    row of the log at t = 0, not a static entry that would replace the log."""
    import stairs.service.robot_meshes as robot_meshes

    real = talos[0]
    monkeypatch.setattr(robot_meshes, "MESH_TYPES", {})
    by_path = _by_path(build_recording(real))
    for name, sp in real.plans.items():
        chunks = by_path[f"/{name}/events"]
        assert not any(c.is_static for c in chunks)
        texts = [t for c in chunks for t in c.to_record_batch().column("TextLog:text").to_pylist()]
        flat = [x for t in texts for x in (t if isinstance(t, list) else [t])]
        warnings = [x for x in flat if x.startswith("meshes Rerun cannot open")]
        assert len(warnings) == 1
        assert len(flat) == 1 + len(sp.events)  # every phase kept beside it


def test_meshes_rerun_cannot_open_are_listed_not_dropped() -> None:
    import rerun as rr

    from stairs.robot.real_robot import RealRobot
    from stairs.service.robot_meshes import log_robot_meshes

    robot = RealRobot.load("romeo")  # Collada meshes: Rerun's Asset3D does not read them
    rec = rr.RecordingStream("test-skipped", send_properties=False)
    stream = rr.binary_stream(recording=rec)
    q = np.tile(robot.neutral(), (2, 1))
    skipped = log_robot_meshes(rec, "/robot", robot, [q], [np.zeros(3)], np.array([0.0, 0.1]))
    assert skipped == [o.name for o in robot.visual.geometryObjects]
    rec.flush()
    assert stream.read() is not None


@pytest.mark.slow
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


def _static_frames(by_path: dict[str, list]) -> dict[str, set[str]]:
    """Each transform frame set by a static transform, and the entities that set it."""
    out: dict[str, set[str]] = {}
    for path, chunks in by_path.items():
        for chunk in chunks:
            batch = chunk.to_record_batch()
            if chunk.is_static and "Transform3D:child_frame" in batch.schema.names:
                for row in batch.column("Transform3D:child_frame").to_pylist():
                    for frame in row or []:
                        out.setdefault(frame, set()).add(path)
    return out


def test_no_frame_is_placed_statically_by_two_entities(chunks: dict[str, list], box_biped_plan: Plan) -> None:
    """The viewer refuses the second ("frame ... was already statically associated with
    /<s>/tf_static") and marks the 3D view with a red "!": a joint that never moves (the
    paper robot's torso) was logged static on top of the transform UrdfTree writes for it."""
    for by_path in (chunks, _by_path(build_recording(box_biped_plan))):
        frames = _static_frames(by_path)
        assert frames  # UrdfTree's own static transforms are there
        twice = {frame: paths for frame, paths in frames.items() if len(paths) > 1}
        assert twice == {}
    # The torso still stands where the plan has it: logged once, on the timeline.
    torso = chunks["/brachistochrone/urdf_joints/torso"]
    assert not any(c.is_static for c in torso)
    assert _times(torso).size == 1


def test_the_stairs_are_solid_treads_as_wide_as_every_lane(chunks: dict[str, list], small_plan: Plan) -> None:
    stairs = small_plan.stairs
    ((centres,),) = [_column(chunks["/stairs"], "Boxes3D:centers")]
    halves = np.array(_column(chunks["/stairs"], "Boxes3D:half_sizes")[0])
    centres = np.array(centres)
    assert _column(chunks["/stairs"], "Boxes3D:fill_mode") == [[3]]  # FillMode.Solid
    assert centres.shape == (stairs.steps + 1, 3)
    tops, bottoms = centres[:, 2] + halves[:, 2], centres[:, 2] - halves[:, 2]
    np.testing.assert_allclose(tops, -stairs.rise * np.arange(stairs.steps + 1), atol=1e-6)
    np.testing.assert_allclose(bottoms, bottoms[0], atol=1e-6)
    # Each tread ends at its nosing, and the next starts there: one solid staircase.
    fronts = centres[:, 0] + halves[:, 0]
    np.testing.assert_allclose(fronts[:-1], [stairs.nosing(k) for k in range(stairs.steps)], atol=1e-6)
    np.testing.assert_allclose(centres[1:, 0] - halves[1:, 0], fronts[:-1], atol=1e-6)
    lanes = len(small_plan.plans)
    assert np.all(centres[:, 1] - halves[:, 1] < 0.0)
    assert np.all(centres[:, 1] + halves[:, 1] > (lanes - 1) * LANE_WIDTH)


def test_zmp_points_are_sized_in_screen_points(chunks: dict[str, list], small_plan: Plan) -> None:
    """A radius in metres was too small to see unless the view was maximised."""
    for name in small_plan.plans:
        for entity in ("zmp/point", "zmp/multibody_point"):
            (radius,) = [r for c in chunks[f"/{name}/{entity}"] if c.is_static
                         for r in c.to_record_batch().column("Points3D:radii").to_pylist()]  # fmt: skip
            assert radius[0] <= -5.0  # negative: UI points, at least 5 of them


def _blueprint(rrd: Path) -> tuple[dict[str, dict], dict[str, dict], str]:
    """The recording's blueprint read back: views and containers by id, and the root's id."""
    reader = RrdReader(rrd)
    (entry,) = reader.blueprints()
    views: dict[str, dict] = {}
    containers: dict[str, dict] = {}
    root = ""
    for chunk in reader.store(store=entry).stream().to_chunks():
        path, batch = str(chunk.entity_path), chunk.to_record_batch()
        values = {n.split(":", 1)[1]: batch.column(n).to_pylist()[0] for n in batch.schema.names if ":" in n}
        parts = path.strip("/").split("/")
        if parts[0] == "view" and len(parts) == 2:
            views.setdefault(parts[1], {}).update(values)
        elif parts[0] == "view":
            views.setdefault(parts[1], {})["query"] = values.get("query")
        elif parts[0] == "container":
            containers[parts[1]] = values
        elif parts[0] == "viewport":
            root = str(uuid.UUID(bytes=bytes(values["root_container"][0])))
    return views, containers, root


def test_one_scene_a_tab_per_strategy_with_its_own_phases_and_a_wide_metrics_panel(rrd: Path, small_plan: Plan) -> None:
    views, containers, root = _blueprint(rrd)
    top = containers[root]
    kinds = {v: views[v.split("/")[1]]["class_identifier"][0] if v.startswith("view/") else "container"
             for v in top["contents"]}  # fmt: skip
    assert list(kinds.values()) == ["3D", "container", "TextDocument"]
    shares = top["col_shares"]
    assert shares[2] / sum(shares) >= 0.2  # the metrics panel: a fifth of the width or more
    # The phase log of each strategy sits in that strategy's tab, showing only its events.
    tabs = containers[top["contents"][1].split("/")[1]]
    for name, tab_id in zip(small_plan.plans, tabs["contents"], strict=True):
        tab = containers[tab_id.split("/")[1]]
        assert tab["display_name"] == [name]
        logs = [
            views[v.split("/")[1]] for v in tab["contents"] if views[v.split("/")[1]]["class_identifier"] == ["TextLog"]
        ]
        assert [log["space_origin"] for log in logs] == [[f"/{name}/events"]]


def test_the_top_view_draws_the_com_and_zmp_over_each_frames_support(talos: tuple) -> None:
    """TALOS: the CoM and the 3-D checks' multibody ZMP in x-y at every animation frame, the
    robot's left up; each frame's support a closed outline of the soles' touching hull, which
    the multibody ZMP of a frame lies in or beyond as the 3-D check says."""
    from stairs.planning.support_region import SupportRegion
    from stairs.simulation.support_polygon import margin

    real, by_path, _ = talos
    for name, sp in real.plans.items():
        frames = np.arange(0, sp.t.size, max(1, round(1.0 / (float(sp.t[1] - sp.t[0]) * ANIMATION_RATE_HZ))))
        com = np.array(_column(by_path[f"/{name}/top/com"], "Points2D:positions"))[:, 0]
        assert com == pytest.approx(np.column_stack([sp.com[frames, 0], -sp.com[frames, 1]]), abs=1e-6)
        zmp = np.array(_column(by_path[f"/{name}/top/zmp"], "Points2D:positions"))[:, 0]
        strips = [np.array(s[0]) for s in _column(by_path[f"/{name}/top/support"], "LineStrips2D:strips")]
        assert len(strips) == len(zmp) == frames.size
        region = SupportRegion.of(real.robot, sp.points, real.feet.contact, float(sp.t[1] - sp.t[0]))
        d = sp.physics.dynamics
        for k, i in enumerate(frames):
            assert np.allclose(strips[k][0], strips[k][-1])
            assert np.allclose(strips[k][:-1], np.column_stack([region.polygon(i)[:, 0], -region.polygon(i)[:, 1]]))
            row = np.flatnonzero(d.index == i)
            if row.size:  # a checked sample: the drawn ZMP is the check's, its margin the check's
                ground = np.array([zmp[k][0], -zmp[k][1]])
                assert ground == pytest.approx(d.zmp[row[0]], abs=1e-6)  # rerun stores float32
                assert margin(region.polygon(i), ground) == pytest.approx(d.support_margin[row[0]], abs=2e-3)
