//! Cost of one lock-step step of the body node: `odometry()` + `state()` + `advance()`.
//!
//! `cargo run --release -p ornithopter_body --example bench_body [STEPS]`
//!
//! Each mode runs STEPS (default 2e6) steps of h = 0.5 ms with a flapping-like wing wrench
//! (a 6 Hz table that roughly carries the weight and the drag, so the free body stays near
//! its trim and its sub-step count at one) and prints ns per step and the body's real-time
//! factor h / cost.

use std::hint::black_box;
use std::time::Instant;

use ornithopter_body::Body;
use ornithopter_config::{Config, Overrides};
use ornithopter_msgs::Wrench;

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000_000);
    let h_ns: i64 = 500_000;
    for mode in ["fixed", "free", "longitudinal"] {
        let mut overrides = Overrides::new();
        overrides.push("body.mode", mode);
        let cfg = match Config::from_overrides(&overrides) {
            Ok(cfg) => cfg,
            Err(e) => {
                eprintln!("config: {e}");
                std::process::exit(2);
            }
        };
        let weight = cfg.body.mass_kg * cfg.flight.gravity_mps2;
        let drag = 0.5
            * cfg.flight.air_density_kgpm3
            * cfg.body.drag_area_m2
            * cfg.flight.speed_mps.powi(2);
        // One 6 Hz cycle at 0.5 ms: 333 samples (the table repeats; exact period is moot).
        let table: Vec<[Wrench; 2]> = (0..333)
            .map(|k| {
                let ph = k as f64 / 333.0 * std::f64::consts::TAU;
                let w = Wrench {
                    stamp_ns: 0,
                    force_n: [
                        0.5 * drag * (1.0 + (2.0 * ph).cos()),
                        0.0,
                        0.5 * weight * (1.0 + 0.8 * ph.sin()),
                    ],
                    torque_nm: [0.0, -1e-3 * ph.sin(), 0.0],
                };
                [w, w]
            })
            .collect();
        let mut body = match Body::new(&cfg) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("body: {e}");
                std::process::exit(2);
            }
        };
        let start = Instant::now();
        for k in 0..steps {
            black_box(body.odometry());
            black_box(body.state());
            if let Err(e) = body.advance(black_box(&table[k % table.len()]), h_ns) {
                eprintln!("{e}");
                std::process::exit(1);
            }
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
        println!(
            "{mode:>12}: {ns:7.1} ns/step  (body alone {:8.0}x real time at h = 0.5 ms; {} sub-step(s) at the end)",
            h_ns as f64 / ns,
            body.substeps(h_ns as f64 * 1e-9)
        );
    }
}
