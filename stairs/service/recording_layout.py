"""Where a recording's parts go: the strategies' lanes in the scene and the viewer's layout.

One 3D scene holds every strategy, each walking down its own lane; beside it a tab per
strategy with its joint series, hip height and ZMP, a top view (the support polygon, the CoM
and the ZMP in x-y) and its own phase log; on the right the
metrics table, one row per metric, so that every metric shows in a narrow panel.
"""

from __future__ import annotations

import rerun.blueprint as rrb

__all__ = ["LANE_WIDTH", "blueprint", "camera", "lane_offset"]

LANE_WIDTH = 1.2
"""[m] between the strategies' lanes (y): wider than any catalogue robot's stance (TALOS's feet
are 0.17 m apart, its hips 0.35 m wide)."""


def lane_offset(lane: int) -> tuple[float, float, float]:
    """[m] the translation of lane ``lane`` (0 for the first strategy) in the scene."""
    return (0.0, lane * LANE_WIDTH, 0.0)


def camera(x: tuple[float, float], z: tuple[float, float], lanes: int) -> tuple[list[float], list[float]]:
    """[m] an eye and the point it looks at that frame stairs spanning ``x`` and ``z`` (low,
    high) and ``lanes`` lanes: from the side of the first lane, ahead of the top, a little above."""
    middle = [0.5 * (x[0] + x[1]), 0.5 * (lanes - 1) * LANE_WIDTH, 0.5 * (z[0] + z[1])]
    span = max(x[1] - x[0], lanes * LANE_WIDTH)
    eye = [middle[0] - 0.35 * span, middle[1] - 0.9 * span, z[1] + 0.5 * span]
    return eye, middle


def blueprint(strategies: list[str], urdf_name: str | None, view: tuple[list[float], list[float]]) -> rrb.Blueprint:
    """The layout for ``strategies``; ``urdf_name`` is the entity-path part of a robot shown
    through its URDF (None for one shown by its meshes, under ``/robot``); ``view`` the 3D
    view's eye and target [m] (:func:`camera`)."""
    robot = [f"/{s}/{urdf_name}/**" for s in strategies] if urdf_name is not None else ["/robot/**"]
    lanes = [
        path
        for s in strategies
        for path in (
            f"/{s}/urdf_joints/**",
            f"/{s}/tf_static",
            f"/{s}/urdf_root",
            f"/{s}/robot/**",
            f"/{s}/paths/**",
            f"/{s}/zmp/point",
            f"/{s}/zmp/multibody_point",
            f"/{s}/support/**",
            f"/{s}/sim/**",
        )
    ]
    scene = rrb.Spatial3DView(
        name="descent: " + ", ".join(strategies),
        origin="/",
        contents=["/stairs", *robot, *lanes],
        eye_controls=rrb.EyeControls3D(position=view[0], look_target=view[1], eye_up=[0.0, 0.0, 1.0]),
    )
    tabs = [
        rrb.Vertical(
            rrb.TimeSeriesView(name=f"{s}: joint angles [rad]", origin=f"/{s}/joints/angle"),
            rrb.TimeSeriesView(name=f"{s}: velocities [rad/s]", origin=f"/{s}/joints/velocity"),
            rrb.TimeSeriesView(name=f"{s}: accelerations [rad/s^2]", origin=f"/{s}/joints/acceleration"),
            rrb.TimeSeriesView(name=f"{s}: jerks [rad/s^3]", origin=f"/{s}/joints/jerk"),
            rrb.TimeSeriesView(
                name=f"{s}: hip height, ZMP, support [m]",
                contents=[f"/{s}/hip/**", f"/{s}/zmp/x", f"/{s}/zmp/multibody_x"],
            ),
            rrb.Spatial2DView(name=f"{s}: top view, CoM and ZMP over the support [m] (left up)", origin=f"/{s}/top"),
            rrb.TextLogView(name=f"{s}: phases", origin=f"/{s}/events"),
            name=s,
        )
        for s in strategies
    ]
    metrics = rrb.TextDocumentView(name="metrics (paper's Table IV in parentheses)", origin="/metrics")
    return rrb.Blueprint(
        rrb.Horizontal(scene, rrb.Tabs(*tabs), metrics, column_shares=[9, 8, 6]),
        collapse_panels=True,
    )
