//! Node logs on `/rosout` (`rcl_interfaces/msg/Log`), as rcl publishes them, besides stderr.
//!
//! [`layer`] is a `tracing` layer installed with the stderr formatter; [`attach`] gives it the
//! node's `/rosout` writer once the node exists. Every event of our own crates that passes the
//! log filter (`--log-level`, `RUST_LOG`; INFO by default) is then published with rcl's
//! conventions: `name` = the node's logger name (fully qualified name without the leading
//! `/`, `/` replaced by `.`: `left.motor`), `level` 10/20/30/40 for DEBUG/INFO/WARN/ERROR,
//! `stamp` = wall time (rcl stamps logs with the system clock), `file`, `function` (the
//! module path) and `line` of the call, `msg` = the message text. One node per process (the
//! node binaries): the in-process suite of `ornithopter run --transport dds` does not attach.

use std::fmt::Write as _;
use std::sync::{Mutex, OnceLock};

use ros2_client::log::Log;
use tracing::field::{Field, Visit};
use tracing::{Event, Level, Subscriber};
use tracing_subscriber::layer::{Context, Layer};

use crate::topics::TopicSpec;
use crate::transport::{DdsNode, Out, TransportError};

/// The `/rosout` writer of this process's node and its logger name.
struct Sink {
    out: Out<Log>,
    logger: String,
}

static SINK: OnceLock<Mutex<Sink>> = OnceLock::new();

/// rcl's `/rosout` QoS: reliable, transient-local, keep-last 1000 (a late `ros2 topic echo
/// /rosout` still gets the recent lines).
fn rosout_spec() -> TopicSpec {
    use ros2_client::qos::{Durability, History, Reliability};
    TopicSpec {
        type_name: ("rcl_interfaces", "Log"),
        qos: ros2_client::QosProfile::subscription_default()
            .reliability(Reliability::Reliable {
                when_full: ros2_client::qos::WhenFull::Wait(std::time::Duration::ZERO),
            })
            .durability(Durability::TransientLocal)
            .history(History::KeepLast { depth: 1000 }),
    }
}

/// The logger name rcl gives node `fqn` (`/left/motor` -> `left.motor`).
pub fn logger_name(fqn: &str) -> String {
    fqn.trim_start_matches('/').replace('/', ".")
}

/// Creates the node's `/rosout` writer and sends every later log event there too.
pub fn attach(node: &mut DdsNode) -> Result<(), TransportError> {
    let out = node.writer::<Log>(&rosout_spec(), "/rosout")?;
    let logger = logger_name(node.fqn());
    let _ = SINK.set(Mutex::new(Sink { out, logger }));
    Ok(())
}

/// The `tracing` layer that forwards events to `/rosout` once [`attach`] ran.
pub fn layer() -> RosoutLayer {
    RosoutLayer
}

/// See [`layer`].
pub struct RosoutLayer;

/// rcl's severity of a `tracing` level (TRACE has none: DEBUG).
pub fn severity(level: &Level) -> u8 {
    match *level {
        Level::ERROR => Log::ERROR,
        Level::WARN => Log::WARN,
        Level::INFO => Log::INFO,
        _ => Log::DEBUG,
    }
}

/// Collects an event's message and its other fields (`key=value`) as one line.
#[derive(Default)]
struct Text {
    message: String,
    fields: String,
}

impl Visit for Text {
    fn record_debug(&mut self, field: &Field, value: &dyn std::fmt::Debug) {
        if field.name() == "message" {
            let _ = write!(self.message, "{value:?}");
        } else if field.name() != "node" {
            let _ = write!(self.fields, " {}={value:?}", field.name());
        }
    }

    fn record_str(&mut self, field: &Field, value: &str) {
        if field.name() == "message" {
            self.message.push_str(value);
        } else if field.name() != "node" {
            let _ = write!(self.fields, " {}={value}", field.name());
        }
    }
}

impl<S: Subscriber> Layer<S> for RosoutLayer {
    fn on_event(&self, event: &Event<'_>, _ctx: Context<'_, S>) {
        let meta = event.metadata();
        // Only the suite's own lines: publishing must not log through DDS crates again.
        if !meta.target().starts_with("ornithopter") {
            return;
        }
        let Some(sink) = SINK.get() else { return };
        let mut text = Text::default();
        event.record(&mut text);
        let log = Log {
            stamp: ros2_client::builtin_interfaces::Time::now(),
            level: severity(meta.level()),
            name: String::new(),
            msg: text.message + &text.fields,
            file: meta.file().unwrap_or_default().to_string(),
            function: meta.module_path().unwrap_or_default().to_string(),
            line: meta.line().unwrap_or_default(),
        };
        // A poisoned lock or a full window loses one log line, never the node.
        if let Ok(sink) = sink.try_lock() {
            let log = Log {
                name: sink.logger.clone(),
                ..log
            };
            let _ = sink.out.publish_lossy(&sink.logger, log);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// rcl's logger name of a node is its fully qualified name with `.` for `/`, no leading
    /// separator; severities are rcl_interfaces/msg/Log's constants.
    #[test]
    fn logger_names_and_severities_follow_rcl() {
        assert_eq!(logger_name("/left/motor"), "left.motor");
        assert_eq!(logger_name("/sim_clock"), "sim_clock");
        assert_eq!(
            [
                Level::ERROR,
                Level::WARN,
                Level::INFO,
                Level::DEBUG,
                Level::TRACE
            ]
            .map(|l| severity(&l)),
            [40, 30, 20, 10, 10]
        );
    }
}
