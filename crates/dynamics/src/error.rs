//! Errors of walkspec-dynamics.
