"""The result document as JSON: the normalised request, the robot, the stairs, every plan."""

from __future__ import annotations

from typing import TYPE_CHECKING

from stairs.service.writers.writer import Writer

if TYPE_CHECKING:
    from stairs.planning.plan_result import Plan
    from stairs.planning.request import PlanRequest

__all__ = ["JsonWriter"]


class JsonWriter(Writer):
    """``plan.json``; with ``final`` the document says ``"final": true`` (the service's last reply).

    Its timings hold every stage measured before it, the other writers' included: it runs last.
    """

    name = "json"
    default_path = "plan.json"
    encoding = "application/json"

    def __init__(self, final: bool = False) -> None:
        self.final = final

    def render(self, request: PlanRequest, plan: Plan, timing: dict[str, float]) -> dict[str, bytes]:
        from stairs.planning.result_document import encode_document, result_document

        document = result_document(request, plan, timing)
        if self.final:
            document["final"] = True
        return {"": encode_document(document)}
