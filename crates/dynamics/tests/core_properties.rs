//! Algebraic identities of the multibody core at seeded random states: rnea = M a + h,
//! columns of M from rnea, nonlinear effects, aba inverts rnea (with and without contact
//! forces), M symmetric positive definite, energies and momentum against M, flight momentum
//! rates, contact kinematics against finite differences, rnea_with_contacts = rnea - J^T F,
//! rnea_and_contact_points = both calls,
//! slice-length panics and NaN inputs.

use nalgebra::{SMatrix, SVector};
use walkspec_dynamics::{
    ContactPointState, Data, Model, aba, aba_with_contacts, base_inertia, center_of_mass,
    check_data, contact_jacobian, contact_points, crba, kinetic_energy, momentum,
    nonlinear_effects, potential_energy, rnea, rnea_and_contact_points, rnea_with_contacts,
};
use walkspec_model::Biped;

/// Identities that hold exactly in exact arithmetic, evaluated through different recursions
/// (rnea vs crba vs aba): terms reach ~1e3 (gravity 588 N plus inertial forces), rounding of
/// ~50 flops per entry gives ~1e-14 relative; 1e-12 relative to the largest term is tight.
const EXACT: f64 = 1e-12;
/// Second-order central differences with step H: truncation ~H^2 * (third derivative ~ 10)
/// ~ 1e-9, rounding ~ 1e-16 * 1e3 / H ~ 1e-8 on terms of order 1e3; 1e-6 relative is safe
/// yet far below any real error (a missing term is order 1e-2 or more).
const FD: f64 = 1e-6;
/// Finite-difference step [m, rad, m/s, rad/s].
const H: f64 = 1e-5;
/// Number of random states per test.
const STATES: usize = 64;

/// SplitMix64: deterministic, no dependency.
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
    fn vec9(&mut self, lo: f64, hi: f64) -> [f64; 9] {
        std::array::from_fn(|_| self.uniform(lo, hi))
    }
    fn forces(&mut self) -> [[f64; 2]; 4] {
        std::array::from_fn(|_| [self.uniform(-150.0, 150.0), self.uniform(-50.0, 450.0)])
    }
}

fn setup() -> (Model, Data) {
    let model = Model::new(&Biped::huang1999());
    let data = Data::new(&model);
    (model, data)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// One comparison helper: `|a - b| <= tol * max(1, scale)` entry by entry.
fn check(what: &str, a: &[f64], b: &[f64], tol: f64, scale: f64) {
    assert_eq!(a.len(), b.len());
    let s = scale.max(1.0);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * s,
            "{what}[{i}]: {x} vs {y}, diff {} > {} (scale {s})",
            (x - y).abs(),
            tol * s
        );
    }
}

fn states(seed: u64) -> Vec<([f64; 9], [f64; 9], [f64; 9])> {
    let mut rng = Rng(seed);
    (0..STATES)
        .map(|_| {
            let mut q = rng.vec9(-1.2, 1.2);
            q[0] *= 5.0;
            (q, rng.vec9(-3.0, 3.0), rng.vec9(-8.0, 8.0))
        })
        .collect()
}

#[test]
fn rnea_equals_mass_matrix_times_a_plus_nonlinear_effects() {
    let (model, mut data) = setup();
    for (q, v, a) in states(1) {
        let tau = *rnea(&model, &mut data, &q, &v, &a);
        let h = SVector::<f64, 9>::from(*nonlinear_effects(&model, &mut data, &q, &v));
        let m = *crba(&model, &mut data, &q);
        let ma = m * SVector::<f64, 9>::from(a) + h;
        let scale = max_abs(&tau).max(max_abs(h.as_slice()));
        check("M a + h", ma.as_slice(), &tau, EXACT, scale);
    }
}

#[test]
fn mass_matrix_columns_from_unit_accelerations() {
    let (model, mut data) = setup();
    let zero = [0.0; 9];
    for (q, _, _) in states(2).into_iter().take(16) {
        let m = *crba(&model, &mut data, &q);
        let g = *rnea(&model, &mut data, &q, &zero, &zero);
        for j in 0..9 {
            let mut e = [0.0; 9];
            e[j] = 1.0;
            let t = *rnea(&model, &mut data, &q, &zero, &e);
            let col: Vec<f64> = (0..9).map(|i| t[i] - g[i]).collect();
            let mcol: Vec<f64> = (0..9).map(|i| m[(i, j)]).collect();
            check("column of M", &mcol, &col, EXACT, max_abs(&g));
        }
    }
}

#[test]
fn nonlinear_effects_is_rnea_at_zero_acceleration() {
    let (model, mut data) = setup();
    for (q, v, _) in states(3) {
        let h = *nonlinear_effects(&model, &mut data, &q, &v);
        let r = *rnea(&model, &mut data, &q, &v, &[0.0; 9]);
        assert_eq!(h, r, "same recursion, same bits");
    }
}

#[test]
fn aba_inverts_rnea() {
    let (model, mut data) = setup();
    for (q, v, a) in states(4) {
        let tau = *rnea(&model, &mut data, &q, &v, &a);
        let a2 = *aba(&model, &mut data, &q, &v, &tau);
        // Accelerations reach ~10; a 9x9 solve with condition number ~1e4 loses 4 digits.
        check("aba(rnea(a))", &a2, &a, EXACT * 1e2, max_abs(&a));
    }
}

#[test]
fn aba_with_contacts_inverts_rnea_with_contacts() {
    let (model, mut data) = setup();
    let mut rng = Rng(44);
    for (q, v, a) in states(5) {
        let f = rng.forces();
        let tau = *rnea_with_contacts(&model, &mut data, &q, &v, &a, &f);
        let a2 = *aba_with_contacts(&model, &mut data, &q, &v, &tau, &f);
        check("aba_with_contacts", &a2, &a, EXACT * 1e2, max_abs(&a));
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let (model, mut data) = setup();
    for (q, _, _) in states(6) {
        let m = *crba(&model, &mut data, &q);
        assert_eq!(m, m.transpose(), "both triangles filled identically");
        assert!(m.cholesky().is_some(), "Cholesky of M at q = {q:?}");
        let eig = m.symmetric_eigen().eigenvalues;
        let min = eig.iter().cloned().fold(f64::INFINITY, f64::min);
        // The smallest eigenvalue is set by the foot (about I_foot = 0.01 kg m^2 plus its mass
        // times the ankle-COM distance squared, ~0.013); 1e-3 is a safe positive floor.
        assert!(min > 1e-3, "smallest eigenvalue {min} at {q:?}");
    }
}

#[test]
fn base_inertia_is_the_base_block_of_m() {
    let (model, mut data) = setup();
    for (q, _, _) in states(7) {
        let m = *crba(&model, &mut data, &q);
        let b = base_inertia(&model, &q);
        for i in 0..3 {
            for j in 0..3 {
                assert!((b[i][j] - m[(i, j)]).abs() <= EXACT * 60.0, "({i},{j})");
            }
        }
        assert_eq!(b[0][0], model.total_mass());
    }
}

#[test]
fn energy_and_momentum_agree_with_m() {
    let (model, mut data) = setup();
    for (q, v, _) in states(8) {
        let m = *crba(&model, &mut data, &q);
        let vv = SVector::<f64, 9>::from(v);
        let mv = m * vv;
        let t = kinetic_energy(&model, &q, &v);
        let t_ref = 0.5 * vv.dot(&mv);
        check("kinetic energy", &[t], &[t_ref], EXACT, t_ref);
        let (p, l) = momentum(&model, &q, &v);
        check(
            "linear momentum",
            &p,
            &[mv[0], mv[1]],
            EXACT,
            max_abs(mv.as_slice()),
        );
        // Generalized momentum of the base pitch = angular momentum about the hip point.
        let c = center_of_mass(&model, &mut data, &q);
        let (cx, cz) = (c[0] - q[0], c[1] - q[1]);
        let l_ref = mv[2] - (cz * mv[0] - cx * mv[1]);
        check(
            "angular momentum about the COM",
            &[l],
            &[l_ref],
            EXACT,
            max_abs(mv.as_slice()),
        );
        let pe = potential_energy(&model, &q);
        let pe_ref = model.total_mass() * model.gravity() * c[1];
        check("potential energy", &[pe], &[pe_ref], EXACT, pe_ref.abs());
    }
}

#[test]
fn flight_momentum_rates_from_aba() {
    // No contact, no torque: d p / dt = m g (down), d L_com / dt = 0. The rates are taken by
    // central differences of momentum() along (q + t v, v + t a) with a from aba.
    let (model, mut data) = setup();
    let mg = model.total_mass() * model.gravity();
    for (q, v, _) in states(9) {
        let a = *aba(&model, &mut data, &q, &v, &[0.0; 9]);
        let at = |s: f64| {
            let qs: [f64; 9] = std::array::from_fn(|i| q[i] + s * v[i] + 0.5 * s * s * a[i]);
            let vs: [f64; 9] = std::array::from_fn(|i| v[i] + s * a[i]);
            momentum(&model, &qs, &vs)
        };
        let (p1, l1) = at(H);
        let (p0, l0) = at(-H);
        let dp = [(p1[0] - p0[0]) / (2.0 * H), (p1[1] - p0[1]) / (2.0 * H)];
        let dl = (l1 - l0) / (2.0 * H);
        check("d p/dt in flight", &dp, &[0.0, -mg], FD, mg);
        check("d L_com/dt in flight", &[dl], &[0.0], FD, mg);
    }
}

#[test]
fn contact_jacobian_matches_finite_differences_and_velocities() {
    let (model, mut data) = setup();
    for (q, v, a) in states(10).into_iter().take(32) {
        let j = *contact_jacobian(&model, &mut data, &q);
        let pts: [ContactPointState; 4] = *contact_points(&model, &mut data, &q, &v);
        // Velocities = J v.
        let jv = j * SVector::<f64, 9>::from(v);
        for k in 0..4 {
            check(
                "point velocity = J v",
                &pts[k].vel,
                &[jv[2 * k], jv[2 * k + 1]],
                EXACT,
                10.0,
            );
        }
        // Columns of J by central differences of positions.
        for c in 0..9 {
            let mut qp = q;
            let mut qm = q;
            qp[c] += H;
            qm[c] -= H;
            let pp = *contact_points(&model, &mut data, &qp, &v);
            let pm = *contact_points(&model, &mut data, &qm, &v);
            for k in 0..4 {
                for r in 0..2 {
                    let fd = (pp[k].pos[r] - pm[k].pos[r]) / (2.0 * H);
                    check(
                        "J by finite differences",
                        &[j[(2 * k + r, c)]],
                        &[fd],
                        FD,
                        1.0,
                    );
                }
            }
        }
        // Acceleration of the points = J a + Jdot v, by differences of the velocities along
        // (q + t v, v + t a).
        let ja = j * SVector::<f64, 9>::from(a);
        let qp: [f64; 9] = std::array::from_fn(|i| q[i] + H * v[i] + 0.5 * H * H * a[i]);
        let vp: [f64; 9] = std::array::from_fn(|i| v[i] + H * a[i]);
        let qm: [f64; 9] = std::array::from_fn(|i| q[i] - H * v[i] + 0.5 * H * H * a[i]);
        let vm: [f64; 9] = std::array::from_fn(|i| v[i] - H * a[i]);
        let pp = *contact_points(&model, &mut data, &qp, &vp);
        let pm = *contact_points(&model, &mut data, &qm, &vm);
        for k in 0..4 {
            let acc: Vec<f64> = (0..2).map(|r| ja[2 * k + r] + pts[k].bias_acc[r]).collect();
            let fd: Vec<f64> = (0..2)
                .map(|r| (pp[k].vel[r] - pm[k].vel[r]) / (2.0 * H))
                .collect();
            check("J a + Jdot v", &acc, &fd, FD, 100.0);
        }
    }
}

#[test]
fn rnea_with_contacts_is_rnea_minus_jt_f() {
    let (model, mut data) = setup();
    let mut rng = Rng(11);
    for (q, v, a) in states(11) {
        let f = rng.forces();
        let tau = *rnea(&model, &mut data, &q, &v, &a);
        let j: SMatrix<f64, 8, 9> = *contact_jacobian(&model, &mut data, &q);
        let fv = SVector::<f64, 8>::from_iterator(f.iter().flatten().copied());
        let expect = SVector::<f64, 9>::from(tau) - j.transpose() * fv;
        let got = *rnea_with_contacts(&model, &mut data, &q, &v, &a, &f);
        check(
            "rnea - J^T F",
            &got,
            expect.as_slice(),
            EXACT,
            max_abs(&tau).max(450.0),
        );
    }
}

#[test]
fn rnea_and_contact_points_is_both_calls_bit_for_bit() {
    let (model, mut data) = setup();
    for (q, v, a) in states(17) {
        let tau = *rnea(&model, &mut data, &q, &v, &a);
        let points = *contact_points(&model, &mut data, &q, &v);
        let (t2, p2) = rnea_and_contact_points(&model, &mut data, &q, &v, &a);
        assert_eq!(&tau, t2, "rnea at q = {q:?}");
        assert_eq!(&points, p2, "contact points at q = {q:?}");
    }
}

#[test]
fn non_finite_inputs_give_non_finite_outputs_without_panicking() {
    let (model, mut data) = setup();
    let mut q = [0.1; 9];
    q[4] = f64::NAN;
    let t = *rnea(&model, &mut data, &q, &[0.0; 9], &[0.0; 9]);
    assert!(t.iter().any(|x| x.is_nan()));
    let a = *aba(&model, &mut data, &q, &[0.0; 9], &[0.0; 9]);
    assert!(a.iter().any(|x| x.is_nan()));
    let m = *crba(&model, &mut data, &q);
    assert!(m.iter().any(|x| x.is_nan()));
    // The workspace is still usable afterwards.
    let t = *rnea(&model, &mut data, &[0.0; 9], &[0.0; 9], &[0.0; 9]);
    assert!(t.iter().all(|x| x.is_finite()));
}

#[test]
fn data_is_consistent_with_its_model_and_results_are_deterministic() {
    let (model, mut data) = setup();
    assert!(check_data(&model, &data));
    let mut other = Data::new(&model);
    let (q, v, a) = states(12)[0];
    let t1 = *rnea(&model, &mut data, &q, &v, &a);
    // Dirty the second workspace first: results must not depend on previous calls.
    let _ = aba(&model, &mut other, &v, &q, &a);
    let _ = crba(&model, &mut other, &a);
    let t2 = *rnea(&model, &mut other, &q, &v, &a);
    assert_eq!(t1, t2);
    let m1 = *crba(&model, &mut data, &q);
    let _ = contact_jacobian(&model, &mut other, &v);
    let m2 = *crba(&model, &mut other, &q);
    assert_eq!(m1, m2);
}
