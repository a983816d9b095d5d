//! Progress of a long command on stderr: an indicatif bar or spinner, only when stderr is a
//! terminal (piped or captured output stays as it was), and drawn only once the work has taken
//! [`SHOW_AFTER`], so that quick runs print nothing extra.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Wall time before a bar first appears.
pub const SHOW_AFTER: Duration = Duration::from_millis(700);

/// A bar or spinner; every method does nothing when stderr is not a terminal. Safe to update
/// from several threads.
pub struct Progress {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: AtomicBool,
}

impl Progress {
    /// A bar over `total` units, drawn with an indicatif `template`
    /// (`"maneuver {bar:40} {pos}/{len} s"`).
    pub fn bar(total: u64, template: &str) -> Progress {
        Progress::new(Some(total), template)
    }

    /// A spinner (no known end), drawn with `template` (`"settle {spinner} {msg}"`).
    pub fn spinner(template: &str) -> Progress {
        Progress::new(None, template)
    }

    fn new(total: Option<u64>, template: &str) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::with_draw_target(total, ProgressDrawTarget::hidden());
            if let Ok(style) = ProgressStyle::with_template(template) {
                b.set_style(style);
            }
            b
        });
        Progress {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    /// Whether stderr is a terminal (else nothing is drawn).
    pub fn on_terminal(&self) -> bool {
        self.bar.is_some()
    }

    /// The bar, made visible once [`SHOW_AFTER`] has passed.
    fn visible(&self) -> Option<&ProgressBar> {
        let b = self.bar.as_ref()?;
        if !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() >= SHOW_AFTER
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            b.set_draw_target(ProgressDrawTarget::stderr());
        }
        Some(b)
    }

    /// Move to `pos` units.
    pub fn set(&self, pos: u64) {
        if let Some(b) = self.visible() {
            b.set_position(pos);
        }
    }

    /// Advance by `n` units.
    pub fn inc(&self, n: u64) {
        if let Some(b) = self.visible() {
            b.inc(n);
        }
    }

    /// Set the `{msg}` text (and tick a spinner).
    pub fn message(&self, msg: String) {
        if let Some(b) = self.visible() {
            b.set_message(msg);
            b.tick();
        }
    }

    /// Run `f` (printing to stdout or stderr) with the bar out of the way.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.bar {
            Some(b) => b.suspend(f),
            None => f(),
        }
    }

    /// Stop, leaving the bar's last state on the terminal.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }

    /// Stop and erase the bar.
    pub fn clear(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Drop for Progress {
    /// A bar left unfinished (an error return) is erased, so the error stands alone.
    fn drop(&mut self) {
        if let Some(b) = &self.bar {
            if !b.is_finished() {
                b.finish_and_clear();
            }
        }
    }
}
