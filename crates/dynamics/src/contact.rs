//! Ground contact laws: spring-damper (eq. 6), Hertz/restitution (eq. 7), tanh friction (eq. 8).
