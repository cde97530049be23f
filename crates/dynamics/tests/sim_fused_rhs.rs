//! The motion-driven right-hand side runs one position and velocity pass over the links for
//! everything it needs (contact points, inverse dynamics twice, base inertia) and reuses its
//! last evaluation for the guard and the output sample at a step's end. Every output sample
//! must still be what the stand-alone public functions give at its state, to the last bit:
//! the contact forces from `contact_points` and `Ground::contact`, the base acceleration from
//! `rnea_with_contacts` and `base_inertia`, the torques from `rnea_with_contacts` again.

use nalgebra::{Matrix3, Vector3};
use walkspec_dynamics::{
    Data, Ground, Model, SimOutput, SimParams, Simulator, base_inertia, contact_points,
    rnea_with_contacts,
};
use walkspec_model::Biped;

mod common;
use common::{walk_like, walk_like_start};

#[test]
fn every_sample_is_the_stand_alone_functions_bit_for_bit() {
    let biped = Biped::huang1999();
    let ground = Ground::huang1999();
    let mut sim = Simulator::new(&biped, ground, SimParams::default()).unwrap();
    let base = walk_like_start(&mut sim);
    let mut out = SimOutput::default();
    sim.run_motion_driven(0.0, base, [0.0; 3], 1.0, walk_like, &mut out)
        .expect("walks");
    assert!(out.len() > 900, "{} samples", out.len());
    let model = Model::new(&biped);
    let mut data = Data::new(&model);
    let mut loaded = 0;
    for k in 0..out.len() {
        let (q, v) = (&out.q[k], &out.v[k]);
        let points = *contact_points(&model, &mut data, q, v);
        let mut forces = [[0.0; 2]; 4];
        for (f, p) in forces.iter_mut().zip(&points) {
            *f = ground.contact(p.pos, p.vel).force;
        }
        assert_eq!(forces, out.contact_force[k], "forces at t = {}", out.t[k]);
        if forces.iter().any(|f| f[1] > 0.0) {
            loaded += 1;
        }
        let mut a = out.a[k];
        a[..3].fill(0.0);
        let r = *rnea_with_contacts(&model, &mut data, q, v, &a, &forces);
        let m = base_inertia(&model, q);
        let ab = Matrix3::from_fn(|i, j| m[i][j])
            .cholesky()
            .expect("positive definite")
            .solve(&Vector3::new(-r[0], -r[1], -r[2]));
        a[..3].copy_from_slice(ab.as_slice());
        assert_eq!(a, out.a[k], "accelerations at t = {}", out.t[k]);
        let tau = rnea_with_contacts(&model, &mut data, q, v, &a, &forces);
        assert_eq!(tau[3..], out.tau[k], "torques at t = {}", out.t[k]);
    }
    // The walk-like motion keeps a foot on the ground: the forces were really compared.
    assert!(loaded > out.len() / 2, "{loaded} loaded samples");
}
