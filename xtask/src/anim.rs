//! The default walk as a moving stick figure (the paper's Fig. 6 made to move): an animated
//! GIF of frames drawn with plotters from the simulated coordinates, with the ground
//! reaction forces as arrows at the contact points. One palette (NeuQuant, trained on a few
//! frames) serves every frame, each pixel mapped through a 15-bit colour table: a tenth of
//! the time of quantising every frame on its own, as plotters' GIF backend does.

use std::path::Path;
use walkspec_model::NQ;

use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::prelude::*;
use walkspec_model::{Biped, link_poses};

use crate::plots::{PALETTE, register_font};

/// Frames per second of the animation.
pub(crate) const FPS: f64 = 25.0;
/// Size of the animation [px].
const SIZE: (u32, u32) = (480, 320);
/// [m/N] Arrow length per newton of ground reaction force (1 m per 1000 N).
pub(crate) const FORCE_SCALE: f64 = 1.0e-3;

/// The simulated walk the animation draws.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Motion {
    /// [s] Sample times (increasing).
    pub(crate) t: Vec<f64>,
    /// Generalized coordinates per sample.
    pub(crate) q: Vec<[f64; NQ]>,
    /// [N] Contact forces `[fx, fz]` on `[heel_R, toe_R, heel_L, toe_L]` per sample.
    pub(crate) force: Vec<[[f64; 2]; 4]>,
}

/// World points of the stick figure at `q`: trunk top, hip, knees, ankles, heels, toes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stick {
    /// [m] Top of the trunk.
    pub(crate) head: [f64; 2],
    /// [m] Hip point.
    pub(crate) hip: [f64; 2],
    /// [m] Knee, ankle, heel, toe of the right (index 0) and left (1) leg.
    pub(crate) legs: [[[f64; 2]; 4]; 2],
}

/// `origin + R(pitch) p` with the project's rotation convention.
fn place(origin: [f64; 2], pitch: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = pitch.sin_cos();
    [
        origin[0] + c * p[0] + s * p[1],
        origin[1] - s * p[0] + c * p[1],
    ]
}

/// The stick figure of `robot` at `q` (from `walkspec_model::link_poses`).
pub(crate) fn stick(robot: &Biped, q: &[f64; NQ]) -> Stick {
    let links = link_poses(robot, q);
    let trunk = links[0];
    let head = place(trunk.origin, trunk.pitch, [0.0, robot.trunk.length]);
    let f = &robot.foot;
    let leg = |base: usize| {
        let shin = links[base + 1];
        let foot = links[base + 2];
        [
            shin.origin,
            foot.origin,
            place(foot.origin, foot.pitch, [-f.heel_length, -f.ankle_height]),
            place(foot.origin, foot.pitch, [f.toe_length, -f.ankle_height]),
        ]
    };
    Stick {
        head,
        hip: trunk.origin,
        legs: [leg(1), leg(4)],
    }
}

/// The frame times: every 1/FPS from the first to the last sample.
pub(crate) fn frame_times(t: &[f64]) -> Vec<f64> {
    let (Some(&t0), Some(&t1)) = (t.first(), t.last()) else {
        return Vec::new();
    };
    let n = ((t1 - t0) * FPS).floor() as usize + 1;
    (0..n).map(|k| t0 + k as f64 / FPS).collect()
}

/// Index of the sample nearest to `time` (samples increasing).
fn nearest(t: &[f64], time: f64) -> usize {
    let i = t.partition_point(|&s| s < time);
    if i == 0 {
        0
    } else if i >= t.len() {
        t.len() - 1
    } else if time - t[i - 1] <= t[i] - time {
        i - 1
    } else {
        i
    }
}

/// The fixed view over the whole walk (1:1 scale): x and z ranges [m].
type View = (std::ops::Range<f64>, std::ops::Range<f64>);

fn view_of(sticks: &[Stick]) -> View {
    let xs = sticks.iter().flat_map(|s| {
        [s.head[0], s.hip[0]]
            .into_iter()
            .chain(s.legs.iter().flatten().map(|p| p[0]))
    });
    let (xlo, xhi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let height = 1.75;
    let width = height * f64::from(SIZE.0) / f64::from(SIZE.1 - 30);
    let centre = 0.5 * (xlo + xhi);
    (
        (centre - 0.5 * width)..(centre + 0.5 * width),
        -0.1..(height - 0.1),
    )
}

/// Draws one frame: ground, legs (the left one lighter), trunk, force arrows.
fn draw_frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &View,
    s: &Stick,
    force: &[[f64; 2]; 4],
    time: f64,
) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing a frame failed: {e:?}");
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(root)
        .caption(
            format!("default walk, t = {time:.2} s (GRF: 1 m per 1000 N)"),
            ("sans-serif", 14),
        )
        .margin(4)
        .build_cartesian_2d(view.0.clone(), view.1.clone())
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(view.0.start, 0.0), (view.0.end, 0.0)],
            BLACK.stroke_width(1),
        )))
        .map_err(err)?;
    for (leg, colour) in [(1usize, PALETTE[3].mix(0.6)), (0, PALETTE[0].mix(1.0))] {
        let [knee, ankle, heel, toe] = s.legs[leg];
        let pts = vec![
            (s.hip[0], s.hip[1]),
            (knee[0], knee[1]),
            (ankle[0], ankle[1]),
            (heel[0], heel[1]),
            (toe[0], toe[1]),
            (ankle[0], ankle[1]),
        ];
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts,
                colour.stroke_width(3),
            )))
            .map_err(err)?;
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(s.hip[0], s.hip[1]), (s.head[0], s.head[1])],
            BLACK.stroke_width(4),
        )))
        .map_err(err)?;
    // Ground reaction force arrows at [heel_R, toe_R, heel_L, toe_L].
    let points = [s.legs[0][2], s.legs[0][3], s.legs[1][2], s.legs[1][3]];
    let green = PALETTE[2];
    for (p, f) in points.iter().zip(force) {
        let len = (f[0] * f[0] + f[1] * f[1]).sqrt() * FORCE_SCALE;
        if len < 0.01 {
            continue;
        }
        let tip = (p[0] + f[0] * FORCE_SCALE, p[1] + f[1] * FORCE_SCALE);
        // Arrow head: two short strokes back from the tip.
        let (ux, uz) = (f[0] * FORCE_SCALE / len, f[1] * FORCE_SCALE / len);
        let h = 0.04_f64.min(0.4 * len);
        let left = (tip.0 - h * (ux - 0.5 * uz), tip.1 - h * (uz + 0.5 * ux));
        let right = (tip.0 - h * (ux + 0.5 * uz), tip.1 - h * (uz - 0.5 * ux));
        chart
            .draw_series([
                PathElement::new(vec![(p[0], p[1]), tip], green.stroke_width(2)),
                PathElement::new(vec![left, tip, right], green.stroke_width(2)),
            ])
            .map_err(err)?;
    }
    Ok(())
}

/// A rectangle of pixels: its top-left corner and size [px].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Rect {
    left: usize,
    top: usize,
    width: usize,
    height: usize,
}

impl Rect {
    /// The whole `w` x `h` frame.
    fn whole(w: usize, h: usize) -> Rect {
        Rect {
            left: 0,
            top: 0,
            width: w,
            height: h,
        }
    }
}

/// The smallest rectangle holding every pixel where `next` differs from `prev` (two frames
/// of `bpp` bytes per pixel, rows of `w` pixels); a single pixel at the origin when none
/// does (a frame must still be written for its delay).
fn changed(prev: &[u8], next: &[u8], w: usize, bpp: usize) -> Rect {
    let (mut top, mut bottom, mut left, mut right) = (usize::MAX, 0, usize::MAX, 0);
    let row = w * bpp;
    for (y, (a, b)) in prev
        .chunks_exact(row)
        .zip(next.chunks_exact(row))
        .enumerate()
    {
        // Most rows are unchanged: one slice comparison (memcmp) each.
        if a == b {
            continue;
        }
        let differs = |(p, q): (&u8, &u8)| p != q;
        let first = a.iter().zip(b).position(differs).unwrap_or(0);
        let from_end = a.iter().rev().zip(b.iter().rev()).position(differs);
        let last = row - 1 - from_end.unwrap_or(0);
        top = top.min(y);
        bottom = y;
        left = left.min(first / bpp);
        right = right.max(last / bpp);
    }
    if top == usize::MAX {
        return Rect {
            left: 0,
            top: 0,
            width: 1,
            height: 1,
        };
    }
    Rect {
        left,
        top,
        width: right - left + 1,
        height: bottom - top + 1,
    }
}

/// Writes frames of palette indices to a GIF encoder, each as a rectangle kept over the
/// previous frame (`DisposalMethod::Keep`): the first whole ([`Rect::whole`]), each later one
/// the rectangle of the pixels that changed ([`changed`]). The decoded frames are the full
/// ones, and the encoder (LZW, the animation's largest cost) reads a fraction of the pixels.
struct DeltaFrames {
    /// [px] Frame width.
    w: usize,
    /// The rectangle's indices, row by row (reused).
    part: Vec<u8>,
}

impl DeltaFrames {
    fn new(w: usize, h: usize) -> Self {
        DeltaFrames {
            w,
            part: Vec::with_capacity(w * h),
        }
    }

    /// Writes the rectangle `rect` of the frame `indices` (palette indices, rows of `w`)
    /// shown for `delay` [1/100 s]; `rect` must hold every pixel that differs from the
    /// previous frame (the whole frame for the first).
    fn write<W: std::io::Write>(
        &mut self,
        enc: &mut ::gif::Encoder<W>,
        indices: &[u8],
        rect: Rect,
        delay: u16,
    ) -> Result<(), ::gif::EncodingError> {
        let w = self.w;
        self.part.clear();
        for row in indices.chunks_exact(w).skip(rect.top).take(rect.height) {
            self.part
                .extend_from_slice(&row[rect.left..rect.left + rect.width]);
        }
        let frame = ::gif::Frame {
            left: rect.left as u16,
            top: rect.top as u16,
            width: rect.width as u16,
            height: rect.height as u16,
            delay,
            dispose: ::gif::DisposalMethod::Keep,
            buffer: std::borrow::Cow::Borrowed(&self.part),
            ..Default::default()
        };
        enc.write_frame(&frame)
    }
}

/// Writes the animation to `gif` (25 frames per second) and the frame nearest to `still_at`
/// [s] to `still` (PNG); returns the frame count.
pub(crate) fn write_gif(
    gif: &Path,
    still: &Path,
    still_at: f64,
    robot: &Biped,
    motion: &Motion,
) -> anyhow::Result<usize> {
    register_font()?;
    if motion.t.is_empty()
        || motion.force.len() != motion.t.len()
        || motion.q.len() != motion.t.len()
    {
        return Err(anyhow!("the simulation has no samples to animate"));
    }
    let times = frame_times(&motion.t);
    let sticks: Vec<Stick> = motion.q.iter().map(|q| stick(robot, q)).collect();
    let view = view_of(&sticks);
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    // Every frame is drawn into the same RGB buffer.
    let mut rgb = vec![0u8; 3 * w * h];
    let render = |time: f64, rgb: &mut [u8]| -> anyhow::Result<()> {
        let k = nearest(&motion.t, time);
        let root = BitMapBackend::with_buffer(rgb, SIZE).into_drawing_area();
        draw_frame(&root, &view, &sticks[k], &motion.force[k], time)?;
        root.present()
            .map_err(|e| anyhow!("drawing a frame failed: {e:?}"))
    };
    // The palette from the first, the middle and the last frame (RGBA for NeuQuant).
    let mut sample = Vec::with_capacity(3 * 4 * w * h);
    for &i in &[0, times.len() / 2, times.len() - 1] {
        render(times[i], &mut rgb)?;
        for px in rgb.chunks_exact(3) {
            sample.extend_from_slice(&[px[0], px[1], px[2], 255]);
        }
    }
    let nq = color_quant::NeuQuant::new(10, 256, &sample);
    let palette = nq.color_map_rgb();
    // 15-bit colour -> palette index, filled as colours appear (u16::MAX: not yet).
    let mut table = vec![u16::MAX; 1 << 15];
    let file =
        std::fs::File::create(gif).map_err(|e| anyhow!("cannot create {}: {e}", gif.display()))?;
    let mut enc = ::gif::Encoder::new(
        std::io::BufWriter::new(file),
        SIZE.0 as u16,
        SIZE.1 as u16,
        &palette,
    )
    .map_err(|e| anyhow!("cannot start {}: {e}", gif.display()))?;
    enc.set_repeat(::gif::Repeat::Infinite)
        .map_err(|e| anyhow!("writing {} failed: {e}", gif.display()))?;
    let delay = (100.0 / FPS).round() as u16;
    let mut indices = vec![0u8; w * h];
    let mut frames = DeltaFrames::new(w, h);
    // The previous frame's colours: only the rectangle where they changed is mapped to
    // the palette again (the indices outside it are the previous frame's) and written.
    let mut previous: Option<Vec<u8>> = None;
    for &time in &times {
        render(time, &mut rgb)?;
        let rect = match &previous {
            Some(prev) => changed(prev, &rgb, w, 3),
            None => Rect::whole(w, h),
        };
        for y in rect.top..rect.top + rect.height {
            let (a, b) = (y * w + rect.left, y * w + rect.left + rect.width);
            for (out, px) in indices[a..b]
                .iter_mut()
                .zip(rgb[3 * a..3 * b].chunks_exact(3))
            {
                let key = (usize::from(px[0] >> 3) << 10)
                    | (usize::from(px[1] >> 3) << 5)
                    | usize::from(px[2] >> 3);
                if table[key] == u16::MAX {
                    table[key] = nq.index_of(&[px[0], px[1], px[2], 255]) as u16;
                }
                *out = table[key] as u8;
            }
        }
        frames
            .write(&mut enc, &indices, rect, delay)
            .map_err(|e| anyhow!("writing {} failed: {e}", gif.display()))?;
        match &mut previous {
            Some(prev) => prev.copy_from_slice(&rgb),
            None => previous = Some(rgb.clone()),
        }
    }
    use std::io::Write as _;
    enc.into_inner()
        .and_then(|mut w| w.flush())
        .map_err(|e| anyhow!("writing {} failed: {e}", gif.display()))?;
    let root = BitMapBackend::new(still, SIZE).into_drawing_area();
    let k = nearest(&motion.t, still_at);
    draw_frame(&root, &view, &sticks[k], &motion.force[k], motion.t[k])?;
    root.present()
        .map_err(|e| anyhow!("writing {} failed: {e:?}", still.display()))?;
    Ok(times.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact for sums of a few products of lengths and unit sines (a few ulps of 1 m).
    const TOL: f64 = 1e-12;

    #[test]
    fn standing_stick_matches_the_table_lengths() {
        let robot = Biped::huang1999();
        let q = [0.0, 0.9, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let s = stick(&robot, &q);
        assert!((s.head[1] - 1.5).abs() < TOL);
        let [knee, ankle, heel, toe] = s.legs[0];
        assert!((knee[1] - 0.5).abs() < TOL && (ankle[1] - 0.1).abs() < TOL);
        assert!((heel[0] + 0.10).abs() < TOL && heel[1].abs() < TOL);
        assert!((toe[0] - 0.13).abs() < TOL && toe[1].abs() < TOL);
        // A forward trunk pitch moves its top forward (+z turns toward +x).
        let q = [0.0, 0.9, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(stick(&robot, &q).head[0] > 0.0);
    }

    #[test]
    fn the_changed_rectangle_bounds_every_changed_pixel() {
        let (w, h) = (7, 5);
        let a = vec![3u8; w * h];
        let one = Rect {
            left: 0,
            top: 0,
            width: 1,
            height: 1,
        };
        assert_eq!(changed(&a, &a, w, 1), one);
        let mut b = a.clone();
        b[2 * w + 4] = 9;
        let at = |left, top, width, height| Rect {
            left,
            top,
            width,
            height,
        };
        assert_eq!(changed(&a, &b, w, 1), at(4, 2, 1, 1));
        b[w + 6] = 1;
        b[4 * w + 1] = 0;
        assert_eq!(changed(&a, &b, w, 1), at(1, 1, 6, 4));
        // Three bytes a pixel: a change in any byte of pixel 4 of row 2.
        let rgb = vec![7u8; 3 * w * h];
        let mut rgb2 = rgb.clone();
        rgb2[3 * (2 * w + 4) + 2] = 0;
        assert_eq!(changed(&rgb, &rgb2, w, 3), at(4, 2, 1, 1));
    }

    /// Frames written as changed rectangles decode, composited as the GIF's `Keep` disposal
    /// says, to the full frames, bit for bit: moving blocks and a changing caption-like strip
    /// over a fixed background, and a frame equal to the one before.
    #[test]
    fn delta_frames_decode_to_the_full_frames() {
        let (w, h) = (40usize, 30usize);
        let frames: Vec<Vec<u8>> = (0..12)
            .map(|k| {
                let mut f: Vec<u8> = (0..w * h).map(|i| ((i / w) % 3) as u8).collect();
                let k2 = if k == 6 { 5 } else { k };
                for y in 10..18 {
                    for x in (2 + 2 * k2)..(6 + 2 * k2) {
                        f[y * w + x] = 7;
                    }
                }
                f[15..16 + k2 % 4].fill(5);
                f
            })
            .collect();
        let palette: Vec<u8> = (0..8u8)
            .flat_map(|i| [i * 30, 255 - i * 30, i * 10])
            .collect();
        let mut bytes = Vec::new();
        {
            let mut enc = ::gif::Encoder::new(&mut bytes, w as u16, h as u16, &palette).unwrap();
            let mut delta = DeltaFrames::new(w, h);
            for (k, f) in frames.iter().enumerate() {
                let rect = if k == 0 {
                    Rect::whole(w, h)
                } else {
                    changed(&frames[k - 1], f, w, 1)
                };
                delta.write(&mut enc, f, rect, 4).unwrap();
            }
        }
        let mut opts = ::gif::DecodeOptions::new();
        opts.set_color_output(::gif::ColorOutput::Indexed);
        let mut dec = opts.read_info(bytes.as_slice()).unwrap();
        let mut canvas = vec![0u8; w * h];
        let mut n = 0;
        let mut smaller = 0;
        while let Some(fr) = dec.read_next_frame().unwrap() {
            assert_eq!(fr.dispose, ::gif::DisposalMethod::Keep);
            let (l, t, fw) = (
                usize::from(fr.left),
                usize::from(fr.top),
                usize::from(fr.width),
            );
            for (r, row) in fr.buffer.chunks_exact(fw).enumerate() {
                canvas[(t + r) * w + l..(t + r) * w + l + fw].copy_from_slice(row);
            }
            assert_eq!(canvas, frames[n], "frame {n}");
            if fr.buffer.len() < w * h {
                smaller += 1;
            }
            n += 1;
        }
        assert_eq!(n, frames.len());
        assert_eq!(smaller, frames.len() - 1);
    }

    #[test]
    fn frames_every_forty_milliseconds() {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
        let f = frame_times(&t);
        assert_eq!(f.len(), 26);
        assert!((f[25] - 1.0).abs() < 1e-12);
        assert_eq!(nearest(&t, 0.0404), 40);
        assert_eq!(nearest(&t, 5.0), 1000);
        assert!(frame_times(&[]).is_empty());
    }
}
