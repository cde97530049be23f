//! Cross-check of the multibody core against Pinocchio 4.1 on the same robot
//! (`../shared/peers/models/biped7.urdf` beside the repository, joints reordered to the
//! project's order): rnea, nonlinear effects, crba, aba, centre of mass, contact Jacobian and rnea with contact
//! forces at fixed random states. The numbers and the script that made them are in
//! `tests/data/`.

use walkspec_dynamics::{
    Data, Model, aba, center_of_mass, contact_jacobian, crba, nonlinear_effects, rnea,
    rnea_with_contacts,
};
use walkspec_model::Biped;

/// Relative tolerance: both sides are double-precision recursions over 7 bodies with entries
/// of order 1-600; the observed differences are <= 4e-16 relative (1.1e-14 for aba, which
/// divides by articulated inertias), so 1e-12 leaves a 100x margin while any convention error
/// (sign, order, reference point) shows up at order 1e-2.
const TOL: f64 = 1e-12;

struct State {
    fields: Vec<(String, Vec<f64>)>,
}

impl State {
    fn get(&self, name: &str) -> &[f64] {
        &self
            .fields
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("field {name} missing"))
            .1
    }

    /// A nine-entry field (q, v, a, tau), its length checked once here.
    fn get9(&self, name: &str) -> [f64; 9] {
        let x = self.get(name);
        x.try_into()
            .unwrap_or_else(|_| panic!("field {name} has {} entries, not 9", x.len()))
    }
}

fn states() -> Vec<State> {
    let text = include_str!("data/pinocchio_reference.txt");
    let mut out: Vec<State> = Vec::new();
    for line in text.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        if line.starts_with("state") {
            out.push(State { fields: Vec::new() });
            continue;
        }
        let mut it = line.split_whitespace();
        let name = it.next().unwrap().to_string();
        let vals: Vec<f64> = it.map(|t| t.parse().unwrap()).collect();
        out.last_mut().unwrap().fields.push((name, vals));
    }
    assert_eq!(out.len(), 6, "reference file holds 6 states");
    out
}

/// Asserts agreement and returns the largest error relative to the scale.
fn check(what: &str, ours: &[f64], theirs: &[f64]) -> f64 {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    let scale = theirs.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let mut worst = 0.0_f64;
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!(
            (a - b).abs() <= TOL * scale,
            "{what}[{i}]: ours {a} vs Pinocchio {b} (scale {scale})"
        );
        worst = worst.max((a - b).abs() / scale);
    }
    worst
}

#[test]
fn matches_pinocchio_at_reference_states() {
    let model = Model::new(&Biped::huang1999());
    let mut data = Data::new(&model);
    let mut worst = [0.0_f64; 7];
    for (k, s) in states().iter().enumerate() {
        let (q, v, a) = (&s.get9("q"), &s.get9("v"), &s.get9("a"));
        worst[0] = worst[0].max(check(
            &format!("state {k} rnea"),
            rnea(&model, &mut data, q, v, a),
            s.get("rnea"),
        ));
        worst[1] = worst[1].max(check(
            &format!("state {k} nle"),
            nonlinear_effects(&model, &mut data, q, v),
            s.get("nle"),
        ));
        let m = crba(&model, &mut data, q);
        let mut rows = Vec::new();
        for i in 0..9 {
            for j in 0..9 {
                rows.push(m[(i, j)]);
            }
        }
        worst[2] = worst[2].max(check(&format!("state {k} crba"), &rows, s.get("crba")));
        worst[3] = worst[3].max(check(
            &format!("state {k} aba"),
            aba(&model, &mut data, q, v, &s.get9("tau_in")),
            s.get("aba"),
        ));
        worst[4] = worst[4].max(check(
            &format!("state {k} com"),
            &center_of_mass(&model, &mut data, q),
            s.get("com"),
        ));
        let j = contact_jacobian(&model, &mut data, q);
        let mut rows = Vec::new();
        for i in 0..8 {
            for c in 0..9 {
                rows.push(j[(i, c)]);
            }
        }
        worst[5] = worst[5].max(check(
            &format!("state {k} contact jacobian"),
            &rows,
            s.get("jc"),
        ));
        let fl = s.get("forces");
        let forces = [
            [fl[0], fl[1]],
            [fl[2], fl[3]],
            [fl[4], fl[5]],
            [fl[6], fl[7]],
        ];
        worst[6] = worst[6].max(check(
            &format!("state {k} rnea with contacts"),
            rnea_with_contacts(&model, &mut data, q, v, a, &forces),
            s.get("rnea_forces"),
        ));
    }
    eprintln!(
        "largest error vs Pinocchio, relative to each result's scale: rnea {:.1e}, nle {:.1e}, \
         crba {:.1e}, aba {:.1e}, com {:.1e}, contact jacobian {:.1e}, rnea with contacts {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6]
    );
}
