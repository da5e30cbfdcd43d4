"""The request flags shared by ``stairs plan`` and ``stairs request``, merged into the request JSON."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from stairs.exceptions import StairsError
from stairs.planning.balance import BALANCE_MODES

__all__ = ["add_request_flags", "request_data", "section"]


def add_request_flags(p: argparse.ArgumentParser, outputs: bool = True) -> None:
    """The request's flags; ``outputs``: and the files a plan is written to (``stairs simulate``
    writes none of them: it has its own)."""
    from stairs.ik import SOLVERS
    from stairs.planning.hip import STRATEGIES
    from stairs.robot.catalogue import ROBOT_NAMES

    p.add_argument("--config", type=Path, help="request as a JSON file; flags below override it")
    p.add_argument(
        "--robot", help=f"robot: {', '.join(ROBOT_NAMES)} (default {ROBOT_NAMES[0]}; stairs robots describes them)"
    )
    p.add_argument(
        "--urdf",
        type=Path,
        help="plan for the biped in this URDF file (robot.name 'urdf'; its text goes in the request, meshes are "
        "left out); needs --legs",
    )
    p.add_argument(
        "--legs", type=Path, help="JSON file: the URDF robot's two legs (robot.legs; docs/examples/box_biped_legs.json)"
    )
    p.add_argument("--rise", type=float, help="stair rise [m] (default 0.17)")
    p.add_argument("--tread", type=float, help="stair tread [m] (default 0.29)")
    p.add_argument("--steps", type=int, help="number of rises (default 3)")
    p.add_argument(
        "--strategy",
        action="append",
        dest="strategies",
        help=f"hip strategy: {', '.join(STRATEGIES)} (repeatable; default all)",
    )
    p.add_argument("--rate", type=float, dest="rate_hz", help="sampling rate [Hz] (default 1000)")
    p.add_argument(
        "--ik",
        help=f"inverse-kinematics solver: {', '.join(SOLVERS)} "
        "(default: neural-amortised for the paper's robot, analytic for the others)",
    )
    p.add_argument("--ik-seed", type=int, dest="ik_seed", help="seed of the neural IK solvers (default 0)")
    p.add_argument(
        "--balance",
        choices=BALANCE_MODES,
        help="lipm: the paper's one-mass plan (its Table IV); multibody: the hip moved until the "
        "full model's ZMP is 1 cm inside the feet, or refused (the paper robot's default); multibody_3d: a "
        "3-D robot's hip moved in x and sideways until that holds in the soles' 3-D polygon, the 3-D checks as "
        "constraints (every 3-D robot's default)",
    )
    p.add_argument(
        "--theta-c0",
        dest="theta_c0",
        help="cycloid start parameter [rad] in [pi, 2 pi), or 'derive' to compute it from the stairs "
        "(default pi + 0.01, Table III); the swing's fit keeps it where the foot clears the stairs by 1 cm, "
        "else adapts it (the result's swings say so)",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    if not outputs:
        p.set_defaults(series_format=None, json_path=None, arrow_path=None, rrd=None)
        return
    p.add_argument(
        "--format",
        choices=("json", "arrow"),
        dest="series_format",
        help="where the per-sample series go: the JSON (default), or an Arrow IPC stream beside it (plan.arrow)",
    )
    p.add_argument("--json", type=Path, dest="json_path", help="write the result JSON here")
    p.add_argument("--arrow", type=Path, dest="arrow_path", help="write the Arrow series here (implies --format arrow)")
    p.add_argument("--rrd", type=Path, help="write a rerun recording (.rrd) here")


def section(data: dict[str, Any], key: str) -> dict[str, Any]:
    """``data[key]`` to merge flags into; a non-object there is a schema error, not a crash."""
    value = data.get(key)
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise StairsError(key, f"must be a JSON object, got {type(value).__name__}")
    return dict(value)


def _read(flag: str, path: Path) -> str:
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise StairsError(flag, f"cannot read {path}: {getattr(err, 'strerror', None) or err}") from None


def request_data(args: argparse.Namespace, base: dict[str, Any] | None = None) -> dict[str, Any]:
    """The request the flags describe: ``--config``'s (or ``base``, a request already read), the
    other flags over it."""
    data: dict[str, Any] = dict(base or {})
    if args.config is not None:
        text = _read("config", args.config)
        from stairs.planning.request import load_json

        try:
            config = load_json(text)
        except StairsError as err:
            raise StairsError("config", f"{args.config}: {err.reason}") from None
        if not isinstance(config, dict):
            raise StairsError("config", f"{args.config} must hold a JSON object")
        data.update(config)  # its sections over ``base``'s
    if args.robot is not None:
        data["robot"] = {**section(data, "robot"), "name": args.robot}
    # The CLI reads the files named on its own command line; the request carries their text.
    if args.urdf is not None:
        data["robot"] = {**section(data, "robot"), "name": "urdf", "urdf": _read("urdf", args.urdf)}
    if args.legs is not None:
        from stairs.planning.request import load_json

        try:
            legs = load_json(_read("legs", args.legs))
        except StairsError as err:
            raise StairsError("legs", f"{args.legs}: {err.reason}") from None
        data["robot"] = {**section(data, "robot"), "legs": legs}
    flags = {k: getattr(args, k) for k in ("rise", "tread", "steps") if getattr(args, k) is not None}
    if flags:
        data["stairs"] = {**section(data, "stairs"), **flags}
    if args.theta_c0 is not None:
        foot = section(data, "foot")
        if args.theta_c0 == "derive":
            foot["theta_c0"] = None
        else:
            try:
                foot["theta_c0"] = float(args.theta_c0)
            except ValueError:
                raise StairsError(
                    "foot.theta_c0", f"must be a number in rad or 'derive', got {args.theta_c0!r}"
                ) from None
        data["foot"] = foot
    for key in ("strategies", "rate_hz", "ik", "ik_seed", "balance"):
        value = getattr(args, key)
        if value is not None:
            data[key] = value
    chosen = "arrow" if args.arrow_path is not None else args.series_format
    if chosen is not None:
        data["outputs"] = {**section(data, "outputs"), "format": chosen}
    return data
