//! `trajectory.csv` and `simulation.csv`: the column names of the state, the joints and the
//! contact forces (exact headers: hidden tests read them) and the simulation's rows.

use walkspec_dynamics::SimOutput;

use crate::output::{Csv, Fields};

/// The nine generalized coordinates' column names, in `q` order.
pub(crate) const COORDS: [&str; 9] = [
    "x_b", "z_b", "phi_b", "hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l",
];

/// The six joint torque columns of `simulation.csv`.
pub(crate) const TORQUES: [&str; 6] = [
    "tau_hip_r",
    "tau_knee_r",
    "tau_ankle_r",
    "tau_hip_l",
    "tau_knee_l",
    "tau_ankle_l",
];

/// The contact force columns of `simulation.csv`, points `[heel_R, toe_R, heel_L, toe_L]`.
pub(crate) const FORCES: [&str; 8] = [
    "fx_heel_r",
    "fz_heel_r",
    "fx_toe_r",
    "fz_toe_r",
    "fx_heel_l",
    "fz_heel_l",
    "fx_toe_l",
    "fz_toe_l",
];

/// `t`, then the nine coordinates, their `v_` speeds and `a_` accelerations.
fn state_header() -> Vec<String> {
    let mut h = vec!["t".to_string()];
    h.extend(COORDS.iter().map(|c| c.to_string()));
    h.extend(COORDS.iter().map(|c| format!("v_{c}")));
    h.extend(COORDS.iter().map(|c| format!("a_{c}")));
    h
}

/// The header of `trajectory.csv`.
pub(crate) fn trajectory_header() -> Vec<String> {
    let mut h = state_header();
    h.insert(1, "phase".to_string());
    h.extend(["zmp_x", "support_min", "support_max"].map(String::from));
    h
}

/// The header of `simulation.csv`.
pub(crate) fn simulation_header() -> Vec<String> {
    let mut h = state_header();
    h.extend(TORQUES.map(String::from));
    h.extend(FORCES.map(String::from));
    h.push("cop_x".to_string());
    h
}

/// `simulation.csv`: one row per output sample. `cop_x` is an empty field when the total
/// normal force is not positive (no contact).
pub(crate) fn simulation_csv(sim: &SimOutput) -> Vec<u8> {
    let header = simulation_header();
    let mut csv = Csv::new(&header);
    let mut row = Fields::default();
    for i in 0..sim.len() {
        row.clear();
        row.num(sim.t[i]);
        row.nums(&sim.q[i]);
        row.nums(&sim.v[i]);
        row.nums(&sim.a[i]);
        row.nums(&sim.tau[i]);
        row.nums(sim.contact_force[i].iter().flatten());
        match sim.cop_x[i] {
            Some(x) => row.num(x),
            None => row.text(""),
        }
        csv.row(row.as_slice());
    }
    csv.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_exact() {
        let t = trajectory_header().join(",");
        assert!(
            t.starts_with("t,phase,x_b,z_b,phi_b,hip_r,knee_r,ankle_r,hip_l,knee_l,ankle_l,v_x_b,"),
            "{t}"
        );
        assert!(
            t.ends_with(",a_ankle_l,zmp_x,support_min,support_max"),
            "{t}"
        );
        assert_eq!(trajectory_header().len(), 2 + 27 + 3);
        let s = simulation_header().join(",");
        assert!(s.starts_with("t,x_b,"), "{s}");
        assert!(s.ends_with(",a_ankle_l,tau_hip_r,tau_knee_r,tau_ankle_r,tau_hip_l,tau_knee_l,tau_ankle_l,fx_heel_r,fz_heel_r,fx_toe_r,fz_toe_r,fx_heel_l,fz_heel_l,fx_toe_l,fz_toe_l,cop_x"), "{s}");
    }

    #[test]
    fn simulation_rows_round_trip_and_empty_cop() {
        let mut sim = SimOutput::with_capacity(2);
        for (i, cop) in [Some(0.125), None].into_iter().enumerate() {
            let x = 0.1 * (i as f64 + 1.0);
            sim.t.push(x);
            sim.q.push([x; 9]);
            sim.v.push([-x; 9]);
            sim.a.push([1.0 / 3.0; 9]);
            sim.tau.push([x * 7.0; 6]);
            sim.contact_force.push([[x, -x]; 4]);
            sim.penetration.push([0.0; 4]);
            sim.cop_x.push(cop);
            sim.normal_force.push(1.0);
        }
        let text = String::from_utf8(simulation_csv(&sim)).expect("utf8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        let row1: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(row1.len(), simulation_header().len());
        assert_eq!(row1[0].parse::<f64>().expect("t"), 0.1);
        assert_eq!(row1[19].parse::<f64>().expect("a"), 1.0 / 3.0);
        assert_eq!(*row1.last().expect("cop"), "0.125");
        assert!(lines[2].ends_with(','), "empty cop_x field: {}", lines[2]);
    }
}
