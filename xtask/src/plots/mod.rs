//! The figures' charts: the paper's 2x3 bar-chart layout, the dense sweeps as curves, joint
//! torques over a cycle and the ZMP in its support interval, as PNG and SVG.
//!
//! Text uses the DejaVu Sans bundled in walkspec-plot, registered once as plotters'
//! `sans-serif` font, so no system font is needed.
//!
//! Here: the font, the palette and drawing one chart into PNG and SVG (`png_and_svg!`);
//! the sweeps' 2x3 grids are `grids`, the default walk's cycle series are `cycle`.

use anyhow::anyhow;

/// Registers the bundled font (walkspec-plot) as `sans-serif` (once per process).
pub(crate) fn register_font() -> anyhow::Result<()> {
    walkspec_plot::register_font().map_err(|e| anyhow!(e))
}

/// Colours of the groups (series x hip mode), cycled.
pub(crate) use walkspec_plot::PALETTE;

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

mod cycle;
mod grids;

pub(crate) use cycle::{Cycle, torque_series, zmp_series};
pub(crate) use grids::{bar_grid, curve_grid, groups};

#[cfg(test)]
mod tests {
    use super::grids::swept_axis;
    use super::*;
    use crate::rows::{Measured, Row};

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

    #[test]
    fn swept_axis_names_each_unit() {
        let with = |swept: &[(&str, f64)]| {
            let mut r = row("a", 0.15, true);
            r.swept = swept.iter().map(|(n, v)| (n.to_string(), *v)).collect();
            r
        };
        let slopes = [
            with(&[("q_b", 0.1), ("q_f", 0.1)]),
            with(&[("q_b", 0.2), ("q_f", 0.3)]),
        ];
        assert_eq!(swept_axis(&slopes), "q_b, q_f [rad]");
        let hips = [
            with(&[("H_hmax", 0.7), ("H_hmin", 0.66)]),
            with(&[("H_hmax", 0.8), ("H_hmin", 0.76)]),
        ];
        assert_eq!(swept_axis(&hips), "H_hmax, H_hmin [m]");
        let terrain = [
            with(&[("rise", 0.0)]),
            with(&[("rise", 0.15)]),
            with(&[("slope", 0.0)]),
            with(&[("slope", 0.1)]),
        ];
        assert_eq!(swept_axis(&terrain), "rise [m] / slope [rad]");
        let other = [with(&[("D_s", 0.4)]), with(&[("D_s", 0.5)])];
        assert_eq!(swept_axis(&other), "D_s [m or rad]");
    }
}
