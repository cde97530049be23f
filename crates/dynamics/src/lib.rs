//! walkspec-dynamics (under construction: see docs/architecture.md).
