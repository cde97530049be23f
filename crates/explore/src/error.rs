//! The explorer's errors: each names the space-file field, the value and what is allowed.

/// What went wrong in an exploration.
#[derive(Debug, thiserror::Error)]
pub enum ExploreError {
    /// The space file is not valid RON for a [`crate::Space`].
    #[error("space file, line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A field has a value outside its allowed range.
    #[error("space file: `{field}` = {value} is invalid: must be {allowed}")]
    InvalidField {
        /// The field, as written in the space file (`search.population`, `parameters.H_ao`).
        field: String,
        /// The value found.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A name that is not one of the allowed ones.
    #[error("space file: `{field}` names `{name}`, which is not one of: {allowed}")]
    UnknownName {
        /// The field holding the name.
        field: String,
        /// The name found.
        name: String,
        /// The allowed names.
        allowed: String,
    },
    /// Fields that contradict each other.
    #[error("space file: `{field}` contradicts itself: {detail}")]
    Contradiction {
        /// The fields involved.
        field: String,
        /// Why.
        detail: String,
    },
    /// The base walk (or the robot, ground, motors) cannot be used.
    #[error("{0}")]
    Inputs(String),
    /// No candidate met the constraints.
    #[error(
        "no feasible walk among the {evaluated} candidates evaluated: `{constraint}` removed the most ({removed} of them){others}"
    )]
    NothingFeasible {
        /// Candidates evaluated.
        evaluated: usize,
        /// The constraint that removed the most candidates.
        constraint: String,
        /// How many it removed.
        removed: usize,
        /// The other constraints' counts, in words (may be empty).
        others: String,
    },
    /// The run stopped early as asked ([`crate::Options::max_new_batches`]); rerunning
    /// continues from the journal.
    #[error("stopped after {batches} new batches (rerun to continue)")]
    Stopped {
        /// New batches evaluated before stopping.
        batches: usize,
    },
    /// Reading or writing the exploration directory failed.
    #[error("{path}: {message}")]
    Io {
        /// The file or directory.
        path: String,
        /// What failed.
        message: String,
    },
}

impl ExploreError {
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: f64,
        allowed: impl Into<String>,
    ) -> Self {
        ExploreError::InvalidField {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// Whether this error is the user's input (exit code 2) rather than a run that found
    /// nothing or failed (exit code 1).
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            ExploreError::Parse { .. }
                | ExploreError::InvalidField { .. }
                | ExploreError::UnknownName { .. }
                | ExploreError::Contradiction { .. }
                | ExploreError::Inputs(_)
        )
    }
}
