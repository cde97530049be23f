//! The sweeps' figures: the paper's 2x3 layout of peak torque, speed and power per joint,
//! as bars (one slot per point, grouped by series and hip mode) or, for the dense sweeps,
//! as curves, with a shared legend.

use std::path::Path;

use anyhow::Context;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{PALETTE, draw_err, register_font};
use crate::rows::{self, JOINTS, QUANTITIES, Row, UNITS};

/// Size of the 2x3 figures [px].
const GRID_SIZE: (u32, u32) = (1500, 900);

/// The groups of rows in order of first appearance: (group label, rows).
pub(crate) fn groups(rows: &[Row]) -> Vec<(String, Vec<&Row>)> {
    let mut out: Vec<(String, Vec<&Row>)> = Vec::new();
    for row in rows {
        let g = row.group();
        match out.iter_mut().find(|(label, _)| *label == g) {
            Some((_, members)) => members.push(row),
            None => out.push((g, vec![row])),
        }
    }
    out
}

/// The unit of a swept name: [rad] for the slopes (`q_b`, `q_f`, the terrain's `slope`), [m]
/// for the heights and lengths (`H_*`, `L_*`, the terrain's `rise`), None otherwise.
fn unit_of(name: &str) -> Option<&'static str> {
    if name.starts_with('q') || name == "slope" {
        Some("rad")
    } else if name.starts_with('H') || name.starts_with('L') || name == "rise" || name == "drop" {
        Some("m")
    } else {
        None
    }
}

/// Axis text for the swept parameters of `rows`: their names and unit ("q_b, q_f [rad]"), or
/// each name with its own when they differ ("rise [m] / slope [rad]").
pub(crate) fn swept_axis(rows: &[Row]) -> String {
    let all: Vec<&Row> = rows.iter().collect();
    let mut names = rows::varying_names(&all);
    if names.is_empty() {
        names = rows
            .first()
            .map(|r| r.swept.iter().map(|(n, _)| n.clone()).collect())
            .unwrap_or_default();
    }
    let units: Vec<Option<&str>> = names.iter().map(|n| unit_of(n)).collect();
    match units.first() {
        Some(Some(u)) if units.iter().all(|x| x == &Some(*u)) => {
            format!("{} [{u}]", names.join(", "))
        }
        _ if units.iter().all(Option::is_some) && !names.is_empty() => names
            .iter()
            .zip(&units)
            .map(|(n, u)| format!("{n} [{}]", u.unwrap_or("?")))
            .collect::<Vec<_>>()
            .join(" / "),
        _ => format!("{} [m or rad]", names.join(", ")),
    }
}

/// Upper end of a value axis: 10 % above the largest finite value (1 if there is none).
fn axis_top(values: impl Iterator<Item = f64>) -> f64 {
    let max = values.filter(|v| v.is_finite()).fold(0.0_f64, f64::max);
    if max > 0.0 { max * 1.1 } else { 1.0 }
}

/// Panel title "(a) hip" ... "(f) ankle" of panel `k` (0..6, torques first).
fn panel_title(k: usize) -> String {
    let letter = (b'a' + k as u8) as char;
    format!("({letter}) {}", JOINTS[k % 3])
}

/// The paper's layout as bars: panels (a)-(c) peak torques of hip, knee, ankle, (d)-(f) peak
/// speeds; one bar per sweep point, grouped and coloured by series and hip mode.
pub(crate) fn bar_grid(stem: &Path, title: &str, rows: &[Row]) -> anyhow::Result<()> {
    let groups = groups(rows);
    // Slot of each bar: groups side by side with one empty slot between them.
    let mut slots: Vec<(usize, usize, String)> = Vec::new(); // (slot, group, label)
    let mut next = 0usize;
    for (g, (_, members)) in groups.iter().enumerate() {
        let varying = rows::varying_names(members);
        for row in members {
            slots.push((next, g, rows::point_label(row, &varying)));
            next += 1;
        }
        next += 1;
    }
    let n_slots = next.saturating_sub(1).max(1);
    let xaxis = swept_axis(rows);
    png_and_svg!(
        stem,
        GRID_SIZE,
        |root: &DrawingArea<_, Shift>| -> anyhow::Result<()> {
            root.fill(&WHITE).map_err(draw_err)?;
            let (top, body) = root.split_vertically(60);
            top.titled(title, ("sans-serif", 26)).map_err(draw_err)?;
            let (body, legend) = body.split_vertically(GRID_SIZE.1 - 60 - 40);
            let panels = body.split_evenly((2, 3));
            for (k, panel) in panels.iter().enumerate() {
                let quantity = k / 3;
                let joint = k % 3;
                let values: Vec<f64> = groups
                    .iter()
                    .flat_map(|(_, m)| m.iter().map(|r| r.peak(quantity, joint)))
                    .collect();
                let ymax = axis_top(values.iter().copied());
                let mut chart = ChartBuilder::on(panel)
                    .caption(panel_title(k), ("sans-serif", 20))
                    .margin(8)
                    .x_label_area_size(if slots.len() > 10 { 70 } else { 55 })
                    .y_label_area_size(60)
                    .build_cartesian_2d(
                        (0..(n_slots as i32 - 1).max(1)).into_segmented(),
                        0.0..ymax,
                    )
                    .map_err(draw_err)?;
                let label_of = |v: &SegmentValue<i32>| -> String {
                    match v {
                        SegmentValue::CenterOf(i) => slots
                            .iter()
                            .find(|(s, _, _)| *s as i32 == *i)
                            .map(|(_, _, l)| l.clone())
                            .unwrap_or_default(),
                        _ => String::new(),
                    }
                };
                let rotate = slots.len() > 10;
                let xfont = if rotate {
                    ("sans-serif", 11)
                        .into_font()
                        .transform(FontTransform::Rotate270)
                } else {
                    ("sans-serif", 12).into_font()
                };
                chart
                    .configure_mesh()
                    .max_light_lines(1)
                    .disable_x_mesh()
                    .x_labels(n_slots + 1)
                    .x_label_formatter(&label_of)
                    .x_desc(xaxis.as_str())
                    .y_desc(format!(
                        "peak {} [{}]",
                        QUANTITIES[quantity], UNITS[quantity]
                    ))
                    .label_style(("sans-serif", 12))
                    .x_label_style(xfont)
                    .axis_desc_style(("sans-serif", 14))
                    .draw()
                    .map_err(draw_err)?;
                let mut i = 0;
                for (g, (_, members)) in groups.iter().enumerate() {
                    let colour = PALETTE[g % PALETTE.len()];
                    let bars: Vec<(i32, f64)> = members
                        .iter()
                        .map(|r| {
                            let slot = slots[i].0 as i32;
                            i += 1;
                            (slot, r.peak(quantity, joint))
                        })
                        .filter(|(_, v)| v.is_finite())
                        .collect();
                    chart
                        .draw_series(bars.into_iter().map(|(slot, v)| {
                            let mut bar = Rectangle::new(
                                [
                                    (SegmentValue::Exact(slot), 0.0),
                                    (SegmentValue::Exact(slot + 1), v),
                                ],
                                colour.filled(),
                            );
                            bar.set_margin(0, 0, 2, 2);
                            bar
                        }))
                        .map_err(draw_err)?;
                }
            }
            draw_legend(
                &legend,
                &groups.iter().map(|(l, _)| l.clone()).collect::<Vec<_>>(),
            )?;
            Ok(())
        }
    )
}

/// A one-line legend of coloured boxes.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &[String],
) -> anyhow::Result<()> {
    let (w, _) = area.dim_in_pixel();
    let step = (w as i32 - 40) / labels.len().max(1) as i32;
    for (g, label) in labels.iter().enumerate() {
        let x = 20 + g as i32 * step;
        let colour = PALETTE[g % PALETTE.len()];
        area.draw(&Rectangle::new([(x, 12), (x + 16, 28)], colour.filled()))
            .map_err(draw_err)?;
        area.draw(&Text::new(
            label.clone(),
            (x + 22, 12),
            ("sans-serif", 14).into_font(),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// The swept value a dense row is drawn at: its first swept parameter that varies in its
/// group (or the first swept parameter).
fn curve_x(row: &Row, varying: &[String]) -> f64 {
    row.swept
        .iter()
        .find(|(n, _)| varying.contains(n))
        .or(row.swept.first())
        .map_or(f64::NAN, |(_, v)| *v)
}

/// The dense sweeps as curves of the swept parameter, same 2x3 layout.
pub(crate) fn curve_grid(stem: &Path, title: &str, rows: &[Row]) -> anyhow::Result<()> {
    let groups = groups(rows);
    let curves: Vec<(String, Vec<&Row>, Vec<f64>)> = groups
        .iter()
        .map(|(label, members)| {
            let varying = rows::varying_names(members);
            let xs = members.iter().map(|r| curve_x(r, &varying)).collect();
            (label.clone(), members.clone(), xs)
        })
        .collect();
    let finite = |v: &&f64| v.is_finite();
    let xmin = curves
        .iter()
        .flat_map(|c| c.2.iter())
        .filter(finite)
        .fold(f64::INFINITY, |a, &b| a.min(b));
    let xmax = curves
        .iter()
        .flat_map(|c| c.2.iter())
        .filter(finite)
        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let (xmin, xmax) = if xmin < xmax {
        (xmin, xmax)
    } else {
        (xmin - 0.5, xmin + 0.5)
    };
    let xmin = if xmin.is_finite() { xmin } else { 0.0 };
    let xmax = if xmax.is_finite() { xmax } else { 1.0 };
    let pad = 0.03 * (xmax - xmin);
    let xaxis = swept_axis(rows);
    png_and_svg!(
        stem,
        GRID_SIZE,
        |root: &DrawingArea<_, Shift>| -> anyhow::Result<()> {
            root.fill(&WHITE).map_err(draw_err)?;
            let (top, body) = root.split_vertically(60);
            top.titled(title, ("sans-serif", 26)).map_err(draw_err)?;
            let (body, legend) = body.split_vertically(GRID_SIZE.1 - 60 - 40);
            for (k, panel) in body.split_evenly((2, 3)).iter().enumerate() {
                let (quantity, joint) = (k / 3, k % 3);
                let ymax = axis_top(rows.iter().map(|r| r.peak(quantity, joint)));
                let mut chart = ChartBuilder::on(panel)
                    .caption(panel_title(k), ("sans-serif", 20))
                    .margin(8)
                    .x_label_area_size(45)
                    .y_label_area_size(60)
                    .build_cartesian_2d(xmin - pad..xmax + pad, 0.0..ymax)
                    .map_err(draw_err)?;
                chart
                    .configure_mesh()
                    .max_light_lines(1)
                    .x_desc(xaxis.as_str())
                    .y_desc(format!(
                        "peak {} [{}]",
                        QUANTITIES[quantity], UNITS[quantity]
                    ))
                    .label_style(("sans-serif", 12))
                    .axis_desc_style(("sans-serif", 14))
                    .draw()
                    .map_err(draw_err)?;
                for (g, (_, members, xs)) in curves.iter().enumerate() {
                    let colour = PALETTE[g % PALETTE.len()];
                    let pts: Vec<(f64, f64)> = members
                        .iter()
                        .zip(xs)
                        .map(|(r, &x)| (x, r.peak(quantity, joint)))
                        .collect();
                    // Break the curve at failed points.
                    for run in pts.split(|(x, y)| !(x.is_finite() && y.is_finite())) {
                        chart
                            .draw_series(LineSeries::new(
                                run.iter().copied(),
                                colour.stroke_width(2),
                            ))
                            .map_err(draw_err)?;
                        chart
                            .draw_series(run.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                            .map_err(draw_err)?;
                    }
                }
            }
            draw_legend(
                &legend,
                &curves.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
            )?;
            Ok(())
        }
    )
}
