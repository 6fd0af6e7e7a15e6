//! The progress bar of long runs (sweeps, Monte Carlo).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar on stderr when it is a terminal and not `quiet`; hidden otherwise.
pub fn bar(jobs: usize, quiet: bool) -> ProgressBar {
    let target = if quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(jobs as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} walks, {elapsed} elapsed, ETA {eta}")
    {
        bar.set_style(style);
    }
    bar
}
