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

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::data::{ContactPointState, Data};
use crate::model::{Model, NB, PARENT};
use walkspec_model::core_trig::sin_cos7;
use walkspec_model::{NQ, NV};

/// Foot body index and point of each contact, in the order `[heel_R, toe_R, heel_L, toe_L]`.
const CONTACT_BODY: [usize; 4] = [3, 3, 6, 6];

/// Ancestor bodies of each foot with a revolute joint (the base pitch is handled apart).
const LEG_CHAIN: [[usize; 3]; 2] = [[1, 2, 3], [4, 5, 6]];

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

/// Solves the symmetric 3x3 system `A x = r`, `A` given as `(xx, xz, xw, zz, zw, ww)`, by a
/// stack Cholesky factorization. `A` (the articulated inertia of the base) is positive
/// definite for every finite state; otherwise the result is NaN, as for any non-finite
/// input (never a panic).
#[inline(always)]
fn sym_solve(a: &[f64; 6], r: &[f64; 3]) -> [f64; 3] {
    let [xx, xz, xw, zz, zw, ww] = *a;
    match Matrix3::new(xx, xz, xw, xz, zz, zw, xw, zw, ww).cholesky() {
        Some(chol) => chol.solve(&Vector3::from(*r)).into(),
        None => [f64::NAN; 3],
    }
}

/// Per-call kinematic state, kept in locals (registers and stack) rather than in [`Data`]:
/// the optimiser then folds the structural zeros (hip joints at the reference point, the
/// trunk's base joint) and unrolls the recursions into straight-line code.
#[derive(Clone, Copy)]
struct Pos {
    /// Sine and cosine of each body's absolute pitch.
    sc: [[f64; 2]; NB],
    /// [m] Each body's frame origin (its proximal joint) relative to the hip point.
    origin: [[f64; 2]; NB],
    /// Each body's inertia `(m, m cx, m cz, I_o)` about the hip point.
    inertia: [[f64; 4]; NB],
}

/// Position pass: sines and cosines of the absolute pitches, joint origins, centres of mass
/// and inertias about the hip point.
#[inline(always)]
fn positions(model: &Model, q: &[f64; NQ]) -> Pos {
    let t0 = q[2];
    let t1 = t0 + q[3];
    let t2 = t1 + q[4];
    let t3 = t2 + q[5];
    let t4 = t0 + q[6];
    let t5 = t4 + q[7];
    let t6 = t5 + q[8];
    let th = [t0, t1, t2, t3, t4, t5, t6];
    let sc = sin_cos7(&th);
    let lth = model.thigh_length;
    let lsh = model.shin_length;
    let mut origin = [[0.0; 2]; NB];
    for b in [1, 4] {
        let [s1, c1] = sc[b];
        let knee = [-s1 * lth, -c1 * lth];
        origin[b + 1] = knee;
        let [s2, c2] = sc[b + 1];
        origin[b + 2] = [knee[0] - s2 * lsh, knee[1] - c2 * lsh];
    }
    let mut inertia = [[0.0; 4]; NB];
    for i in 0..NB {
        let [s, c] = sc[i];
        let o = origin[i];
        let [lx, lz] = model.com[i];
        let x = o[0] + c * lx + s * lz;
        let z = o[1] - s * lx + c * lz;
        let m = model.mass[i];
        inertia[i] = [m, m * x, m * z, model.inertia[i] + m * (x * x + z * z)];
    }
    Pos {
        sc,
        origin,
        inertia,
    }
}

/// Velocity pass: spatial velocities and velocity-product accelerations `c_i = v_parent x S qd`
/// (`c_0` is the base's `(-zd phid, xd phid, 0)`).
#[inline(always)]
fn velocities(pos: &Pos, v: &[f64; NV]) -> ([[f64; 3]; NB], [[f64; 3]; NB]) {
    let mut vel = [[0.0; 3]; NB];
    let mut c = [[0.0; 3]; NB];
    vel[0] = [v[0], v[1], v[2]];
    c[0] = [-v[1] * v[2], v[0] * v[2], 0.0];
    for i in 1..NB {
        let p = PARENT[i];
        let o = pos.origin[i];
        let qd = v[i + 2];
        let vp = vel[p];
        c[i] = cross_motion_s(&vp, &o, qd);
        vel[i] = [vp[0] - o[1] * qd, vp[1] + o[0] * qd, vp[2] + qd];
    }
    (vel, c)
}

/// Position `r` (relative to the hip) of contact `k` on its foot.
#[inline(always)]
fn contact_offset(model: &Model, pos: &Pos, k: usize) -> [f64; 2] {
    let b = CONTACT_BODY[k];
    let p = if k.is_multiple_of(2) {
        model.heel
    } else {
        model.toe
    };
    let [s, c] = pos.sc[b];
    let o = pos.origin[b];
    [o[0] + c * p[0] + s * p[1], o[1] - s * p[0] + c * p[1]]
}

/// The recursive Newton-Euler core; `forces` are world-frame contact forces to subtract.
#[inline(always)]
fn rnea_core(
    model: &Model,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
    forces: Option<&[[f64; 2]; 4]>,
) -> [f64; NV] {
    // The passes without `LinkPasses`' copy of `q` (rnea is the hottest kernel).
    let pos = positions(model, q);
    let (vel, c) = velocities(&pos, v);
    rnea_passes(model, &pos, &vel, &c, a, forces)
}

/// The acceleration, force and back passes of the recursive Newton-Euler algorithm from
/// the position and velocity passes' results.
#[inline(always)]
fn rnea_passes(
    model: &Model,
    pos: &Pos,
    vel: &[[f64; 3]; NB],
    c: &[[f64; 3]; NB],
    a: &[f64; NV],
    forces: Option<&[[f64; 2]; 4]>,
) -> [f64; NV] {
    let g = model.gravity;
    let mut acc = [[0.0; 3]; NB];
    acc[0] = [a[0] + c[0][0], a[1] + g + c[0][1], a[2]];
    for i in 1..NB {
        let p = PARENT[i];
        let o = pos.origin[i];
        let qdd = a[i + 2];
        let ap = acc[p];
        let ci = c[i];
        acc[i] = [
            ap[0] + ci[0] - o[1] * qdd,
            ap[1] + ci[1] + o[0] * qdd,
            ap[2] + qdd,
        ];
    }
    let mut f = [[0.0; 3]; NB];
    for i in 0..NB {
        let ine = &pos.inertia[i];
        let h = inertia_mul(ine, &vel[i]);
        let ia = inertia_mul(ine, &acc[i]);
        let vh = cross_force(&vel[i], &h);
        f[i] = add3(&ia, &vh);
    }
    if let Some(fs) = forces {
        for (k, fk) in fs.iter().enumerate() {
            let r = contact_offset(model, pos, k);
            let fb = &mut f[CONTACT_BODY[k]];
            fb[0] -= fk[0];
            fb[1] -= fk[1];
            fb[2] -= r[1] * fk[0] - r[0] * fk[1];
        }
    }
    let mut tau = [0.0; 9];
    // Leaves to root, spelled out so every index is a constant.
    let back = |i: usize, f: &mut [[f64; 3]; NB], tau: &mut [f64; NV]| {
        let fi = f[i];
        tau[i + 2] = s_dot(&pos.origin[i], &fi);
        let p = PARENT[i];
        f[p] = add3(&f[p], &fi);
    };
    back(6, &mut f, &mut tau);
    back(5, &mut f, &mut tau);
    back(4, &mut f, &mut tau);
    back(3, &mut f, &mut tau);
    back(2, &mut f, &mut tau);
    back(1, &mut f, &mut tau);
    tau[0] = f[0][0];
    tau[1] = f[0][1];
    tau[2] = f[0][2];
    tau
}

/// Inverse dynamics (recursive Newton-Euler): the generalized forces
/// `tau = M(q) a + h(q, v)` of eq. (9) without contact forces.
///
/// `q` [m, m, rad x7], `v` [m/s, m/s, rad/s x7], `a` [m/s^2, m/s^2, rad/s^2 x7]. Returns
/// `[f_x [N], f_z [N], n_y [N m] at the hip point, then the six joint torques [N m]]`: the
/// base's entries are the world-frame force and moment the base joint would have to supply.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
) -> &'a [f64; NV] {
    data.tau = rnea_core(model, q, v, a, None);
    &data.tau
}

/// Inverse dynamics with ground contact: `rnea(q, v, a) - D(q) F` with `D = J_c^T`, the
/// generalized forces the actuators (entries 3..9, [N m]) and the base (entries 0..3, [N, N,
/// N m]; zero for a motion consistent with the contact forces) must supply.
///
/// `forces[k] = (f_x, f_z)` [N] is the world-frame force the ground exerts on contact point `k`
/// of `[heel_R, toe_R, heel_L, toe_L]`. The forces are applied to the foot bodies inside the
/// recursion; the Jacobian is not formed.
pub fn rnea_with_contacts<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
    forces: &[[f64; 2]; 4],
) -> &'a [f64; NV] {
    data.tau = rnea_core(model, q, v, a, Some(forces));
    &data.tau
}

/// [`rnea`] and [`contact_points`] at one state from one position and velocity pass over the
/// links (as Pinocchio's `computeAllTerms` fills several quantities of `data` at once): the
/// same bits as the two calls. Units as theirs.
pub fn rnea_and_contact_points<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
) -> (&'a [f64; NV], &'a [ContactPointState; 4]) {
    let passes = LinkPasses::new(model, q, v);
    data.tau = passes.inverse_dynamics(model, a, None);
    data.contacts = passes.contact_points(model);
    (&data.tau, &data.contacts)
}

/// Coriolis, centrifugal and gravity forces `h(q, v) = rnea(q, v, 0)` [N, N, N m x7].
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
) -> &'a [f64; NV] {
    data.nle = rnea_core(model, q, v, &[0.0; 9], None);
    &data.nle
}

/// Joint-space mass matrix `M(q)` of eq. (9) by the composite rigid body algorithm, both
/// triangles filled. Units: [kg] on the translational block, [kg m] between translation and
/// rotation, [kg m^2] between rotations.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64; NQ]) -> &'a SMatrix<f64, NV, NV> {
    let pos = positions(model, q);
    let mut comp = pos.inertia;
    for i in (1..NB).rev() {
        let p = PARENT[i];
        let ci = comp[i];
        for k in 0..4 {
            comp[p][k] += ci[k];
        }
    }
    let m = &mut data.m;
    // Entries between the right and the left leg are structurally zero: they were zeroed in
    // Data::new and nothing ever writes them.
    for i in 1..NB {
        let o = pos.origin[i];
        let s = [-o[1], o[0], 1.0];
        let f = inertia_mul(&comp[i], &s);
        let di = i + 2;
        m[(di, di)] = s_dot(&o, &f);
        let mut j = PARENT[i];
        while j != 0 {
            let x = s_dot(&pos.origin[j], &f);
            m[(di, j + 2)] = x;
            m[(j + 2, di)] = x;
            j = PARENT[j];
        }
        for k in 0..3 {
            m[(di, k)] = f[k];
            m[(k, di)] = f[k];
        }
    }
    let [mt, hx, hz, io] = comp[0];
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

/// Articulated-body state of the backward pass.
struct Articulated {
    ia: [[f64; 6]; NB],
    pa: [[f64; 3]; NB],
    u: [[f64; 3]; NB],
    dinv: [f64; NB],
    uu: [f64; NB],
}

/// One body of the ABA's backward pass: project body `i`'s articulated inertia and bias force
/// across its joint and add them to its parent.
#[inline(always)]
fn aba_backward_step(
    art: &mut Articulated,
    pos: &Pos,
    c: &[[f64; 3]; NB],
    tau: &[f64; NV],
    i: usize,
) {
    let o = pos.origin[i];
    let s = [-o[1], o[0], 1.0];
    let iai = art.ia[i];
    let pai = art.pa[i];
    let u = sym_mul(&iai, &s);
    let di = 1.0 / s_dot(&o, &u);
    let ui = tau[i + 2] - s_dot(&o, &pai);
    art.u[i] = u;
    art.dinv[i] = di;
    art.uu[i] = ui;
    let ud = [u[0] * di, u[1] * di, u[2] * di];
    let iaa = [
        iai[0] - u[0] * ud[0],
        iai[1] - u[0] * ud[1],
        iai[2] - u[0] * ud[2],
        iai[3] - u[1] * ud[1],
        iai[4] - u[1] * ud[2],
        iai[5] - u[2] * ud[2],
    ];
    let ic = sym_mul(&iaa, &c[i]);
    let p = PARENT[i];
    for k in 0..6 {
        art.ia[p][k] += iaa[k];
    }
    for k in 0..3 {
        art.pa[p][k] += pai[k] + ic[k] + ud[k] * ui;
    }
}

/// The articulated-body core; `forces` are world-frame contact forces.
#[inline(always)]
fn aba_core(
    model: &Model,
    q: &[f64; NQ],
    v: &[f64; NV],
    tau: &[f64; NV],
    forces: Option<&[[f64; 2]; 4]>,
) -> [f64; NV] {
    let pos = positions(model, q);
    let (vel, c) = velocities(&pos, v);
    let mut ia = [[0.0; 6]; NB];
    let mut pa = [[0.0; 3]; NB];
    for i in 0..NB {
        let ine = pos.inertia[i];
        ia[i] = [ine[0], 0.0, ine[2], ine[0], -ine[1], ine[3]];
        let h = inertia_mul(&ine, &vel[i]);
        pa[i] = cross_force(&vel[i], &h);
    }
    if let Some(fs) = forces {
        for (k, fk) in fs.iter().enumerate() {
            let r = contact_offset(model, &pos, k);
            let pb = &mut pa[CONTACT_BODY[k]];
            pb[0] -= fk[0];
            pb[1] -= fk[1];
            pb[2] -= r[1] * fk[0] - r[0] * fk[1];
        }
    }
    let mut art = Articulated {
        ia,
        pa,
        u: [[0.0; 3]; NB],
        dinv: [0.0; NB],
        uu: [0.0; NB],
    };
    // Leaf to root, spelled out so every index is a constant and the state stays in
    // registers.
    aba_backward_step(&mut art, &pos, &c, tau, 6);
    aba_backward_step(&mut art, &pos, &c, tau, 5);
    aba_backward_step(&mut art, &pos, &c, tau, 4);
    aba_backward_step(&mut art, &pos, &c, tau, 3);
    aba_backward_step(&mut art, &pos, &c, tau, 2);
    aba_backward_step(&mut art, &pos, &c, tau, 1);
    let Articulated {
        ia,
        pa,
        u: uvec,
        dinv,
        uu,
    } = art;
    let rhs = [tau[0] - pa[0][0], tau[1] - pa[0][1], tau[2] - pa[0][2]];
    let mut acc = [[0.0; 3]; NB];
    acc[0] = sym_solve(&ia[0], &rhs);
    let mut ddq = [0.0; 9];
    ddq[0] = acc[0][0] - c[0][0];
    ddq[1] = acc[0][1] - model.gravity - c[0][1];
    ddq[2] = acc[0][2];
    // Root to leaves, spelled out like the backward pass.
    let fwd = |i: usize, acc: &mut [[f64; 3]; NB], ddq: &mut [f64; NV]| {
        let o = pos.origin[i];
        let ap = add3(&acc[PARENT[i]], &c[i]);
        let u = uvec[i];
        let qdd = (uu[i] - (u[0] * ap[0] + u[1] * ap[1] + u[2] * ap[2])) * dinv[i];
        acc[i] = [ap[0] - o[1] * qdd, ap[1] + o[0] * qdd, ap[2] + qdd];
        ddq[i + 2] = qdd;
    };
    fwd(1, &mut acc, &mut ddq);
    fwd(2, &mut acc, &mut ddq);
    fwd(3, &mut acc, &mut ddq);
    fwd(4, &mut acc, &mut ddq);
    fwd(5, &mut acc, &mut ddq);
    fwd(6, &mut acc, &mut ddq);
    ddq
}

/// Forward dynamics (articulated body algorithm): the accelerations `a` solving
/// `M(q) a + h(q, v) = tau` [m/s^2, m/s^2, rad/s^2 x7], with `tau` [N, N, N m x7] laid out as
/// [`rnea`]'s result (base entries are zero for an unactuated floating base).
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
    tau: &[f64; NV],
) -> &'a [f64; NV] {
    data.ddq = aba_core(model, q, v, tau, None);
    &data.ddq
}

/// Forward dynamics with ground contact: the accelerations solving
/// `M(q) a + h(q, v) = tau + D(q) F` [m/s^2, m/s^2, rad/s^2 x7]; `forces` as in
/// [`rnea_with_contacts`] [N].
pub fn aba_with_contacts<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
    tau: &[f64; NV],
    forces: &[[f64; 2]; 4],
) -> &'a [f64; NV] {
    data.ddq = aba_core(model, q, v, tau, Some(forces));
    &data.ddq
}

/// First moment `sum m_i c_i` [kg m] of the bodies about the hip point.
#[inline(always)]
fn first_moment(pos: &Pos) -> [f64; 2] {
    let (mut hx, mut hz) = (0.0, 0.0);
    for i in 0..NB {
        hx += pos.inertia[i][1];
        hz += pos.inertia[i][2];
    }
    [hx, hz]
}

/// [m] World position `(x, z)` of the whole robot's centre of mass.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64; NQ]) -> [f64; 2] {
    let h = first_moment(&positions(model, q));
    data.com = [
        q[0] + h[0] / model.total_mass,
        q[1] + h[1] / model.total_mass,
    ];
    data.com
}

/// [J] Kinetic energy `v^T M(q) v / 2`.
pub fn kinetic_energy(model: &Model, q: &[f64; NQ], v: &[f64; NV]) -> f64 {
    let pos = positions(model, q);
    let (vel, _) = velocities(&pos, v);
    let mut e = 0.0;
    for i in 0..NB {
        let vi = vel[i];
        let h = inertia_mul(&pos.inertia[i], &vi);
        e += vi[0] * h[0] + vi[1] * h[1] + vi[2] * h[2];
    }
    0.5 * e
}

/// [J] Gravitational potential energy `g sum m_i z_i`, zero when the centre of mass is at
/// `z = 0`.
pub fn potential_energy(model: &Model, q: &[f64; NQ]) -> f64 {
    let h = first_moment(&positions(model, q));
    model.gravity * (model.total_mass * q[1] + h[1])
}

/// Momentum of the whole robot: linear momentum `(p_x, p_z)` [kg m/s] and angular momentum
/// about +y at the centre of mass [kg m^2/s].
pub fn momentum(model: &Model, q: &[f64; NQ], v: &[f64; NV]) -> ([f64; 2], f64) {
    let pos = positions(model, q);
    let (vel, _) = velocities(&pos, v);
    let mut h = [0.0; 3];
    for i in 0..NB {
        h = add3(&h, &inertia_mul(&pos.inertia[i], &vel[i]));
    }
    let fm = first_moment(&pos);
    let cx = fm[0] / model.total_mass;
    let cz = fm[1] / model.total_mass;
    ([h[0], h[1]], h[2] - (cz * h[0] - cx * h[1]))
}

/// The 3x3 base block of `M(q)`: the composite inertia of the whole robot at the hip point,
/// rows and columns `(x_b, z_b, phi_b)`: `[[m, 0, m c_z], [0, m, -m c_x], [m c_z, -m c_x,
/// I_hip]]` [kg, kg m, kg m^2], with `c` the centre of mass relative to the hip point.
pub fn base_inertia(model: &Model, q: &[f64; NQ]) -> [[f64; 3]; 3] {
    base_inertia_of(&positions(model, q))
}

/// [`base_inertia`] from the position pass.
#[inline(always)]
fn base_inertia_of(pos: &Pos) -> [[f64; 3]; 3] {
    let mut t = [0.0; 4];
    for i in 0..NB {
        for k in 0..4 {
            t[k] += pos.inertia[i][k];
        }
    }
    [[t[0], 0.0, t[2]], [0.0, t[0], -t[1]], [t[2], -t[1], t[3]]]
}

/// Contact-point kinematics of `[heel_R, toe_R, heel_L, toe_L]`: world position [m],
/// velocity [m/s] and the bias acceleration `Jdot v` [m/s^2].
pub fn contact_points<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
    v: &[f64; NV],
) -> &'a [ContactPointState; 4] {
    data.contacts = LinkPasses::new(model, q, v).contact_points(model);
    &data.contacts
}

/// The contact points' states from the position and velocity passes (`q` for the base's
/// position).
#[inline(always)]
fn contact_states(
    model: &Model,
    pos: &Pos,
    vel: &[[f64; 3]; NB],
    c: &[[f64; 3]; NB],
    q: &[f64; NQ],
) -> [ContactPointState; 4] {
    // Spatial accelerations at zero generalized acceleration and without gravity.
    let mut acc = [[0.0; 3]; NB];
    acc[0] = c[0];
    for i in 1..NB {
        acc[i] = add3(&acc[PARENT[i]], &c[i]);
    }
    let mut out = [ContactPointState::default(); 4];
    for k in 0..4 {
        let r = contact_offset(model, pos, k);
        let b = CONTACT_BODY[k];
        let vb = vel[b];
        let ab = acc[b];
        let w = vb[2];
        let pv = [vb[0] + w * r[1], vb[1] - w * r[0]];
        let pa = [
            ab[0] + ab[2] * r[1] + w * pv[1],
            ab[1] - ab[2] * r[0] - w * pv[0],
        ];
        out[k] = ContactPointState {
            pos: [q[0] + r[0], q[1] + r[1]],
            vel: pv,
            bias_acc: pa,
        };
    }
    out
}

/// The position and velocity passes at one state `(q, v)`, done once and shared by
/// everything asked at that state: the contact points, inverse dynamics (the motion-driven
/// right-hand side's twice at an output sample) and the base inertia. [`contact_points`] and
/// [`rnea_and_contact_points`] are these passes and the methods; [`rnea`] and
/// [`rnea_with_contacts`] run the same passes without the copy of `q`.
#[derive(Clone, Copy)]
pub(crate) struct LinkPasses {
    pos: Pos,
    vel: [[f64; 3]; NB],
    c: [[f64; 3]; NB],
    q: [f64; NQ],
}

impl LinkPasses {
    /// The passes at `q` [m, m, rad x7], `v` [m/s, m/s, rad/s x7].
    #[inline(always)]
    pub(crate) fn new(model: &Model, q: &[f64; NQ], v: &[f64; NV]) -> Self {
        let pos = positions(model, q);
        let (vel, c) = velocities(&pos, v);
        LinkPasses { pos, vel, c, q: *q }
    }

    /// [`contact_points`] at this state.
    #[inline(always)]
    pub(crate) fn contact_points(&self, model: &Model) -> [ContactPointState; 4] {
        contact_states(model, &self.pos, &self.vel, &self.c, &self.q)
    }

    /// [`rnea_with_contacts`] at this state with accelerations `a`, contact forces `forces`.
    #[inline]
    pub(crate) fn rnea_with_contacts(
        &self,
        model: &Model,
        a: &[f64; NV],
        forces: &[[f64; 2]; 4],
    ) -> [f64; NV] {
        self.inverse_dynamics(model, a, Some(forces))
    }

    /// Inverse dynamics at this state with accelerations `a`, less the contact `forces` if
    /// any ([`rnea`], [`rnea_with_contacts`]).
    #[inline(always)]
    fn inverse_dynamics(
        &self,
        model: &Model,
        a: &[f64; NV],
        forces: Option<&[[f64; 2]; 4]>,
    ) -> [f64; NV] {
        rnea_passes(model, &self.pos, &self.vel, &self.c, a, forces)
    }

    /// [`base_inertia`] at this state.
    #[inline]
    pub(crate) fn base_inertia(&self) -> [[f64; 3]; 3] {
        base_inertia_of(&self.pos)
    }
}

/// Contact Jacobian `J_c(q)` (8 x 9): rows `(x, z)` of `[heel_R, toe_R, heel_L, toe_L]`, so a
/// point's world velocity is `J_c v` [m/s] and `D(q) = J_c^T` in eq. (9). Units: [1] on the
/// base translation columns, [m/rad] on the rotation columns.
pub fn contact_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64; NQ],
) -> &'a SMatrix<f64, 8, 9> {
    let pos = positions(model, q);
    let j = &mut data.jc;
    // Columns of the other leg are structurally zero (zeroed in Data::new, never written).
    for k in 0..4 {
        let r = contact_offset(model, &pos, k);
        let (rx, rz) = (2 * k, 2 * k + 1);
        j[(rx, 0)] = 1.0;
        j[(rx, 1)] = 0.0;
        j[(rx, 2)] = r[1];
        j[(rz, 0)] = 0.0;
        j[(rz, 1)] = 1.0;
        j[(rz, 2)] = -r[0];
        for &b in &LEG_CHAIN[k / 2] {
            let o = pos.origin[b];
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
