//! Criterion benches of the multibody core: rnea, crba, aba, nonlinear_effects,
//! center_of_mass, rnea_with_contacts, contact_jacobian, on 1024 pre-generated random states
//! cycled (so branch predictors and caches see varied inputs, as in a simulation); and the
//! contact laws of a right-hand side (four points' Hertz normal force and tanh friction).
//! Pinocchio 3.x anchors on this model (same machine class): rnea 1300 ns, aba 2230 ns,
//! crba 470 ns, nonLinearEffects 1180 ns.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use walkspec_dynamics::{
    Data, Ground, Model, NormalLaw, aba, center_of_mass, contact_jacobian, contact_points, crba,
    nonlinear_effects, rnea, rnea_and_contact_points, rnea_with_contacts,
};
use walkspec_model::Biped;

const N: usize = 1024;

struct Sample {
    q: [f64; 9],
    v: [f64; 9],
    a: [f64; 9],
    tau: [f64; 9],
    f: [[f64; 2]; 4],
}

/// SplitMix64: a small deterministic generator (no dependency needed).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn samples() -> Vec<Sample> {
    let mut rng = Rng(1999);
    (0..N)
        .map(|_| {
            let mut s = Sample {
                q: [0.0; 9],
                v: [0.0; 9],
                a: [0.0; 9],
                tau: [0.0; 9],
                f: [[0.0; 2]; 4],
            };
            for i in 0..9 {
                s.q[i] = rng.uniform(-1.0, 1.0);
                s.v[i] = rng.uniform(-2.0, 2.0);
                s.a[i] = rng.uniform(-5.0, 5.0);
                s.tau[i] = if i < 3 { 0.0 } else { rng.uniform(-50.0, 50.0) };
            }
            for f in &mut s.f {
                *f = [rng.uniform(-100.0, 100.0), rng.uniform(0.0, 400.0)];
            }
            s
        })
        .collect()
}

/// Minimum over 2000 batches of 256 calls [ns per call]: robust to preemption on a shared,
/// loaded machine (a batch of ~50 us almost never straddles a scheduler tick), where
/// criterion's means include other processes' time slices.
fn min_batch(mut f: impl FnMut(usize)) -> f64 {
    let mut best = f64::INFINITY;
    let mut k = 0usize;
    for _ in 0..2000 {
        let t = std::time::Instant::now();
        for _ in 0..256 {
            k = (k + 1) & (N - 1);
            f(k);
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / 256.0);
    }
    best
}

/// Prints the min-of-batches figures when `WALKSPEC_MINBATCH` is set.
fn report_min_batch(model: &Model, data: &mut Data, s: &[Sample]) {
    if std::env::var_os("WALKSPEC_MINBATCH").is_none() {
        return;
    }
    let d = std::cell::RefCell::new(data);
    let rows: [(&str, f64); 9] = [
        (
            "rnea",
            min_batch(|k| {
                let x = &s[k];
                black_box(rnea(model, &mut d.borrow_mut(), black_box(&x.q), &x.v, &x.a)[3]);
            }),
        ),
        (
            "nonlinear_effects",
            min_batch(|k| {
                let x = &s[k];
                black_box(nonlinear_effects(model, &mut d.borrow_mut(), black_box(&x.q), &x.v)[3]);
            }),
        ),
        (
            "crba",
            min_batch(|k| {
                black_box(crba(model, &mut d.borrow_mut(), black_box(&s[k].q))[(3, 4)]);
            }),
        ),
        (
            "aba",
            min_batch(|k| {
                let x = &s[k];
                black_box(aba(model, &mut d.borrow_mut(), black_box(&x.q), &x.v, &x.tau)[3]);
            }),
        ),
        (
            "center_of_mass",
            min_batch(|k| {
                black_box(center_of_mass(
                    model,
                    &mut d.borrow_mut(),
                    black_box(&s[k].q),
                ));
            }),
        ),
        (
            "rnea_with_contacts",
            min_batch(|k| {
                let x = &s[k];
                black_box(
                    rnea_with_contacts(
                        model,
                        &mut d.borrow_mut(),
                        black_box(&x.q),
                        &x.v,
                        &x.a,
                        &x.f,
                    )[3],
                );
            }),
        ),
        (
            "contact_jacobian",
            min_batch(|k| {
                black_box(contact_jacobian(model, &mut d.borrow_mut(), black_box(&s[k].q))[(0, 2)]);
            }),
        ),
        (
            "contact_points",
            min_batch(|k| {
                let x = &s[k];
                black_box(
                    contact_points(model, &mut d.borrow_mut(), black_box(&x.q), &x.v)[0].pos[1],
                );
            }),
        ),
        (
            "std sin_cos x7",
            min_batch(|k| {
                let q = black_box(&s[k].q);
                let mut acc = 0.0;
                for &x in &q[2..] {
                    let (sn, cs) = x.sin_cos();
                    acc += sn + cs;
                }
                black_box(acc);
            }),
        ),
    ];
    for (name, ns) in rows {
        println!("min-batch {name:>20}: {ns:8.1} ns/call");
    }
}

fn bench(c: &mut Criterion) {
    let model = Model::new(&Biped::huang1999());
    let mut data = Data::new(&model);
    let s = samples();
    report_min_batch(&model, &mut data, &s);
    let mut g = c.benchmark_group("multibody");
    let mut k = 0usize;
    g.bench_function("rnea", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            black_box(rnea(&model, &mut data, black_box(&x.q), &x.v, &x.a)[3])
        })
    });
    g.bench_function("nonlinear_effects", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            black_box(nonlinear_effects(&model, &mut data, black_box(&x.q), &x.v)[3])
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            black_box(crba(&model, &mut data, black_box(&x.q))[(3, 4)])
        })
    });
    g.bench_function("aba", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            black_box(aba(&model, &mut data, black_box(&x.q), &x.v, &x.tau)[3])
        })
    });
    g.bench_function("center_of_mass", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            black_box(center_of_mass(&model, &mut data, black_box(&s[k].q)))
        })
    });
    g.bench_function("rnea_with_contacts", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            black_box(rnea_with_contacts(&model, &mut data, black_box(&x.q), &x.v, &x.a, &x.f)[3])
        })
    });
    g.bench_function("contact_jacobian", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            black_box(contact_jacobian(&model, &mut data, black_box(&s[k].q))[(0, 2)])
        })
    });
    g.bench_function("contact_points", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            black_box(contact_points(&model, &mut data, black_box(&x.q), &x.v)[0].pos[1])
        })
    });
    g.bench_function("rnea_and_contact_points", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let x = &s[k];
            let (tau, points) =
                rnea_and_contact_points(&model, &mut data, black_box(&x.q), &x.v, &x.a);
            black_box(tau[3] + points[0].pos[1])
        })
    });
    g.bench_function("sin_cos_x7", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let q = black_box(&s[k].q);
            let mut acc = 0.0;
            for &x in &q[2..] {
                let (sn, cs) = x.sin_cos();
                acc += sn + cs;
            }
            black_box(acc)
        })
    });
    // Four contact points' laws at slips and depth rates spread over the transition band
    // (|v| < v_t, where both laws take a tanh) and beyond it.
    let ground = Ground::huang1999();
    g.bench_function("contact_laws_x4", |b| {
        b.iter(|| {
            k = (k + 1) & (N - 1);
            let v = black_box(&s[k].v);
            let mut acc = 0.0;
            for p in 0..4 {
                let (rate, slip) = (0.01 * v[p + 3], 0.01 * v[p + 4]);
                let fn_ = ground.normal.normal_force(1e-3, rate);
                acc += fn_ + ground.friction.force(slip, fn_);
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
