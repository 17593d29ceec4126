"""The interface every peer backend of the integration suite implements.

A backend is an independent ROS 2 / DDS participant (Cyclone DDS from Python, rclpy in the
Jazzy container, ...) that the tests use to watch and command the node suite. Everything
crosses this interface as plain data:

- topics are ROS names (`/left/wing/wrench`), types ROS names
  (`geometry_msgs/msg/WrenchStamped`);
- messages are dicts shaped like the ROS message: field name → value, nested messages as
  dicts, arrays and sequences as lists, `builtin_interfaces/Time` as
  `{"sec": int, "nanosec": int}` (see `interfaces.default_value` for the shape of a type).

A backend never blocks longer than the timeout it is given, and `close()` releases every
DDS entity, so a test module can start and stop peers freely.
"""

from __future__ import annotations

import abc
import threading
import time
from typing import Any, Callable, Iterable

Message = dict[str, Any]


class WaitTimeout(AssertionError):
    """A wait ran out of time (an AssertionError, so pytest reports it as a failure)."""


class Buffer:
    """Messages received on one subscription, in arrival order (thread-safe).

    Backends call `_push` from their receive thread; tests call `wait_for`.
    """

    def __init__(self, topic: str, maxlen: int = 200_000):
        self.topic = topic
        self._maxlen = maxlen
        self._items: list[Message] = []
        self._dropped = 0
        self._cond = threading.Condition()

    def _push(self, msgs: Iterable[Message]) -> None:
        with self._cond:
            self._items.extend(msgs)
            excess = len(self._items) - self._maxlen
            if excess > 0:
                del self._items[:excess]
                self._dropped += excess
            self._cond.notify_all()

    def messages(self) -> list[Message]:
        """A snapshot of everything kept so far."""
        with self._cond:
            return list(self._items)

    def clear(self) -> None:
        """Forgets what was received; later waits see only newer messages."""
        with self._cond:
            self._items.clear()

    def __len__(self) -> int:
        with self._cond:
            return len(self._items)

    def wait_for(self, predicate: Callable[[Message], bool] = lambda m: True,
                 timeout: float = 10.0, what: str = "") -> Message:
        """The first kept message (oldest first) for which `predicate` holds, waiting up to
        `timeout` s for one to arrive. Raises `WaitTimeout` naming the topic otherwise."""
        deadline = time.monotonic() + timeout
        seen = 0
        with self._cond:
            while True:
                for m in self._items[seen:]:
                    if predicate(m):
                        return m
                seen = len(self._items)
                left = deadline - time.monotonic()
                if left <= 0:
                    raise WaitTimeout(
                        f"{self.topic}: no message {what or 'matching'} within {timeout} s "
                        f"({len(self._items)} received)")
                self._cond.wait(left)

    def wait_count(self, n: int, timeout: float = 10.0) -> list[Message]:
        """Waits until at least `n` messages are kept; returns them all."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while len(self._items) < n:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise WaitTimeout(
                        f"{self.topic}: {len(self._items)} of {n} messages within {timeout} s")
                self._cond.wait(left)
            return list(self._items)


class Peer(abc.ABC):
    """One independent DDS participant on the suite's domain (loopback only)."""

    #: Backend name, as given to `--backend`.
    name: str = "abstract"

    @abc.abstractmethod
    def subscribe(self, topic: str, type_name: str, *, reliable: bool = True,
                  depth: int = 1000) -> Buffer:
        """Starts receiving `topic` of ROS type `type_name` (volatile durability; reliable
        or best-effort; keep-last `depth`). Messages arrive in the returned buffer."""

    def unsubscribe(self, buffer: Buffer) -> None:
        """Stops receiving into `buffer` (its messages stay readable). Backends that cannot
        delete a single reader keep it: the buffer then just goes on filling."""

    @abc.abstractmethod
    def publish(self, topic: str, type_name: str, value: Message, *,
                reliable: bool = True) -> None:
        """Publishes one message. The first call for a topic creates its writer and waits
        (bounded, a few seconds) for the suite's reader to match, so the sample is not
        published into the void."""

    @abc.abstractmethod
    def node_names(self, timeout: float, expect: Iterable[str] = ()) -> set[str]:
        """Fully qualified names (`/left/motor`) of the ROS nodes in the graph, as the
        ROS graph (`ros_discovery_info`) reports them. Returns as soon as every name in
        `expect` is seen, else after `timeout` s with what was seen."""

    def node_endpoints(self, node: str, timeout: float,
                       expect: Iterable[tuple[str, str, str]] = ()) -> set[tuple[str, str, str]]:
        """The publishers and subscriptions of node `node` (`/left/motor`) as the ROS graph
        reports them (`ros2 node info`): a set of (`pub` | `sub`, topic, type), e.g.
        (`pub`, `/left/wing/wrench`, `geometry_msgs/msg/WrenchStamped`). Returns as soon as
        every entry of `expect` is seen, else after `timeout` s with what was seen.
        Backends without the ROS graph API raise NotImplementedError."""
        raise NotImplementedError(f"the {self.name} peer has no ROS graph queries")

    def topic_endpoints(self, topic: str, timeout: float,
                        expect_nodes: Iterable[str] = ()) -> set[tuple[str, str, str]]:
        """Every publisher and subscription of `topic` as `ros2 topic info -v` lists them:
        a set of (`pub` | `sub`, node name, type hash) with the hash as `RIHS01_<hex>`, or
        `INVALID` when the endpoint announces none. Returns as soon as every node of
        `expect_nodes` has an endpoint, else after `timeout` s with what was seen. Backends
        without the ROS graph API raise NotImplementedError."""
        raise NotImplementedError(f"the {self.name} peer has no ROS graph queries")

    def call_service(self, service: str, type_name: str, request: Message,
                     timeout: float) -> Message:
        """Calls ROS service `service` (`/left/motor/list_parameters`) of type `type_name`
        (`rcl_interfaces/srv/ListParameters`) with `request` (a dict shaped like the
        request) as `ros2 service call` does: waits for the server, sends, and returns the
        response as a dict. Raises `WaitTimeout` when the server is not there or no response
        arrives within `timeout` s. Backends without ROS services raise
        NotImplementedError."""
        raise NotImplementedError(f"the {self.name} peer has no ROS service client")

    @abc.abstractmethod
    def close(self) -> None:
        """Deletes every entity and the participant. Idempotent."""

    def __enter__(self) -> "Peer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
