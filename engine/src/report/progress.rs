//! Terminal progress bars, in one style for every command.
//!
//! indicatif draws only when stderr is a terminal, so logs and tests stay clean.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where bars draw: stderr when `visible`, else nowhere.
pub fn target(visible: bool) -> ProgressDrawTarget {
    if visible {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    }
}

/// A single bar of `len` steps on stderr (hidden unless `visible`), drawn with `template` (an
/// indicatif template with `{bar}`, `{pos}`, `{len}`, `{eta}`, `{msg}`...).
pub fn bar(len: u64, visible: bool, template: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), target(visible));
    bar.set_style(style(template));
    bar
}

/// The bars' style with `template`.
pub fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .expect("progress templates are valid")
        .progress_chars("=> ")
}
