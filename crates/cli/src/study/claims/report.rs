//! The scorecard as text, as JSON and as a one-page PNG.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use plotters::prelude::*;

use super::evaluate::Scorecard;

/// Cuts `s` to at most `n` characters (with an ellipsis).
fn cut(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// The scorecard as a plain-text table: verdict, id, the paper's claim as read, ours.
pub fn text(card: &Scorecard, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# {title}");
    for v in &card.verdicts {
        let _ = writeln!(
            s,
            "{} {:<32} paper: {} | ours: {}",
            if v.pass { "PASS" } else { "fail" },
            v.id,
            v.reading,
            v.ours
        );
    }
    let _ = writeln!(
        s,
        "{} of {} claims pass ({:.0} %); distance to the paper's numbers {:.3}",
        card.passed,
        card.total,
        100.0 * card.passed as f64 / card.total.max(1) as f64,
        card.distance
    );
    s
}

/// Two scorecards of the same catalogue side by side as a Markdown table: claim, the paper's
/// claim as read, then each profile's result and verdict (failures in bold), and the totals
/// with the distance D to the paper's numbers.
pub fn markdown_side_by_side(a: &Scorecard, b: &Scorecard, labels: [&str; 2]) -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let verdict = |pass: bool| if pass { "pass" } else { "**fail**" };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| claim | paper (as read) | {} | | {} | |",
        labels[0], labels[1]
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for (va, vb) in a.verdicts.iter().zip(&b.verdicts) {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {} | {} |",
            va.id,
            cell(&va.reading),
            cell(&va.ours),
            verdict(va.pass),
            cell(&vb.ours),
            verdict(vb.pass)
        );
    }
    let _ = writeln!(
        s,
        "| **total** | | {} of {}, D = {:.3} | | {} of {}, D = {:.3} | |",
        a.passed, a.total, a.distance, b.passed, b.total, b.distance
    );
    s
}

/// Draws the scorecard on one page: a row per claim, pass in green, fail in red.
pub fn png(path: &Path, card: &Scorecard, title: &str) -> Result<()> {
    crate::plot::ensure_font()?;
    let row_h = 26i32;
    let (w, h) = (
        2000u32,
        (110 + row_h * card.verdicts.len() as i32 + 40) as u32,
    );
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let big = ("sans-serif", 30).into_font();
    let font = ("sans-serif", 17).into_font();
    let bold = ("sans-serif", 17).into_font().style(FontStyle::Normal);
    root.draw(&Text::new(title.to_string(), (20, 15), big.clone()))?;
    let head = format!(
        "{} of {} claims pass ({:.0} %), distance to the paper's numbers {:.3}",
        card.passed,
        card.total,
        100.0 * card.passed as f64 / card.total.max(1) as f64,
        card.distance
    );
    root.draw(&Text::new(head, (20, 55), font.clone()))?;
    let cols = [20, 90, 420, 510, 1250];
    let y0 = 90;
    for (i, label) in ["", "claim", "figure", "paper (as read)", "ours"]
        .iter()
        .enumerate()
    {
        root.draw(&Text::new(label.to_string(), (cols[i], y0), bold.clone()))?;
    }
    for (r, v) in card.verdicts.iter().enumerate() {
        let y = y0 + row_h * (r as i32 + 1);
        if r % 2 == 0 {
            root.draw(&Rectangle::new(
                [(10, y - 4), (w as i32 - 10, y + row_h - 6)],
                RGBColor(245, 245, 245).filled(),
            ))?;
        }
        let (word, color) = if v.pass {
            ("PASS", RGBColor(0, 130, 0))
        } else {
            ("FAIL", RGBColor(200, 0, 0))
        };
        root.draw(&Text::new(word, (cols[0], y), font.clone().color(&color)))?;
        root.draw(&Text::new(cut(&v.id, 34), (cols[1], y), font.clone()))?;
        root.draw(&Text::new(v.figure.clone(), (cols[2], y), font.clone()))?;
        root.draw(&Text::new(cut(&v.reading, 80), (cols[3], y), font.clone()))?;
        root.draw(&Text::new(cut(&v.ours, 78), (cols[4], y), font.clone()))?;
    }
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
