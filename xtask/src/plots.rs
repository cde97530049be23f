//! The figures' charts: the paper's 2x3 bar-chart layout, the dense sweeps as curves, joint
//! torques over a cycle and the ZMP in its support interval, as PNG and SVG.
//!
//! Text uses the bundled DejaVu Sans (`assets/DejaVuSans.ttf`), registered once as plotters'
//! `sans-serif` font, so no system font is needed.

use std::path::Path;
use std::sync::OnceLock;
use walkspec_model::NJ;

use anyhow::{Context, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::rows::{self, JOINTS, QUANTITIES, Row, UNITS};

/// The bundled font.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the bundled font as `sans-serif` (once per process).
pub(crate) fn register_font() -> anyhow::Result<()> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the bundled DejaVu Sans font is invalid".to_string())
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

/// Colours of the groups (series x hip mode), cycled.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Size of the 2x3 figures [px].
const GRID_SIZE: (u32, u32) = (1500, 900);
/// Size of the time-series figures [px].
const SERIES_SIZE: (u32, u32) = (1200, 800);

fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Draws the closure `$draw` (taking `&DrawingArea<_, Shift>`) into `<stem>.png` and
/// `<stem>.svg` (the closure is expanded once per backend).
macro_rules! png_and_svg {
    ($stem:expr, $size:expr, $draw:expr) => {{
        register_font()?;
        let png = $stem.with_extension("png");
        {
            let root = BitMapBackend::new(&png, $size).into_drawing_area();
            ($draw)(&root).with_context(|| format!("drawing {}", png.display()))?;
            root.present().map_err(draw_err)?;
        }
        let svg = $stem.with_extension("svg");
        {
            let root = SVGBackend::new(&svg, $size).into_drawing_area();
            ($draw)(&root).with_context(|| format!("drawing {}", svg.display()))?;
            root.present().map_err(draw_err)?;
        }
        Ok(())
    }};
}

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

/// Axis text for the swept parameters of `rows`: their names and unit.
pub(crate) fn swept_axis(rows: &[Row]) -> String {
    let all: Vec<&Row> = rows.iter().collect();
    let mut names = rows::varying_names(&all);
    if names.is_empty() {
        names = rows
            .first()
            .map(|r| r.swept.iter().map(|(n, _)| n.clone()).collect())
            .unwrap_or_default();
    }
    let unit = if names.iter().all(|n| n.starts_with('q')) {
        "rad"
    } else if names
        .iter()
        .all(|n| n.starts_with('H') || n.starts_with('L'))
    {
        "m"
    } else {
        "m or rad"
    };
    format!("{} [{unit}]", names.join(", "))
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

/// One steady cycle of the default walk, for the time-series plots.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Cycle {
    /// [s] Start of the cycle (times are drawn relative to it).
    pub(crate) start: f64,
    /// [s] Simulation sample times inside the cycle.
    pub(crate) t: Vec<f64>,
    /// [N m] Simulated joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
    pub(crate) tau: Vec<[f64; NJ]>,
    /// [m] Simulated centre of pressure x (None: no contact).
    pub(crate) cop: Vec<Option<f64>>,
    /// [s] Pattern sample times inside the cycle.
    pub(crate) t_plan: Vec<f64>,
    /// [m] Planned ZMP x.
    pub(crate) zmp: Vec<f64>,
    /// [m] Support interval `(min, max)` of the plan.
    pub(crate) support: Vec<(f64, f64)>,
}

/// Joint torques of the six joints over the cycle: hip, knee, ankle panels, right and left.
pub(crate) fn torque_series(stem: &Path, cycle: &Cycle) -> anyhow::Result<()> {
    png_and_svg!(
        stem,
        SERIES_SIZE,
        |root: &DrawingArea<_, Shift>| -> anyhow::Result<()> {
            root.fill(&WHITE).map_err(draw_err)?;
            let (top, body) = root.split_vertically(50);
            top.titled(
                "Default walk: simulated joint torques over one steady cycle (2 T_c)",
                ("sans-serif", 22),
            )
            .map_err(draw_err)?;
            let tmax = cycle.t.last().map_or(1.0, |t| t - cycle.start).max(1e-3);
            for (j, panel) in body.split_evenly((3, 1)).iter().enumerate() {
                let vals = cycle.tau.iter().flat_map(|r| [r[j], r[j + 3]]);
                let (lo, hi) = vals.fold((0.0_f64, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
                let span = (hi - lo).max(1.0);
                let mut chart = ChartBuilder::on(panel)
                    .caption(
                        format!("({}) {}", (b'a' + j as u8) as char, JOINTS[j]),
                        ("sans-serif", 18),
                    )
                    .margin(6)
                    .x_label_area_size(35)
                    .y_label_area_size(60)
                    .build_cartesian_2d(0.0..tmax, lo - 0.05 * span..hi + 0.05 * span)
                    .map_err(draw_err)?;
                chart
                    .configure_mesh()
                    .max_light_lines(1)
                    .x_desc("time in cycle [s]")
                    .y_desc("torque [N m]")
                    .label_style(("sans-serif", 12))
                    .axis_desc_style(("sans-serif", 14))
                    .draw()
                    .map_err(draw_err)?;
                for (side, offset, colour) in [("right", 0, PALETTE[0]), ("left", 3, PALETTE[3])] {
                    chart
                        .draw_series(LineSeries::new(
                            cycle
                                .t
                                .iter()
                                .zip(&cycle.tau)
                                .map(|(t, r)| (t - cycle.start, r[j + offset])),
                            colour.stroke_width(2),
                        ))
                        .map_err(draw_err)?
                        .label(format!("{} {side}", JOINTS[j]))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .draw()
                    .map_err(draw_err)?;
            }
            Ok(())
        }
    )
}

/// The planned ZMP and the simulated centre of pressure inside the support interval.
pub(crate) fn zmp_series(stem: &Path, cycle: &Cycle) -> anyhow::Result<()> {
    png_and_svg!(
        stem,
        SERIES_SIZE,
        |root: &DrawingArea<_, Shift>| -> anyhow::Result<()> {
            root.fill(&WHITE).map_err(draw_err)?;
            let xs = cycle
                .support
                .iter()
                .flat_map(|&(a, b)| [a, b])
                .chain(cycle.zmp.iter().copied())
                .chain(cycle.cop.iter().flatten().copied())
                .filter(|v| v.is_finite());
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            let (lo, hi) = if lo < hi { (lo, hi) } else { (0.0, 1.0) };
            let span = hi - lo;
            let tmax = cycle
                .t_plan
                .last()
                .map_or(1.0, |t| t - cycle.start)
                .max(1e-3);
            let mut chart = ChartBuilder::on(root)
                .caption(
                    "Default walk: ZMP inside the support interval over one steady cycle",
                    ("sans-serif", 22),
                )
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..tmax, lo - 0.05 * span..hi + 0.05 * span)
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .max_light_lines(1)
                .x_desc("time in cycle [s]")
                .y_desc("x [m]")
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 16))
                .draw()
                .map_err(draw_err)?;
            // The band as one quadrilateral per sample interval (it jumps at phase switches).
            let band = RGBColor(160, 200, 240).mix(0.6);
            chart
                .draw_series(
                    cycle
                        .t_plan
                        .windows(2)
                        .zip(cycle.support.windows(2))
                        .map(|(t, s)| {
                            let (t0, t1) = (t[0] - cycle.start, t[1] - cycle.start);
                            Polygon::new(
                                vec![(t0, s[0].0), (t1, s[0].0), (t1, s[0].1), (t0, s[0].1)],
                                band.filled(),
                            )
                        }),
                )
                .map_err(draw_err)?
                .label("support interval (plan)")
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], band.filled()));
            chart
                .draw_series(LineSeries::new(
                    cycle
                        .t_plan
                        .iter()
                        .zip(&cycle.zmp)
                        .map(|(t, z)| (t - cycle.start, *z)),
                    BLACK.stroke_width(2),
                ))
                .map_err(draw_err)?
                .label("ZMP (plan)")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2))
                });
            let red = PALETTE[3];
            let cop: Vec<(f64, f64)> = cycle
                .t
                .iter()
                .zip(&cycle.cop)
                .filter_map(|(t, c)| c.map(|c| (t - cycle.start, c)))
                .collect();
            chart
                .draw_series(LineSeries::new(cop, red.stroke_width(1)))
                .map_err(draw_err)?
                .label("centre of pressure (simulation)")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], red.stroke_width(1))
                });
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(draw_err)?;
            Ok(())
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rows::Measured;

    fn row(series: &str, value: f64, ok: bool) -> Row {
        Row {
            series: series.into(),
            hip: "fixed".into(),
            point: 0,
            swept: vec![("H_ao".into(), value)],
            params: [value, 0.78, 0.74, 0.35, 0.35],
            outcome: if ok {
                Ok(Measured {
                    x_sd: 0.1,
                    x_ed: 0.1,
                    margin: 0.02,
                    peaks: [[100.0, 200.0, 50.0], [4.0, 5.0, 3.0], [300.0, 250.0, 100.0]],
                    detail: None,
                })
            } else {
                Err("unreachable".into())
            },
        }
    }

    /// Degenerate inputs (one point, every point failed, an empty cycle) still draw.
    #[test]
    fn degenerate_inputs_draw_without_panicking() {
        let dir = std::env::temp_dir().join(format!("xtask-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let one = [row("a", 0.15, true)];
        bar_grid(&dir.join("one"), "one", &one).unwrap();
        curve_grid(&dir.join("one_dense"), "one", &one).unwrap();
        let failed = [row("a", 0.1, false), row("b", 0.2, false)];
        bar_grid(&dir.join("failed"), "failed", &failed).unwrap();
        curve_grid(&dir.join("failed_dense"), "failed", &failed).unwrap();
        let empty = Cycle {
            start: 0.0,
            t: vec![],
            tau: vec![],
            cop: vec![],
            t_plan: vec![],
            zmp: vec![],
            support: vec![],
        };
        torque_series(&dir.join("torques"), &empty).unwrap();
        zmp_series(&dir.join("zmp"), &empty).unwrap();
        for stem in [
            "one",
            "one_dense",
            "failed",
            "failed_dense",
            "torques",
            "zmp",
        ] {
            let png = std::fs::read(dir.join(format!("{stem}.png"))).unwrap();
            assert!(png.starts_with(b"\x89PNG"), "{stem}");
        }
        assert_eq!(swept_axis(&one), "H_ao [m]");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
