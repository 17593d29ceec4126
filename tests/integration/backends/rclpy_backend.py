"""rclpy backend of the integration suite: a real ROS 2 Jazzy node as the peer.

Runs where ROS 2 is installed and sourced (the Jazzy container of docker/, or any Jazzy
install with `ornithopter_msgs` built by colcon): `pytest tests/integration --backend rclpy`.
Message classes are the generated ones (`ornithopter_msgs.msg`, `geometry_msgs.msg`, ...);
messages cross the `Peer` interface as dicts (see base.py), converted field by field from
the classes' own introspection (`get_fields_and_field_types`, `SLOT_TYPES`), as
`ros2 topic echo` / `ros2 topic pub` convert them (rosidl_runtime_py is not among the
Jazzy wheels on PyPI, so the backend does not need it).

Each peer owns its rclpy `Context` (its own DDS participant), one node and a
single-threaded executor spun by a background thread; `close()` tears all of it down.
Entities are created and destroyed only between two turns of the executor (under the
peer's lock, which the spin thread holds for each turn): rclpy raises `InvalidHandle` in
the executor when a subscription is destroyed while it builds its wait set, and that
exception ended the spin thread, after which every later test of the module waited in
vain for messages (seen in CI: `/left/motor/state: no message at all within 60 s` for
the rest of the module, the suite's writers matched and sending). Should the spin thread
still end, the next call says why instead of timing out.
The RMW is whatever `RMW_IMPLEMENTATION` selects (Fast DDS by default in Jazzy); discovery
is limited to localhost unless `ROS_AUTOMATIC_DISCOVERY_RANGE` says otherwise, since the
suite's own participants use the loopback interface only.
"""

from __future__ import annotations

import importlib
import itertools
import os
import threading
import time
from typing import Any, Iterable

from .base import Buffer, Message, Peer, WaitTimeout

# rclpy reads these when its context is initialised; only defaults, never overrides.
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

import rclpy  # noqa: E402  (after the environment defaults above)
import rclpy.node  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import (  # noqa: E402
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from rclpy.signals import SignalHandlerOptions  # noqa: E402

#: Longest a first `publish` on a topic waits for the suite's reader to match, s (as the
#: Cyclone backend).
MATCH_TIMEOUT_S = 10.0
#: Pause after the match: a matched reliable reader may still be completing its handshake.
MATCH_SETTLE_S = 0.2
#: Executor wake-up period, s: bounds how long `close()` waits for the spin thread.
SPIN_PERIOD_S = 0.05

_counter = itertools.count()


def message_class(type_name: str) -> type:
    """The generated class of `pkg/msg/Name` (or `pkg/Name`)."""
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or parts[1] != "msg":
        raise ValueError(f"not a message type name: {type_name!r}")
    pkg, _, name = parts
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def service_class(type_name: str) -> type:
    """The generated class of service `pkg/srv/Name`."""
    parts = type_name.split("/")
    if len(parts) != 3 or parts[1] != "srv":
        raise ValueError(f"not a service type name: {type_name!r}")
    pkg, _, name = parts
    return getattr(importlib.import_module(f"{pkg}.srv"), name)


def _is_message(value: Any) -> bool:
    return hasattr(value, "get_fields_and_field_types")


def to_dict(msg: Any) -> Message:
    """A message as plain data: nested messages as dicts, arrays and sequences as lists of
    Python numbers (exact: float64 stays the same double), Time as {"sec", "nanosec"}."""
    return {name: _plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}


def _plain(value: Any) -> Any:
    if _is_message(value):
        return to_dict(value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):  # array.array (sequences), numpy arrays (fixed arrays)
        return value.tolist()
    return value


def from_dict(type_name: str, value: Message) -> Any:
    """A new message of `type_name` with the fields of `value` (missing fields default)."""
    msg = message_class(type_name)()
    _set_fields(msg, value)
    return msg


def _set_fields(msg: Any, value: Message) -> None:
    fields = list(msg.get_fields_and_field_types())
    for name, v in value.items():
        if name not in fields:
            raise KeyError(f"{type(msg).__name__} has no field {name!r}")
        current = getattr(msg, name)
        if _is_message(current):
            _set_fields(current, v)
            continue
        slot = msg.SLOT_TYPES[fields.index(name)]
        element = getattr(slot, "value_type", None)
        if isinstance(v, list) and hasattr(element, "namespaces"):
            cls = message_class("/".join([*element.namespaces, element.name]))
            items = []
            for item in v:
                m = cls()
                _set_fields(m, item)
                items.append(m)
            v = items
        setattr(msg, name, v)


def _qos(reliable: bool, depth: int) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.VOLATILE,
    )


class RclpyPeer(Peer):
    """A ROS 2 node of its own (own context, own DDS participant) on `domain_id`."""

    name = "rclpy"

    def __init__(self, domain_id: int):
        self.domain_id = domain_id
        self._context = rclpy.Context()
        rclpy.init(
            context=self._context,
            domain_id=domain_id,
            signal_handler_options=SignalHandlerOptions.NO,
        )
        self._node = rclpy.create_node(
            f"ornithopter_test_peer_{os.getpid()}_{next(_counter)}",
            context=self._context,
            use_global_arguments=False,
            enable_rosout=False,
            start_parameter_services=False,
        )
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self._node)
        self._publishers: dict[str, Any] = {}
        #: id(buffer) -> its subscription.
        self._subscriptions: dict[int, Any] = {}
        #: service name -> its client.
        self._clients: dict[str, Any] = {}
        #: Held by the spin thread for each executor turn and by every creation or
        #: destruction of an entity (module doc).
        self._lock = threading.Lock()
        self._spin_error: BaseException | None = None
        self._closed = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, name="rclpy-peer", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            while not self._stop.is_set() and self._context.ok():
                with self._lock:
                    self._executor.spin_once(timeout_sec=SPIN_PERIOD_S)
        except BaseException as e:
            self._spin_error = e
            raise

    def subscribe(self, topic: str, type_name: str, *, reliable: bool = True,
                  depth: int = 1000) -> Buffer:
        buffer = Buffer(topic)
        cls = message_class(type_name)

        def on_message(msg: Any) -> None:
            buffer._push([to_dict(msg)])

        with self._lock:
            self._check_open()
            sub = self._node.create_subscription(cls, topic, on_message, _qos(reliable, depth))
            self._subscriptions[id(buffer)] = sub
        return buffer

    def unsubscribe(self, buffer: Buffer) -> None:
        with self._lock:
            sub = self._subscriptions.pop(id(buffer), None)
            if sub is not None and not self._closed:
                # Between two executor turns (the lock): never while it builds its wait set.
                self._node.destroy_subscription(sub)

    def publish(self, topic: str, type_name: str, value: Message, *,
                reliable: bool = True) -> None:
        msg = from_dict(type_name, value)
        key = f"{topic} {reliable}"
        with self._lock:
            self._check_open()
            publisher = self._publishers.get(key)
            first = publisher is None
            if first:
                publisher = self._node.create_publisher(
                    message_class(type_name), topic, _qos(reliable, 10))
                self._publishers[key] = publisher
        if first:
            deadline = time.monotonic() + MATCH_TIMEOUT_S
            while publisher.get_subscription_count() == 0:
                if time.monotonic() >= deadline:
                    raise WaitTimeout(
                        f"{topic}: no reader of the suite matched within {MATCH_TIMEOUT_S} s")
                time.sleep(0.05)
            time.sleep(MATCH_SETTLE_S)
        publisher.publish(msg)

    def node_names(self, timeout: float, expect: Iterable[str] = ()) -> set[str]:
        wanted = set(expect)
        own = self._node.get_fully_qualified_name()
        deadline = time.monotonic() + timeout
        while True:
            seen = {
                (ns.rstrip("/") + "/" + name)
                for name, ns in self._node.get_node_names_and_namespaces()
            }
            seen.discard(own)
            if (wanted and wanted <= seen) or time.monotonic() >= deadline:
                return seen
            time.sleep(0.1)

    def node_endpoints(self, node: str, timeout: float,
                       expect: Iterable[tuple[str, str, str]] = ()) -> set[tuple[str, str, str]]:
        ns, _, name = node.rpartition("/")
        ns = ns or "/"
        wanted = set(expect)
        deadline = time.monotonic() + timeout
        while True:
            seen: set[tuple[str, str, str]] = set()
            try:
                for kind, query in (
                        ("pub", self._node.get_publisher_names_and_types_by_node),
                        ("sub", self._node.get_subscriber_names_and_types_by_node)):
                    for topic, types in query(name, ns):
                        seen |= {(kind, topic, t) for t in types}
            except rclpy.node.NodeNameNonExistentError:
                pass  # not discovered yet
            if (wanted and wanted <= seen) or time.monotonic() >= deadline:
                return seen
            time.sleep(0.2)

    def topic_endpoints(self, topic: str, timeout: float,
                        expect_nodes: Iterable[str] = ()) -> set[tuple[str, str, str]]:
        wanted = set(expect_nodes)
        deadline = time.monotonic() + timeout
        while True:
            seen = set()
            for kind, infos in (("pub", self._node.get_publishers_info_by_topic(topic)),
                                ("sub", self._node.get_subscriptions_info_by_topic(topic))):
                for i in infos:
                    h = i.topic_type_hash
                    text = (f"RIHS{h.version:02d}_{h.value.hex()}" if h.version > 0
                            else "INVALID")
                    node = i.node_namespace.rstrip("/") + "/" + i.node_name
                    seen.add((kind, node, text))
            if (wanted and wanted <= {n for _, n, _ in seen}) or time.monotonic() >= deadline:
                return seen
            time.sleep(0.2)

    def call_service(self, service: str, type_name: str, request: Message,
                     timeout: float) -> Message:
        cls = service_class(type_name)
        req = cls.Request()
        _set_fields(req, request)
        with self._lock:
            self._check_open()
            # One client per service, kept: a new client's first request waits for the
            # server to discover it (up to a Fast DDS heartbeat period, 3 s).
            client = self._clients.get(service)
            if client is None:
                client = self._node.create_client(cls, service)
                self._clients[service] = client
        deadline = time.monotonic() + timeout
        if not client.wait_for_service(timeout_sec=timeout):
            raise WaitTimeout(f"{service}: no server within {timeout} s")
        future = client.call_async(req)  # the spin thread completes it
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        if not done.wait(max(0.0, deadline - time.monotonic())):
            client.remove_pending_request(future)
            raise WaitTimeout(f"{service}: no response within {timeout} s")
        return to_dict(future.result())

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
        self._stop.set()
        self._thread.join(timeout=5.0)
        for sub in self._subscriptions.values():
            self._node.destroy_subscription(sub)
        self._subscriptions.clear()
        for publisher in self._publishers.values():
            self._node.destroy_publisher(publisher)
        for client in self._clients.values():
            self._node.destroy_client(client)
        self._executor.remove_node(self._node)
        self._executor.shutdown(timeout_sec=1.0)
        self._node.destroy_node()
        self._context.try_shutdown()

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("peer is closed")
        if self._spin_error is not None:
            raise RuntimeError(f"the peer's spin thread ended: {self._spin_error!r}")


def make_peer(domain_id: int) -> RclpyPeer:
    """The backend entry point (see `backends.make_peer`)."""
    return RclpyPeer(domain_id)
