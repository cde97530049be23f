//! The immutable multibody `Model` built from a `walkspec_model::Biped`.
