//! Sweep figures: the paper's four panels against a parameter, and an efficiency heat map.

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::grammar::Axis;
use crate::plot::{draw_legend, legend_mark};

/// The four panels of the paper's Figs. 14-20: (column, title, unit).
pub const PANELS: [(&str, &str, &str); 4] = [
    ("mean_fx_n", "Mean propulsive force", "N"),
    ("mean_fz_n", "Mean vertical force", "N"),
    ("p_flap_w", "Mean consumed power", "W"),
    ("efficiency", "Propulsive efficiency", "P_useful / P_flap"),
];

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// A tick label: 6 significant digits, no binary noise (0.30000000000000004 → 0.3).
fn tick(x: f64) -> String {
    let r: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    if r.abs() < 1e-300 {
        "0".into()
    } else {
        r.to_string()
    }
}

/// Where the axis values sit on the x axis: their numbers, or 0, 1, 2... for words.
fn positions(axis: &Axis) -> (Vec<f64>, bool) {
    match axis.numeric() {
        Some(v) => (v, true),
        None => ((0..axis.values.len()).map(|i| i as f64).collect(), false),
    }
}

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let pad = ((hi - lo) * 0.08)
        .max(hi.abs().max(lo.abs()) * 1e-3)
        .max(1e-12);
    Some((lo - pad, hi + pad))
}

/// One series: a label and, per axis value, the four panel metrics (`None`: failed point).
pub type Series = (String, Vec<Option<[f64; 4]>>);

/// Draws the four panels against `axis` to `path`; one line per series.
pub fn four_panels(path: &Path, title: &str, axis: &Axis, series: &[Series]) -> Result<()> {
    crate::plot::ensure_font()?;
    let (xs, numeric) = positions(axis);
    let root = BitMapBackend::new(path, (1200, 860)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 26))?;
    let areas = root.split_evenly((2, 2));
    for (k, area) in areas.iter().enumerate() {
        panel(area, k, axis, &xs, numeric, series)?;
    }
    root.present()?;
    Ok(())
}

fn panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    k: usize,
    axis: &Axis,
    xs: &[f64],
    numeric: bool,
    series: &[Series],
) -> Result<()> {
    let (name, caption, unit) = PANELS[k];
    let ys = series
        .iter()
        .flat_map(|(_, v)| v.iter().filter_map(|m| m.map(|m| m[k])));
    let (y0, y1) = range(ys).unwrap_or((-1.0, 1.0));
    let (x0, x1) = range(xs.iter().copied()).unwrap_or((-0.5, 0.5));
    let (x0, x1) = if numeric {
        (x0, x1)
    } else {
        (-0.5, xs.len() as f64 - 0.5)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{caption} ({name})"), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let labels = axis.values.clone();
    let fmt = move |x: &f64| -> String {
        if numeric {
            tick(*x)
        } else {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[i as usize].clone()
            } else {
                String::new()
            }
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(WHITE);
    mesh.x_desc(axis.key.as_str())
        .y_desc(unit)
        .x_label_formatter(&fmt);
    if !numeric {
        mesh.x_labels(xs.len().max(2));
    }
    mesh.draw()?;
    chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.3)))?;
    for (s, (label, values)) in series.iter().enumerate() {
        let color = COLORS[s % COLORS.len()];
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .zip(values)
            .filter_map(|(&x, m)| m.map(|m| (x, m[k])))
            .collect();
        let drawn = chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?;
        if series.len() > 1 {
            drawn.label(label.as_str()).legend(legend_mark(color));
        }
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
        // Failed points: a red cross at the foot of the panel.
        let foot = y0 + 0.03 * (y1 - y0);
        chart.draw_series(
            xs.iter()
                .zip(values)
                .filter(|(_, m)| m.is_none())
                .map(|(&x, _)| Cross::new((x, foot), 6, RED.stroke_width(2))),
        )?;
    }
    if series.len() > 1 {
        draw_legend(&mut chart)?;
    }
    Ok(())
}

/// Viridis-like colour of t in [0, 1].
fn colormap(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Heat map of `values[i][j]` (axis 0 index i along x, axis 1 index j along y) with a
/// colour bar; `None` cells (failed points) are grey with a cross.
pub fn heat_map(
    path: &Path,
    title: &str,
    axes: [&Axis; 2],
    metric: &str,
    values: &[Vec<Option<f64>>],
) -> Result<()> {
    crate::plot::ensure_font()?;
    let (n0, n1) = (axes[0].values.len(), axes[1].values.len());
    if values.len() != n0 || values.iter().any(|c| c.len() != n1) {
        return Err(anyhow!("heat map: grid shape does not match the axes"));
    }
    let finite = values.iter().flatten().flatten().copied();
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo + 1e-12))
    } else {
        (0.0, 1.0)
    };
    let root = BitMapBackend::new(path, (1200, 950)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 26))?;
    let (main, bar) = root.split_horizontally(1040);
    let labels = |a: &Axis| {
        let l = a.values.clone();
        move |x: &f64| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < l.len() {
                l[i as usize].clone()
            } else {
                String::new()
            }
        }
    };
    let (fx, fy) = (labels(axes[0]), labels(axes[1]));
    let mut chart = ChartBuilder::on(&main)
        .caption(metric, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5..n0 as f64 - 0.5, -0.5..n1 as f64 - 0.5)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(n0.clamp(2, 25))
        .y_labels(n1.clamp(2, 25))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(axes[0].key.as_str())
        .y_desc(axes[1].key.as_str())
        .draw()?;
    let show_text = n0 <= 16 && n1 <= 16;
    for (i, col) in values.iter().enumerate() {
        for (j, v) in col.iter().enumerate() {
            let (x, y) = (i as f64, j as f64);
            let cell = [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)];
            match v {
                Some(v) => {
                    let t = (v - lo) / (hi - lo);
                    chart.draw_series([Rectangle::new(cell, colormap(t).filled())])?;
                    if show_text {
                        let ink = if t > 0.6 { BLACK } else { WHITE };
                        chart.draw_series([Text::new(
                            format!("{v:.3}"),
                            (x - 0.3, y + 0.1),
                            ("sans-serif", 14).into_font().color(&ink),
                        )])?;
                    }
                }
                None => {
                    chart.draw_series([Rectangle::new(cell, RGBColor(200, 200, 200).filled())])?;
                    chart.draw_series([Cross::new((x, y), 8, RED.stroke_width(2))])?;
                }
            }
        }
    }
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(60)
        .margin_bottom(65)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .draw()?;
    let steps = 100;
    scale.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            colormap(k as f64 / (steps - 1) as f64).filled(),
        )
    }))?;
    root.present()?;
    Ok(())
}
