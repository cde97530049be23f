//! Rigid-body algorithms: rnea, crba, aba, nonlinear effects, centre of mass, energies.
//!
//! Planar spatial algebra in world-aligned axes about the current hip point (a world-fixed
//! point coinciding with the hip at this instant), so no coordinate transforms are needed
//! between bodies: a revolute joint at `o` (relative to the hip) has the motion subspace
//! `S = (-o_z, o_x, 1)`, the base joint (prismatic x, prismatic z, revolute y at the hip) has
//! `S = I_3`. Motion vectors are `(vx, vz, w)`, force vectors `(fx, fz, n)` with `n` the moment
//! about +y at the hip point, inertias `(m, m c_x, m c_z, I_o)`. Gravity enters as a fictitious
//! upward acceleration `(0, g, 0)` of the world. See `docs/method/dynamics-core.md`.

// The recursions walk several index-parallel per-body arrays (origins, inertias, velocities,
// parents): an index loop is the clear form here.
#![allow(clippy::needless_range_loop)]

use nalgebra::SMatrix;

use crate::data::{ContactPointState, Data};
use crate::model::{Model, NB, PARENT};

/// Foot body index and point of each contact, in the order `[heel_R, toe_R, heel_L, toe_L]`.
const CONTACT_BODY: [usize; 4] = [3, 3, 6, 6];

/// Ancestor bodies of each foot with a revolute joint (the base pitch is handled apart).
const LEG_CHAIN: [[usize; 3]; 2] = [[1, 2, 3], [4, 5, 6]];

#[inline]
#[track_caller]
fn as9<'a>(name: &str, s: &'a [f64]) -> &'a [f64; 9] {
    match s.try_into() {
        Ok(a) => a,
        Err(_) => panic!(
            "walkspec-dynamics: `{name}` has length {} but must have length 9 (nv)",
            s.len()
        ),
    }
}

/// `S^T f` for a revolute joint at `o`: the moment of `f` about `o`.
#[inline(always)]
fn s_dot(o: &[f64; 2], f: &[f64; 3]) -> f64 {
    f[2] - o[1] * f[0] + o[0] * f[1]
}

/// `I v` for an inertia `(m, hx, hz, io)`.
#[inline(always)]
fn inertia_mul(i: &[f64; 4], v: &[f64; 3]) -> [f64; 3] {
    [
        i[0] * v[0] + i[2] * v[2],
        i[0] * v[1] - i[1] * v[2],
        i[2] * v[0] - i[1] * v[1] + i[3] * v[2],
    ]
}

/// `v x* h`: the spatial force cross product.
#[inline(always)]
fn cross_force(v: &[f64; 3], h: &[f64; 3]) -> [f64; 3] {
    [v[2] * h[1], -v[2] * h[0], v[1] * h[0] - v[0] * h[1]]
}

/// `(v x S) qd` for a revolute joint at `o` (third component is zero).
#[inline(always)]
fn cross_motion_s(v: &[f64; 3], o: &[f64; 2], qd: f64) -> [f64; 3] {
    [(v[2] * o[0] - v[1]) * qd, (v[0] + v[2] * o[1]) * qd, 0.0]
}

#[inline(always)]
fn add3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Symmetric 3x3 `(xx, xz, xw, zz, zw, ww)` times a vector.
#[inline(always)]
fn sym_mul(a: &[f64; 6], s: &[f64; 3]) -> [f64; 3] {
    [
        a[0] * s[0] + a[1] * s[1] + a[2] * s[2],
        a[1] * s[0] + a[3] * s[1] + a[4] * s[2],
        a[2] * s[0] + a[4] * s[1] + a[5] * s[2],
    ]
}

/// Solves the symmetric 3x3 system `A x = r` by Cholesky (`A` positive definite).
#[inline(always)]
fn sym_solve(a: &[f64; 6], r: &[f64; 3]) -> [f64; 3] {
    // A = L L^T, L lower triangular.
    let l00 = a[0].sqrt();
    let l10 = a[1] / l00;
    let l20 = a[2] / l00;
    let l11 = (a[3] - l10 * l10).sqrt();
    let l21 = (a[4] - l20 * l10) / l11;
    let l22 = (a[5] - l20 * l20 - l21 * l21).sqrt();
    let y0 = r[0] / l00;
    let y1 = (r[1] - l10 * y0) / l11;
    let y2 = (r[2] - l20 * y0 - l21 * y1) / l22;
    let x2 = y2 / l22;
    let x1 = (y1 - l21 * x2) / l11;
    let x0 = (y0 - l10 * x1 - l20 * x2) / l00;
    [x0, x1, x2]
}

/// Position pass: sines and cosines of the absolute pitches, joint origins, centres of mass
/// and inertias about the hip point.
#[inline(always)]
fn positions(model: &Model, d: &mut Data, q: &[f64; 9]) {
    let t0 = q[2];
    let t1 = t0 + q[3];
    let t2 = t1 + q[4];
    let t3 = t2 + q[5];
    let t4 = t0 + q[6];
    let t5 = t4 + q[7];
    let t6 = t5 + q[8];
    let th = [t0, t1, t2, t3, t4, t5, t6];
    for i in 0..NB {
        let (s, c) = th[i].sin_cos();
        d.sc[i] = [s, c];
    }
    let lth = model.thigh_length;
    let lsh = model.shin_length;
    d.origin[0] = [0.0, 0.0];
    for b in [1, 4] {
        d.origin[b] = [0.0, 0.0];
        let [s1, c1] = d.sc[b];
        let knee = [-s1 * lth, -c1 * lth];
        d.origin[b + 1] = knee;
        let [s2, c2] = d.sc[b + 1];
        d.origin[b + 2] = [knee[0] - s2 * lsh, knee[1] - c2 * lsh];
    }
    for i in 0..NB {
        let [s, c] = d.sc[i];
        let o = d.origin[i];
        let [lx, lz] = model.com[i];
        let x = o[0] + c * lx + s * lz;
        let z = o[1] - s * lx + c * lz;
        let m = model.mass[i];
        d.com[i] = [x, z];
        d.inertia[i] = [m, m * x, m * z, model.inertia[i] + m * (x * x + z * z)];
    }
}

/// Velocity pass: spatial velocities and velocity-product accelerations `c_i = v_parent x S qd`
/// (`c_0` is the base's `(-zd phid, xd phid, 0)`).
#[inline(always)]
fn velocities(d: &mut Data, v: &[f64; 9]) {
    d.v[0] = [v[0], v[1], v[2]];
    d.c[0] = [-v[1] * v[2], v[0] * v[2], 0.0];
    for i in 1..NB {
        let p = PARENT[i];
        let o = d.origin[i];
        let qd = v[i + 2];
        let vp = d.v[p];
        d.c[i] = cross_motion_s(&vp, &o, qd);
        d.v[i] = [vp[0] - o[1] * qd, vp[1] + o[0] * qd, vp[2] + qd];
    }
}

/// Position `r` (relative to the hip) of contact `k` on its foot.
#[inline(always)]
fn contact_offset(model: &Model, d: &Data, k: usize) -> [f64; 2] {
    let b = CONTACT_BODY[k];
    let p = if k.is_multiple_of(2) {
        model.heel
    } else {
        model.toe
    };
    let [s, c] = d.sc[b];
    let o = d.origin[b];
    [o[0] + c * p[0] + s * p[1], o[1] - s * p[0] + c * p[1]]
}

/// The recursive Newton-Euler core; `forces` are world-frame contact forces to subtract.
#[inline(always)]
fn rnea_core(
    model: &Model,
    d: &mut Data,
    q: &[f64; 9],
    v: &[f64; 9],
    a: &[f64; 9],
    forces: Option<&[[f64; 2]; 4]>,
) -> [f64; 9] {
    positions(model, d, q);
    velocities(d, v);
    let g = model.gravity;
    let c0 = d.c[0];
    d.a[0] = [a[0] + c0[0], a[1] + g + c0[1], a[2]];
    for i in 1..NB {
        let p = PARENT[i];
        let o = d.origin[i];
        let qdd = a[i + 2];
        let ap = d.a[p];
        let ci = d.c[i];
        d.a[i] = [
            ap[0] + ci[0] - o[1] * qdd,
            ap[1] + ci[1] + o[0] * qdd,
            ap[2] + qdd,
        ];
    }
    for i in 0..NB {
        let ine = &d.inertia[i];
        let h = inertia_mul(ine, &d.v[i]);
        let ia = inertia_mul(ine, &d.a[i]);
        let vh = cross_force(&d.v[i], &h);
        d.f[i] = add3(&ia, &vh);
    }
    if let Some(fs) = forces {
        for (k, fk) in fs.iter().enumerate() {
            let r = contact_offset(model, d, k);
            let b = CONTACT_BODY[k];
            let f = &mut d.f[b];
            f[0] -= fk[0];
            f[1] -= fk[1];
            f[2] -= r[1] * fk[0] - r[0] * fk[1];
        }
    }
    let mut tau = [0.0; 9];
    for i in (1..NB).rev() {
        let fi = d.f[i];
        tau[i + 2] = s_dot(&d.origin[i], &fi);
        let p = PARENT[i];
        d.f[p] = add3(&d.f[p], &fi);
    }
    tau[0] = d.f[0][0];
    tau[1] = d.f[0][1];
    tau[2] = d.f[0][2];
    tau
}

/// Inverse dynamics (recursive Newton-Euler): the generalized forces
/// `tau = M(q) a + h(q, v)` of eq. (9) without contact forces.
///
/// `q` [m, m, rad x7], `v` [m/s, m/s, rad/s x7], `a` [m/s^2, m/s^2, rad/s^2 x7]. Returns
/// `[f_x [N], f_z [N], n_y [N m] at the hip point, then the six joint torques [N m]]`: the
/// base's entries are the world-frame force and moment the base joint would have to supply.
///
/// # Panics
/// If `q`, `v` or `a` does not have length 9.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> &'a [f64; 9] {
    let (q, v, a) = (as9("q", q), as9("v", v), as9("a", a));
    data.tau = rnea_core(model, data, q, v, a, None);
    &data.tau
}

/// Inverse dynamics with ground contact: `rnea(q, v, a) - D(q) F` with `D = J_c^T`, the
/// generalized forces the actuators (entries 3..9, [N m]) and the base (entries 0..3, [N, N,
/// N m]; zero for a motion consistent with the contact forces) must supply.
///
/// `forces[k] = (f_x, f_z)` [N] is the world-frame force the ground exerts on contact point `k`
/// of `[heel_R, toe_R, heel_L, toe_L]`. The forces are applied to the foot bodies inside the
/// recursion; the Jacobian is not formed.
///
/// # Panics
/// If `q`, `v` or `a` does not have length 9.
pub fn rnea_with_contacts<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    forces: &[[f64; 2]; 4],
) -> &'a [f64; 9] {
    let (q, v, a) = (as9("q", q), as9("v", v), as9("a", a));
    data.tau = rnea_core(model, data, q, v, a, Some(forces));
    &data.tau
}

/// Coriolis, centrifugal and gravity forces `h(q, v) = rnea(q, v, 0)` [N, N, N m x7].
///
/// # Panics
/// If `q` or `v` does not have length 9.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> &'a [f64; 9] {
    let (q, v) = (as9("q", q), as9("v", v));
    data.nle = rnea_core(model, data, q, v, &[0.0; 9], None);
    &data.nle
}

/// Joint-space mass matrix `M(q)` of eq. (9) by the composite rigid body algorithm, both
/// triangles filled. Units: [kg] on the translational block, [kg m] between translation and
/// rotation, [kg m^2] between rotations.
///
/// # Panics
/// If `q` does not have length 9.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a SMatrix<f64, 9, 9> {
    let q = as9("q", q);
    positions(model, data, q);
    data.composite = data.inertia;
    for i in (1..NB).rev() {
        let p = PARENT[i];
        let ci = data.composite[i];
        let cp = &mut data.composite[p];
        for k in 0..4 {
            cp[k] += ci[k];
        }
    }
    let m = &mut data.m;
    // Entries between the right and the left leg are structurally zero: they were zeroed in
    // Data::new and nothing ever writes them.
    for i in 1..NB {
        let o = data.origin[i];
        let s = [-o[1], o[0], 1.0];
        let f = inertia_mul(&data.composite[i], &s);
        let di = i + 2;
        m[(di, di)] = s_dot(&o, &f);
        let mut j = PARENT[i];
        while j != 0 {
            let x = s_dot(&data.origin[j], &f);
            m[(di, j + 2)] = x;
            m[(j + 2, di)] = x;
            j = PARENT[j];
        }
        for k in 0..3 {
            m[(di, k)] = f[k];
            m[(k, di)] = f[k];
        }
    }
    let [mt, hx, hz, io] = data.composite[0];
    m[(0, 0)] = mt;
    m[(1, 1)] = mt;
    m[(0, 1)] = 0.0;
    m[(1, 0)] = 0.0;
    m[(0, 2)] = hz;
    m[(2, 0)] = hz;
    m[(1, 2)] = -hx;
    m[(2, 1)] = -hx;
    m[(2, 2)] = io;
    &data.m
}

/// The articulated-body core; `forces` are world-frame contact forces.
#[inline(always)]
fn aba_core(
    model: &Model,
    d: &mut Data,
    q: &[f64; 9],
    v: &[f64; 9],
    tau: &[f64; 9],
    forces: Option<&[[f64; 2]; 4]>,
) {
    positions(model, d, q);
    velocities(d, v);
    for i in 0..NB {
        let ine = d.inertia[i];
        d.ia[i] = [ine[0], 0.0, ine[2], ine[0], -ine[1], ine[3]];
        let h = inertia_mul(&ine, &d.v[i]);
        d.pa[i] = cross_force(&d.v[i], &h);
    }
    if let Some(fs) = forces {
        for (k, fk) in fs.iter().enumerate() {
            let r = contact_offset(model, d, k);
            let b = CONTACT_BODY[k];
            let pa = &mut d.pa[b];
            pa[0] -= fk[0];
            pa[1] -= fk[1];
            pa[2] -= r[1] * fk[0] - r[0] * fk[1];
        }
    }
    for i in (1..NB).rev() {
        let o = d.origin[i];
        let s = [-o[1], o[0], 1.0];
        let ia = d.ia[i];
        let pa = d.pa[i];
        let u = sym_mul(&ia, &s);
        let dinv = 1.0 / s_dot(&o, &u);
        let uu = tau[i + 2] - s_dot(&o, &pa);
        d.u[i] = u;
        d.dinv[i] = dinv;
        d.uu[i] = uu;
        let ud = [u[0] * dinv, u[1] * dinv, u[2] * dinv];
        let iaa = [
            ia[0] - u[0] * ud[0],
            ia[1] - u[0] * ud[1],
            ia[2] - u[0] * ud[2],
            ia[3] - u[1] * ud[1],
            ia[4] - u[1] * ud[2],
            ia[5] - u[2] * ud[2],
        ];
        let ic = sym_mul(&iaa, &d.c[i]);
        let p = PARENT[i];
        for k in 0..6 {
            d.ia[p][k] += iaa[k];
        }
        for k in 0..3 {
            d.pa[p][k] += pa[k] + ic[k] + ud[k] * uu;
        }
    }
    let pa0 = d.pa[0];
    let rhs = [tau[0] - pa0[0], tau[1] - pa0[1], tau[2] - pa0[2]];
    let a0 = sym_solve(&d.ia[0], &rhs);
    d.a[0] = a0;
    let c0 = d.c[0];
    d.ddq[0] = a0[0] - c0[0];
    d.ddq[1] = a0[1] - model.gravity - c0[1];
    d.ddq[2] = a0[2];
    for i in 1..NB {
        let p = PARENT[i];
        let o = d.origin[i];
        let ap = add3(&d.a[p], &d.c[i]);
        let u = d.u[i];
        let qdd = (d.uu[i] - (u[0] * ap[0] + u[1] * ap[1] + u[2] * ap[2])) * d.dinv[i];
        d.a[i] = [ap[0] - o[1] * qdd, ap[1] + o[0] * qdd, ap[2] + qdd];
        d.ddq[i + 2] = qdd;
    }
}

/// Forward dynamics (articulated body algorithm): the accelerations `a` solving
/// `M(q) a + h(q, v) = tau` [m/s^2, m/s^2, rad/s^2 x7], with `tau` [N, N, N m x7] laid out as
/// [`rnea`]'s result (base entries are zero for an unactuated floating base).
///
/// # Panics
/// If `q`, `v` or `tau` does not have length 9.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> &'a [f64; 9] {
    let (q, v, tau) = (as9("q", q), as9("v", v), as9("tau", tau));
    aba_core(model, data, q, v, tau, None);
    &data.ddq
}

/// Forward dynamics with ground contact: the accelerations solving
/// `M(q) a + h(q, v) = tau + D(q) F` [m/s^2, m/s^2, rad/s^2 x7]; `forces` as in
/// [`rnea_with_contacts`] [N].
///
/// # Panics
/// If `q`, `v` or `tau` does not have length 9.
pub fn aba_with_contacts<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    forces: &[[f64; 2]; 4],
) -> &'a [f64; 9] {
    let (q, v, tau) = (as9("q", q), as9("v", v), as9("tau", tau));
    aba_core(model, data, q, v, tau, Some(forces));
    &data.ddq
}

/// [m] World position `(x, z)` of the whole robot's centre of mass.
///
/// # Panics
/// If `q` does not have length 9.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> [f64; 2] {
    let q = as9("q", q);
    positions(model, data, q);
    let (mut hx, mut hz) = (0.0, 0.0);
    for i in 0..NB {
        hx += data.inertia[i][1];
        hz += data.inertia[i][2];
    }
    [q[0] + hx / model.total_mass, q[1] + hz / model.total_mass]
}

/// [J] Kinetic energy `v^T M(q) v / 2`.
///
/// # Panics
/// If `q` or `v` does not have length 9.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> f64 {
    let (q, v) = (as9("q", q), as9("v", v));
    positions(model, data, q);
    velocities(data, v);
    let mut e = 0.0;
    for i in 0..NB {
        let vi = data.v[i];
        let h = inertia_mul(&data.inertia[i], &vi);
        e += vi[0] * h[0] + vi[1] * h[1] + vi[2] * h[2];
    }
    0.5 * e
}

/// [J] Gravitational potential energy `g sum m_i z_i`, zero when the centre of mass is at
/// `z = 0`.
///
/// # Panics
/// If `q` does not have length 9.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    let q = as9("q", q);
    positions(model, data, q);
    let mut hz = 0.0;
    for i in 0..NB {
        hz += data.inertia[i][2];
    }
    model.gravity * (model.total_mass * q[1] + hz)
}

/// Momentum of the whole robot: linear momentum `(p_x, p_z)` [kg m/s] and angular momentum
/// about +y at the centre of mass [kg m^2/s].
///
/// # Panics
/// If `q` or `v` does not have length 9.
pub fn momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> ([f64; 2], f64) {
    let (q, v) = (as9("q", q), as9("v", v));
    positions(model, data, q);
    velocities(data, v);
    let mut h = [0.0; 3];
    let (mut hx, mut hz) = (0.0, 0.0);
    for i in 0..NB {
        let hi = inertia_mul(&data.inertia[i], &data.v[i]);
        h = add3(&h, &hi);
        hx += data.inertia[i][1];
        hz += data.inertia[i][2];
    }
    let cx = hx / model.total_mass;
    let cz = hz / model.total_mass;
    ([h[0], h[1]], h[2] - (cz * h[0] - cx * h[1]))
}

/// The 3x3 base block of `M(q)`: the composite inertia of the whole robot at the hip point,
/// rows and columns `(x_b, z_b, phi_b)`: `[[m, 0, m c_z], [0, m, -m c_x], [m c_z, -m c_x,
/// I_hip]]` [kg, kg m, kg m^2], with `c` the centre of mass relative to the hip point.
///
/// # Panics
/// If `q` does not have length 9.
pub fn base_inertia(model: &Model, data: &mut Data, q: &[f64]) -> [[f64; 3]; 3] {
    let q = as9("q", q);
    positions(model, data, q);
    let mut t = [0.0; 4];
    for i in 0..NB {
        for k in 0..4 {
            t[k] += data.inertia[i][k];
        }
    }
    [[t[0], 0.0, t[2]], [0.0, t[0], -t[1]], [t[2], -t[1], t[3]]]
}

/// Contact-point kinematics of `[heel_R, toe_R, heel_L, toe_L]`: world position [m],
/// velocity [m/s] and the bias acceleration `Jdot v` [m/s^2].
///
/// # Panics
/// If `q` or `v` does not have length 9.
pub fn contact_points<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> &'a [ContactPointState; 4] {
    let (q, v) = (as9("q", q), as9("v", v));
    positions(model, data, q);
    velocities(data, v);
    // Spatial accelerations at zero generalized acceleration and without gravity.
    data.a[0] = data.c[0];
    for i in 1..NB {
        data.a[i] = add3(&data.a[PARENT[i]], &data.c[i]);
    }
    for k in 0..4 {
        let r = contact_offset(model, data, k);
        let b = CONTACT_BODY[k];
        let vb = data.v[b];
        let ab = data.a[b];
        let w = vb[2];
        let vel = [vb[0] + w * r[1], vb[1] - w * r[0]];
        let acc = [
            ab[0] + ab[2] * r[1] + w * vel[1],
            ab[1] - ab[2] * r[0] - w * vel[0],
        ];
        data.contacts[k] = ContactPointState {
            pos: [q[0] + r[0], q[1] + r[1]],
            vel,
            bias_acc: acc,
        };
    }
    &data.contacts
}

/// Contact Jacobian `J_c(q)` (8 x 9): rows `(x, z)` of `[heel_R, toe_R, heel_L, toe_L]`, so a
/// point's world velocity is `J_c v` [m/s] and `D(q) = J_c^T` in eq. (9). Units: [1] on the
/// base translation columns, [m/rad] on the rotation columns.
///
/// # Panics
/// If `q` does not have length 9.
pub fn contact_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> &'a SMatrix<f64, 8, 9> {
    let q = as9("q", q);
    positions(model, data, q);
    // Columns of the other leg are structurally zero (zeroed in Data::new, never written).
    for k in 0..4 {
        let r = contact_offset(model, data, k);
        let (rx, rz) = (2 * k, 2 * k + 1);
        let j = &mut data.jc;
        j[(rx, 0)] = 1.0;
        j[(rx, 1)] = 0.0;
        j[(rx, 2)] = r[1];
        j[(rz, 0)] = 0.0;
        j[(rz, 1)] = 1.0;
        j[(rz, 2)] = -r[0];
        for &b in &LEG_CHAIN[k / 2] {
            let o = data.origin[b];
            j[(rx, b + 2)] = r[1] - o[1];
            j[(rz, b + 2)] = o[0] - r[0];
        }
    }
    &data.jc
}

/// Whether `data` was made for `model` (sizes consistent), as Pinocchio's `checkData`.
pub fn check_data(model: &Model, data: &Data) -> bool {
    data.nv == Model::NV
        && data.nbodies == model.mass.len()
        && data.tau.len() == Model::NV
        && data.contacts.len() == Model::NCONTACTS
}
