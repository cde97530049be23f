//! The front's pictures: a scatter matrix of the objectives and a parallel-coordinates plot
//! of the explored parameters and the objectives, each as PNG and SVG.

use plotters::coord::Shift;
use plotters::prelude::*;
use walkspec_explore::{Exploration, FIGURES, Stage};
use walkspec_plot::{PALETTE, register_font};

use crate::output::OutFile;

type DrawResult = Result<(), String>;

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// Draws `draw` into an in-memory PNG and an SVG named `stem.png`, `stem.svg`.
fn png_and_svg(
    stem: &str,
    size: (u32, u32),
    draw: &dyn Fn(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
    draw_svg: &dyn Fn(&DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult,
) -> Result<Vec<OutFile>, String> {
    register_font()?;
    let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        draw(&root)?;
        root.present().map_err(err)?;
    }
    let mut png = Vec::new();
    {
        let mut enc = png_encoder(&mut png, size)?;
        enc.write_image_data(&rgb).map_err(err)?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_svg(&root)?;
        root.present().map_err(err)?;
    }
    Ok(vec![
        OutFile {
            name: format!("{stem}.png"),
            bytes: png,
        },
        OutFile {
            name: format!("{stem}.svg"),
            bytes: svg.into_bytes(),
        },
    ])
}

fn png_encoder(out: &mut Vec<u8>, size: (u32, u32)) -> Result<png::Writer<&mut Vec<u8>>, String> {
    let mut e = png::Encoder::new(out, size.0, size.1);
    e.set_color(png::ColorType::Rgb);
    e.set_depth(png::BitDepth::Eight);
    e.set_compression(png::Compression::Best);
    e.write_header().map_err(err)
}

/// `(screened feasible estimates, simulated front)` of one figure pair, for the scatter.
struct Points {
    screened: Vec<Vec<f64>>,
    front: Vec<Vec<f64>>,
}

fn points(ex: &Exploration) -> Points {
    let figs: Vec<usize> = ex.objectives.iter().map(|o| o.figure).collect();
    let pick = |r: &walkspec_explore::Record| figs.iter().map(|&f| r.outcome.figures[f]).collect();
    Points {
        screened: ex
            .records
            .iter()
            .filter(|r| {
                r.stage != Stage::Simulated && r.outcome.failure.is_none() && r.violation <= 0.0
            })
            .map(pick)
            .collect(),
        front: ex.front.iter().map(|&i| pick(&ex.records[i])).collect(),
    }
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.05 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

fn scatter<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, ex: &Exploration) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let p = points(ex);
    let k = ex.objectives.len();
    let (title, body) = root.split_vertically(40);
    title
        .titled(
            "explore: the front's objectives (grey: screened estimates; colour: simulated front)",
            ("sans-serif", 20),
        )
        .map_err(err)?;
    let cells = body.split_evenly((k, k));
    for (n, cell) in cells.iter().enumerate() {
        let (row, col) = (n / k, n % k);
        let name = |i: usize| FIGURES[ex.objectives[i].figure];
        if row == col {
            cell.draw(&Text::new(
                name(row).to_string(),
                (20, 20),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(err)?;
            continue;
        }
        let all = p.screened.iter().chain(&p.front);
        let xr = range(all.clone().map(|v| v[col]));
        let yr = range(all.map(|v| v[row]));
        let mut chart = ChartBuilder::on(cell)
            .margin(6)
            .x_label_area_size(28)
            .y_label_area_size(44)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_labels(4)
            .y_labels(4)
            .max_light_lines(0)
            .x_desc(name(col))
            .y_desc(name(row))
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(
                p.screened
                    .iter()
                    .map(|v| Circle::new((v[col], v[row]), 2, RGBColor(190, 190, 190).filled())),
            )
            .map_err(err)?;
        chart
            .draw_series(
                p.front
                    .iter()
                    .map(|v| Circle::new((v[col], v[row]), 4, PALETTE[0].filled())),
            )
            .map_err(err)?;
    }
    Ok(())
}

fn parallel<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, ex: &Exploration) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let mut axes: Vec<(String, Vec<f64>)> = Vec::new();
    for (j, name) in ex.names.iter().enumerate() {
        axes.push((
            name.clone(),
            ex.front.iter().map(|&i| ex.records[i].values[j]).collect(),
        ));
    }
    for o in &ex.objectives {
        axes.push((
            o.name().to_string(),
            ex.front
                .iter()
                .map(|&i| ex.records[i].outcome.figures[o.figure])
                .collect(),
        ));
    }
    let n = axes.len();
    let ranges: Vec<(f64, f64)> = axes.iter().map(|(_, v)| range(v.iter().copied())).collect();
    let mut chart = ChartBuilder::on(root)
        .caption(
            "explore: the front in parallel coordinates (each axis from its min to its max)",
            ("sans-serif", 20),
        )
        .margin(20)
        .x_label_area_size(50)
        .build_cartesian_2d(-0.3..(n as f64 - 0.4), -0.16..1.08)
        .map_err(err)?;
    for (a, ((name, _), r)) in axes.iter().zip(&ranges).enumerate() {
        let x = a as f64;
        chart
            .draw_series(LineSeries::new([(x, 0.0), (x, 1.0)], BLACK.stroke_width(1)))
            .map_err(err)?;
        for (y, text) in [
            (1.04, crate::tables::sig(r.1)),
            (-0.03, crate::tables::sig(r.0)),
        ] {
            chart
                .draw_series([Text::new(text, (x - 0.1, y), ("sans-serif", 12))])
                .map_err(err)?;
        }
        chart
            .draw_series([Text::new(
                name.clone(),
                (x - 0.25, -0.08),
                ("sans-serif", 13),
            )])
            .map_err(err)?;
    }
    for row in 0..ex.front.len() {
        let colour = PALETTE[row % PALETTE.len()];
        let line: Vec<(f64, f64)> = axes
            .iter()
            .zip(&ranges)
            .enumerate()
            .map(|(a, ((_, v), r))| (a as f64, (v[row] - r.0) / (r.1 - r.0)))
            .collect();
        chart
            .draw_series(LineSeries::new(line, colour.stroke_width(2)))
            .map_err(err)?;
    }
    Ok(())
}

/// `front_objectives.{png,svg}` (scatter matrix) and `front_parallel.{png,svg}`.
pub(crate) fn front_pictures(ex: &Exploration) -> Result<Vec<OutFile>, String> {
    let k = ex.objectives.len().max(1) as u32;
    let cell = if k <= 2 { 360 } else { 260 };
    let mut out = png_and_svg(
        "front_objectives",
        (cell * k, cell * k + 40),
        &|r| scatter(r, ex),
        &|r| scatter(r, ex),
    )?;
    let width = 140 * (ex.names.len() + ex.objectives.len()).max(2) as u32;
    out.extend(png_and_svg(
        "front_parallel",
        (width.max(700), 480),
        &|r| parallel(r, ex),
        &|r| parallel(r, ex),
    )?);
    Ok(out)
}
