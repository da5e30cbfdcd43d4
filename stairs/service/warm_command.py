"""``stairs warm``: train and cache ahead what the default plan would otherwise train on first use."""

from __future__ import annotations

import argparse
import time

__all__ = ["warm_command"]


def warm_command(args: argparse.Namespace) -> int:
    """Train (or find in the cache) the ``neural-amortised`` network of each leg of the paper's
    robot for ``args.ik_seed``, the default solver, so that the first plan of a fresh machine or
    container does not pay its training (about 5 s here); prints where it is kept. Each robot
    of ``args.robots`` gets its whole-body IK's leg seed networks the same way (about 14 s)."""
    import torch

    from stairs.ik.network_cache import NetworkCache
    from stairs.ik.workspace_network import WorkspaceNetwork
    from stairs.robot.paper_robot import PaperRobot

    robot = PaperRobot()
    cache = NetworkCache.current()
    legs = {robot.parameters.leg(k) for k in (1, 2)}  # one network per leg geometry
    for leg in legs:
        key = WorkspaceNetwork.key(leg, args.ik_seed)
        found = cache.path(key).is_file()
        start = time.perf_counter()
        WorkspaceNetwork.for_leg(leg, args.ik_seed, torch.device("cpu"))
        how = "found" if found else f"trained in {time.perf_counter() - start:.1f} s"
        print(f"neural-amortised network (thigh {leg.thigh:g} m, shank {leg.shank:g} m, seed {args.ik_seed}): "
              f"{how}, {cache.path(key)}")  # fmt: skip
    for name in args.robots:
        _warm_robot(name)
    return 0


def _warm_robot(name: str) -> None:
    """A real robot's leg seed networks (``BatchedWholeBodyIK``'s learned first guess), trained
    by planning it once, briefly (which also checks that it plans)."""
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    request = {"robot": {"name": name}, "stairs": {"steps": 1}, "rate_hz": 50, "strategies": ["circular"]}
    start = time.perf_counter()
    plan(parse_request(request).to_config())
    print(f"{name}: leg seed networks ready in {time.perf_counter() - start:.1f} s (trained where not cached)")
