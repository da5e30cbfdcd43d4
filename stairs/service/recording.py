"""Rerun recording of a plan: solid stairs, the robot, paths, ZMP, phases, series.

The strategies walk down side by side, each in its own lane of one 3D scene, ``LANE_WIDTH``
apart in y (the ``/<s>`` entity carries the lane's translation). Entity tree:

- ``/stairs``: the stairs as solid blocks, one per tread, as wide as every lane; static.
- ``/metrics``: the comparison table (a row per metric, a column per strategy); static.
- ``/robot/<object>``: a robot of example-robot-data: each visual mesh once, static, with one
  instance pose per strategy on ``t`` (:mod:`stairs.service.robot_meshes`).
- ``/<s>/<urdf name>/...``: instead, a robot that comes with a URDF reading no file (the
  paper's; a request's URDF robot), through rerun's URDF support, per strategy;
  ``/<s>/urdf_joints/<joint>``: its joint transforms on ``t``; ``/<s>/urdf_root``: its root
  frame in the lane (moving on ``t`` for a free-flying base).
- ``/<s>/robot/{torso,leg1,leg2}``: the links as line strips (a light stick figure), on ``t``.
- ``/<s>/paths/{hip,ankle1,ankle2,toe1,toe2}``: point paths at the animation rate, static.
- ``/<s>/zmp/point`` (one-mass, red), ``/<s>/zmp/multibody_point`` (the full model's, orange,
  on the ground plane it is taken on), ``/<s>/support/edges``: on ``t``; the points are sized in
  screen points, so they show at any zoom.
- ``/<s>/joints/{angle,velocity,acceleration,jerk}``: the legs' joints in [rad], [rad/s],
  [rad/s^2], [rad/s^3], named as the robot names them (the paper's theta1..theta4 for its
  robot); ``/<s>/hip/height`` [m]; ``/<s>/zmp/x``, ``/<s>/zmp/multibody_x`` [m].
- ``/<s>/events``: the strategy's phase changes, as text log entries (and MuJoCo's verdict).
- ``/<s>/sim/root_path``, ``/<s>/sim/root``: with ``outputs.simulation``, the root as MuJoCo
  moved it (world position [m], the lane's offset), beside the planned motion.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin
import rerun as rr
import rerun.urdf as rru

from stairs.planning.metrics import joint_derivatives
from stairs.planning.plan_result import Plan, StrategyPlan
from stairs.planning.stairs import LANDING_MARGIN
from stairs.robot.model import JOINT_NAMES
from stairs.service.recording_layout import blueprint, camera, lane_offset
from stairs.service.robot_meshes import log_robot_meshes
from stairs.service.table import metrics_markdown

__all__ = ["ANIMATION_RATE_HZ", "JOINT_NAMES", "build_recording", "joint_series"]

ANIMATION_RATE_HZ = 50.0
"""[Hz] rate of the animated robot, ZMP, support polygon and the derivative series; the joint
angles keep the plan's full rate."""

_COLORS = {"brachistochrone": (230, 120, 30), "circular": (40, 150, 220), "virtual_slope": (120, 190, 60)}
_CHAINS = (("H", "U"), ("H", "K1", "A1", "S1", "T1"), ("H", "K2", "A2", "S2", "T2"))
_STAIR_COLOR = (175, 160, 140)
_FLOOR_DEPTH = 0.05  # [m] the floor slab under the last tread
_ZMP_RADIUS = rr.Radius.ui_points(6.0)


def _xyz(xz: np.ndarray) -> np.ndarray:
    """Sagittal [x, z] points as 3D [x, 0, z]."""
    xz = np.asarray(xz, dtype=np.float32)
    return np.stack([xz[..., 0], np.zeros_like(xz[..., 0]), xz[..., 1]], axis=-1)


def joint_series(plan: Plan, sp: StrategyPlan) -> tuple[list[str], np.ndarray]:
    """The legs' joints as the recording plots them: names and (n, k) angles [rad]. A real
    robot's are its own leg joints from the configuration; the paper robot's its theta1..theta4."""
    own = plan.robot.leg_joints
    if not own:
        return ["theta1", "theta2", "theta3", "theta4"], sp.joints[:, :4]
    if sp.configuration is None:
        raise ValueError(f"{sp.strategy}: a plan for {plan.robot.name} carries no configuration")
    return [name for name, _ in own], sp.configuration[:, [q for _, q in own]]


def _log_stairs(rec: rr.RecordingStream, plan: Plan) -> None:
    """One solid block per tread, from the floor slab's underside to the tread, across every lane."""
    stairs = plan.stairs
    edges = [-LANDING_MARGIN, *(stairs.nosing(k) for k in range(stairs.steps)), float(stairs.profile()[-1, 0])]
    bottom = -stairs.steps * stairs.rise - _FLOOR_DEPTH
    lanes = len(plan.plans)
    y0, y1 = lane_offset(0)[1] - 0.5, lane_offset(lanes - 1)[1] + 0.5
    centres, halves = [], []
    for k in range(stairs.steps + 1):
        top = -k * stairs.rise
        centres.append([0.5 * (edges[k] + edges[k + 1]), 0.5 * (y0 + y1), 0.5 * (top + bottom)])
        halves.append([0.5 * (edges[k + 1] - edges[k]), 0.5 * (y1 - y0), 0.5 * (top - bottom)])
    rec.log(
        "/stairs",
        rr.Boxes3D(centers=centres, half_sizes=halves, colors=[_STAIR_COLOR], fill_mode="solid"),
        static=True,
    )


def _log_urdf(
    rec: rr.RecordingStream, name: str, tree: rru.UrdfTree, model: pin.Model, q: np.ndarray, times: np.ndarray
) -> None:
    """A robot from its URDF (rerun's URDF support), each joint of the Pinocchio ``model``
    driven by its column of the configurations ``q`` (frames, nq) at ``times`` (frames,) [s]; a
    free-flying root moves the
    URDF's root frame. ``UrdfTree`` logs every joint's default transform statically: a joint
    that never moves is logged once on the timeline, since a second static transform of the
    same frame is refused by the viewer."""
    tree.log_to_recording(rec)
    anim = [rr.TimeColumn("t", duration=times)]
    # Hang the URDF's root frame on the strategy's lane.
    root = f"/{name}/urdf_root"
    child = f"{name}/{tree.root_link().name}"
    floating = model.njoints > 1 and model.joints[1].nq == 7
    if floating:
        rr.send_columns(
            root,
            indexes=anim,
            columns=rr.Transform3D.columns(translation=q[:, 0:3], quaternion=q[:, 3:7]),
            recording=rec,
        )
        rec.log(root, rr.Transform3D.from_fields(parent_frame=f"tf#/{name}", child_frame=child), static=True)
    else:
        rec.log(root, rr.Transform3D(translation=[0.0, 0.0, 0.0], parent_frame=f"tf#/{name}", child_frame=child),
                static=True)  # fmt: skip
    for j in range(2 if floating else 1, model.njoints):
        joint_name, idx, nq = model.names[j], model.joints[j].idx_q, model.joints[j].nq
        if nq == 1:
            values = q[:, idx]
        elif nq == 2:  # a continuous joint: (cos, sin) of its angle
            values = np.arctan2(q[:, idx + 1], q[:, idx])
        else:
            continue
        joint = tree.get_joint_by_name(joint_name)
        if joint is None:
            raise KeyError(f"URDF has no joint {joint_name!r}")
        rows = slice(0, 1) if np.ptp(values) == 0.0 else slice(None)
        rr.send_columns(
            f"/{name}/urdf_joints/{joint_name}",
            indexes=[rr.TimeColumn("t", duration=times[rows])],
            columns=joint.compute_transform_columns(values[rows].tolist(), clamp=False),
            recording=rec,
        )


def _log_strategy(rec: rr.RecordingStream, plan: Plan, sp: StrategyPlan, lane: int, urdf_path: Path | None) -> None:
    name = sp.strategy
    color = _COLORS.get(name, (200, 200, 200))
    t = sp.t
    frames = _frames(sp)
    anim = [rr.TimeColumn("t", duration=t[frames])]
    full = [rr.TimeColumn("t", duration=t)]
    rec.log(f"/{name}", rr.Transform3D(translation=lane_offset(lane)), static=True)

    if urdf_path is not None:
        if sp.configuration is None:
            raise ValueError(f"{name}: a plan for {plan.robot.name} carries no configuration")
        # The prefix is one entity-path part: rerun escapes any slash in it.
        tree = rru.UrdfTree.from_file_path(
            urdf_path,
            entity_path_prefix=name,
            frame_prefix=f"{name}/",
            static_transform_entity_path=f"/{name}/tf_static",
        )
        _log_urdf(rec, name, tree, plan.robot.full_model, sp.configuration[frames], t[frames])

    # One (frames, points, 3) array per chain: rerun takes it whole, no per-frame Python objects.
    for label, chain in zip(("torso", "leg1", "leg2"), _CHAINS, strict=True):
        strips = _xyz(np.stack([sp.points[p][frames] for p in chain], axis=1))
        rr.send_columns(
            f"/{name}/robot/{label}",
            indexes=anim,
            columns=rr.LineStrips3D.columns(strips=strips).partition([1] * frames.size),
            recording=rec,
        )
        rec.log(f"/{name}/robot/{label}", rr.LineStrips3D.from_fields(colors=[color], radii=[0.006]), static=True)
    for label, point in (("hip", "H"), ("ankle1", "A1"), ("ankle2", "A2"), ("toe1", "T1"), ("toe2", "T2")):
        path = _xyz(sp.points[point][frames])
        rec.log(f"/{name}/paths/{label}", rr.LineStrips3D([path], colors=[color], radii=[0.002]), static=True)

    # Both ZMPs and the support polygon's x-extent, each on the ground it is taken on.
    zmp = np.stack([sp.zmp_x[frames], plan.stairs.surface(sp.zmp_x[frames])], axis=1)
    rr.send_columns(f"/{name}/zmp/point", indexes=anim, columns=rr.Points3D.columns(positions=_xyz(zmp)), recording=rec)
    rec.log(f"/{name}/zmp/point", rr.Points3D.from_fields(colors=[(220, 30, 30)], radii=_ZMP_RADIUS), static=True)
    multibody = sp.zmp_x_multibody[frames]
    on_plane = np.stack([multibody, sp.zmp_plane_z[frames]], axis=1)
    rr.send_columns(
        f"/{name}/zmp/multibody_point", indexes=anim, columns=rr.Points3D.columns(positions=_xyz(on_plane)),
        recording=rec,
    )  # fmt: skip
    rec.log(
        f"/{name}/zmp/multibody_point", rr.Points3D.from_fields(colors=[(230, 140, 20)], radii=_ZMP_RADIUS), static=True
    )
    lo, hi = sp.support[0][frames], sp.support[1][frames]
    # Each edge on the tread under it (the support may span two treads in double support).
    edges = _xyz(np.stack([np.stack([lo, plan.stairs.surface(lo)], 1), np.stack([hi, plan.stairs.surface(hi)], 1)], 1))
    rr.send_columns(
        f"/{name}/support/edges",
        indexes=anim,
        columns=rr.LineStrips3D.columns(strips=edges).partition([1] * frames.size),
        recording=rec,
    )
    rec.log(f"/{name}/support/edges", rr.LineStrips3D.from_fields(colors=[(30, 180, 30)], radii=[0.006]), static=True)
    _log_top(rec, plan, sp, frames, anim)
    _log_series(rec, plan, sp, frames, anim, full)


def _top(xy: np.ndarray) -> np.ndarray:
    """Ground points (..., 2) [m] as the top view draws them: x to the right, the robot's left
    (+y) up (a 2-D view's v axis points down)."""
    return np.stack([xy[..., 0], -xy[..., 1]], axis=-1)


def _log_top(rec: rr.RecordingStream, plan: Plan, sp: StrategyPlan, frames: np.ndarray, anim: list) -> None:
    """The top view: the support polygon of each frame, the true CoM and the multibody ZMP in
    x-y (a 3-D robot's from its 3-D checks; the planar robot's at y = 0), and their paths."""
    name = sp.strategy
    com = sp.com[:, :2]
    zmp = np.column_stack([sp.zmp_x_multibody, np.zeros(sp.t.size)])
    if sp.physics is not None:
        d = sp.physics.dynamics
        zmp = np.column_stack([np.interp(sp.t, d.t, d.zmp[:, 0]), np.interp(sp.t, d.t, d.zmp[:, 1])])
    if plan.robot.three_dimensional:
        from stairs.planning.support_region import SupportRegion

        region = SupportRegion.of(plan.robot, sp.points, plan.feet.contact, float(sp.t[1] - sp.t[0]))
        outlines = [region.polygon(int(i)) for i in frames]
        outlines = [np.vstack([c, c[:1]]) if len(c) else np.zeros((0, 2)) for c in outlines]
    else:  # the planar feet: the support interval on the middle line
        outlines = [np.array([[sp.support[0][i], 0.0], [sp.support[1][i], 0.0]]) for i in frames]
    rr.send_columns(
        f"/{name}/top/support", indexes=anim,
        columns=rr.LineStrips2D.columns(strips=[_top(c) for c in outlines]).partition([1] * frames.size),
        recording=rec,
    )  # fmt: skip
    rec.log(f"/{name}/top/support", rr.LineStrips2D.from_fields(colors=[(30, 180, 30)], radii=[0.002]), static=True)
    for label, series, colour in (("com", com, (40, 90, 220)), ("zmp", zmp, (230, 140, 20))):
        rr.send_columns(
            f"/{name}/top/{label}", indexes=anim, columns=rr.Points2D.columns(positions=_top(series[frames])),
            recording=rec,
        )  # fmt: skip
        rec.log(f"/{name}/top/{label}", rr.Points2D.from_fields(colors=[colour], radii=[0.006]), static=True)
        rec.log(
            f"/{name}/top/{label}_path",
            rr.LineStrips2D([_top(series[frames])], colors=[colour], radii=[0.001]),
            static=True,
        )


def _frames(sp: StrategyPlan) -> np.ndarray:
    """The samples shown at :data:`ANIMATION_RATE_HZ`."""
    dt = float(sp.t[1] - sp.t[0])
    return np.arange(0, sp.t.size, max(1, round(1.0 / (dt * ANIMATION_RATE_HZ))))


def _log_series(
    rec: rr.RecordingStream, plan: Plan, sp: StrategyPlan, frames: np.ndarray, anim: list, full: list
) -> None:
    """Angles at the plan's rate, their derivatives, hip height and ZMP at the animation rate, events."""
    name = sp.strategy
    names, angles = joint_series(plan, sp)
    rec.log(f"/{name}/joints/angle", rr.SeriesLines(names=names), static=True)
    rr.send_columns(f"/{name}/joints/angle", indexes=full, columns=rr.Scalars.columns(scalars=angles), recording=rec)
    for label, values in zip(("velocity", "acceleration", "jerk"), joint_derivatives(angles, float(sp.t[1] - sp.t[0])),
                             strict=True):  # fmt: skip
        rec.log(f"/{name}/joints/{label}", rr.SeriesLines(names=names), static=True)
        rr.send_columns(
            f"/{name}/joints/{label}", indexes=anim, columns=rr.Scalars.columns(scalars=values[frames]), recording=rec
        )
    hip = sp.points["H"][frames]
    rec.log(f"/{name}/hip/height", rr.SeriesLines(names=["hip height above the stairs"]), static=True)
    height = hip[:, 1] - plan.stairs.surface(hip[:, 0])
    rr.send_columns(f"/{name}/hip/height", indexes=anim, columns=rr.Scalars.columns(scalars=height), recording=rec)
    lo, hi = sp.support[0][frames], sp.support[1][frames]
    rec.log(f"/{name}/zmp/x", rr.SeriesLines(names=["ZMP x (one-mass)", "support min x", "support max x"]), static=True)
    rr.send_columns(
        f"/{name}/zmp/x", indexes=anim, columns=rr.Scalars.columns(scalars=np.stack([sp.zmp_x[frames], lo, hi], 1)),
        recording=rec,
    )  # fmt: skip
    rec.log(f"/{name}/zmp/multibody_x", rr.SeriesLines(names=["ZMP x (multibody)"]), static=True)
    rr.send_columns(
        f"/{name}/zmp/multibody_x", indexes=anim, columns=rr.Scalars.columns(scalars=sp.zmp_x_multibody[frames]),
        recording=rec,
    )  # fmt: skip
    events = sp.events
    rr.send_columns(
        f"/{name}/events",
        indexes=[rr.TimeColumn("t", duration=[e.time for e in events])],
        columns=rr.TextLog.columns(text=[f"leg {e.leg}: {e.name}" for e in events], level=["INFO"] * len(events)),
        recording=rec,
    )


def build_recording(plan: Plan, recording_id: str | None = None) -> bytes:
    """The plan as one complete .rrd file, returned as bytes (see the module doc for its layout)."""
    rec = rr.RecordingStream("stairs", recording_id=recording_id, send_properties=False)
    stream = rr.binary_stream(recording=rec)
    strategies = list(plan.plans)
    urdf_name = rr.escape_entity_path_part(plan.robot.urdf_name) if plan.robot.urdf_text is not None else None
    profile = plan.stairs.profile()
    view = camera((float(profile[0, 0]), float(profile[-1, 0])), (float(profile[-1, 1]), 0.0), len(strategies))
    rec.send_blueprint(blueprint(strategies, urdf_name, view))
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    _log_stairs(rec, plan)
    metrics = {name: sp.metrics.as_dict() for name, sp in plan.plans.items()}
    rec.log("/metrics", rr.TextDocument(metrics_markdown(metrics), media_type=rr.MediaType.MARKDOWN), static=True)
    with tempfile.TemporaryDirectory() as folder:
        urdf_path = None
        if plan.robot.urdf_text is not None:  # the robot comes with a URDF that reads no file
            urdf_path = Path(folder) / f"{plan.robot.name}.urdf"
            urdf_path.write_text(plan.robot.urdf_text)
        for lane, sp in enumerate(plan.plans.values()):
            _log_strategy(rec, plan, sp, lane, urdf_path)
            if sp.simulation is not None:
                _log_simulation(rec, sp)
    if plan.robot.urdf_text is None:
        _log_meshes(rec, plan)
    rec.flush()
    data = stream.read()
    return bytes(data) if data is not None else b""


def _log_simulation(rec: rr.RecordingStream, sp: StrategyPlan) -> None:
    """The root as MuJoCo moved it (``outputs.simulation``), in the strategy's lane beside the
    planned one, and the verdict in the phase log when it came."""
    name, report = sp.strategy, sp.simulation
    rec.log(
        f"/{name}/sim/root_path", rr.LineStrips3D([report.root], colors=[(230, 60, 40)], radii=[0.003]), static=True
    )
    rr.send_columns(
        f"/{name}/sim/root", indexes=[rr.TimeColumn("t", duration=report.t)],
        columns=rr.Points3D.columns(positions=report.root), recording=rec,
    )  # fmt: skip
    rec.log(f"/{name}/sim/root", rr.Points3D.from_fields(colors=[(230, 60, 40)], radii=_ZMP_RADIUS), static=True)
    if report.standing:
        verdict, level, at = "MuJoCo: reached the bottom standing", "INFO", float(report.t[-1])
    elif report.fall_time is not None:
        verdict, level, at = (
            f"MuJoCo: fell (the root tilted or dropped), {report.as_dict()['model']}",
            "WARN",
            report.fall_time,
        )
    else:
        verdict, level, at = "MuJoCo: stopped short of the bottom", "WARN", float(report.t[-1])
    rr.send_columns(
        f"/{name}/events", indexes=[rr.TimeColumn("t", duration=[at])],
        columns=rr.TextLog.columns(text=[verdict], level=[level]), recording=rec,
    )  # fmt: skip


def _log_meshes(rec: rr.RecordingStream, plan: Plan) -> None:
    """A robot of example-robot-data: its meshes once, an instance per strategy's lane."""
    plans = list(plan.plans.values())
    frames = _frames(plans[0])
    configurations = []
    for sp in plans:
        if sp.configuration is None:
            raise ValueError(f"{sp.strategy}: a plan for {plan.robot.name} carries no configuration")
        configurations.append(sp.configuration[frames])
    offsets = [np.asarray(lane_offset(k)) for k in range(len(plans))]
    skipped = log_robot_meshes(rec, "/robot", plan.robot, configurations, offsets, plans[0].t[frames])
    if skipped:
        # On the timeline at its start: a static entry would replace the whole phase log.
        text = f"meshes Rerun cannot open, not shown: {', '.join(skipped)}"
        for sp in plans:
            rr.send_columns(
                f"/{sp.strategy}/events",
                indexes=[rr.TimeColumn("t", duration=[0.0])],
                columns=rr.TextLog.columns(text=[text], level=["WARN"]),
                recording=rec,
            )
