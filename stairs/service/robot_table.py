"""The table of known robots and their derived sagittal geometry (``stairs robots``)."""

from __future__ import annotations

import pinocchio as pin

from stairs.robot.catalogue import PAPER_ROBOT, REAL_ROBOTS
from stairs.robot.paper_robot import PaperRobot

__all__ = ["robot_table"]

_HEADER = (
    "| robot | mass [kg] | thigh [m] | shank [m] | ankle height [m] | foot ahead / behind ankle [m] "
    "| hip height max / min [m] | knee limit [rad] | ankle dorsi- / plantar-flexion [rad] | toe joint "
    "| toe-off theta_b [rad] | landing theta_l [rad] | theta_b alternatives [rad] | theta_l alternatives [rad] "
    "| hip lowers from (t_lower) | default ik | default balance |"
)


def robot_table() -> str:
    """Markdown table: the paper's biped (Table I) and each real robot, geometry by Pinocchio FK."""
    from stairs.robot.real_robot import RealRobot  # loads example-robot-data

    paper = PaperRobot()
    p = paper.parameters
    rows = [
        _HEADER,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        f"| {PAPER_ROBOT} (Table I) | {p.total_mass:.1f} | {p.l1:.3f} | {p.l2:.3f} | 0 | {p.l6 + p.l7:.3f} / 0 "
        f"| {p.l1 + p.l2:.3f} / - | - | - | yes | {paper.toe_off:.3f} | {paper.toe_off:.3f} | - | - "
        f"| the step's start | {paper.default_ik} | {paper.default_balance} |",
    ]
    for name in REAL_ROBOTS:
        r = RealRobot.load(name)
        g = r.geometry
        landing = REAL_ROBOTS[name].landing if REAL_ROBOTS[name].landing is not None else r.toe_off
        alternatives = ", ".join(f"{a:.3f}" for a in REAL_ROBOTS[name].toe_off_alternatives) or "-"
        landings = ", ".join(f"{a:.3f}" for a in REAL_ROBOTS[name].landing_alternatives) or "-"
        lowers = "lift-off (t2)" if REAL_ROBOTS[name].lowers_at_lift_off else "the step's start"
        rows.append(
            f"| {name} | {pin.computeTotalMass(r.model):.1f} | {g.thigh:.3f} | {g.shank:.3f} | {g.ankle_height:.3f} "
            f"| {g.foot_front:.3f} / {g.foot_back:.3f} | {g.hip_height_max:.3f} / {g.hip_height_min:.3f} "
            f"| {g.knee_limit:.3f} | {g.ankle_dorsiflexion:.3f} / {g.ankle_plantarflexion:.3f} "
            f"| {'yes' if r.toe_joint else 'no'} | {r.toe_off:.3f} | {landing:.3f} | {alternatives} | {landings} "
            f"| {lowers} | {r.default_ik} | {r.default_balance} |"
        )
    return "\n".join(rows)
