//! The progress bar of long commands: the command line's observer of the
//! library's [`Progress`] reports, drawn on stderr and hidden by `--quiet`
//! or when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nmopso::run::Progress;

/// A bar counting `unit`s (iterations, runs), and whether warnings are
/// silenced (`--quiet`).
pub struct Bar(ProgressBar, bool);

impl Bar {
    pub fn new(unit: &str, quiet: bool) -> Bar {
        if quiet {
            return Bar(ProgressBar::hidden(), true);
        }
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
        let template = format!(
            "{{spinner}} [{{elapsed_precise}}] {{bar:30}} {{pos}}/{{len}} {unit}  ETA {{eta}}  {{prefix}} {{msg}}"
        );
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        Bar(bar, false)
    }
}

impl Progress for Bar {
    fn start(&self, total: u64, note: &str) {
        self.0.set_length(total);
        self.0.set_prefix(note.to_string());
    }
    fn tick(&self, message: &str) {
        self.0.inc(1);
        self.0.set_message(message.to_string());
    }
    fn warn(&self, message: &str) {
        if !self.1 {
            self.0.suspend(|| nmopso::note!("{message}"));
        }
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}
