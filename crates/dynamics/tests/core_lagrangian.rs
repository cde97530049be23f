//! Cross-check of the recursive algorithms against an independent Lagrangian formulation
//! built here from the method notes' definitions alone: link centres of mass by direct
//! planar forward kinematics, `M = sum m_i J_ci^T J_ci + I_i J_wi^T J_wi` with `J_ci` by
//! finite differences, gravity `g(q) = dV/dq`, and the velocity terms
//! `h - g = d/dt(M v) - dT/dq`, all by finite differences.

use nalgebra::{SMatrix, SVector};
use walkspec_dynamics::{Data, Model, crba, nonlinear_effects, potential_energy, rnea};
use walkspec_model::Biped;

type M9 = SMatrix<f64, 9, 9>;
type V9 = SVector<f64, 9>;

/// Fourth-order central difference step for J_c [rad or m]: truncation ~h^4 ~ 1e-12, rounding
/// ~1e-16 / h ~ 1e-13.
const H4: f64 = 1e-3;
/// Second-order step of the outer difference of M along v: truncation ~h^2 ~ 1e-8, rounding
/// ~1e-12 / h ~ 1e-8.
const H2: f64 = 1e-4;
/// Tolerance of M from Jacobians (one fourth-order difference): 1e-9 relative to 10 kg m^2.
const TOL_M: f64 = 1e-9;
/// Tolerance of gravity and velocity terms (nested differences): 1e-6 relative.
const TOL_H: f64 = 1e-6;

/// Bodies: (mass, inertia about the COM) in the order trunk, thigh_R, shin_R, foot_R,
/// thigh_L, shin_L, foot_L.
fn bodies(b: &Biped) -> [(f64, f64); 7] {
    let (t, th, sh, f) = (&b.trunk, &b.thigh, &b.shin, &b.foot);
    [
        (t.mass, t.inertia),
        (th.mass, th.inertia),
        (sh.mass, sh.inertia),
        (f.mass, f.inertia),
        (th.mass, th.inertia),
        (sh.mass, sh.inertia),
        (f.mass, f.inertia),
    ]
}

fn rot(th: f64, p: [f64; 2]) -> [f64; 2] {
    [
        th.cos() * p[0] + th.sin() * p[1],
        -th.sin() * p[0] + th.cos() * p[1],
    ]
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// World COM positions of the seven links, straight from the method notes.
fn coms(b: &Biped, q: &[f64; 9]) -> [[f64; 2]; 7] {
    let hip = [q[0], q[1]];
    let mut out = [[0.0; 2]; 7];
    out[0] = add(hip, rot(q[2], b.trunk.com));
    for (leg, base) in [(3usize, 1usize), (6, 4)] {
        let t1 = q[2] + q[leg];
        let t2 = t1 + q[leg + 1];
        let t3 = t2 + q[leg + 2];
        let knee = add(hip, rot(t1, [0.0, -b.thigh.length]));
        let ankle = add(knee, rot(t2, [0.0, -b.shin.length]));
        out[base] = add(hip, rot(t1, b.thigh.com));
        out[base + 1] = add(knee, rot(t2, b.shin.com));
        out[base + 2] = add(ankle, rot(t3, b.foot.com));
    }
    out
}

/// Angular-velocity Jacobian rows: which coordinates add to each link's absolute pitch.
fn jw(i: usize) -> V9 {
    let mut r = V9::zeros();
    r[2] = 1.0;
    let chain: &[usize] = match i {
        0 => &[],
        1 => &[3],
        2 => &[3, 4],
        3 => &[3, 4, 5],
        4 => &[6],
        5 => &[6, 7],
        _ => &[6, 7, 8],
    };
    for &c in chain {
        r[c] = 1.0;
    }
    r
}

/// Mass matrix from COM Jacobians by fourth-order central differences.
fn mass_matrix_ref(b: &Biped, q: &[f64; 9]) -> M9 {
    let mut jc = [SMatrix::<f64, 2, 9>::zeros(); 7];
    for c in 0..9 {
        let at = |s: f64| {
            let mut qq = *q;
            qq[c] += s;
            coms(b, &qq)
        };
        let (p1, m1, p2, m2) = (at(H4), at(-H4), at(2.0 * H4), at(-2.0 * H4));
        for i in 0..7 {
            for r in 0..2 {
                jc[i][(r, c)] = (8.0 * (p1[i][r] - m1[i][r]) - (p2[i][r] - m2[i][r])) / (12.0 * H4);
            }
        }
    }
    let mut m = M9::zeros();
    for (i, (mass, inertia)) in bodies(b).iter().enumerate() {
        let w = jw(i);
        m += jc[i].transpose() * jc[i] * *mass + w * w.transpose() * *inertia;
    }
    m
}

/// Potential energy from the independent kinematics [J].
fn potential_ref(b: &Biped, q: &[f64; 9]) -> f64 {
    let c = coms(b, q);
    bodies(b)
        .iter()
        .zip(c)
        .map(|((m, _), p)| m * b.gravity * p[1])
        .sum()
}

fn states() -> Vec<([f64; 9], [f64; 9])> {
    // A fixed spread of poses and velocities (deterministic LCG).
    let mut s: u64 = 0x1999_1017;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..12)
        .map(|_| {
            let q: [f64; 9] = std::array::from_fn(|_| 1.2 * next());
            let v: [f64; 9] = std::array::from_fn(|_| 2.5 * next());
            (q, v)
        })
        .collect()
}

fn check(what: &str, a: &[f64], b: &[f64], tol: f64) {
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} vs {y} (diff {}, scale {scale})",
            (x - y).abs()
        );
    }
}

#[test]
fn crba_matches_lagrangian_mass_matrix() {
    let b = Biped::huang1999();
    let model = Model::new(&b);
    let mut data = Data::new(&model);
    for (q, _) in states() {
        let m = *crba(&model, &mut data, &q);
        let r = mass_matrix_ref(&b, &q);
        check("M", m.as_slice(), r.as_slice(), TOL_M);
    }
}

#[test]
fn gravity_is_the_gradient_of_potential_energy() {
    let b = Biped::huang1999();
    let model = Model::new(&b);
    let mut data = Data::new(&model);
    let zero = [0.0; 9];
    for (q, _) in states() {
        let g = *rnea(&model, &mut data, &q, &zero, &zero);
        let mut dv_ref = [0.0; 9];
        let mut dv_ours = [0.0; 9];
        for c in 0..9 {
            let mut qp = q;
            let mut qm = q;
            qp[c] += H2;
            qm[c] -= H2;
            dv_ref[c] = (potential_ref(&b, &qp) - potential_ref(&b, &qm)) / (2.0 * H2);
            dv_ours[c] =
                (potential_energy(&model, &qp) - potential_energy(&model, &qm)) / (2.0 * H2);
        }
        check("g = dV/dq (independent V)", &g, &dv_ref, TOL_H);
        check("g = dV/dq (our V)", &g, &dv_ours, TOL_H);
        check(
            "V",
            &[potential_energy(&model, &q)],
            &[potential_ref(&b, &q)],
            1e-13,
        );
    }
}

#[test]
fn velocity_terms_match_the_lagrangian() {
    // h(q, v) - g(q) = d/dt (M(q) v)|_{v fixed} - d/dq (v^T M(q) v / 2).
    let b = Biped::huang1999();
    let model = Model::new(&b);
    let mut data = Data::new(&model);
    let zero = [0.0; 9];
    for (q, v) in states() {
        let h = *nonlinear_effects(&model, &mut data, &q, &v);
        let g = *rnea(&model, &mut data, &q, &zero, &zero);
        let vv = V9::from(v);
        let shift =
            |s: f64, dir: &[f64; 9]| -> [f64; 9] { std::array::from_fn(|i| q[i] + s * dir[i]) };
        let mdot_v = (mass_matrix_ref(&b, &shift(H2, &v)) - mass_matrix_ref(&b, &shift(-H2, &v)))
            * vv
            / (2.0 * H2);
        let mut dtdq = V9::zeros();
        for c in 0..9 {
            let mut e = [0.0; 9];
            e[c] = 1.0;
            let tp = 0.5 * vv.dot(&(mass_matrix_ref(&b, &shift(H2, &e)) * vv));
            let tm = 0.5 * vv.dot(&(mass_matrix_ref(&b, &shift(-H2, &e)) * vv));
            dtdq[c] = (tp - tm) / (2.0 * H2);
        }
        let cor_ref = mdot_v - dtdq;
        let cor: Vec<f64> = (0..9).map(|i| h[i] - g[i]).collect();
        check("Coriolis + centrifugal", &cor, cor_ref.as_slice(), TOL_H);
    }
}
