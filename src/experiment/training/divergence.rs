//! A run whose loss turns NaN or ∞ has diverged: it stops there, before
//! its next checkpoint, so the last one on disk is a good one.

use crate::{Error, Result};
use std::path::Path;

/// `loss`, or the error that stops a diverged run: the loss is NaN or ∞
/// at `step`, and the `checkpoint` on disk (written before it) is kept.
pub(super) fn finite_loss(loss: f64, step: usize, checkpoint: &Path) -> Result<f64> {
    if loss.is_finite() {
        return Ok(loss);
    }
    Err(Error::invalid(
        "training",
        format!(
            "the loss turned {loss} at step {step} (diverged: try a smaller --lr or reward scale); the last \
             checkpoint, {}, is kept as it was",
            checkpoint.display()
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_loss_stops_the_run_naming_the_step_and_the_kept_checkpoint() {
        let dir = Path::new("out/run.checkpoint");
        assert_eq!(finite_loss(0.25, 10, dir).unwrap(), 0.25);
        for bad in [f64::NAN, f64::INFINITY] {
            let e = finite_loss(bad, 1234, dir).unwrap_err().to_string();
            assert!(
                e.contains("step 1234") && e.contains("out/run.checkpoint") && e.contains("kept"),
                "{e}"
            );
        }
    }
}
