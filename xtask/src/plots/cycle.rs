//! The default walk's time series over one steady cycle: the six joint torques, and the
//! planned ZMP in its support interval beside the simulated centre of pressure.

use std::path::Path;

use anyhow::Context;
use plotters::coord::Shift;
use plotters::prelude::*;
use walkspec_model::NJ;

use super::{PALETTE, draw_err, register_font};
use crate::rows::JOINTS;

/// Size of the time-series figures [px].
const SERIES_SIZE: (u32, u32) = (1200, 800);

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
