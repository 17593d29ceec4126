"""Cyclone DDS peer (Python `cyclonedds`, no ROS needed): the backend CI runs.

It speaks the ROS 2 wire conventions itself: topics `rt/<ros name>`, type names
`pkg::msg::dds_::T_`, XCDR1 (plain CDR, what every ROS 2 rmw and RustDDS use). The IDL
dataclasses are built from `interfaces.REGISTRY`, i.e. from the same `.msg` definitions
the Rust mirrors are tested against. Loopback only, via `cyclonedds.xml`.
"""

from __future__ import annotations

import pathlib
import threading
import time
import types
from dataclasses import dataclass
from typing import Any, Iterable

from cyclonedds.core import Listener, Policy, Qos
from cyclonedds.domain import Domain, DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types as t
from cyclonedds.internal import InvalidSample
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from .. import interfaces
from .base import Buffer, Message, Peer, WaitTimeout

CONFIG = pathlib.Path(__file__).resolve().parents[1] / "cyclonedds.xml"

_IDL_PRIMITIVE = {
    "bool": bool, "byte": t.uint8, "char": t.uint8, "float32": t.float32,
    "float64": t.float64, "int8": t.int8, "uint8": t.uint8, "int16": t.int16,
    "uint16": t.uint16, "int32": t.int32, "uint32": t.uint32, "int64": t.int64,
    "uint64": t.uint64, "string": str,
}

_CLASSES: dict[str, type] = {}
_LOCK = threading.Lock()

#: Cyclone allows one `Domain` object per domain id and process: peers on the same domain
#: share it (domain id -> [Domain, number of peers using it]).
_DOMAINS: dict[int, list[Any]] = {}


def _acquire_domain(domain_id: int) -> None:
    with _LOCK:
        entry = _DOMAINS.get(domain_id)
        if entry is None:
            _DOMAINS[domain_id] = [Domain(domain_id, config=CONFIG.read_text()), 1]
        else:
            entry[1] += 1


def _release_domain(domain_id: int) -> None:
    with _LOCK:
        entry = _DOMAINS.get(domain_id)
        if entry is not None:
            entry[1] -= 1
            if entry[1] == 0:
                del _DOMAINS[domain_id]


def idl_class(type_name: str) -> type:
    """The Cyclone IDL dataclass of a ROS type (built once from the registry)."""
    spec = interfaces.spec(type_name)
    with _LOCK:
        if spec.dds_name in _CLASSES:
            return _CLASSES[spec.dds_name]
    annotations: dict[str, Any] = {}
    for f in spec.fields:
        base = _IDL_PRIMITIVE[f.base] if f.primitive else idl_class(f.base)
        if f.array == -1:
            annotations[f.name] = t.sequence[base]
        elif f.array is not None:
            annotations[f.name] = t.array[base, f.array]
        else:
            annotations[f.name] = base
    cls = dataclass(types.new_class(
        f"{spec.name}_", (IdlStruct,), {"typename": spec.dds_name},
        lambda ns: ns.update({"__annotations__": annotations})))
    with _LOCK:
        return _CLASSES.setdefault(spec.dds_name, cls)


def to_idl(type_name: str, value: Message) -> Any:
    """A message dict → its IDL dataclass instance (missing fields take ROS defaults)."""
    spec = interfaces.spec(type_name)
    full = interfaces.default_value(type_name)
    unknown = set(value) - set(full)
    if unknown:
        raise KeyError(f"{type_name} has no field(s) {sorted(unknown)}")
    full.update(value)
    kwargs = {}
    for f in spec.fields:
        v = full[f.name]
        if f.primitive:
            if f.base in ("char", "byte", "uint8") and f.array is not None:
                v = bytes(v)
            kwargs[f.name] = v
        elif f.array is not None:
            kwargs[f.name] = [to_idl(f.base, e) for e in v]
        else:
            kwargs[f.name] = to_idl(f.base, v)
    return idl_class(type_name)(**kwargs)


def from_idl(type_name: str, obj: Any) -> Message:
    """An IDL dataclass instance → a message dict."""
    out: Message = {}
    for f in interfaces.spec(type_name).fields:
        v = getattr(obj, f.name)
        if f.primitive:
            out[f.name] = list(v) if f.array is not None else v
        elif f.array is not None:
            out[f.name] = [from_idl(f.base, e) for e in v]
        else:
            out[f.name] = from_idl(f.base, v)
    return out


def dds_topic(ros_topic: str) -> str:
    """ROS topic `/a/b` → DDS topic `rt/a/b` (names without a leading `/` are DDS-level,
    like `ros_discovery_info`, and kept as they are)."""
    return "rt" + ros_topic if ros_topic.startswith("/") else ros_topic


def reader_qos(reliable: bool, depth: int, transient_local: bool = False) -> Qos:
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)) if reliable
        else Policy.Reliability.BestEffort,
        Policy.Durability.TransientLocal if transient_local else Policy.Durability.Volatile,
        Policy.History.KeepLast(depth),
    )


def writer_qos(reliable: bool) -> Qos:
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)) if reliable
        else Policy.Reliability.BestEffort,
        Policy.Durability.Volatile,
        Policy.History.KeepLast(10),
        # Plain CDR: RustDDS reads only XCDR1, and XCDR2 would align float64 to 4.
        Policy.DataRepresentation(use_cdrv0_representation=True),
    )


class CyclonePeer(Peer):
    """A Cyclone DDS participant on `domain_id`, configured by `cyclonedds.xml`."""

    name = "cyclone"

    def __init__(self, domain_id: int):
        self.domain_id = domain_id
        _acquire_domain(domain_id)
        try:
            self._dp = DomainParticipant(domain_id)
        except Exception:
            _release_domain(domain_id)
            raise
        self._topics: dict[str, Topic] = {}
        self._readers: list[DataReader] = []
        self._by_buffer: dict[int, DataReader] = {}
        self._writers: dict[str, DataWriter] = {}
        self._graph: Buffer | None = None
        self._closed = False

    def _topic(self, dds_name: str, type_name: str) -> Topic:
        if dds_name not in self._topics:
            self._topics[dds_name] = Topic(self._dp, dds_name, idl_class(type_name))
        return self._topics[dds_name]

    def _reader(self, dds_name: str, type_name: str, qos: Qos, buffer: Buffer) -> None:
        depth = qos[Policy.History].depth  # type: ignore[union-attr]

        def on_data(reader: DataReader) -> None:
            try:
                samples = reader.take(N=depth)
            except Exception:  # noqa: BLE001 - entity being deleted at close
                return
            # Invalid samples carry only instance state (a writer disposed or left): no data.
            buffer._push([from_idl(type_name, s) for s in samples
                          if s is not None and not isinstance(s, InvalidSample)])

        reader = DataReader(self._dp, self._topic(dds_name, type_name), qos=qos,
                            listener=Listener(on_data_available=on_data))
        self._readers.append(reader)
        self._by_buffer[id(buffer)] = reader
        on_data(reader)  # anything that arrived before the listener was attached

    def subscribe(self, topic: str, type_name: str, *, reliable: bool = True,
                  depth: int = 1000) -> Buffer:
        buffer = Buffer(topic)
        self._reader(dds_topic(topic), type_name, reader_qos(reliable, depth), buffer)
        return buffer

    def unsubscribe(self, buffer: Buffer) -> None:
        reader = self._by_buffer.pop(id(buffer), None)
        if reader is not None:
            reader.set_listener(None)
            self._readers.remove(reader)
            # The last reference: the reader is deleted from the participant now.
            del reader

    def publish(self, topic: str, type_name: str, value: Message, *,
                reliable: bool = True) -> None:
        key = f"{topic} {reliable}"
        writer = self._writers.get(key)
        if writer is None:
            writer = DataWriter(self._dp, self._topic(dds_topic(topic), type_name),
                                qos=writer_qos(reliable))
            self._writers[key] = writer
            deadline = time.monotonic() + 10.0
            while not writer.get_matched_subscriptions():
                if time.monotonic() > deadline:
                    raise WaitTimeout(f"{topic}: no reader of the suite matched within 10 s")
                time.sleep(0.05)
            # A matched reader may still be completing its reliable handshake.
            time.sleep(0.2)
        writer.write(to_idl(type_name, value))

    def node_names(self, timeout: float, expect: Iterable[str] = ()) -> set[str]:
        if self._graph is None:
            self._graph = Buffer("ros_discovery_info")
            # ros_discovery_info is an ordinary (not a DDS built-in) topic: take() is safe.
            # Transient-local, so participants that published before we joined are seen.
            self._reader("ros_discovery_info", "rmw_dds_common/msg/ParticipantEntitiesInfo",
                         reader_qos(True, 256, transient_local=True), self._graph)
        expect = set(expect)
        deadline = time.monotonic() + timeout
        while True:
            names = self._current_names()
            if expect and expect <= names:
                return names
            left = deadline - time.monotonic()
            if left <= 0:
                return names
            time.sleep(min(0.1, left))

    def _current_names(self) -> set[str]:
        """The node names of the latest ParticipantEntitiesInfo of every participant."""
        assert self._graph is not None
        latest: dict[bytes, Message] = {}
        for info in self._graph.messages():
            latest[bytes(info["gid"]["data"])] = info
        names = set()
        for info in latest.values():
            for node in info["node_entities_info_seq"]:
                ns = node["node_namespace"].rstrip("/")
                names.add(f"{ns}/{node['node_name']}")
        return names

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        for r in self._readers:
            r.set_listener(None)
        self._readers.clear()
        self._by_buffer.clear()
        self._writers.clear()
        self._topics.clear()
        self._graph = None
        # Dropping the references deletes the entities; the participant, then the domain last.
        del self._dp
        _release_domain(self.domain_id)


def make_peer(domain_id: int) -> CyclonePeer:
    """The backend entry point (see `backends.make_peer`)."""
    return CyclonePeer(domain_id)
