//! The FMUs' log messages, per thread.
//!
//! The `fmi` crate passes every message an FMU logs (through its
//! `fmi2CallbackLogger`) to the `log` crate, with the instance's name as
//! the target. [`capture`] installs a `log` logger that keeps them, per
//! thread, until [`take`] (an FMU logs on the thread that called it, so a
//! thread's messages are those of its own calls): what the campaign's rows
//! name when an FMU refuses a run. A program that installed its own `log`
//! logger first keeps it, and then no message is captured.

use std::cell::RefCell;

thread_local! {
    static LOGGED: RefCell<Vec<(String, String)>> = const { RefCell::new(Vec::new()) };
}

/// The `fmi` crate marks the FMUs' messages with this module path.
const FROM_FMU: &str = "logger";

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }

    fn log(&self, record: &log::Record<'_>) {
        if record.module_path() == Some(FROM_FMU) {
            let message = (record.target().to_owned(), record.args().to_string());
            LOGGED.with(|l| l.borrow_mut().push(message));
        }
    }

    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capture (once per process); `false` if another `log`
/// logger was installed before it.
pub fn capture() -> bool {
    static INSTALLED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *INSTALLED.get_or_init(|| {
        let ok = log::set_logger(&CAPTURE).is_ok();
        if ok {
            log::set_max_level(log::LevelFilter::Info);
        }
        ok
    })
}

/// Forgets this thread's messages.
pub fn clear() {
    LOGGED.with(|l| l.borrow_mut().clear());
}

/// This thread's messages since the last [`clear`] or [`take`], as
/// `(instance name, message)`, and forgets them.
pub fn take() -> Vec<(String, String)> {
    LOGGED.with(|l| std::mem::take(&mut *l.borrow_mut()))
}
