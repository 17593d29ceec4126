"""Peer backends of the integration suite; `make_peer(name, domain_id)` picks one.

Each backend module exposes `make_peer(domain_id: int) -> base.Peer`. Backends are
imported only when selected, so the Cyclone backend needs no ROS and the rclpy backend
no `cyclonedds`.
"""

from __future__ import annotations

import importlib

from .base import Peer

MODULES = {"cyclone": "cyclone", "rclpy": "rclpy_backend"}


def make_peer(name: str, domain_id: int) -> Peer:
    """A new peer of backend `name` (`cyclone` | `rclpy`) on `domain_id`."""
    try:
        module = importlib.import_module(f".{MODULES[name]}", __name__)
    except KeyError:
        raise ValueError(f"unknown backend {name!r}; known: {sorted(MODULES)}") from None
    return module.make_peer(domain_id)
