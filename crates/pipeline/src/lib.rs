//! walkspec-pipeline (under construction: see docs/architecture.md).
