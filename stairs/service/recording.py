"""Rerun recording of a plan: stairs, the robot from its URDF, paths, ZMP, phases, series.

Entity tree (one subtree per strategy ``<s>``):

- ``/stairs``: the stair outline, static.
- ``/metrics``: the comparison table as a markdown text document, static.
- ``/<s>/<urdf name>/...``: a robot that comes with a URDF reading no file (the paper's,
  ``paper_toe_foot``; a request's URDF robot, under its ``<robot name>``) loaded through rerun's
  URDF support, static geometry; ``/<s>/urdf_joints/<joint>``: its joint transforms on the ``t``
  timeline; ``/<s>/urdf_root``: its root frame (moving on ``t`` for a free-flying base).
- ``/<s>/<robot>/<object>`` instead, for a robot of example-robot-data: each visual mesh of its
  package, moved on ``t`` (:mod:`stairs.service.robot_meshes`).
- ``/<s>/robot/{torso,leg1,leg2}``: the same links as line strips (a light stick figure), on ``t``.
- ``/<s>/paths/{hip,ankle1,ankle2,toe1,toe2}``: point paths at the animation rate, static.
- ``/<s>/zmp/point`` (one-mass, red), ``/<s>/zmp/multibody_point`` (the full model's, orange, on
  the ground plane it is taken on), ``/<s>/support/edges``: both ZMPs and the support polygon on
  the ground, on ``t``.
- ``/<s>/joints/{angle,velocity,acceleration,jerk}``: theta1..theta4 in [rad], [rad/s],
  [rad/s^2], [rad/s^3]; ``/<s>/hip/height`` [m]; ``/<s>/zmp/x`` one-mass ZMP and support edges,
  ``/<s>/zmp/multibody_x`` the multibody ZMP, in [m].
- ``/<s>/events``: phase changes as text log entries.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin
import rerun as rr
import rerun.blueprint as rrb
import rerun.urdf as rru

from stairs.planning.metrics import joint_derivatives
from stairs.planning.plan_result import Plan, StrategyPlan
from stairs.robot.model import JOINT_NAMES
from stairs.service.robot_meshes import log_robot_meshes

__all__ = ["ANIMATION_RATE_HZ", "JOINT_NAMES", "build_recording"]

ANIMATION_RATE_HZ = 50.0
"""[Hz] rate of the animated robot, ZMP, support polygon and the derivative series; the joint
angles keep the plan's full rate."""

_COLORS = {"brachistochrone": (230, 120, 30), "circular": (40, 150, 220), "virtual_slope": (120, 190, 60)}
_CHAINS = (("H", "U"), ("H", "K1", "A1", "S1", "T1"), ("H", "K2", "A2", "S2", "T2"))
_THETAS = ["theta1", "theta2", "theta3", "theta4"]


def _xyz(xz: np.ndarray) -> np.ndarray:
    """Sagittal [x, z] points as 3D [x, 0, z]."""
    xz = np.asarray(xz, dtype=np.float32)
    return np.stack([xz[..., 0], np.zeros_like(xz[..., 0]), xz[..., 1]], axis=-1)


def _entity(plan: Plan) -> str:
    """The entity-path part of the robot's geometry: its URDF's robot name (rerun's URDF
    support), else the robot's name (its meshes)."""
    # rerun escapes the name in the entity path (a slash or a space in it).
    return rr.escape_entity_path_part(plan.robot.urdf_name) if plan.robot.urdf_text is not None else plan.robot.name


def _blueprint(strategies: list[str], robot_name: str) -> rrb.Blueprint:
    scenes = [
        rrb.Spatial3DView(
            name=f"{s}",
            origin="/",
            contents=[
                "/stairs/**",
                f"/{s}/{robot_name}/**",
                f"/{s}/urdf_joints/**",
                f"/{s}/tf_static",
                f"/{s}/urdf_root",
                f"/{s}/robot/**",
                f"/{s}/paths/**",
                f"/{s}/zmp/point",
                f"/{s}/zmp/multibody_point",
                f"/{s}/support/**",
            ],
        )
        for s in strategies
    ]
    tabs = [
        rrb.Vertical(
            rrb.TimeSeriesView(name=f"{s}: joint angles", origin=f"/{s}/joints/angle"),
            rrb.TimeSeriesView(name=f"{s}: velocities", origin=f"/{s}/joints/velocity"),
            rrb.TimeSeriesView(name=f"{s}: accelerations", origin=f"/{s}/joints/acceleration"),
            rrb.TimeSeriesView(name=f"{s}: jerks", origin=f"/{s}/joints/jerk"),
            rrb.TimeSeriesView(
                name=f"{s}: hip height, ZMP, support", contents=[f"/{s}/hip/**", f"/{s}/zmp/x", f"/{s}/zmp/multibody_x"]
            ),
            name=s,
        )
        for s in strategies
    ]
    side = rrb.Vertical(
        rrb.TextDocumentView(name="metrics", origin="/metrics"),
        rrb.TextLogView(name="phases", contents=[f"/{s}/events" for s in strategies]),
    )
    return rrb.Blueprint(
        rrb.Horizontal(rrb.Vertical(*scenes), rrb.Tabs(*tabs), side, column_shares=[4, 3, 1]),
        collapse_panels=True,
    )


def _metrics_markdown(plan: Plan) -> str:
    from stairs.service.table import comparison_table

    return comparison_table({name: sp.metrics.as_dict() for name, sp in plan.plans.items()}, markdown=True)


def _log_urdf(
    rec: rr.RecordingStream, name: str, tree: rru.UrdfTree, model: pin.Model, q: np.ndarray, anim: list
) -> None:
    """A robot from its URDF (rerun's URDF support), each joint of the Pinocchio ``model``
    driven by its column of the configurations ``q`` (frames, nq); a free-flying root moves the
    URDF's root frame."""
    tree.log_urdf_to_recording(rec)
    # Hang the URDF's root frame on the scene's root, where the stairs and paths live.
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
        rec.log(root, rr.Transform3D.from_fields(parent_frame="tf#/", child_frame=child), static=True)
    else:
        rec.log(root, rr.Transform3D(translation=[0.0, 0.0, 0.0], parent_frame="tf#/", child_frame=child), static=True)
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
        if np.ptp(values) == 0.0:  # a joint that never moves (the torso) is logged once
            rec.log(
                f"/{name}/urdf_joints/{joint_name}", joint.compute_transform(float(values[0]), clamp=False), static=True
            )
            continue
        rr.send_columns(
            f"/{name}/urdf_joints/{joint_name}",
            indexes=anim,
            columns=joint.compute_transform_columns(values.tolist(), clamp=False),
            recording=rec,
        )


def _log_strategy(rec: rr.RecordingStream, plan: Plan, sp: StrategyPlan, urdf_path: Path | None) -> None:
    name = sp.strategy
    color = _COLORS.get(name, (200, 200, 200))
    t = sp.t
    dt = float(t[1] - t[0])
    step = max(1, round(1.0 / (dt * ANIMATION_RATE_HZ)))
    frames = np.arange(0, t.size, step)
    anim = [rr.TimeColumn("t", duration=t[frames])]
    full = [rr.TimeColumn("t", duration=t)]

    robot = plan.robot
    if sp.configuration is None:
        raise ValueError(f"{name}: a plan for {robot.name} carries no configuration")
    q = sp.configuration[frames]
    if urdf_path is not None:
        # The prefix is one entity-path part: rerun escapes any slash in it.
        tree = rru.UrdfTree.from_file_path(
            urdf_path,
            entity_path_prefix=name,
            frame_prefix=f"{name}/",
            static_transform_entity_path=f"/{name}/tf_static",
        )
        _log_urdf(rec, name, tree, robot.full_model, q, anim)
    else:
        skipped = log_robot_meshes(rec, f"/{name}/{robot.name}", robot, q, t[frames])
        if skipped:
            rec.log(
                f"/{name}/events",
                rr.TextLog(f"meshes Rerun cannot open, not shown: {', '.join(skipped)}", level="WARN"),
                static=True,
            )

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

    # ZMP and the support polygon's x-extent, on the ground under the hip.
    ground = plan.stairs.surface(sp.points["H"][frames, 0])
    zmp = np.stack([sp.zmp_x[frames], plan.stairs.surface(sp.zmp_x[frames])], axis=1)
    rr.send_columns(f"/{name}/zmp/point", indexes=anim, columns=rr.Points3D.columns(positions=_xyz(zmp)), recording=rec)
    rec.log(f"/{name}/zmp/point", rr.Points3D.from_fields(colors=[(220, 30, 30)], radii=[0.012]), static=True)
    # The full model's ZMP beside the one-mass one, on the ground plane it is taken on.
    multibody = sp.zmp_x_multibody[frames]
    plane = sp.zmp_plane_z[frames]
    rr.send_columns(
        f"/{name}/zmp/multibody_point",
        indexes=anim,
        columns=rr.Points3D.columns(positions=_xyz(np.stack([multibody, plane], axis=1))),
        recording=rec,
    )
    rec.log(
        f"/{name}/zmp/multibody_point", rr.Points3D.from_fields(colors=[(230, 140, 20)], radii=[0.012]), static=True
    )
    lo, hi = sp.support[0][frames], sp.support[1][frames]
    # Each edge on the tread under it (the support may span two treads in double support).
    low_edge = np.stack([lo, plan.stairs.surface(lo)], axis=1)
    high_edge = np.stack([hi, plan.stairs.surface(hi)], axis=1)
    edges = _xyz(np.stack([low_edge, high_edge], axis=1))
    rr.send_columns(
        f"/{name}/support/edges",
        indexes=anim,
        columns=rr.LineStrips3D.columns(strips=edges).partition([1] * frames.size),
        recording=rec,
    )
    rec.log(f"/{name}/support/edges", rr.LineStrips3D.from_fields(colors=[(30, 180, 30)], radii=[0.006]), static=True)

    # Series: angles at the plan's rate, their derivatives at the animation rate.
    rec.log(f"/{name}/joints/angle", rr.SeriesLines(names=_THETAS), static=True)
    rr.send_columns(
        f"/{name}/joints/angle", indexes=full, columns=rr.Scalars.columns(scalars=sp.joints[:, :4]), recording=rec
    )
    derivatives = joint_derivatives(sp.joints[:, :4], dt)
    for label, values in zip(("velocity", "acceleration", "jerk"), derivatives, strict=True):
        rec.log(f"/{name}/joints/{label}", rr.SeriesLines(names=_THETAS), static=True)
        rr.send_columns(
            f"/{name}/joints/{label}", indexes=anim, columns=rr.Scalars.columns(scalars=values[frames]), recording=rec
        )
    rec.log(f"/{name}/hip/height", rr.SeriesLines(names=["hip height above the stairs"]), static=True)
    height = sp.points["H"][frames, 1] - ground
    rr.send_columns(f"/{name}/hip/height", indexes=anim, columns=rr.Scalars.columns(scalars=height), recording=rec)
    rec.log(f"/{name}/zmp/x", rr.SeriesLines(names=["ZMP x (one-mass)", "support min x", "support max x"]), static=True)
    rr.send_columns(
        f"/{name}/zmp/x",
        indexes=anim,
        columns=rr.Scalars.columns(scalars=np.stack([sp.zmp_x[frames], lo, hi], axis=1)),
        recording=rec,
    )
    rec.log(f"/{name}/zmp/multibody_x", rr.SeriesLines(names=["ZMP x (multibody)"]), static=True)
    rr.send_columns(
        f"/{name}/zmp/multibody_x", indexes=anim, columns=rr.Scalars.columns(scalars=multibody), recording=rec
    )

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
    rec.send_blueprint(_blueprint(strategies, _entity(plan)))
    rec.log("/stairs", rr.LineStrips3D([_xyz(plan.stairs.profile())], colors=[(150, 150, 150)]), static=True)
    rec.log("/metrics", rr.TextDocument(_metrics_markdown(plan), media_type=rr.MediaType.MARKDOWN), static=True)
    with tempfile.TemporaryDirectory() as folder:
        urdf_path = None
        if plan.robot.urdf_text is not None:  # the robot comes with a URDF that reads no file
            urdf_path = Path(folder) / f"{plan.robot.name}.urdf"
            urdf_path.write_text(plan.robot.urdf_text)
        for sp in plan.plans.values():
            _log_strategy(rec, plan, sp, urdf_path)
    rec.flush()
    data = stream.read()
    return bytes(data) if data is not None else b""
