"""Step sequence of a descent: legs alternate, step over step, from the landing to the floor."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Step", "step_sequence"]


@dataclass(frozen=True)
class Step:
    """One step of duration t3: the swing leg moves from one tread to another.

    Attributes:
        index: 1-based step number.
        swing_leg: the leg that lifts off at the step's start and touches down at its end.
        stance_leg: the other leg, which stays on ``stance_tread``.
        swing_from: tread the swing foot leaves (0 = landing).
        swing_to: tread it lands on.
        stance_tread: tread of the stance foot.
    """

    index: int
    swing_leg: int
    stance_leg: int
    swing_from: int
    swing_to: int
    stance_tread: int


def step_sequence(steps: int) -> list[Step]:
    """The ``steps + 1`` steps that take both feet from the landing to the floor.

    Both feet start on the landing (tread 0). Step 1 puts leg 1 on tread 1; each following
    step takes the trailing foot over the stance foot two treads down (step over step, as
    people descend); the last step brings the trailing foot onto the floor beside the other.
    """
    sequence = []
    for c in range(1, steps + 2):
        swing = 1 if c % 2 else 2
        if c == 1:
            origin, target = 0, 1
        elif c == steps + 1:
            origin, target = steps - 1, steps
        else:
            origin, target = c - 2, c
        sequence.append(
            Step(
                index=c,
                swing_leg=swing,
                stance_leg=3 - swing,
                swing_from=origin,
                swing_to=target,
                stance_tread=c - 1,
            )
        )
    return sequence
