//! Criterion benches of walkspec-spline: construction for n = 5, 10, 100 knots, and
//! evaluation of (S, S', S'') at 10,000 sorted points on n = 10 and 100, with the cursor
//! (`eval_sorted_into`, `Cursor::eval`) and with independent binary searches (`eval`).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use walkspec_spline::{Boundary, CubicSpline};

/// Non-uniform knots on [0, 10) and smooth values (deterministic, no RNG needed).
fn data(n: usize) -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..n)
        .map(|i| {
            let u = i as f64 / (n - 1) as f64;
            10.0 * (u + 0.05 * (7.0 * u).sin())
        })
        .collect();
    let f = t.iter().map(|&x| (0.8 * x).sin() + 0.1 * x).collect();
    (t, f)
}

fn construction(c: &mut Criterion) {
    let mut g = c.benchmark_group("construct");
    for n in [5, 10, 100] {
        let (t, f) = data(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                CubicSpline::new(
                    black_box(&t),
                    black_box(&f),
                    Boundary::Clamped(0.0),
                    Boundary::Natural,
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

fn evaluation(c: &mut Criterion) {
    const POINTS: usize = 10_000;
    let mut g = c.benchmark_group("eval_10k_sorted");
    g.throughput(Throughput::Elements(POINTS as u64));
    for n in [10, 100] {
        let (t, f) = data(n);
        let s = CubicSpline::new(&t, &f, Boundary::Clamped(0.0), Boundary::Clamped(0.0)).unwrap();
        // Sorted times covering the domain plus a little extrapolation at both ends.
        let ts: Vec<f64> = (0..POINTS)
            .map(|i| -0.2 + 10.4 * i as f64 / (POINTS - 1) as f64)
            .collect();
        let (mut v, mut d1, mut d2) = (vec![0.0; POINTS], vec![0.0; POINTS], vec![0.0; POINTS]);
        g.bench_with_input(BenchmarkId::new("batch_cursor", n), &n, |b, _| {
            b.iter(|| {
                s.eval_sorted_into(black_box(&ts), &mut v, &mut d1, &mut d2)
                    .unwrap();
                black_box(v[POINTS / 2] + d1[POINTS / 3] + d2[POINTS / 4])
            })
        });
        g.bench_with_input(BenchmarkId::new("cursor", n), &n, |b, _| {
            b.iter(|| {
                let mut cursor = s.cursor();
                let mut acc = 0.0;
                for &x in black_box(&ts) {
                    let (a, b, c) = cursor.eval(x);
                    acc += a + b + c;
                }
                acc
            })
        });
        g.bench_with_input(BenchmarkId::new("binary_search", n), &n, |b, _| {
            b.iter(|| {
                let mut acc = 0.0;
                for &x in black_box(&ts) {
                    let (a, b, c) = s.eval(x);
                    acc += a + b + c;
                }
                acc
            })
        });
    }
    g.finish();
}

criterion_group!(benches, construction, evaluation);
criterion_main!(benches);
