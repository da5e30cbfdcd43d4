"""Front ends of the planner: the ``stairs`` CLI, result writers (recording, plots, table)."""

__all__: list[str] = []
