//! Which designs of a sweep the synthesis builds a linkage for: one kinematics key over a
//! grid, the rest from the overrides, and for each value the harmonic approximation's error
//! against the linkage, or why no linkage reaches it (docs/model.md, "Linkage").
//!
//! `cargo run -p ornithopter_motor --example linkage_reach -- KEY LO:HI:STEP [KEY=VALUE ...]`
//! (e.g. `kinematics.fold_deg 0:50:5 kinematics.amplitude_outer_deg=0`).

use ornithopter_config::{Config, Overrides};
use ornithopter_motor::linkage::Linkage;
use ornithopter_motor::synthesis::Targets;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [key, grid, sets @ ..] = args.as_slice() else {
        return Err("usage: linkage_reach KEY LO:HI:STEP [KEY=VALUE ...]".into());
    };
    let bad_grid = || format!("{grid}: the grid must be LO:HI:STEP with STEP > 0 and LO ≤ HI");
    let g: Vec<f64> = grid
        .split(':')
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|_| bad_grid())?;
    let [lo, hi, step] = g[..] else {
        return Err(bad_grid().into());
    };
    if !(step > 0.0 && lo <= hi) {
        return Err(bad_grid().into());
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize;
    let (mut built, mut total) = (0, 0);
    for i in 0..=n {
        let value = lo + step * i as f64;
        let mut all: Vec<String> = vec!["kinematics.mode=linkage".into()];
        all.extend(sets.iter().cloned());
        all.push(format!("{key}={value}"));
        let cfg = Config::from_overrides(&Overrides::parse_all(&all)?)?;
        total += 1;
        match Linkage::from_config(&cfg) {
            Ok(l) => {
                built += 1;
                let t = Targets::from_config(&cfg);
                let e = l.harmonic_error(&t);
                // Relative to the amplitude, or in rad where the amplitude is 0.
                let show = |e: f64, a: f64| {
                    if a > 0.0 {
                        format!("{:.2} %", 100.0 * e)
                    } else {
                        format!("{e:.4} rad (amplitude 0)")
                    }
                };
                println!(
                    "{key} = {value}: built; max |γ_link − γ_harm|: γ1 {}, γ2 {}",
                    show(e[0], t.amplitude_inner_rad),
                    show(e[1], t.amplitude_outer_rad)
                );
            }
            Err(e) => println!("{key} = {value}: {e}"),
        }
    }
    println!("{built} of {total} designs built");
    Ok(())
}
