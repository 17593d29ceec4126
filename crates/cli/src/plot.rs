//! The paper's Fig. 13: eight time histories over the last complete flapping cycle.

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use ornithopter_aggregator::{record::COLUMNS, Aggregator};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The embedded font was rejected by the plotting backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the embedded DejaVu Sans is not a usable font")]
pub struct FontError;

/// Registers the embedded DejaVu Sans as "sans-serif" for the bitmap backend (once per
/// process), so plots need no system font.
pub fn ensure_font() -> Result<()> {
    static FONT: std::sync::OnceLock<Result<(), FontError>> = std::sync::OnceLock::new();
    let registered = *FONT.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| FontError)
    });
    Ok(registered?)
}

fn column(name: &str) -> Result<usize> {
    COLUMNS
        .iter()
        .position(|c| *c == name)
        .ok_or_else(|| anyhow!("no column {name}"))
}

/// One panel: title, y label, and (label, column, scale) series.
struct Panel {
    file: &'static str,
    title: &'static str,
    y_label: &'static str,
    series: &'static [(&'static str, &'static str, f64)],
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

const PANELS: [Panel; 8] = [
    Panel {
        file: "propulsive_force",
        title: "Propulsive force Fx (net)",
        y_label: "N",
        series: &[("Fx net", "fx_n", 1.0), ("Fx wings", "fx_wings_n", 1.0)],
    },
    Panel {
        file: "vertical_force",
        title: "Vertical force Fz",
        y_label: "N",
        series: &[("Fz net", "fz_n", 1.0)],
    },
    Panel {
        file: "pitch_moment",
        title: "Pitch moment My (REP-103, + nose-down)",
        y_label: "N m",
        series: &[("My", "my_nm", 1.0)],
    },
    Panel {
        file: "flapping_angles",
        title: "Flapping angles (left wing)",
        y_label: "deg",
        series: &[
            ("gamma1", "gamma1_l_rad", DEG),
            ("gamma2", "gamma2_l_rad", DEG),
        ],
    },
    Panel {
        file: "consumed_power",
        title: "Consumed (flapping) power",
        y_label: "W",
        series: &[("P_flap", "p_flap_w", 1.0)],
    },
    Panel {
        file: "useful_power",
        title: "Useful power Fx Vx",
        y_label: "W",
        series: &[("P_useful", "p_useful_w", 1.0)],
    },
    Panel {
        file: "tip_angle_of_attack",
        title: "Wing tip angle of attack",
        y_label: "deg",
        series: &[("alpha_tip", "alpha_tip_l_rad", DEG)],
    },
    Panel {
        file: "tip_twist",
        title: "Wing tip elastic twist",
        y_label: "deg",
        series: &[("twist_tip", "twist_tip_l_rad", DEG)],
    },
];

const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// Draws `fig13.png` (all eight panels) and one PNG per panel into `dir`.
pub fn fig13(dir: &Path, history: &[[f64; COLUMNS.len()]], agg: &Aggregator) -> Result<()> {
    ensure_font()?;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let (t0, t1) = match agg.last_cycle() {
        Some(c) => (c.t_start_s, c.t_end_s),
        None => (
            history.first().map(|r| r[0]).unwrap_or(0.0),
            history.last().map(|r| r[0]).unwrap_or(1.0),
        ),
    };
    let rows: Vec<&[f64; COLUMNS.len()]> = history
        .iter()
        .filter(|r| r[0] >= t0 && r[0] <= t1)
        .collect();
    if rows.len() < 2 {
        return Err(anyhow!(
            "too few samples to plot (run longer than one cycle)"
        ));
    }
    let all = dir.join("fig13.png");
    {
        let root = BitMapBackend::new(&all, (1400, 1800)).into_drawing_area();
        root.fill(&WHITE)?;
        let areas = root.split_evenly((4, 2));
        for (panel, area) in PANELS.iter().zip(areas.iter()) {
            draw_panel(area, panel, &rows, t0)?;
        }
        root.present()?;
    }
    for panel in &PANELS {
        let path = dir.join(format!("{}.png", panel.file));
        let root = BitMapBackend::new(&path, (800, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        draw_panel(&root, panel, &rows, t0)?;
        root.present()?;
    }
    Ok(())
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    panel: &Panel,
    rows: &[&[f64; COLUMNS.len()]],
    t0: f64,
) -> Result<()> {
    let mut series = Vec::new();
    for (label, name, scale) in panel.series {
        let c = column(name)?;
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0] - t0, r[c] * scale)).collect();
        series.push((*label, pts));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, pts) in &series {
        for &(_, y) in pts {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(anyhow!("non-finite values in {}", panel.title));
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    let t_end = rows.last().map(|r| r[0] - t0).unwrap_or(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("time in cycle, s")
        .y_desc(panel.y_label)
        .draw()?;
    for (i, (label, pts)) in series.into_iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
            .label(label)
            .legend(legend_mark(color));
    }
    draw_legend(&mut chart)
}

/// A chart of every figure: f64 axes on a bitmap.
pub type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The legend mark of a series: a short line, 20 px, in its colour.
pub fn legend_mark(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color)
}

/// Draws the series labels in a framed, 80 % opaque white box.
pub fn draw_legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>) -> Result<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
