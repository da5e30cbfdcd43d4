"""What machine a benchmark ran on, for the figures it prints."""

from __future__ import annotations

import os
import platform

__all__ = ["cpu_name"]


def cpu_name() -> str:
    """The CPU model (from /proc/cpuinfo where there is one) and the number of cores."""
    name = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    name = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{name}, {os.cpu_count()} cores"
