//! walkspec-spline (under construction: see docs/architecture.md).
