//! The progress bar of long runs.

use indicatif::{ProgressBar, ProgressStyle};

/// Runs of fewer steps show no bar.
const MIN_STEPS: usize = 2000;
/// The bar moves every this many steps.
const EVERY: usize = 200;

pub struct Progress(Option<ProgressBar>);

impl Progress {
    /// A bar over `n_steps` when `enabled` and the run is long.
    pub fn new(enabled: bool, n_steps: usize) -> Result<Progress, String> {
        if !(enabled && n_steps >= MIN_STEPS) {
            return Ok(Progress(None));
        }
        let b = ProgressBar::new(n_steps as u64);
        b.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps {msg}")
                .map_err(|e| e.to_string())?
                .progress_chars("=> "),
        );
        Ok(Progress(Some(b)))
    }

    /// After step `step` (0-based).
    pub fn stepped(&self, step: usize) {
        if let Some(b) = &self.0 {
            if step.is_multiple_of(EVERY) {
                b.set_position(step as u64);
            }
        }
    }

    /// Remove the bar.
    pub fn finish(self) {
        if let Some(b) = self.0 {
            b.finish_and_clear();
        }
    }
}
