"""``stairs warm``: train and cache ahead what the default plan would otherwise train on first use."""

from __future__ import annotations

import argparse
import time

__all__ = ["warm_command"]


def warm_command(args: argparse.Namespace) -> int:
    """Train (or find in the cache) the ``neural-amortised`` network of each leg of the paper's
    robot for ``args.ik_seed``, the default solver, so that the first plan of a fresh machine or
    container does not pay its training (about 5 s here); prints where it is kept."""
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
    return 0
