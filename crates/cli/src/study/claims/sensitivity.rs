//! Which unknown decides which claim: central finite differences of every claim's margin
//! with respect to each calibrated constant and the mid-hinge location (and, for a profile
//! that runs the linkage, the mechanism's geometry), per tenth of its bound range.

use std::fmt::Write as _;

use indicatif::ProgressBar;
use serde::Serialize;

use super::catalogue::Catalogue;
use super::evaluate::score;
use super::exec::{key_value, observe_many, Grid};
use crate::calibrate::unknowns::{round4, Extras, Selection};
use crate::error::CliError;
use crate::load::Base;

/// Step of the differences: this fraction of each bound range on either side.
const STEP: f64 = 0.05;

/// The sensitivity table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// The unknowns' keys (columns).
    pub keys: Vec<String>,
    /// The base values the differences are taken at.
    pub at: Vec<f64>,
    /// One row per claim: its id and, per unknown, Δmargin per tenth of the bound range
    /// (none where a side could not be decided).
    pub rows: Vec<(String, Vec<Option<f64>>)>,
}

/// The unknowns differenced beside the nine: the dynamic-stall lag only where the profile
/// uses it, the mechanism's geometry only where it runs the linkage, the mid-hinge location
/// always (its outer section taking the rest of the half-span).
fn differenced(cfg0: &ornithopter_config::Config) -> Extras {
    Extras {
        dynamic_stall: cfg0.aero.separation_lag_chords > 0.0,
        mid_hinge: true,
        linkage: cfg0.kinematics.mode == ornithopter_config::KinematicsMode::Linkage,
    }
}

/// Runs the 2 × unknowns shifted designs and differences the margins.
pub fn table(
    cat: &Catalogue,
    base: &Base,
    grid: Grid,
    bar: &ProgressBar,
) -> Result<Table, CliError> {
    let cfg0 = base.config(&[]).map_err(CliError::bad)?;
    let mut bases = Vec::new();
    let mut at = Vec::new();
    let mut spans = Vec::new();
    let sel = Selection::new(differenced(&cfg0), &cfg0);
    let unknowns = &sel.unknowns;
    for u in unknowns {
        let x0 = key_value(&cfg0, u.key).unwrap_or(u.literature);
        let h = STEP * (u.hi - u.lo);
        let (xm, xp) = (round4((x0 - h).max(u.lo)), round4((x0 + h).min(u.hi)));
        for x in [xm, xp] {
            let mut b = base.clone();
            b.set.extend(sel.overrides_of(u, x));
            bases.push(b);
        }
        at.push(x0);
        spans.push((xp - xm, 0.1 * (u.hi - u.lo)));
    }
    let obs = observe_many(cat, &bases, grid, bar)?;
    let cards: Vec<_> = obs.iter().map(|o| score(cat, o)).collect();
    let rows = cat
        .claims
        .iter()
        .enumerate()
        .map(|(c, claim)| {
            let per: Vec<Option<f64>> = spans
                .iter()
                .enumerate()
                .map(|(k, (dx, tenth))| {
                    let m = cards[2 * k].verdicts[c].margin?;
                    let p = cards[2 * k + 1].verdicts[c].margin?;
                    (*dx > 0.0).then(|| (p - m) / dx * tenth)
                })
                .collect();
            (claim.id.clone(), per)
        })
        .collect();
    Ok(Table {
        keys: unknowns.iter().map(|u| u.key.to_string()).collect(),
        at,
        rows,
    })
}

/// The table as Markdown (blank below 0.01, "?" where undecided).
pub fn markdown(t: &Table) -> String {
    let mut s = String::new();
    let short: Vec<&str> = t
        .keys
        .iter()
        .map(|k| k.rsplit('.').next().unwrap_or(k))
        .collect();
    let _ = writeln!(s, "| claim | {} |", short.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(short.len()));
    let at: Vec<String> = t.at.iter().map(|v| format!("{}", round4(*v))).collect();
    let _ = writeln!(s, "| *at* | {} |", at.join(" | "));
    for (id, per) in &t.rows {
        let cells: Vec<String> = per
            .iter()
            .map(|v| match v {
                None => "?".into(),
                Some(v) if v.abs() < 0.01 => String::new(),
                Some(v) => format!("{v:+.2}"),
            })
            .collect();
        let _ = writeln!(s, "| {id} | {} |", cells.join(" | "));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use ornithopter_config::{Config, KinematicsMode};

    /// The columns follow the profile: the literature defaults difference the nine and the
    /// mid-hinge (10), a lagged profile the lag too (11), a profile that runs the linkage
    /// the five geometry keys after them (16), which a harmonic one leaves out (its
    /// kinematics does not depend on them).
    #[test]
    fn columns_follow_the_profile() {
        let count = |cfg: &Config| Selection::new(differenced(cfg), cfg).unknowns.len();
        let mut cfg = Config::default();
        assert_eq!(count(&cfg), 10);
        cfg.aero.separation_lag_chords = 2.7;
        assert_eq!(count(&cfg), 11);
        cfg.kinematics.mode = KinematicsMode::Linkage;
        let sel = Selection::new(differenced(&cfg), &cfg);
        assert_eq!(sel.unknowns.len(), 16);
        assert_eq!(
            sel.unknowns[11..].iter().map(|u| u.key).collect::<Vec<_>>(),
            crate::calibrate::unknowns::LINKAGE.map(|u| u.key)
        );
    }
}
