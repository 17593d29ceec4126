//! Cost of one drivetrain step: ns per `advance` (0.5 ms coupling step) in each drive and
//! kinematics mode, against hinge dampers, with the integrator's sub-steps per step.
//!
//! `cargo run --release -p ornithopter_motor --example bench_motor`

use std::time::Instant;

use ornithopter_config::{Config, Overrides};
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{HingeEffort, Side};

const H_NS: i64 = 500_000;
const STEPS: usize = 20_000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for kin in ["harmonic", "linkage"] {
        for drive in ["ideal", "voltage", "speed"] {
            let sets = [
                format!("kinematics.mode={kin}"),
                format!("drive.mode={drive}"),
            ];
            let cfg = Config::from_overrides(&Overrides::parse_all(&sets)?)?;
            let mut d = Drivetrain::new(Side::Left, &cfg)?;
            let start = Instant::now();
            for _ in 0..STEPS {
                let f = d.flow();
                let q = HingeEffort {
                    stamp_ns: f.stamp_ns,
                    q_nm: [-0.005 * f.dgamma_radps[0], -0.002 * f.dgamma_radps[1]],
                };
                d.advance(&q, H_NS)?;
            }
            let ns = start.elapsed().as_nanos() as f64 / STEPS as f64;
            let (acc, rej) = d.substeps();
            println!(
                "{kin:8} {drive:7}: {ns:8.0} ns/advance, {:.2} sub-steps/step ({:.3} rejected)",
                acc as f64 / STEPS as f64,
                rej as f64 / STEPS as f64
            );
        }
    }
    Ok(())
}
