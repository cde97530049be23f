//! walkspec-zmp (under construction: see docs/architecture.md).
