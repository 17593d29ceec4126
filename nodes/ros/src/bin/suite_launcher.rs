//! `suite_launcher [SIM_CLOCK OPTIONS] [--ros-args ROS ARGUMENTS]`: starts every node of
//! the suite as its own process (from the directory of this binary) and waits for the run
//! to end. The ROS arguments go to every node; the options before `--ros-args` to
//! `sim_clock_node` (see `sim_clock_node --help`). Exit status: the sim clock's; 2 for bad
//! input (a bad discovery variable, node names already on the domain); 128 + the signal
//! when stopped by SIGINT/SIGTERM/SIGHUP (every node is stopped first, see `launch.rs`).

use ornithopter_ros::launch::{launch, own_bin_dir, LaunchError, LaunchSpec, Restart};
use ornithopter_ros::transport::{domain_id, Discovery};

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    if argv.iter().any(|a| a == "-h" || a == "--help") {
        println!(
            "usage: suite_launcher [--restart no|on-failure|on-failure:N] [--window N] \
             [--stall-timeout S] [--checkpoint-every N] [--ros-args --params-file FILE -p KEY:=VALUE ...]\n\
             Environment: ORNITHOPTER_RUN_ID (the run id given to every node; default: a fresh one)."
        );
        return;
    }
    let mut argv = argv;
    let mut restart = Restart::No;
    if let Some(i) = argv.iter().position(|a| a == "--restart") {
        let value = argv.get(i + 1).cloned().unwrap_or_default();
        restart = match Restart::parse(&value) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("suite_launcher: {e}");
                std::process::exit(2);
            }
        };
        argv.drain(i..(i + 2).min(argv.len()));
    }
    let run_id = match ornithopter_ros::checkpoint::run_id_from_env() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("suite_launcher: {e}");
            std::process::exit(2);
        }
    };
    let split = argv
        .iter()
        .position(|a| a == "--ros-args")
        .unwrap_or(argv.len());
    let discovery = domain_id(std::env::var("ROS_DOMAIN_ID").ok().as_deref())
        .and_then(|d| Discovery::from_env().map(|disc| (d, disc)));
    let graph_check = match discovery {
        Ok(c) => Some(c),
        Err(e) => {
            eprintln!("suite_launcher: {e}");
            std::process::exit(2);
        }
    };
    let spec = LaunchSpec {
        bin_dir: own_bin_dir(),
        clock_args: argv[..split].to_vec(),
        ros_args: argv
            .get(split + 1..)
            .map(<[String]>::to_vec)
            .unwrap_or_default(),
        graph_check,
        run_id,
        restart,
        ..LaunchSpec::default()
    };
    match launch(&spec) {
        Ok(code) => std::process::exit(code),
        Err(e @ LaunchError::Duplicate { .. }) => {
            eprintln!("suite_launcher: {e}");
            std::process::exit(2);
        }
        Err(e) => {
            eprintln!("suite_launcher: {e}");
            std::process::exit(1);
        }
    }
}
