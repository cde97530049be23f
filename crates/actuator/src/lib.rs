//! walkspec-actuator (under construction: see docs/architecture.md).
