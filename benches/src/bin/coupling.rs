//! Exchange-step accuracy table: `cargo run --release -p ornithopter_benches --bin coupling
//! [STEP_S]`.
//!
//! For each case of [`cases`] at h = STEP_S (default 0.125 ms) and each scheme, the error of every cycle mean
//! against the per-step exchange (module `ornithopter_benches::coupling`) at H = h, 2h, …,
//! 32h, with the audit residual and the coupling energy. The default H must keep every error
//! under 1e-3.

use ornithopter_benches::coupling::{cases, config, errors, run, QUANTITIES};
use ornithopter_config::Coupling;

/// The step when none is given, s.
const DEFAULT_H_S: f64 = 0.125e-3;
const MS: [u64; 6] = [1, 2, 4, 8, 16, 32];

fn main() -> Result<(), String> {
    let h_s = match std::env::args().nth(1) {
        None => DEFAULT_H_S,
        Some(a) => a
            .parse::<f64>()
            .ok()
            .filter(|h| *h > 0.0)
            .ok_or_else(|| format!("STEP_S must be a positive number of seconds, got {a:?}"))?,
    };
    let schemes = [
        (Coupling::Extrapolate, 0),
        (Coupling::Extrapolate, 1),
        (Coupling::Extrapolate, 2),
        (Coupling::Correct, 0),
        (Coupling::Correct, 1),
        (Coupling::Correct, 2),
    ];
    println!(
        "h = {} ms; error = max over cycles of |Δ cycle mean| / cycle rms (η: / |η|)",
        h_s * 1e3
    );
    for (name, sets) in cases() {
        let reference = run(&config(&sets, h_s, 1, Coupling::Correct, 1)?)?;
        println!("\ncase {name}");
        print!("{:<14} {:>4} {:>7}", "scheme", "M", "H ms");
        for q in QUANTITIES {
            print!(" {q:>9}");
        }
        println!(" {:>9} {:>9} {:>9}", "worst", "audit", "E_coupl");
        for (coupling, order) in schemes {
            for m in MS {
                let got = run(&config(&sets, h_s, m, coupling, order)?)?;
                let e = errors(&reference, &got);
                let label = format!("{coupling:?}/{order}").to_lowercase();
                print!("{label:<14} {m:>4} {:>7.3}", m as f64 * h_s * 1e3);
                for v in e {
                    print!(" {v:>9.2e}");
                }
                let worst = e.iter().cloned().fold(0.0, f64::max);
                println!(
                    " {worst:>9.2e} {:>9.1e} {:>9.1e}",
                    got.audit_residual, got.coupling_energy
                );
            }
        }
    }
    Ok(())
}
