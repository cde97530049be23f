//! Motion-driven and torque-driven simulation of the biped on the ground.
