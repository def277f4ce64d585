//! Progress bars for long map builds.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How a long computation reports progress.
#[derive(Clone, Debug, Default)]
pub enum Progress {
    /// A bar on stderr when the work is expected to take over about a second; indicatif hides it
    /// by itself when stderr is not a terminal.
    #[default]
    Auto,
    /// No bar.
    Hidden,
    /// The caller's bar: its length is set to the number of work units and it is advanced
    /// (and finished) by the computation.
    Bar(ProgressBar),
}

/// Work expected to take longer than this (in nanoseconds) gets a bar under [`Progress::Auto`].
pub const AUTO_BAR_THRESHOLD_NS: f64 = 1e9;

/// One running computation's bar, if any.
pub(crate) struct Work {
    bar: Option<ProgressBar>,
}

impl Work {
    /// Starts reporting `units` work units expected to take `estimate_ns` of single-core time.
    pub(crate) fn start(progress: &Progress, units: u64, estimate_ns: f64, what: &str) -> Self {
        let threads = rayon::current_num_threads().max(1) as f64;
        let bar = match progress {
            Progress::Hidden => None,
            Progress::Bar(b) => {
                b.set_length(units);
                Some(b.clone())
            }
            Progress::Auto => {
                if estimate_ns / threads > AUTO_BAR_THRESHOLD_NS {
                    let b =
                        ProgressBar::with_draw_target(Some(units), ProgressDrawTarget::stderr());
                    if let Ok(style) = ProgressStyle::with_template(
                        "{msg} {wide_bar} {pos}/{len} rows, {eta} left",
                    ) {
                        b.set_style(style);
                    }
                    b.set_message(what.to_string());
                    Some(b)
                } else {
                    None
                }
            }
        };
        Self { bar }
    }

    /// The bar to advance, if any.
    pub(crate) fn bar(&self) -> Option<&ProgressBar> {
        self.bar.as_ref()
    }

    /// Finishes the bar.
    pub(crate) fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}
