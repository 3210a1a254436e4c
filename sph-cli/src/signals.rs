//! The signals that end a run gracefully: SIGINT (Ctrl-C), SIGTERM (what
//! `timeout`, batch schedulers and systemd send) and SIGHUP (a closed
//! terminal). The first one asks the run loop to stop at the next step
//! boundary and write its summary; a second one ends the process at once
//! (frames are written atomically, so what is on disk stays complete).

use std::sync::Arc;
#[cfg(unix)]
use std::sync::atomic::AtomicBool;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The signals handled, with their names.
#[cfg(unix)]
const HANDLED: [(i32, &str); 3] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
    (signal_hook::consts::SIGHUP, "SIGHUP"),
];

/// Which handled signal arrived, if any.
#[derive(Clone, Debug)]
pub struct Signals {
    last: Arc<AtomicUsize>,
}

impl Signals {
    /// Installs the handlers. Where they cannot be installed the signals
    /// keep their default action (the process ends; atomic writes keep the
    /// directory readable) and a note says so.
    pub fn install() -> Self {
        let last = Arc::new(AtomicUsize::new(0));
        #[cfg(unix)]
        {
            let armed = Arc::new(AtomicBool::new(false));
            for (sig, name) in HANDLED {
                // The shutdown goes first: it acts only once `armed` is set,
                // that is on the second signal.
                let ok =
                    signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, armed.clone())
                        .and_then(|_| signal_hook::flag::register(sig, armed.clone()))
                        .and_then(|_| {
                            signal_hook::flag::register_usize(sig, last.clone(), sig as usize)
                        });
                if let Err(e) = ok {
                    crate::note(&format!(
                        "warning: cannot handle {name} ({e}); it will end the run without a summary"
                    ));
                }
            }
        }
        Signals { last }
    }

    /// The signal that arrived (the last one, if several), as its number.
    pub fn received(&self) -> Option<i32> {
        match self.last.load(Ordering::SeqCst) {
            0 => None,
            s => i32::try_from(s).ok(),
        }
    }
}

/// The name of a signal number, e.g. `SIGTERM`.
pub fn name(sig: i32) -> String {
    #[cfg(unix)]
    if let Some((_, n)) = HANDLED.iter().find(|(s, _)| *s == sig) {
        return (*n).to_owned();
    }
    format!("signal {sig}")
}

/// The conventional exit status of a process ended by `sig`: 128 + its
/// number (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP).
pub fn exit_status(sig: i32) -> u8 {
    u8::try_from(128 + sig).unwrap_or(128)
}
