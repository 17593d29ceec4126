//! A node binary: what every node binary's `main` calls ([`run`]): parse the ROS arguments,
//! load the parameters, set up logging and the participant, run the node, and map the
//! outcome to an exit status (0 = run finished, 1 = the run failed, 2 = bad arguments or
//! parameters, 128 + the signal = stopped by SIGINT, SIGTERM or SIGHUP before the run was
//! over, e.g. 130 for SIGINT).

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use ornithopter_config::Config;
use ornithopter_msgs::Side;

use crate::args::{self, ArgError, NodeIdentity, RosArgs};
use crate::graph::parameters::ParameterTable;
use crate::node::clock::{run_clock, ClockOptions, ClockOutcome};
use crate::params;
use crate::protocol::LockstepParams;
use ornithopter_lockstep::Schedule;

use crate::roster::{self, Binary, Role};
use crate::runtime::{drive, NodeError, Runtime};
use crate::stop_signal;
use crate::transport::{self, DdsNode, Discovery};
use tracing_subscriber::layer::SubscriberExt as _;
use tracing_subscriber::util::SubscriberInitExt as _;

/// Usage text of a node binary.
pub fn usage(bin: Binary) -> String {
    let extra = if bin == Binary::SimClock {
        "\nsim_clock_node options (before --ros-args):\n  --window N            run-ahead window, steps (default 64)\n  --stall-timeout S     report a silent or stuck participant after S seconds (default 3)\n  --startup-timeout S   wait this long for every participant at start (default 30)\n  --participants A,B    fully qualified names to wait for (default: the six suite nodes)\n  --expect NAME         one more participant (e.g. a recorder)\n  --checkpoint-every N  coordinated checkpoints every N exchange steps (default 256, 0 = none)\n"
    } else {
        ""
    };
    format!(
        "usage: {} [--ros-args [-r __ns:=/NS] [-r __node:=NAME] [-r FROM:=TO] [-p KEY:=VALUE] \
         [--params-file FILE] [--log-level LEVEL]]\n{extra}Environment: ROS_DOMAIN_ID (default 0), ROS_AUTOMATIC_DISCOVERY_RANGE \
         (SUBNET default, LOCALHOST, OFF, SYSTEM_DEFAULT), ROS_STATIC_PEERS, RUST_LOG, \
         ORNITHOPTER_RUN_ID (the run, 16 hex digits; default: the sim clock's), \
         ORNITHOPTER_CHECKPOINT_DIR (default: the temporary directory).\n",
        bin.program()
    )
}

/// Side from a namespace `/left` or `/right`.
fn side_of(bin: Binary, id: &NodeIdentity) -> Result<Side, ArgError> {
    match id.namespace.rsplit('/').next() {
        Some("left") => Ok(Side::Left),
        Some("right") => Ok(Side::Right),
        _ => Err(ArgError::Malformed {
            flag: "-r".into(),
            value: format!("__ns:={}", id.namespace),
            rule: format!("{} needs the namespace /left or /right", bin.program()),
        }),
    }
}

struct Setup {
    identity: NodeIdentity,
    args: RosArgs,
    cfg: Config,
    use_sim_time: bool,
    params: LockstepParams,
    participants: Vec<String>,
    domain: u16,
    discovery: Discovery,
    run_id: Option<u64>,
}

fn number<T: std::str::FromStr>(flag: &str, v: Option<&String>) -> Result<T, ArgError> {
    let text = v.cloned().unwrap_or_default();
    text.parse::<T>().map_err(|_| ArgError::Malformed {
        flag: flag.into(),
        value: text,
        rule: "expected a number".into(),
    })
}

/// The environment of discovery as ROS 2 reads it (`ROS_DOMAIN_ID` and the discovery variables).
#[derive(Debug, Clone, Default)]
struct DiscoveryEnv {
    domain: Option<String>,
    range: Option<String>,
    localhost_only: Option<String>,
    static_peers: Option<String>,
    run_id: Option<String>,
}

impl DiscoveryEnv {
    fn read() -> Self {
        let var = |n: &str| std::env::var(n).ok();
        Self {
            domain: var("ROS_DOMAIN_ID"),
            range: var("ROS_AUTOMATIC_DISCOVERY_RANGE"),
            localhost_only: var("ROS_LOCALHOST_ONLY"),
            static_peers: var("ROS_STATIC_PEERS"),
            run_id: var(crate::protocol::RUN_ID_VAR),
        }
    }

    #[cfg(test)]
    fn domain(d: &str) -> Self {
        Self {
            domain: Some(d.to_string()),
            ..Self::default()
        }
    }
}

/// Bad command line or bad environment: the binary exits 2 on either.
#[derive(Debug, thiserror::Error)]
enum SetupError {
    #[error(transparent)]
    Arg(#[from] ArgError),
    #[error(transparent)]
    Env(#[from] transport::DiscoveryError),
    #[error("{0}")]
    RunId(String),
}

fn setup(bin: Binary, argv: &[String], env: &DiscoveryEnv) -> Result<Setup, SetupError> {
    let args = args::parse(argv)?;
    let identity = NodeIdentity::resolve("/", bin.node_name(), &args);
    let mut params = LockstepParams::default();
    let mut participants = roster::participants();
    let mut it = args.user_args.iter();
    while let Some(a) = it.next() {
        match (bin, a.as_str()) {
            (Binary::SimClock, "--window") => params.window_steps = number(a, it.next())?,
            (Binary::SimClock, "--stall-timeout") => {
                params.stall_timeout =
                    Duration::from_secs_f64(number::<f64>(a, it.next())?.max(0.1))
            }
            (Binary::SimClock, "--startup-timeout") => {
                params.startup_timeout =
                    Duration::from_secs_f64(number::<f64>(a, it.next())?.max(0.1))
            }
            (Binary::SimClock, "--participants") => {
                participants = it
                    .next()
                    .map(|s| {
                        s.split(',')
                            .filter(|n| !n.is_empty())
                            .map(str::to_string)
                            .collect()
                    })
                    .unwrap_or_default()
            }
            (Binary::SimClock, "--expect") => {
                participants.extend(it.next().cloned());
            }
            (Binary::SimClock, "--checkpoint-every") => {
                params.checkpoint_every = number(a, it.next())?
            }
            _ => return Err(ArgError::Unknown(a.clone()).into()),
        }
    }
    params.validate().map_err(|rule| ArgError::Malformed {
        flag: if rule.starts_with("checkpoint") {
            "--checkpoint-every".into()
        } else {
            "--window".into()
        },
        value: if rule.starts_with("checkpoint") {
            params.checkpoint_every.to_string()
        } else {
            params.window_steps.to_string()
        },
        rule,
    })?;
    let (cfg, use_sim_time) =
        params::load_config(&args, &identity, &|p| std::fs::read_to_string(p))?;
    if bin.sided() {
        side_of(bin, &identity)?;
    }
    let domain = transport::domain_id(env.domain.as_deref())?;
    let discovery = Discovery::from_values(
        env.range.as_deref(),
        env.localhost_only.as_deref(),
        env.static_peers.as_deref(),
    )?;
    let run_id = match env.run_id.as_deref().map(str::trim) {
        None | Some("") => None,
        Some(text) => Some(crate::protocol::parse_run_id(text).map_err(SetupError::RunId)?),
    };
    Ok(Setup {
        identity,
        args,
        cfg,
        use_sim_time,
        params,
        participants,
        domain,
        discovery,
        run_id,
    })
}

fn init_logging(level: Option<&str>) {
    let filter = match level {
        Some(l) => tracing_subscriber::EnvFilter::new(l),
        None => tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| {
            tracing_subscriber::EnvFilter::new("info,rustdds=off,ros2_client=warn")
        }),
    };
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .finish()
        .with(crate::graph::rosout::layer())
        .try_init();
}

/// The whole `main` of a node binary; returns the exit status.
pub fn run(bin: Binary) -> i32 {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    if argv.iter().any(|a| a == "-h" || a == "--help") {
        print!("{}", usage(bin));
        return 0;
    }
    let s = match setup(bin, &argv, &DiscoveryEnv::read()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{}: {e}", bin.program());
            eprint!("{}", usage(bin));
            return 2;
        }
    };
    init_logging(s.args.log_level.as_deref());
    let fqn = s.identity.fqn();
    // Caught whatever was inherited (a background job's SIGINT is ignored); a second signal
    // exits at once.
    if let Err(e) = stop_signal::install(
        &[libc::SIGINT, libc::SIGTERM, libc::SIGHUP],
        stop_signal::Second::Exit,
    ) {
        tracing::warn!(node = fqn, "stop signals keep their default action: {e}");
    }
    // A DDS setup stuck in RustDDS's discovery deadlock starts the process afresh.
    crate::setup_watchdog::restart_on_stall(bin.program());
    let mut dds = match DdsNode::with_discovery(
        s.domain,
        &s.discovery,
        s.identity.clone(),
        s.args.remaps.clone(),
    ) {
        Ok(d) => d,
        Err(e) => {
            tracing::error!(node = fqn, "{e}");
            return 1;
        }
    };
    if let Err(e) = crate::graph::rosout::attach(&mut dds) {
        tracing::warn!(node = fqn, "no /rosout: {e}");
    }
    match ParameterTable::new(&s.cfg, bin.parameter_sections(), s.use_sim_time) {
        Ok(table) => {
            if let Err(e) = crate::graph::parameters::serve(&mut dds, table) {
                tracing::warn!(node = fqn, "no parameter services: {e}");
            }
        }
        Err(e) => tracing::warn!(node = fqn, "no parameter services: {e}"),
    }
    if bin == Binary::SimClock {
        let opts = ClockOptions {
            run_id: s.run_id.unwrap_or_else(crate::checkpoint::fresh_id),
            params: s.params,
            participants: s.participants.clone(),
            stop: None,
            abort: None::<Arc<AtomicBool>>,
        };
        return match run_clock(&mut dds, &s.cfg, &opts) {
            Ok(ClockOutcome::Finished { steps }) => {
                tracing::info!(node = fqn, "run finished after {steps} steps");
                0
            }
            Ok(ClockOutcome::Failed(f)) => {
                tracing::error!(node = fqn, "run failed: {f}");
                eprintln!("sim_clock: {f}");
                1
            }
            Ok(ClockOutcome::Aborted) => 1,
            Ok(ClockOutcome::Stopped { signal, steps }) => {
                let sig = stop_signal::name(signal);
                tracing::info!(node = fqn, "stopped by {sig} after {steps} steps");
                128 + signal
            }
            Err(e) => {
                tracing::error!(node = fqn, "{e}");
                1
            }
        };
    }
    let Some(role) = Role::of(bin, side_of(bin, &s.identity).ok()) else {
        // Only the sim clock has no role, and it returned above; a sided binary's side
        // was checked in `setup`.
        eprintln!("{}: no node role for {fqn}", bin.program());
        return 2;
    };
    let mut rt = match Runtime::new(dds, s.params, Schedule::of(&s.cfg), None, s.run_id) {
        Ok(rt) => rt,
        Err(e) => {
            tracing::error!(node = fqn, "{e}");
            return 1;
        }
    };
    let mut stepper = match role.stepper(&s.cfg, &mut rt) {
        Ok(st) => st,
        Err(e) => {
            eprintln!("{}: {e}", bin.program());
            return 2;
        }
    };
    tracing::info!(node = fqn, "ready");
    match drive(&mut rt, stepper.as_mut()) {
        Ok(_) => {
            tracing::info!(node = fqn, "run finished");
            0
        }
        Err(NodeError::Stopped { signal, .. }) => {
            let sig = stop_signal::name(signal);
            tracing::info!(
                node = fqn,
                "stopped by {sig}; checkpoints kept for a restart"
            );
            128 + signal
        }
        Err(e) => {
            eprintln!("{fqn}: {e}");
            1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argv(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    /// A motor or wing node outside /left or /right, an unknown program option, a bad window
    /// and a bad domain id are named errors (the binaries exit 2 on them).
    #[test]
    fn setup_errors_are_named() {
        let e = setup(
            Binary::Motor,
            &argv("--ros-args -r __ns:=/middle"),
            &DiscoveryEnv::default(),
        )
        .err()
        .unwrap();
        assert!(e.to_string().contains("/left or /right"), "{e}");
        let e = setup(
            Binary::Body,
            &argv("--frobnicate"),
            &DiscoveryEnv::default(),
        )
        .err()
        .unwrap();
        assert!(e.to_string().contains("--frobnicate"), "{e}");
        let e = setup(
            Binary::SimClock,
            &argv("--window 4"),
            &DiscoveryEnv::default(),
        )
        .err()
        .unwrap();
        assert!(e.to_string().contains("window"), "{e}");
        let e = setup(Binary::Body, &[], &DiscoveryEnv::domain("x"))
            .err()
            .unwrap();
        assert!(e.to_string().contains("ROS_DOMAIN_ID"), "{e}");
        let env = DiscoveryEnv {
            range: Some("LAN".into()),
            ..DiscoveryEnv::default()
        };
        let e = setup(Binary::Body, &[], &env).err().unwrap();
        assert!(
            e.to_string().contains("ROS_AUTOMATIC_DISCOVERY_RANGE"),
            "{e}"
        );
        let s = setup(
            Binary::SimClock,
            &argv("--expect /rec --window 32 --ros-args -p sim.duration_s:=0.25"),
            &DiscoveryEnv::domain("7"),
        )
        .unwrap();
        assert_eq!(s.domain, 7);
        assert_eq!(s.params.window_steps, 32);
        assert_eq!(s.participants.len(), 7);
        assert_eq!(s.cfg.sim.duration_s, 0.25);
        let s = setup(
            Binary::Wing,
            &argv("--ros-args -r __ns:=/right"),
            &DiscoveryEnv::default(),
        )
        .unwrap();
        assert_eq!(s.identity.fqn(), "/right/wing");
    }
}
