//! Time integrators: RK4, semi-implicit Euler, adaptive embedded Runge-Kutta.
