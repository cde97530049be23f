//! The per-call workspace `Data`: every buffer the algorithms write.
