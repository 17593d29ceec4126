//! One DDS participant per node, restricted to loopback, and typed readers/writers on it.
//!
//! Every node owns one ros2-client [`Context`] (one RustDDS `DomainParticipant`: two nodes in
//! one Context do not discover each other on a loopback-only host) and one ROS [`Node`] in it,
//! so the node appears in the ROS graph (`ros_discovery_info`) under its name. Readers are
//! mio 1 event sources registered in one [`Poll`] per node: a node thread sleeps in
//! [`DdsNode::wait`] until any of its readers has data or the timeout expires.

use std::net::{IpAddr, Ipv4Addr};
use std::time::{Duration, Instant};

use mio::{Events, Interest, Poll, Token};
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::dds::{Context, Node, Publisher, Subscription};
use ros2_client::{MessageTypeName, Name, NodeName, NodeOptions};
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

/// Creates a RustDDS participant that advertises and uses only the loopback network.
fn loopback_participant(
    domain_id: u16,
) -> Result<ros2_client::dds::rustdds::DomainParticipant, String> {
    DomainParticipantBuilder::new(domain_id)
        .with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)])
        .same_host_loopback(true)
        .build()
        .map_err(|e| format!("{e:?}"))
}

/// A ROS node with its own participant, its name, remaps and a poll of its readers.
pub struct DdsNode {
    node: Node,
    identity: NodeIdentity,
    remaps: Vec<Remap>,
    fqn: String,
    poll: Poll,
    events: Events,
    next_token: usize,
    /// Kept alive (and dropped last): dropping the context leaves the graph.
    _context: Context,
}

impl DdsNode {
    /// Joins DDS domain `domain_id` on loopback as node `identity`.
    pub fn new(
        domain_id: u16,
        identity: NodeIdentity,
        remaps: Vec<Remap>,
    ) -> Result<Self, TransportError> {
        let fqn = identity.fqn();
        let setup = |what: &str, message: String| TransportError::Setup {
            node: fqn.clone(),
            what: what.to_string(),
            message,
        };
        let participant = loopback_participant(domain_id).map_err(|e| setup("participant", e))?;
        let context = Context::from_domain_participant(participant)
            .map_err(|e| setup("context", format!("{e:?}")))?;
        let name = NodeName::new(&identity.namespace, &identity.name)
            .map_err(|e| setup("node name", format!("{e}")))?;
        let node = context
            .new_node(name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| setup("node", format!("{e:?}")))?;
        let poll = Poll::new().map_err(|e| setup("poll", e.to_string()))?;
        Ok(Self {
            _context: context,
            node,
            identity,
            remaps,
            fqn,
            poll,
            events: Events::with_capacity(64),
            next_token: 0,
        })
    }

    /// Fully qualified node name, e.g. `/left/motor`.
    pub fn fqn(&self) -> &str {
        &self.fqn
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
    ///
    /// Readiness is a hint: callers always drain every reader afterwards with [`In::take`].
    pub fn wait(&mut self, timeout: Duration) -> bool {
        match self.poll.poll(&mut self.events, Some(timeout)) {
            Ok(()) => !self.events.is_empty(),
            // EINTR and the like: the caller drains and waits again.
            Err(_) => false,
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
