//! walkspec-gait (under construction: see docs/architecture.md).
