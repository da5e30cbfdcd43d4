"""Zenoh session configuration: where a session listens and connects, flags over file over defaults.

One rule for ``stairs serve``, ``stairs request`` and ``stairs health``: endpoint flags win over
a ``$ZENOH_CONFIG`` file, the file wins over the built-in defaults, and nothing listens where
nobody asked (zenoh itself would listen on every interface when a peer or router has no listen
endpoint: we always write the list, empty when nothing was asked for).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass

import zenoh

__all__ = ["DEFAULT_ENDPOINT", "Topology", "client_topology", "serve_topology", "session_config"]

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
"""Where ``stairs serve`` listens by default (an embedded router) and clients connect."""

MODES = ("client", "peer", "router")


@dataclass(frozen=True)
class Topology:
    """A session's mode and endpoints, with where each came from.

    Attributes:
        mode: "client", "peer" or "router".
        listen: endpoints to listen on (a client never listens; empty: nowhere).
        connect: endpoints to connect to.
        source: "flags", "file" or "defaults": what decided the endpoints.
        config_file: the zenoh config file read first (TLS, access control...), or None.
    """

    mode: str
    listen: tuple[str, ...]
    connect: tuple[str, ...]
    source: str
    config_file: str | None = None

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if self.mode == "client" and self.listen:
            raise ValueError("a client does not listen; use --mode peer or router with --listen")

    def config(self) -> zenoh.Config:
        """The zenoh configuration of this topology (raises zenoh.ZError on a bad endpoint)."""
        return session_config(self.mode, self.listen, self.connect, self.config_file, explicit=True)

    def describe(self) -> str:
        """One line for logs: mode, where it listens and connects, and what decided that."""
        listen = ", ".join(self.listen) or "nowhere"
        connect = ", ".join(self.connect) or "nothing"
        origin = f"{self.source} {self.config_file}" if self.source == "file" else self.source
        return f"{self.mode}, listening on {listen}, connecting to {connect} (from {origin})"


def _file() -> str | None:
    return os.environ.get("ZENOH_CONFIG") or None


def _endpoints(config: zenoh.Config, key: str, mode: str) -> tuple[str, ...]:
    """The file's ``key/endpoints`` for ``mode`` (zenoh allows a list or a per-mode object);
    zenoh's own defaults, which a file that names none reads back as, count as none."""
    text = config.get_json(f"{key}/endpoints")
    if text == zenoh.Config().get_json(f"{key}/endpoints"):
        return ()
    value = json.loads(text)
    if isinstance(value, dict):
        value = value.get(mode, [])
    return tuple(str(v) for v in value or ())


def serve_topology(
    mode: str | None, listen: Sequence[str], connect: Sequence[str], config_file: str | None = None
) -> Topology:
    """Where a replica listens and connects.

    - Endpoint flags (``listen``, ``connect``) replace the file's endpoints and mode: ``--listen``
      alone is a router, ``--connect`` alone a client (it listens nowhere), both a peer.
    - Else a config file (``config_file`` or ``$ZENOH_CONFIG``) decides; a file that names no
      listen endpoint listens nowhere.
    - Else the built-in default: a router on :data:`DEFAULT_ENDPOINT` (a client connects there).

    ``mode`` (``--mode``) overrides the mode in every case.
    """
    path = config_file or _file()
    if listen or connect:
        chosen = mode or ("peer" if listen and connect else "router" if listen else "client")
        return Topology(chosen, tuple(listen), tuple(connect), "flags", path)
    if path is not None:
        from_file = zenoh.Config.from_file(path)
        chosen = mode or str(json.loads(from_file.get_json("mode")) or "peer")
        file_listen = () if chosen == "client" else _endpoints(from_file, "listen", chosen)
        return Topology(chosen, file_listen, _endpoints(from_file, "connect", chosen), "file", path)
    chosen = mode or "router"
    if chosen == "client":
        return Topology(chosen, (), (DEFAULT_ENDPOINT,), "defaults")
    return Topology(chosen, (DEFAULT_ENDPOINT,), (), "defaults")


def client_topology(connect: Sequence[str], config_file: str | None = None) -> Topology:
    """A client's (``stairs request``, ``stairs health``): ``--connect`` flags, else the file's
    connect endpoints, else :data:`DEFAULT_ENDPOINT`. Always client mode: a client never listens."""
    path = config_file or _file()
    if connect:
        return Topology("client", (), tuple(connect), "flags", path)
    if path is not None:
        from_file = _endpoints(zenoh.Config.from_file(path), "connect", "client")
        if from_file:
            return Topology("client", (), from_file, "file", path)
    return Topology("client", (), (DEFAULT_ENDPOINT,), "defaults", path)


def session_config(
    mode: str | None = None,
    listen: Sequence[str] = (),
    connect: Sequence[str] = (),
    config_file: str | None = None,
    explicit: bool = False,
) -> zenoh.Config:
    """A zenoh configuration: the file (or ``$ZENOH_CONFIG``) first, then the given settings.

    Multicast scouting is off unless the file turns it on: peers are found through the
    endpoints given, never by multicast on the local network. With ``explicit``, ``listen``
    and ``connect`` are written even when empty (an empty list listens nowhere), as
    :meth:`Topology.config` does; otherwise empty ones leave the file's.
    """
    path = config_file or _file()
    config = zenoh.Config.from_file(path) if path else zenoh.Config()
    if not path:
        config.insert_json5("scouting/multicast/enabled", "false")
    if mode is not None:
        config.insert_json5("mode", json.dumps(mode))
    if listen or explicit:
        config.insert_json5("listen/endpoints", json.dumps(list(listen)))
    if connect or explicit:
        config.insert_json5("connect/endpoints", json.dumps(list(connect)))
    return config
