"""Planner stage timings, measured in one process, side by side.

Run: .venv/bin/python benchmark/bench_planner.py [--repeat 20]

Plans one strategy (brachistochrone), three steps, 1 kHz, analytic IK, after warm-up runs,
and prints per stage the median and best wall time over the repeats, plus the outputs of that
plan: the JSON as the writer makes it (orjson from numpy), the same with the standard
library from Python lists (the old writer, side by side), the Arrow series. Then the default
request end to end in-process (three strategies, every check, Arrow series, no recording),
with sizes. Pinocchio's forward kinematics is set beside the same points from the
closed-form planar formulas (numpy, vectorised) as a ratio.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numpy as np
from machine import cpu_name

from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.request import parse_request
from stairs.planning.result_document import encode_document, result_document
from stairs.service.recording import build_recording
from stairs.service.writers import ArrowWriter, JsonWriter, render


def _plain(value: object) -> object:
    """The document as the old writer built it: Python lists of floats."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _closed_form_points(hip: np.ndarray, th: np.ndarray, lengths: tuple[float, ...]) -> np.ndarray:
    l1, l2, l6, l7 = lengths
    knee = hip + l1 * np.stack([np.cos(th[:, 0]), -np.sin(th[:, 0])], 1)
    ankle = knee + l2 * np.stack([np.cos(th[:, 0] + th[:, 1]), -np.sin(th[:, 0] + th[:, 1])], 1)
    sole = ankle + l6 * np.stack([np.cos(th[:, 5]), -np.sin(th[:, 5])], 1)
    toe = sole + l7 * np.stack([np.cos(th[:, 6]), -np.sin(th[:, 6])], 1)
    return np.stack([knee, ankle, sole, toe], 1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()

    request = parse_request({"strategies": ["brachistochrone"], "stairs": {"steps": 3}, "rate_hz": 1000})
    config: PlannerConfig = request.to_config()
    arrow_request = parse_request({**request.model_dump(mode="json"), "outputs": {"format": "arrow"}})
    for _ in range(3):
        result = plan(config)
    stages: dict[str, list[float]] = {}
    for _ in range(args.repeat):
        result = plan(config)
        for k, v in result.timing.items():
            stages.setdefault(k, []).append(v)
        start = time.perf_counter()
        encode_document(result_document(request, result))
        stages.setdefault("json", []).append(time.perf_counter() - start)
        start = time.perf_counter()
        json.dumps(_plain(result_document(request, result))).encode()
        stages.setdefault("json (stdlib, lists)", []).append(time.perf_counter() - start)
        start = time.perf_counter()
        ArrowWriter().render(arrow_request, result, {})
        stages.setdefault("arrow", []).append(time.perf_counter() - start)
        start = time.perf_counter()
        build_recording(result, "bench")
        stages.setdefault("recording", []).append(time.perf_counter() - start)

    sp = result.plans["brachistochrone"]
    n = sp.t.size
    # The default recording: three strategies, three steps, 1 kHz.
    default = plan(parse_request({}).to_config())
    build_recording(default)
    record_times, size = [], 0
    for _ in range(5):
        start = time.perf_counter()
        size = len(build_recording(default, "bench"))
        record_times.append(time.perf_counter() - start)
    print(f"machine: {cpu_name()}, {platform.python_implementation()} {platform.python_version()}")
    print(f"plan: brachistochrone, 3 steps, 1 kHz, {n} samples, {args.repeat} repeats after 3 warm-up runs\n")
    print("| stage | median [ms] | best [ms] | per sample [us] (median) |")
    print("|---|---:|---:|---:|")
    for k, v in stages.items():
        med = statistics.median(v)
        print(f"| {k} | {med * 1e3:.2f} | {min(v) * 1e3:.2f} | {med / n * 1e6:.2f} |")
    core = [sum(x) for x in zip(stages["curves"], stages["sampling"], stages["ik"], strict=True)]

    print(f"| curves + sampling + ik | {statistics.median(core) * 1e3:.2f} | {min(core) * 1e3:.2f} | |")
    # The default request end to end, in-process: plan, then the JSON and Arrow outputs.
    full = parse_request({"outputs": {"format": "arrow"}})
    full_config = full.to_config()
    ends, sizes = [], {}
    for _ in range(5):
        start = time.perf_counter()
        outputs, _ = render([JsonWriter(final=True), ArrowWriter()], full, plan(full_config))
        ends.append(time.perf_counter() - start)
        sizes = {name: len(files[""]) for name, files in outputs.items()}
    plain_json = len(JsonWriter().render(parse_request({}), default, {})[""])
    print(
        f"\ndefault request end to end in-process (3 strategies, 3 steps, 1 kHz, every check, arrow, no "
        f"recording): {statistics.median(ends) * 1e3:.0f} ms (median of 5, best {min(ends) * 1e3:.0f} ms); "
        f"arrow {sizes['arrow'] / 1e6:.2f} MB + json {sizes['json'] / 1e3:.1f} kB "
        f"(format json: {plain_json / 1e6:.1f} MB)"
    )
    # The real robots' default request (balanced for the full body), end to end alike (their
    # seed networks cached first), beside their one-mass plan and TALOS's 3-D balance.
    for name, balance in (("talos_legs", "multibody"), ("talos_legs", "lipm"), ("talos_legs", "multibody_3d"),
                          ("human", "multibody"), ("human", "lipm")):  # fmt: skip
        request = {"robot": {"name": name}, "outputs": {"format": "arrow"}, "balance": balance}
        robot_request = parse_request(request)
        robot_config = robot_request.to_config()
        render([JsonWriter(final=True), ArrowWriter()], robot_request, plan(robot_config))
        times = []
        for _ in range(5):
            start = time.perf_counter()
            render([JsonWriter(final=True), ArrowWriter()], robot_request, plan(robot_config))
            times.append(time.perf_counter() - start)
        print(
            f"{name} default request ({balance}) end to end in-process (the same, whole-body IK and coal): "
            f"{statistics.median(times) * 1e3:.0f} ms (median of 5, best {min(times) * 1e3:.0f} ms)"
        )
    print(
        f"\ndefault recording (3 strategies, 3 steps, 1 kHz): {size / 1e6:.2f} MB, built in "
        f"{statistics.median(record_times) * 1e3:.0f} ms (median of 5, best {min(record_times) * 1e3:.0f} ms)"
    )

    # Forward kinematics three ways, same joints, same machine: the planner's batched numpy
    # composition of the model's placements, Pinocchio per sample, the closed form of one leg.
    import pinocchio as pin

    model = result.robot.planar
    q = model.configuration(sp.points["H"], sp.joints)
    p = model.parameters
    data = model.model.createData()
    batched_times, loop_times, np_times = [], [], []
    for _ in range(5):
        start = time.perf_counter()
        pts = model.points(q)
        batched_times.append(time.perf_counter() - start)
        start = time.perf_counter()
        for qi in q:
            pin.framesForwardKinematics(model.model, data, qi)
        loop_times.append(time.perf_counter() - start)
        start = time.perf_counter()
        ref = _closed_form_points(sp.points["H"], sp.joints, (p.l1, p.l2, p.l6, p.l7))
        np_times.append(time.perf_counter() - start)
    err = float(np.max(np.abs(pts[:, 2:6] - ref)))
    t_b, t_loop, t_np = min(batched_times), min(loop_times), min(np_times)
    print(
        f"\nforward kinematics of 10 points: batched (BipedModel.points) {t_b / n * 1e6:.2f} us/sample; "
        f"pin.framesForwardKinematics per sample from Python, without reading the frames out, "
        f"{t_loop / n * 1e6:.2f} us/sample; closed-form numpy (leg 1, 4 points) {t_np / n * 1e6:.3f} us/sample; "
        f"max difference {err:.1e} m"
    )


if __name__ == "__main__":
    main()
