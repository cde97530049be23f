//! Rigid-body algorithms: rnea, crba, aba, nonlinear effects, centre of mass, energies.
