//! Starts the node processes of the suite from one command (`suite_launcher`), as
//! `ros2 launch` would: every node gets the same ROS arguments (parameter files, `-p`
//! overrides), the sides their namespace. The launch ends when `/sim_clock` exits; the
//! other nodes then get a bounded time to exit on their own before they are killed.
//!
//! Process hygiene (Linux):
//! - SIGINT, SIGTERM or SIGHUP to the launcher stops every child: SIGTERM first, SIGKILL
//!   after [`LaunchSpec::stop_grace`] (2 s), all reaped before the launcher exits
//!   (status 128 + the signal, as a shell reports it);
//! - every child dies with its launcher even when the launcher is killed with SIGKILL: the
//!   child asks the kernel for SIGKILL on its parent's death (`PR_SET_PDEATHSIG`) before
//!   `exec`, and kills itself if the launcher already died in between;
//! - before starting anything, the launcher looks at the ROS graph of the domain
//!   ([`crate::transport::graph_nodes`]) and refuses to start a node whose name is already
//!   there (another suite on the same `ROS_DOMAIN_ID`), naming it;
//! - every node gets the launch's run id (`ORNITHOPTER_RUN_ID`, a fresh one unless the
//!   launcher's environment sets it), so two suites on one domain ignore each other;
//! - with [`Restart::OnFailure`], a node other than the sim clock that dies before the run
//!   ends (killed, crashed, any exit status but 0) is started again with the same command
//!   line and run id, at most `max` times in all; the sim clock then rolls every node back
//!   to the last common checkpoint (`docs/ros.md`, "Faults").

use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use ornithopter_msgs::Side;

use crate::args::NodeIdentity;
use crate::roster::{self, Binary};
use crate::stop_signal;
use crate::transport::{self, Discovery};

/// What to start.
#[derive(Debug, Clone)]
pub struct LaunchSpec {
    /// Directory of the node binaries.
    pub bin_dir: PathBuf,
    /// ROS arguments for every node (after `--ros-args`), e.g. `--params-file F -p k:=v`.
    pub ros_args: Vec<String>,
    /// Options of `sim_clock_node` (before `--ros-args`), e.g. `--window 64`.
    pub clock_args: Vec<String>,
    /// After a stop signal: how long children get to exit on SIGTERM before SIGKILL.
    pub stop_grace: Duration,
    /// After the sim clock exited: how long the other nodes get to exit on their own.
    pub exit_grace: Duration,
    /// DDS domain and discovery of the duplicate-name check (`None`: no check).
    pub graph_check: Option<(u16, Discovery)>,
    /// The run id given to every node (`None`: a fresh one).
    pub run_id: Option<u64>,
    /// What to do when a node dies before the run ends.
    pub restart: Restart,
}

/// The restart policy of the node processes (`--restart`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Restart {
    /// A node that dies stays dead (the sim clock names it and fails the run).
    #[default]
    No,
    /// A node (not the sim clock) that exits other than with status 0 before the run ends
    /// is started again, at most `max` restarts in all.
    OnFailure {
        /// Restarts allowed over the whole launch.
        max: u32,
    },
}

impl Restart {
    /// Parses `no`, `on-failure` (3 restarts) or `on-failure:N`.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.split_once(':') {
            None if text == "no" => Ok(Self::No),
            None if text == "on-failure" => Ok(Self::OnFailure { max: 3 }),
            Some(("on-failure", n)) => match n.parse::<u32>() {
                Ok(max) if max > 0 => Ok(Self::OnFailure { max }),
                _ => Err(format!(
                    "--restart `{text}`: N of on-failure:N must be a positive integer"
                )),
            },
            _ => Err(format!(
                "--restart `{text}`: expected no, on-failure or on-failure:N"
            )),
        }
    }
}

impl Default for LaunchSpec {
    fn default() -> Self {
        Self {
            bin_dir: PathBuf::from("."),
            ros_args: Vec::new(),
            clock_args: Vec::new(),
            stop_grace: Duration::from_secs(2),
            exit_grace: Duration::from_secs(5),
            graph_check: None,
            run_id: None,
            restart: Restart::No,
        }
    }
}

/// Why the launch did not run.
#[derive(Debug, thiserror::Error)]
pub enum LaunchError {
    /// A node binary could not be started.
    #[error("starting {label}: {source}")]
    Spawn {
        /// The process (`wing_node /left`).
        label: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// Waiting for or signalling a child failed.
    #[error("watching the node processes: {0}")]
    Wait(#[from] std::io::Error),
    /// Nodes of the suite are already on the domain.
    #[error(
        "node names already on ROS_DOMAIN_ID {domain}: {names:?} (another suite is running \
         there; stop it or choose another ROS_DOMAIN_ID)"
    )]
    Duplicate {
        /// The domain.
        domain: u16,
        /// The fully qualified names found.
        names: Vec<String>,
    },
    /// The graph check could not join the domain.
    #[error("looking at the ROS graph: {0}")]
    Graph(#[from] transport::TransportError),
}

/// Pause between the starts of two node processes. Seven participants started at the same
/// instant made a Jazzy Fast DDS peer (`ros2` tools, rclpy) miss discovery data of some of
/// them in about two starts out of three (the node absent from `ros2 node list`, its
/// parameter services and `/rosout` unseen); 0.2-0.5 s apart, in none of 13
/// (docs/ros.md, "ROS graph conventions").
pub const START_GAP: Duration = Duration::from_millis(200);

/// How long the duplicate-name check listens to the domain's graph.
pub const GRAPH_CHECK_WINDOW: Duration = Duration::from_millis(1500);

/// Makes the child die with the launcher: `PR_SET_PDEATHSIG` = SIGKILL, set between `fork`
/// and `exec`. The kernel sends it when the thread that forked exits, so [`launch`] must run
/// on the launcher's main thread (it does: `suite_launcher`'s `main` calls it).
fn die_with_parent(cmd: &mut Command) {
    // SAFETY: the closure runs in the forked child before exec and calls only
    // async-signal-safe functions (getppid, prctl, raise).
    let parent = std::process::id() as libc::pid_t;
    unsafe {
        std::os::unix::process::CommandExt::pre_exec(cmd, move || {
            #[cfg(target_os = "linux")]
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // The launcher died before prctl took effect: we were re-parented already.
            if libc::getppid() != parent {
                libc::raise(libc::SIGKILL);
            }
            Ok(())
        });
    }
}

fn command(spec: &LaunchSpec, bin: Binary, side: Option<Side>, run_id: u64) -> Command {
    let mut cmd = Command::new(spec.bin_dir.join(bin.program()));
    cmd.env(crate::protocol::RUN_ID_VAR, format!("{run_id:016x}"));
    if bin == Binary::SimClock {
        cmd.args(&spec.clock_args);
    }
    cmd.arg("--ros-args");
    if side.is_some() {
        cmd.args(["-r", &format!("__ns:={}", roster::namespace(side))]);
    }
    cmd.args(&spec.ros_args).stdin(Stdio::null());
    die_with_parent(&mut cmd);
    cmd
}

fn code(status: ExitStatus) -> i32 {
    use std::os::unix::process::ExitStatusExt;
    status
        .code()
        .or_else(|| status.signal().map(|s| 128 + s))
        .unwrap_or(1)
}

/// A process as the launcher's messages name it: `wing_node /left`, `body_node`.
fn label(bin: Binary, side: Option<Side>) -> String {
    match side {
        Some(_) => format!("{} {}", bin.program(), roster::namespace(side)),
        None => bin.program().to_string(),
    }
}

/// Fully qualified node name a process of [`roster::processes`] takes with `ros_args`
/// (which may rename it with `-r __node:=` or `-r __ns:=`).
fn node_name(bin: Binary, side: Option<Side>, ros_args: &[String]) -> String {
    let base = bin.node_name();
    let ns = side.map(|_| roster::namespace(side));
    let mut argv = vec!["--ros-args".to_string()];
    if let Some(ns) = &ns {
        argv.extend(["-r".to_string(), format!("__ns:={ns}")]);
    }
    argv.extend(ros_args.iter().cloned());
    match crate::args::parse(&argv) {
        Ok(args) => NodeIdentity::resolve("/", base, &args).fqn(),
        Err(_) => format!("{}/{base}", ns.unwrap_or_default()),
    }
}

/// The running children, stopped and reaped on every way out.
struct Children(Vec<(String, Child)>);

impl Children {
    /// SIGTERM to every running child, SIGKILL to those still running after `grace`; waits
    /// for all.
    fn stop(&mut self, grace: Duration) {
        for (_, c) in &mut self.0 {
            if matches!(c.try_wait(), Ok(None)) {
                // SAFETY: kill(2) on our own, not yet reaped child's pid.
                unsafe {
                    libc::kill(c.id() as libc::pid_t, libc::SIGTERM);
                }
            }
        }
        let deadline = Instant::now() + grace;
        while Instant::now() < deadline
            && self
                .0
                .iter_mut()
                .any(|(_, c)| matches!(c.try_wait(), Ok(None)))
        {
            std::thread::sleep(Duration::from_millis(20));
        }
        for (label, c) in &mut self.0 {
            if matches!(c.try_wait(), Ok(None)) {
                eprintln!("suite_launcher: {label} ignored SIGTERM for {grace:?}; killed");
                let _ = c.kill();
            }
            let _ = c.wait();
        }
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        self.stop(Duration::from_millis(500));
    }
}

/// Refuses to start when a node name of the suite is already on the domain.
fn check_graph(spec: &LaunchSpec) -> Result<(), LaunchError> {
    let Some((domain, discovery)) = &spec.graph_check else {
        return Ok(());
    };
    let ours: Vec<String> = roster::processes()
        .into_iter()
        .map(|(b, side)| node_name(b, side, &spec.ros_args))
        .collect();
    let seen = transport::graph_nodes(*domain, discovery, GRAPH_CHECK_WINDOW)?;
    let mut names: Vec<String> = ours.into_iter().filter(|n| seen.contains(n)).collect();
    names.sort();
    if names.is_empty() {
        Ok(())
    } else {
        Err(LaunchError::Duplicate {
            domain: *domain,
            names,
        })
    }
}

/// Starts every node, waits for the sim clock, then for the rest ([`LaunchSpec::exit_grace`]
/// at most, then kills them). Returns the launch's exit status: the clock's, or 1 if it was
/// 0 but a node failed; 128 + the signal when stopped by SIGINT/SIGTERM/SIGHUP.
pub fn launch(spec: &LaunchSpec) -> Result<i32, LaunchError> {
    // SIGINT, SIGTERM and SIGHUP (the launch loop polls them).
    stop_signal::install(
        &[libc::SIGINT, libc::SIGTERM, libc::SIGHUP],
        stop_signal::Second::Record,
    )?;
    check_graph(spec)?;
    let run_id = spec.run_id.unwrap_or_else(crate::checkpoint::fresh_id);
    eprintln!("suite_launcher: run {run_id:016x}");
    let mut children = Children(Vec::new());
    for (i, (bin, side)) in roster::processes().into_iter().enumerate() {
        if i > 0 {
            std::thread::sleep(START_GAP);
        }
        let label = label(bin, side);
        let child =
            command(spec, bin, side, run_id)
                .spawn()
                .map_err(|source| LaunchError::Spawn {
                    label: label.clone(),
                    source,
                })?;
        children.0.push((label, child));
    }
    let clock_index = children.0.len() - 1;
    let mut restarts = 0u32;
    let clock_status = loop {
        if let Some(sig) = stop_signal::received() {
            eprintln!("suite_launcher: signal {sig}: stopping every node");
            children.stop(spec.stop_grace);
            crate::checkpoint::remove_run(run_id);
            return Ok(128 + sig);
        }
        if let Some(s) = children.0[clock_index].1.try_wait()? {
            break s;
        }
        if let Restart::OnFailure { max } = spec.restart {
            let processes = roster::processes();
            for (i, &(bin, side)) in processes.iter().enumerate().take(clock_index) {
                let (label, child) = &mut children.0[i];
                let Some(status) = child.try_wait()? else {
                    continue;
                };
                if status.success() || restarts >= max {
                    continue;
                }
                restarts += 1;
                eprintln!(
                    "suite_launcher: {label} exited with {status}; restart {restarts} of {max}"
                );
                *child = command(spec, bin, side, run_id).spawn().map_err(|source| {
                    LaunchError::Spawn {
                        label: label.clone(),
                        source,
                    }
                })?;
            }
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut status = code(clock_status);
    let deadline = Instant::now() + spec.exit_grace;
    for (label, child) in children.0.iter_mut().take(clock_index) {
        let exit = loop {
            if let Some(s) = child.try_wait()? {
                break Some(s);
            }
            if Instant::now() >= deadline || stop_signal::received().is_some() {
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        match exit {
            Some(s) if s.success() => {}
            Some(s) => {
                eprintln!("suite_launcher: {label} exited with {s}");
                if status == 0 {
                    status = 1;
                }
            }
            None => {
                eprintln!(
                    "suite_launcher: {label} still running {:?} after the sim clock; stopped",
                    spec.exit_grace
                );
                if status == 0 {
                    status = 1;
                }
            }
        }
    }
    children.stop(spec.stop_grace);
    crate::checkpoint::remove_run(run_id);
    Ok(status)
}

/// Removes the checkpoints of run `run_id` once every node of the launch has exited (the
/// nodes remove their own at the end of a run; a node stopped by a signal cannot).
/// The directory of the running executable (where cargo puts the node binaries too).
pub fn own_bin_dir() -> PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(Path::to_path_buf))
        .unwrap_or_else(|| PathBuf::from("."))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names the duplicate check looks for follow the same remapping rules as the nodes:
    /// the sides' namespace, and a global `-r __ns:=` in the ROS arguments.
    #[test]
    fn node_names_follow_the_remaps() {
        assert_eq!(node_name(Binary::Wing, Some(Side::Left), &[]), "/left/wing");
        assert_eq!(node_name(Binary::SimClock, None, &[]), "/sim_clock");
        let ns = ["-r".to_string(), "__ns:=/lab2".to_string()];
        assert_eq!(node_name(Binary::Body, None, &ns), "/lab2/body");
    }
}
