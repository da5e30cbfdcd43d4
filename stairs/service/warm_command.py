"""``stairs warm``: train and fit ahead, on disk, what the default plan would otherwise make on first use."""

from __future__ import annotations

import argparse
import time

__all__ = ["warm_command"]


def warm_command(args: argparse.Namespace) -> int:
    """Train (or find in the cache) the ``neural-amortised`` network of each leg of the paper's
    robot for ``args.ik_seed``, the default solver, so that the first plan of a fresh machine or
    container does not pay its training (7-10 s here); prints where it is kept. Then it fits
    the default request's swings (kept on disk too: 1.1 s of a fresh process's plan). Each robot
    of ``args.robots`` gets its whole-body IK's leg seed networks and swings the same way (about
    14 s)."""
    from stairs.ik.network_cache import NetworkCache
    from stairs.ik.workspace_weights import network_key, workspace_weights
    from stairs.robot.paper_robot import PaperRobot

    robot = PaperRobot()
    cache = NetworkCache.current()
    legs = {robot.parameters.leg(k) for k in (1, 2)}  # one network per leg geometry
    for leg in legs:
        key = network_key(leg, args.ik_seed)
        found = cache.path(key).is_file()
        start = time.perf_counter()
        workspace_weights(leg, args.ik_seed)
        how = "found" if found else f"trained in {time.perf_counter() - start:.1f} s"
        print(f"neural-amortised network (thigh {leg.thigh:g} m, shank {leg.shank:g} m, seed {args.ik_seed}): "
              f"{how}, {cache.path(key)}")  # fmt: skip
    _warm_swings()
    for name in args.robots:
        _warm_robot(name)
    return 0


def _warm_swings() -> None:
    """The default request's swing fits (:class:`~stairs.planning.fit_cache.FitCache`)."""
    from stairs.planning.fit_cache import FitCache
    from stairs.planning.planner import planning_context
    from stairs.planning.request import parse_request

    start = time.perf_counter()
    ctx = planning_context(parse_request({}).to_config())
    print(f"swings of the default stairs: {len(ctx.feet.shapes)} fitted in {time.perf_counter() - start:.1f} s "
          f"(or found), {FitCache().store.directory}")  # fmt: skip


def _warm_robot(name: str) -> None:
    """A real robot's leg seed networks (``BatchedWholeBodyIK``'s learned first guess), trained
    by planning it once, briefly (which also checks that it plans)."""
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    # The one-mass plan: the networks are the IK's whatever the balance, and it plans where a
    # balanced one may be refused (the human's).
    request = {
        "robot": {"name": name}, "stairs": {"steps": 1}, "rate_hz": 50, "strategies": ["circular"], "balance": "lipm"
    }  # fmt: skip
    start = time.perf_counter()
    plan(parse_request(request).to_config())
    print(f"{name}: leg seed networks ready in {time.perf_counter() - start:.1f} s (trained where not cached)")
