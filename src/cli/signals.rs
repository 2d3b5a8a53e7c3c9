//! SIGINT and SIGTERM: stop, remove the temporaries, exit 128 + the signal (130, 143).
//!
//! A signal ends a process without running destructors, so the hidden temporary files of
//! [`crate::io::atomic::AtomicFile`] and the staging folder of `generate` would stay. The
//! handler is a thread that `signal-hook` wakes from its async-signal-safe handler; it calls
//! [`crate::io::cleanup::interrupt`] (which removes every registered temporary and keeps new
//! ones from being made) and exits. Final files already renamed into place are complete, as
//! always; the run's other outputs are not written.
//!
//! `signal-hook` (named with `ctrlc` in the Rust CLI book's chapter on signals; its registry
//! crate also underlies tokio's signal handling) is used rather than `ctrlc` because it tells
//! which signal came, for the exit code, and handles SIGTERM without a feature flag.

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

/// Starts the handler thread.
pub(crate) fn install() -> std::io::Result<()> {
    let mut signals = Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("gearcm-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let removed = crate::io::cleanup::interrupt();
                let name = if signal == SIGINT {
                    "SIGINT"
                } else {
                    "SIGTERM"
                };
                errln!(
                    "error: stopped by {name}; {} temporary file(s) removed",
                    removed.len()
                );
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}
