//! What a source hands the workers: a complete input ([`Job`]), through a bounded queue
//! ([`Intake`]) that blocks the source when it is full (backpressure: a source stops reading
//! rather than memory growing).
//!
//! A source is a thread that finds complete inputs and offers them ([`Source::run`]). The inbox
//! ([`super::inbox::Inbox`]) offers files once they are complete. The MQTT source of the next
//! phase fits the same shape: it appends each asset's blocks to a write-ahead MCAP segment,
//! fsyncs before the acknowledgement, and offers a segment as a job once it closes (so the
//! workers, the lake sink and the checkpoint stay as they are, and a redelivered block lands in
//! a segment whose content id is already done).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use sha2::{Digest, Sha256};

use super::Shared;

/// A complete input to analyse.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Job {
    /// Where it is.
    pub path: PathBuf,
    /// Its name in the rows (`file`): the path relative to the inbox, `/`-separated.
    pub name: String,
    /// Its asset.
    pub asset: String,
    /// Its content id ([`content_id`]).
    pub content: String,
}

/// A thread that offers complete inputs to the workers.
pub trait Source: Send {
    /// Its kind, as `/api/v1/status` lists it (`inbox`).
    fn kind(&self) -> &'static str;
    /// Finds inputs and offers them to `intake` until the service stops.
    fn run(&mut self, intake: &Intake);
}

/// The content id of a file: the first 128 bits of its SHA-256, in hex. Two files with the same
/// bytes have the same id (and so the same part names in the lake).
pub fn content_id(path: &Path) -> std::io::Result<String> {
    let mut file = std::fs::File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 20];
    loop {
        let n = file.read(&mut buffer)?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
    }
    let digest = hasher.finalize();
    Ok(digest[..16].iter().map(|b| format!("{b:02x}")).collect())
}

/// The bounded queue between the sources and the workers.
#[derive(Debug, Clone)]
pub struct Intake {
    tx: SyncSender<Job>,
    shared: Arc<Shared>,
}

/// The workers' end of the queue.
pub type JobQueue = Arc<Mutex<Receiver<Job>>>;

/// A queue of at most `capacity` waiting jobs.
pub fn queue(capacity: usize, shared: Arc<Shared>) -> (Intake, JobQueue) {
    let (tx, rx) = sync_channel(capacity);
    (Intake { tx, shared }, Arc::new(Mutex::new(rx)))
}

impl Intake {
    /// The service the source feeds.
    pub fn shared(&self) -> &Arc<Shared> {
        &self.shared
    }

    /// Hands `job` to the workers, waiting while the queue is full. False when the service
    /// stops first (the job is not taken; a later start finds it again).
    pub fn offer(&self, mut job: Job) -> bool {
        loop {
            if self.shared.stopping() {
                return false;
            }
            match self.tx.try_send(job) {
                Ok(()) => {
                    self.shared.metrics.backlog_files.inc();
                    return true;
                }
                Err(TrySendError::Full(j)) => {
                    job = j;
                    std::thread::sleep(Duration::from_millis(20));
                }
                Err(TrySendError::Disconnected(_)) => return false,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::content_id;

    #[test]
    fn the_content_id_is_the_head_of_the_sha256() {
        // FIPS 180-2, appendix B.1: SHA-256("abc") = ba7816bf 8f01cfea 414140de 5dae2223
        // b00361a3 96177a9c b410ff61 f20015ad; the id is its first 128 bits.
        let path = std::env::temp_dir().join(format!("gearcm-content-id-{}", std::process::id()));
        std::fs::write(&path, b"abc").unwrap();
        assert_eq!(
            content_id(&path).unwrap(),
            "ba7816bf8f01cfea414140de5dae2223"
        );
        std::fs::remove_file(&path).unwrap();
    }
}
