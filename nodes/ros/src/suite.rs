//! [`run_suite`]: the whole suite over DDS in one process, every node in its own thread
//! with its own participant, plus a recorder participant that reassembles each step's
//! [`StepFrame`] from the topics. Same interface as [`ornithopter_lockstep::run_embedded`],
//! and the same frames, bit for bit.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use ornithopter_config::{Config, ConfigError};
use ornithopter_lockstep::{Control, Engine, EngineError, RunSummary};
use ornithopter_msgs::{NumericalError, StepFrame};

use crate::args::NodeIdentity;
use crate::node::aggregator::AggregatorNode;
use crate::node::body::BodyNode;
use crate::node::clock::{run_clock, ClockOptions, ClockOutcome};
use crate::node::motor::MotorNode;
use crate::node::recorder::Recorder;
use crate::node::wing::WingNode;
use ornithopter_lockstep::Schedule;

use crate::protocol::{ClockFault, LockstepParams};
use crate::roster::Role;
use crate::runtime::{drive, Exit, NodeError, Runtime, Stepper};
use crate::topics::node;
use crate::transport::{DdsNode, Discovery, TransportError};

/// How to run the suite (default: domain 0, default lock-step, no fault injected).
#[derive(Debug, Clone, Default)]
pub struct SuiteOptions {
    /// DDS domain (as `ROS_DOMAIN_ID`). Default 0.
    pub domain_id: u16,
    /// Discovery of every participant; `None` (the default) = from the environment
    /// ([`Discovery::from_env`]).
    pub discovery: Option<Discovery>,
    /// Lock-step tuning. Default [`LockstepParams::default`].
    pub params: LockstepParams,
    /// Test hook: this node's thread stops serving (goes silent) before step `.1`.
    pub silence: Option<(String, u64)>,
    /// Leave out `/aggregator` (its metrics are then not published; the frames are the
    /// same). For measuring its share of the transport cost.
    pub skip_aggregator: bool,
    /// The run id every participant carries (`None`: a fresh one; with `record_only`, the
    /// remote sim clock's, taken from its first grant).
    pub run_id: Option<u64>,
    /// Run only the recorder (`/suite_observer`): the nodes and the sim clock run elsewhere
    /// on the domain (other processes or hosts; the clock started with `--expect
    /// /suite_observer`). A sink's stop is then not forwarded to the remote clock.
    pub record_only: bool,
}

impl SuiteOptions {
    /// A participant of the suite on its domain, with its discovery settings.
    fn node(&self, id: NodeIdentity) -> Result<DdsNode, TransportError> {
        match &self.discovery {
            Some(d) => DdsNode::with_discovery(self.domain_id, d, id, Vec::new()),
            None => DdsNode::new(self.domain_id, id, Vec::new()),
        }
    }
}

/// Why a DDS run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SuiteError {
    /// The config cannot build the nodes.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A node's state became non-finite.
    #[error(transparent)]
    Numerical(#[from] NumericalError),
    /// The sim clock ended the run (names the node).
    #[error("sim clock: {0}")]
    Clock(ClockFault),
    /// A participant failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// DDS setup failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
}

impl From<EngineError> for SuiteError {
    fn from(e: EngineError) -> Self {
        match e {
            EngineError::Config(c) => Self::Config(c),
            EngineError::Numerical(n) => Self::Numerical(n),
        }
    }
}

impl Role {
    /// Builds this role's stepper on `rt`.
    pub fn stepper(self, cfg: &Config, rt: &mut Runtime) -> Result<Box<dyn Stepper>, NodeError> {
        Ok(match self {
            Role::Motor(s) => Box::new(MotorNode::new(s, cfg, rt)?),
            Role::Wing(s) => Box::new(WingNode::new(s, cfg, rt)?),
            Role::Body => Box::new(BodyNode::new(cfg, rt)?),
            Role::Aggregator => Box::new(AggregatorNode::new(cfg, rt)?),
        })
    }
}

/// Goes silent at a step (the stall test hook): stops stepping and heartbeating.
struct Silenced<'a> {
    inner: Box<dyn Stepper + 'a>,
    steps: u64,
    at: u64,
    abort: Arc<AtomicBool>,
}

impl Stepper for Silenced<'_> {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        if self.steps >= self.at {
            // Hang like a stuck process until the suite is torn down.
            while !self.abort.load(Ordering::Relaxed) {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            return Err(NodeError::Aborted {
                node: rt.name().to_string(),
            });
        }
        let progressed = self.inner.try_step(rt)?;
        if progressed {
            self.steps += 1;
        }
        Ok(progressed)
    }

    fn keeps_state(&self) -> bool {
        self.inner.keeps_state()
    }

    fn save(&self, rt: &Runtime) -> Result<Option<Vec<u8>>, NodeError> {
        self.inner.save(rt)
    }

    fn restore(
        &mut self,
        rt: &mut Runtime,
        saved: Option<&[u8]>,
        resume: u64,
    ) -> Result<(), NodeError> {
        self.inner.restore(rt, saved, resume)
    }
}

/// The lock-step side of one participant of the in-process suite: its own DDS participant,
/// the suite's parameters and run, aborted with the others.
fn runtime(
    id: NodeIdentity,
    cfg: &Config,
    opts: &SuiteOptions,
    abort: &Arc<AtomicBool>,
) -> Result<Runtime, TransportError> {
    Runtime::new(
        opts.node(id)?,
        opts.params,
        Schedule::of(cfg),
        Some(abort.clone()),
        opts.run_id,
    )
}

fn run_role(
    role: Role,
    cfg: &Config,
    opts: &SuiteOptions,
    abort: &Arc<AtomicBool>,
) -> Result<Exit, NodeError> {
    let id = role.identity();
    let mut rt = runtime(id.clone(), cfg, opts, abort)?;
    let inner = role.stepper(cfg, &mut rt)?;
    let mut stepper: Box<dyn Stepper> = match &opts.silence {
        // Progress calls per exchange step: motor and body two (predict, complete).
        Some((n, at)) if *n == id.fqn() => Box::new(Silenced {
            inner,
            steps: 0,
            at: at.div_ceil(rt.schedule.m)
                * if matches!(role, Role::Motor(_) | Role::Body) {
                    2
                } else {
                    1
                },
            abort: abort.clone(),
        }),
        _ => inner,
    };
    drive(&mut rt, stepper.as_mut())
}

/// Runs the suite over DDS for `cfg.sim.duration_s`, giving every frame to `sink` in order:
/// frames k = 0..=N as [`ornithopter_lockstep::run_embedded`] does, bit for bit.
pub fn run_suite(
    cfg: &Config,
    opts: &SuiteOptions,
    sink: &mut dyn FnMut(&StepFrame) -> Control,
) -> Result<RunSummary, SuiteError> {
    // Same construction checks as the embedded engine, before any DDS traffic.
    Engine::new(cfg)?;
    opts.params
        .validate()
        .map_err(|rule| ConfigError::invalid("lock-step window", opts.params.window_steps, rule))?;
    let abort = Arc::new(AtomicBool::new(false));
    let stop = Arc::new(AtomicBool::new(false));
    if opts.record_only {
        return record(cfg, opts, sink, &abort, &stop);
    }
    let opts = &SuiteOptions {
        run_id: Some(opts.run_id.unwrap_or_else(crate::checkpoint::fresh_id)),
        ..opts.clone()
    };
    let roles: Vec<Role> = Role::ALL
        .into_iter()
        .filter(|r| !(opts.skip_aggregator && *r == Role::Aggregator))
        .collect();
    let mut participants: Vec<String> = roles.iter().map(|r| r.identity().fqn()).collect();
    participants.push(node::OBSERVER.to_string());
    let result = std::thread::scope(|scope| {
        let nodes: Vec<_> = roles
            .iter()
            .map(|&role| {
                let abort = abort.clone();
                let handle = scope.spawn(move || {
                    let r = run_role(role, cfg, opts, &abort);
                    if r.is_err() {
                        abort.store(true, Ordering::Relaxed);
                    }
                    r
                });
                (role, handle)
            })
            .collect();
        let clock_opts = ClockOptions {
            run_id: opts.run_id.unwrap_or(0),
            params: opts.params,
            participants,
            stop: Some(stop.clone()),
            abort: Some(abort.clone()),
        };
        let abort_clock = abort.clone();
        let clock = scope.spawn(move || {
            let id = NodeIdentity {
                namespace: "/".into(),
                name: "sim_clock".into(),
            };
            let r = opts
                .node(id)
                .and_then(|mut dds| run_clock(&mut dds, cfg, &clock_opts));
            if !matches!(r, Ok(ClockOutcome::Finished { .. })) {
                abort_clock.store(true, Ordering::Relaxed);
            }
            r
        });
        let recorded = record(cfg, opts, sink, &abort, &stop);
        if recorded.is_err() {
            abort.store(true, Ordering::Relaxed);
        }
        let clock = clock.join();
        let node_results: Vec<_> = nodes.into_iter().map(|(r, h)| (r, h.join())).collect();
        verdict(node_results, clock, recorded)
    });
    // No thread of this process can be restarted: the run's checkpoints are of no use.
    crate::checkpoint::remove_run(opts.run_id.unwrap_or(0));
    result
}

/// How a node's thread ended.
type NodeEnd = std::thread::Result<Result<Exit, NodeError>>;
/// How the clock's thread ended.
type ClockEnd = std::thread::Result<Result<ClockOutcome, TransportError>>;

/// The run's result from how every thread ended: the root cause first (a node's own
/// error, then the clock's verdict, then the recorder's), then a node that ended badly.
fn verdict(
    node_results: Vec<(Role, NodeEnd)>,
    clock: ClockEnd,
    recorded: Result<RunSummary, SuiteError>,
) -> Result<RunSummary, SuiteError> {
    // The root cause first: a node's own error, then the clock's verdict.
    for (_, r) in &node_results {
        match r {
            Ok(Err(NodeError::Numerical(e))) => return Err(SuiteError::Numerical(e.clone())),
            Ok(Err(NodeError::Config(e))) => return Err(SuiteError::Config(e.clone())),
            Ok(Err(
                e
                @ (NodeError::Protocol(_) | NodeError::Malformed { .. } | NodeError::Transport(_)),
            )) => return Err(SuiteError::Node(e.clone())),
            _ => {}
        }
    }
    match clock {
        Ok(Ok(ClockOutcome::Failed(f))) => return Err(SuiteError::Clock(f)),
        Ok(Err(e)) => return Err(SuiteError::Transport(e)),
        Err(_) => {
            return Err(SuiteError::Node(NodeError::Aborted {
                node: node::SIM_CLOCK.into(),
            }))
        }
        _ => {}
    }
    let summary = recorded?;
    for (role, r) in node_results {
        match r {
            Ok(Ok(_)) => {}
            Ok(Err(e)) => return Err(SuiteError::Node(e)),
            Err(_) => {
                return Err(SuiteError::Node(NodeError::Aborted {
                    node: role.identity().fqn(),
                }))
            }
        }
    }
    Ok(summary)
}

fn record(
    cfg: &Config,
    opts: &SuiteOptions,
    sink: &mut dyn FnMut(&StepFrame) -> Control,
    abort: &Arc<AtomicBool>,
    stop: &Arc<AtomicBool>,
) -> Result<RunSummary, SuiteError> {
    let id = NodeIdentity {
        namespace: "/".into(),
        name: node::OBSERVER.trim_start_matches('/').into(),
    };
    let mut rt = runtime(id, cfg, opts, abort)?;
    let mut recorder = Recorder::new(&mut rt, sink, stop.clone())?;
    drive(&mut rt, &mut recorder)?;
    Ok(RunSummary {
        frames: recorder.frames,
        end_ns: recorder.last_ns,
        stopped: recorder.stopped,
    })
}
