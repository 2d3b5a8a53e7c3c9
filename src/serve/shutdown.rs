//! Signals: the first SIGTERM or SIGINT stops intake and lets the workers finish what they hold
//! (the service exits 0 within `shutdown_timeout_s`); a second one exits at once (128 + the
//! signal), which is safe because delivery is at least once and the outputs idempotent (what was
//! not done is analysed again at the next start). SIGHUP reloads the baselines.

use std::sync::Arc;

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

use super::Shared;

/// Starts the signal thread.
pub fn install(shared: Arc<Shared>) -> std::io::Result<()> {
    let mut signals = Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("gearcm-serve-signals".into())
        .spawn(move || {
            for signal in signals.forever() {
                if signal == SIGHUP {
                    let _ = shared.reload_baselines();
                    continue;
                }
                if shared.stopping() {
                    let removed = crate::io::cleanup::interrupt();
                    eprintln!(
                        "gearcm serve: second signal, exiting at once ({} temporary file(s) removed; unfinished inputs are analysed at the next start)",
                        removed.len()
                    );
                    std::process::exit(128 + signal);
                }
                eprintln!(
                    "gearcm serve: stopping (intake stopped, draining; a second signal exits at once)"
                );
                shared.stop();
            }
        })?;
    Ok(())
}
