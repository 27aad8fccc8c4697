//! Study kind `frequency_response` (in development: replaced by its implementation).

use crate::experiment::{Context, StudyError, StudyOutput};

/// Runs the study.
pub fn run(ctx: &Context<'_>) -> Result<StudyOutput, StudyError> {
    Err(ctx.analysis_error("the frequency_response study is being written"))
}
