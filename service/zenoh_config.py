"""Zenoh session configuration for the service and its clients."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence

import zenoh

__all__ = ["DEFAULT_ENDPOINT", "session_config"]

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
"""Where ``stairs serve`` listens by default (an embedded router) and clients connect."""


def session_config(
    mode: str | None = None,
    listen: Sequence[str] = (),
    connect: Sequence[str] = (),
    config_file: str | None = None,
) -> zenoh.Config:
    """A zenoh configuration: the file (or ``$ZENOH_CONFIG``) first, then the explicit settings.

    Multicast scouting is off unless the file turns it on: peers are found through the
    endpoints given, never by multicast on the local network.
    """
    path = config_file or os.environ.get("ZENOH_CONFIG")
    config = zenoh.Config.from_file(path) if path else zenoh.Config()
    if not path:
        config.insert_json5("scouting/multicast/enabled", "false")
    if mode is not None:
        config.insert_json5("mode", json.dumps(mode))
    if listen:
        config.insert_json5("listen/endpoints", json.dumps(list(listen)))
    if connect:
        config.insert_json5("connect/endpoints", json.dumps(list(connect)))
    return config
