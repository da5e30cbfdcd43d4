"""Request text to JSON values, with no crash on what Python's own parser refuses."""

from __future__ import annotations

import json
from typing import Any

from stairs.exceptions import RequestError

__all__ = ["load_json", "short"]

_MAX_INT_DIGITS = 32
"""Integers with more digits are read as floats (and so refused by any range, with their field)."""


def short(value: object, limit: int = 80) -> str:
    """``repr(value)``, cut to ``limit`` characters: an error message never echoes a whole payload."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[: limit - 3]}..."


def _parse_int(text: str) -> int | float:
    # Python refuses integers of more than 4300 digits with a ValueError that names no field;
    # as a float such a number is out of every range below, so the schema names its field.
    return float(text) if len(text) > _MAX_INT_DIGITS else int(text)


def load_json(text: str | bytes, error: type[RequestError] = RequestError) -> Any:
    """Decode JSON text; anything that is not JSON (or nested too deeply to read) raises ``error``."""
    try:
        return json.loads(text, parse_int=_parse_int)
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise error(None, f"request is not valid JSON: {err}") from None
    except RecursionError:
        raise error(None, "request is nested too deeply to be read") from None
