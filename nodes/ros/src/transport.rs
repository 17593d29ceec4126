//! One DDS participant per node, discovering peers as ROS 2 Jazzy's environment says, and
//! typed readers/writers on it.
//!
//! Every node owns one ros2-client [`Context`] (one RustDDS `DomainParticipant`: two nodes in
//! one Context do not discover each other on a loopback-only host) and one ROS [`Node`] in it,
//! so the node appears in the ROS graph (`ros_discovery_info`) under its name. Readers are
//! mio 1 event sources registered in one [`Poll`] per node: a node thread sleeps in
//! [`DdsNode::wait`] until any of its readers has data or the timeout expires.
//!
//! Discovery ([`Discovery`]) follows the variables rcl reads in Jazzy: `ROS_DOMAIN_ID`,
//! `ROS_AUTOMATIC_DISCOVERY_RANGE` (`SUBNET`, the default: multicast on every interface;
//! `LOCALHOST`; `OFF`; `SYSTEM_DEFAULT`), the deprecated `ROS_LOCALHOST_ONLY=1`, and
//! `ROS_STATIC_PEERS`. See docs/ros.md, section "Discovery".

use std::net::{IpAddr, Ipv4Addr};
use std::time::{Duration, Instant};

use mio::{Events, Interest, Poll, Token};
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::dds::{Context, Node, Publisher, Server, ServiceMapping, Subscription};
use ros2_client::{Message, MessageTypeName, Name, NodeName, NodeOptions, ServiceTypeName};
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::args::{NodeIdentity, Remap};
use crate::topics::TopicSpec;

/// What can go wrong while setting up or using DDS.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransportError {
    /// Creating the participant, node, topic, reader or writer failed.
    #[error("DDS setup of {node}: {what}: {message}")]
    Setup {
        /// Node name.
        node: String,
        /// What was being created.
        what: String,
        /// The underlying error.
        message: String,
    },
    /// Writing a sample failed for another reason than a full window.
    #[error("{node}: publishing on {topic}: {message}")]
    Write {
        /// Node name.
        node: String,
        /// Topic.
        topic: String,
        /// The underlying error.
        message: String,
    },
    /// A reader failed (e.g. a sample that does not deserialise as the topic's type).
    #[error("{node}: reading {topic}: {message}")]
    Read {
        /// Node name.
        node: String,
        /// Topic.
        topic: String,
        /// The underlying error.
        message: String,
    },
}

/// Largest `ROS_DOMAIN_ID`: the RTPS port of domain d is 7400 + 250·d, which must stay
/// below 65 536 with its participant offsets (the limit Fast DDS and rcl document).
pub const MAX_DOMAIN_ID: u16 = 232;

/// A discovery variable with a value that breaks its rule.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{var}=`{value}`: {rule}")]
pub struct DiscoveryError {
    /// The environment variable.
    pub var: &'static str,
    /// Its value.
    pub value: String,
    /// What it must be.
    pub rule: String,
}

/// How far automatic discovery reaches (`ROS_AUTOMATIC_DISCOVERY_RANGE`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DiscoveryRange {
    /// Multicast discovery on every multicast-capable interface, plus same-host peers over
    /// loopback (Jazzy's default, also when the variable is empty or unset).
    #[default]
    Subnet,
    /// Only participants on this host, over loopback (`127.0.0.1`); nothing on any other
    /// interface. What every test of this repository uses.
    Localhost,
    /// No automatic discovery at all: the participant finds no peer by itself.
    Off,
    /// The DDS implementation's own default (RustDDS: the same as `SUBNET`).
    SystemDefault,
}

/// The discovery settings of a participant, from the environment as rcl reads it.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Discovery {
    /// Automatic discovery range.
    pub range: DiscoveryRange,
    /// `ROS_STATIC_PEERS`: addresses (IP or host name) to reach regardless of the range.
    pub static_peers: Vec<String>,
}

impl Discovery {
    /// Loopback only, no static peers (tests, one-host runs).
    pub fn localhost() -> Self {
        Self {
            range: DiscoveryRange::Localhost,
            static_peers: Vec::new(),
        }
    }

    /// Reads `ROS_AUTOMATIC_DISCOVERY_RANGE`, `ROS_LOCALHOST_ONLY` and `ROS_STATIC_PEERS`.
    pub fn from_env() -> Result<Self, DiscoveryError> {
        let var = |name: &str| std::env::var(name).ok();
        Self::from_values(
            var("ROS_AUTOMATIC_DISCOVERY_RANGE").as_deref(),
            var("ROS_LOCALHOST_ONLY").as_deref(),
            var("ROS_STATIC_PEERS").as_deref(),
        )
    }

    /// The settings from the three variables' values (`None` = unset).
    ///
    /// Rules (rcl's, except that rcl only warns about a bad range and assumes `LOCALHOST`;
    /// here a bad value is an error, so a typo never silently changes who is reachable):
    /// - range: `SUBNET`, `LOCALHOST`, `OFF`, `SYSTEM_DEFAULT` (exact spelling); unset or empty
    ///   = `SUBNET`, or `LOCALHOST` when the deprecated `ROS_LOCALHOST_ONLY` is `1`;
    /// - `ROS_LOCALHOST_ONLY`: `0`, `1` or empty;
    /// - static peers: `;`-separated IP addresses or host names (empty entries skipped).
    ///   RustDDS 0.15 cannot send discovery to unicast peers, so a static peer is reached
    ///   only through multicast (`SUBNET`, `SYSTEM_DEFAULT`); with `LOCALHOST` or `OFF` it
    ///   could never be reached, and that is an error.
    pub fn from_values(
        range: Option<&str>,
        localhost_only: Option<&str>,
        static_peers: Option<&str>,
    ) -> Result<Self, DiscoveryError> {
        let localhost_only = match localhost_only.map(str::trim) {
            None | Some("") | Some("0") => false,
            Some("1") => true,
            Some(v) => {
                return Err(DiscoveryError {
                    var: "ROS_LOCALHOST_ONLY",
                    value: v.to_string(),
                    rule: "expected 0 or 1 (deprecated: use ROS_AUTOMATIC_DISCOVERY_RANGE)".into(),
                })
            }
        };
        let range = match range {
            None | Some("") if localhost_only => DiscoveryRange::Localhost,
            None | Some("") | Some("SUBNET") => DiscoveryRange::Subnet,
            Some("LOCALHOST") => DiscoveryRange::Localhost,
            Some("OFF") => DiscoveryRange::Off,
            Some("SYSTEM_DEFAULT") => DiscoveryRange::SystemDefault,
            Some(v) => {
                return Err(DiscoveryError {
                    var: "ROS_AUTOMATIC_DISCOVERY_RANGE",
                    value: v.to_string(),
                    rule: "expected SUBNET, LOCALHOST, OFF or SYSTEM_DEFAULT".into(),
                })
            }
        };
        let text = static_peers.unwrap_or("");
        let peers: Vec<String> = text
            .split(';')
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .map(str::to_string)
            .collect();
        for p in &peers {
            if !is_host(p) {
                return Err(DiscoveryError {
                    var: "ROS_STATIC_PEERS",
                    value: text.to_string(),
                    rule: format!(
                        "`{p}` is not an IP address or host name (`;`-separated list expected)"
                    ),
                });
            }
        }
        if !peers.is_empty() && matches!(range, DiscoveryRange::Localhost | DiscoveryRange::Off) {
            return Err(DiscoveryError {
                var: "ROS_STATIC_PEERS",
                value: text.to_string(),
                rule: format!(
                    "static peers need ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET here (range is {range:?}): \
                     RustDDS 0.15 sends discovery only by multicast and to same-host ports, \
                     never to unicast peers"
                ),
            });
        }
        Ok(Self {
            range,
            static_peers: peers,
        })
    }

    /// A RustDDS participant on `domain_id` with these settings.
    fn participant(
        &self,
        domain_id: u16,
    ) -> Result<ros2_client::dds::rustdds::DomainParticipant, String> {
        let builder = DomainParticipantBuilder::new(domain_id);
        let builder = match self.range {
            // Every multicast interface, and the same-host SPDP ports over loopback.
            DiscoveryRange::Subnet | DiscoveryRange::SystemDefault => builder,
            // Advertise and multicast on loopback only (lo has no multicast: discovery goes
            // to the same-host SPDP ports of 127.0.0.1).
            DiscoveryRange::Localhost => builder
                .with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)])
                .same_host_loopback(true),
            // No interface for multicast, no same-host discovery.
            DiscoveryRange::Off => builder
                .with_only_networks(Vec::<IpAddr>::new())
                .same_host_loopback(false),
        };
        builder.build().map_err(|e| format!("{e:?}"))
    }
}

/// An IP address, or a host name of letters, digits, `-` and `.` (RFC 1123 labels).
fn is_host(s: &str) -> bool {
    if s.parse::<IpAddr>().is_ok() {
        return true;
    }
    s.len() <= 253
        && s.split('.').all(|label| {
            !label.is_empty()
                && label.len() <= 63
                && !label.starts_with('-')
                && !label.ends_with('-')
                && label.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
        })
}

/// `ROS_DOMAIN_ID` from its value (`None` or empty = 0): an integer 0..=[`MAX_DOMAIN_ID`].
pub fn domain_id(value: Option<&str>) -> Result<u16, DiscoveryError> {
    let text = value.map(str::trim).unwrap_or("");
    if text.is_empty() {
        return Ok(0);
    }
    match text.parse::<u16>() {
        Ok(d) if d <= MAX_DOMAIN_ID => Ok(d),
        _ => Err(DiscoveryError {
            var: "ROS_DOMAIN_ID",
            value: text.to_string(),
            rule: format!("expected an integer 0..={MAX_DOMAIN_ID}"),
        }),
    }
}

/// The fully qualified names of the ROS nodes on domain `domain_id`, as their participants
/// announce them on `ros_discovery_info`, listening for `window` with its own participant
/// (which is not a ROS node: it does not appear in the graph). Nodes not heard within the
/// window are missed, so callers use a window well above the discovery time (≈ 0.1-0.5 s on
/// one host).
pub fn graph_nodes(
    domain_id: u16,
    discovery: &Discovery,
    window: Duration,
) -> Result<std::collections::BTreeSet<String>, TransportError> {
    use ros2_client::builtin_topics::ros_discovery;
    use ros2_client::dds::rustdds::TopicKind;
    use ros2_client::entities_info::ParticipantEntitiesInfo;
    let setup = |what: &str, message: String| TransportError::Setup {
        node: "graph check".into(),
        what: what.to_string(),
        message,
    };
    // Watched as every creation is (crate::setup_watchdog); dropped before the listening.
    let creating = crate::setup_watchdog::creating("graph check participant");
    let dp = discovery
        .participant(domain_id)
        .map_err(|e| setup("participant", e))?;
    let topic = dp
        .create_topic(
            ros_discovery::TOPIC_NAME.to_string(),
            ros_discovery::TYPE_NAME.to_string(),
            &ros_discovery::QOS_PUB,
            TopicKind::NoKey,
        )
        .map_err(|e| setup("topic ros_discovery_info", format!("{e:?}")))?;
    let subscriber = dp
        .create_subscriber(&ros_discovery::QOS_PUB)
        .map_err(|e| setup("subscriber", format!("{e:?}")))?;
    // Transient-local: each participant's current entry arrives when the reader matches.
    let mut reader = subscriber
        .create_datareader_no_key_cdr::<ParticipantEntitiesInfo>(
            &topic,
            Some(ros_discovery::QOS_PUB.clone()),
        )
        .map_err(|e| setup("reader ros_discovery_info", format!("{e:?}")))?;
    drop(creating);
    let mut latest = std::collections::BTreeMap::new();
    let until = Instant::now() + window;
    while Instant::now() < until {
        // A sample that does not decode is another implementation's business: skip it.
        while let Ok(Some(sample)) = reader.take_next_sample() {
            let info = sample.into_value();
            let names: Vec<String> = info
                .nodes()
                .iter()
                .map(|n| n.fully_qualified_name())
                .collect();
            latest.insert(info.gid(), names);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Ok(latest.into_values().flatten().collect())
}

/// Something a node answers between its steps (ROS services): [`DdsNode::answer_requests`]
/// calls it at most every [`ANSWER_PERIOD`].
pub trait Responder: Send {
    /// Answers every request that arrived; returns how many.
    fn answer(&mut self, node: &str) -> usize;
}

/// How often a node looks for service requests: a request waits at most about this long
/// (plus the node's longest wait, 50 ms) for its answer, and looking costs the stepping
/// loop nothing measurable.
pub const ANSWER_PERIOD: Duration = Duration::from_millis(10);

/// A ROS node with its own participant, its name, remaps and a poll of its readers.
pub struct DdsNode {
    node: Node,
    domain_id: u16,
    identity: NodeIdentity,
    remaps: Vec<Remap>,
    fqn: String,
    poll: Poll,
    events: Events,
    next_token: usize,
    responders: Vec<Box<dyn Responder>>,
    last_answer: Instant,
    /// Kept alive (and dropped last): dropping the context leaves the graph.
    _context: Context,
}

impl DdsNode {
    /// Joins DDS domain `domain_id` as node `identity`, discovering as the environment says
    /// ([`Discovery::from_env`]).
    pub fn new(
        domain_id: u16,
        identity: NodeIdentity,
        remaps: Vec<Remap>,
    ) -> Result<Self, TransportError> {
        let discovery = Discovery::from_env().map_err(|e| TransportError::Setup {
            node: identity.fqn(),
            what: "discovery".into(),
            message: e.to_string(),
        })?;
        Self::with_discovery(domain_id, &discovery, identity, remaps)
    }

    /// Joins DDS domain `domain_id` as node `identity` with `discovery`.
    pub fn with_discovery(
        domain_id: u16,
        discovery: &Discovery,
        identity: NodeIdentity,
        remaps: Vec<Remap>,
    ) -> Result<Self, TransportError> {
        let fqn = identity.fqn();
        let setup = |what: &str, message: String| TransportError::Setup {
            node: fqn.clone(),
            what: what.to_string(),
            message,
        };
        if !discovery.static_peers.is_empty() {
            tracing::warn!(
                node = fqn,
                "ROS_STATIC_PEERS {:?}: reached only if multicast discovery reaches them \
                 (RustDDS sends no discovery to unicast peers)",
                discovery.static_peers
            );
        }
        let creating = crate::setup_watchdog::creating(format!("participant of {fqn}"));
        let participant = discovery
            .participant(domain_id)
            .map_err(|e| setup("participant", e))?;
        let context = Context::from_domain_participant(participant)
            .map_err(|e| setup("context", format!("{e:?}")))?;
        let name = NodeName::new(&identity.namespace, &identity.name)
            .map_err(|e| setup("node name", format!("{e}")))?;
        let node = context
            .new_node(name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| setup("node", format!("{e:?}")))?;
        drop(creating);
        let poll = Poll::new().map_err(|e| setup("poll", e.to_string()))?;
        Ok(Self {
            _context: context,
            node,
            domain_id,
            identity,
            remaps,
            fqn,
            poll,
            events: Events::with_capacity(64),
            next_token: 0,
            responders: Vec::new(),
            last_answer: Instant::now(),
        })
    }

    /// Fully qualified node name, e.g. `/left/motor`.
    pub fn fqn(&self) -> &str {
        &self.fqn
    }

    /// The DDS domain (`ROS_DOMAIN_ID`) it joined.
    pub fn domain_id(&self) -> u16 {
        self.domain_id
    }

    /// The node's identity.
    pub fn identity(&self) -> &NodeIdentity {
        &self.identity
    }

    fn topic(
        &self,
        spec: &TopicSpec,
        name: &str,
    ) -> Result<(ros2_client::dds::rustdds::Topic, String), TransportError> {
        let resolved = self.identity.resolve_topic(name, &self.remaps);
        let setup = |message: String| TransportError::Setup {
            node: self.fqn.clone(),
            what: format!("topic {resolved}"),
            message,
        };
        let ros_name = Name::parse(&resolved).map_err(|e| setup(format!("{e}")))?;
        let (pkg, ty) = spec.type_name;
        let topic = self
            .node
            .create_topic(&ros_name, MessageTypeName::new(pkg, ty), &spec.qos)
            .map_err(|e| setup(format!("{e:?}")))?;
        Ok((topic, resolved))
    }

    /// A writer on `name` (resolved against the namespace and remaps).
    pub fn writer<M: Serialize>(
        &mut self,
        spec: &TopicSpec,
        name: &str,
    ) -> Result<Out<M>, TransportError> {
        let _creating = crate::setup_watchdog::creating(format!("writer {name} of {}", self.fqn));
        let (topic, resolved) = self.topic(spec, name)?;
        let publisher = self
            .node
            .create_publisher(&topic, Some(spec.qos.clone()))
            .map_err(|e| TransportError::Setup {
                node: self.fqn.clone(),
                what: format!("writer {resolved}"),
                message: format!("{e:?}"),
            })?;
        Ok(Out {
            publisher,
            topic: resolved,
        })
    }

    /// A reader on `name`, registered in this node's poll.
    pub fn reader<M: DeserializeOwned + 'static>(
        &mut self,
        spec: &TopicSpec,
        name: &str,
    ) -> Result<In<M>, TransportError> {
        let _creating = crate::setup_watchdog::creating(format!("reader {name} of {}", self.fqn));
        let (topic, resolved) = self.topic(spec, name)?;
        let mut subscription: Subscription<M> = self
            .node
            .create_subscription(&topic, Some(spec.qos.clone()))
            .map_err(|e| TransportError::Setup {
                node: self.fqn.clone(),
                what: format!("reader {resolved}"),
                message: format!("{e:?}"),
            })?;
        let token = Token(self.next_token);
        self.next_token += 1;
        self.poll
            .registry()
            .register(&mut subscription, token, Interest::READABLE)
            .map_err(|e| TransportError::Setup {
                node: self.fqn.clone(),
                what: format!("poll registration of {resolved}"),
                message: e.to_string(),
            })?;
        Ok(In {
            subscription,
            topic: resolved,
        })
    }

    /// Sleeps until a reader may have data or `timeout` passes; returns whether woken by data.
    /// Answers due service requests first ([`DdsNode::answer_requests`]).
    ///
    /// Readiness is a hint: callers always drain every reader afterwards with [`In::take`].
    pub fn wait(&mut self, timeout: Duration) -> bool {
        self.answer_requests();
        match self.poll.poll(&mut self.events, Some(timeout)) {
            Ok(()) => !self.events.is_empty(),
            // EINTR and the like: the caller drains and waits again.
            Err(_) => false,
        }
    }

    /// A service server `name` (resolved against the namespace and remaps) of type
    /// `service_type` with rcl's service QoS and the request/reply mapping of Jazzy's default
    /// RMW (rmw_fastrtps_cpp: the request's sample identity, the reply's related sample
    /// identity; ros2-client's `Enhanced`). Topics `rq/NAMERequest`, `rr/NAMEReply`, types
    /// `PKG::srv::dds_::TYPE_Request_` / `_Response_`, as rcl names them.
    pub fn server<Req, Resp>(
        &mut self,
        name: &str,
        service_type: (&str, &str),
    ) -> Result<Server<Req, Resp>, TransportError>
    where
        Req: Message + Clone + 'static,
        Resp: Message + 'static,
    {
        let resolved = self.identity.resolve_topic(name, &self.remaps);
        let setup = |message: String| TransportError::Setup {
            node: self.fqn.clone(),
            what: format!("service {resolved}"),
            message,
        };
        let ros_name = Name::parse(&resolved).map_err(|e| setup(format!("{e}")))?;
        let qos = crate::topics::service_qos();
        let _creating = crate::setup_watchdog::creating(format!("service {name} of {}", self.fqn));
        self.node
            .create_server(
                ServiceMapping::Enhanced,
                &ros_name,
                &ServiceTypeName::new(service_type.0, service_type.1),
                qos.clone(),
                qos,
            )
            .map_err(|e| setup(format!("{e:?}")))
    }

    /// Adds something this node answers between its steps (see [`Responder`]).
    pub fn add_responder(&mut self, responder: Box<dyn Responder>) {
        self.responders.push(responder);
    }

    /// Answers the requests of every [`Responder`] if [`ANSWER_PERIOD`] passed since the last
    /// time (cheap otherwise: one clock read). Every node loop calls it through
    /// [`DdsNode::wait`], the lock-step participants also from their service round.
    pub fn answer_requests(&mut self) {
        if self.responders.is_empty() || self.last_answer.elapsed() < ANSWER_PERIOD {
            return;
        }
        self.last_answer = Instant::now();
        for r in &mut self.responders {
            r.answer(&self.fqn);
        }
    }
}

/// A typed writer.
pub struct Out<M: Serialize> {
    publisher: Publisher<M>,
    topic: String,
}

impl<M: Serialize> Out<M> {
    /// The resolved topic name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Publishes; while the reliable send window is full (a subscriber lags), waits in slices
    /// and calls `on_blocked` between them (heartbeats, abort checks) until `deadline`.
    pub fn publish_or_wait(
        &self,
        node: &str,
        mut message: M,
        deadline: Instant,
        on_blocked: &mut dyn FnMut() -> Result<(), TransportError>,
    ) -> Result<(), TransportError> {
        loop {
            match self.publisher.publish(message) {
                Ok(()) => return Ok(()),
                Err(ros2_client::WriteError::WouldBlock { data }) => {
                    if Instant::now() >= deadline {
                        return Err(TransportError::Write {
                            node: node.to_string(),
                            topic: self.topic.clone(),
                            message: "reliable send window stayed full (a subscriber stopped acknowledging)".into(),
                        });
                    }
                    on_blocked()?;
                    message = data;
                }
                Err(e) => {
                    return Err(TransportError::Write {
                        node: node.to_string(),
                        topic: self.topic.clone(),
                        message: write_error_text(&e),
                    })
                }
            }
        }
    }

    /// Publishes, dropping the sample if the window is full (telemetry nobody waits for).
    pub fn publish_lossy(&self, node: &str, message: M) -> Result<bool, TransportError> {
        match self.publisher.publish(message) {
            Ok(()) => Ok(true),
            Err(ros2_client::WriteError::WouldBlock { .. }) => Ok(false),
            Err(e) => Err(TransportError::Write {
                node: node.to_string(),
                topic: self.topic.clone(),
                message: write_error_text(&e),
            }),
        }
    }
}

/// The error without its (possibly large, not `Debug`) payload.
fn write_error_text<M>(e: &ros2_client::WriteError<M>) -> String {
    use ros2_client::WriteError as W;
    match e {
        W::Serialization { reason, .. } => format!("serialization: {reason}"),
        W::Poisoned { reason, .. } => format!("poisoned: {reason}"),
        W::Io(io) => format!("I/O: {io}"),
        W::WouldBlock { .. } => "send window full".into(),
        W::Internal { reason } => format!("internal: {reason}"),
        W::Middleware { reason, .. } => format!("middleware: {reason}"),
        #[allow(unreachable_patterns)]
        _ => "unclassified write error".into(),
    }
}

/// A typed reader.
pub struct In<M> {
    subscription: Subscription<M>,
    topic: String,
}

impl<M: DeserializeOwned + 'static> In<M> {
    /// The resolved topic name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// The next received sample, if any.
    pub fn take(&self, node: &str) -> Result<Option<M>, TransportError> {
        match self.subscription.take() {
            Ok(Some((m, _info))) => Ok(Some(m)),
            Ok(None) => Ok(None),
            Err(e) => Err(TransportError::Read {
                node: node.to_string(),
                topic: self.topic.clone(),
                message: format!("{e:?}"),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// rcl's spellings map to the ranges; unset and empty are SUBNET (Jazzy's default), or
    /// LOCALHOST under the deprecated ROS_LOCALHOST_ONLY=1; an explicit range wins over it.
    #[test]
    fn ranges_follow_rcl() {
        let range = |r, l| Discovery::from_values(r, l, None).map(|d| d.range);
        assert_eq!(range(None, None), Ok(DiscoveryRange::Subnet));
        assert_eq!(range(Some(""), None), Ok(DiscoveryRange::Subnet));
        assert_eq!(range(Some("SUBNET"), None), Ok(DiscoveryRange::Subnet));
        assert_eq!(
            range(Some("LOCALHOST"), None),
            Ok(DiscoveryRange::Localhost)
        );
        assert_eq!(range(Some("OFF"), None), Ok(DiscoveryRange::Off));
        assert_eq!(
            range(Some("SYSTEM_DEFAULT"), None),
            Ok(DiscoveryRange::SystemDefault)
        );
        assert_eq!(range(None, Some("1")), Ok(DiscoveryRange::Localhost));
        assert_eq!(range(None, Some("0")), Ok(DiscoveryRange::Subnet));
        assert_eq!(range(Some("SUBNET"), Some("1")), Ok(DiscoveryRange::Subnet));
    }

    /// A misspelt range, a bad ROS_LOCALHOST_ONLY, a malformed peer, static peers that the
    /// range makes unreachable and an out-of-range domain id are errors naming the variable,
    /// the value and the rule.
    #[test]
    fn bad_values_name_the_variable_and_the_rule() {
        let e = Discovery::from_values(Some("localhost"), None, None).unwrap_err();
        assert_eq!(e.var, "ROS_AUTOMATIC_DISCOVERY_RANGE");
        let text = e.to_string();
        assert!(
            text.contains("`localhost`") && text.contains("LOCALHOST"),
            "{text}"
        );
        let e = Discovery::from_values(None, Some("yes"), None).unwrap_err();
        assert_eq!(e.var, "ROS_LOCALHOST_ONLY");
        let e = Discovery::from_values(None, None, Some("10.0.0.1;bad host")).unwrap_err();
        assert_eq!(e.var, "ROS_STATIC_PEERS");
        assert!(e.to_string().contains("`bad host`"), "{e}");
        let e = Discovery::from_values(Some("LOCALHOST"), None, Some("10.0.0.1")).unwrap_err();
        assert_eq!(e.var, "ROS_STATIC_PEERS");
        assert!(e.to_string().contains("SUBNET"), "{e}");
        let d = Discovery::from_values(None, None, Some(" 10.0.0.1;;robot-2.lab ;")).unwrap();
        assert_eq!(d.static_peers, ["10.0.0.1", "robot-2.lab"]);
        assert_eq!(domain_id(None), Ok(0));
        assert_eq!(domain_id(Some(" ")), Ok(0));
        assert_eq!(domain_id(Some("232")), Ok(232));
        for bad in ["233", "-1", "x", "1.5"] {
            let e = domain_id(Some(bad)).unwrap_err();
            assert_eq!(e.var, "ROS_DOMAIN_ID");
            assert!(e.to_string().contains("0..=232"), "{e}");
        }
    }
}
