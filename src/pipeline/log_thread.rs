//! Writing a simulated log on a second thread, so that the samples of one block are encoded,
//! compressed and written while the next block is simulated.
//!
//! The simulation copies each block's channels into a frame and sends it down a bounded
//! channel ([`FRAMES_IN_FLIGHT`] frames), so memory stays bounded whatever the length of the
//! log, and a slow disk holds the simulation back instead of queueing blocks. One thread does
//! every write, in the order the frames were sent: the log is byte for byte what writing on the
//! simulating thread gives. Used frames come back on a second channel and are refilled, so a
//! run allocates a few frames, not one a block.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use crate::io::mcap::{ChannelHandle, LogWriter, McapError};

/// Frames queued for the writer thread at most: one being written, one waiting, while the
/// simulation fills the next.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// One block of every channel, in the order of the writer's channel handles.
type Frame = Vec<Vec<f64>>;

/// A [`LogWriter`] owned by a thread of its own; see the module documentation.
pub struct LogThread {
    frames: Option<SyncSender<Frame>>,
    spare: Receiver<Frame>,
    thread: Option<JoinHandle<Result<LogWriter, McapError>>>,
}

/// The writer thread stopped (on an error, which [`LogThread::finish`] returns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriterStopped;

impl LogThread {
    /// Starts the thread with `writer`; each frame holds the samples of `channels`, in order.
    pub fn spawn(mut writer: LogWriter, channels: Vec<ChannelHandle>) -> std::io::Result<Self> {
        let (frames, queued) = sync_channel::<Frame>(FRAMES_IN_FLIGHT);
        let (give_back, spare) = sync_channel::<Frame>(FRAMES_IN_FLIGHT + 1);
        let thread = std::thread::Builder::new()
            .name("gearcm-log-writer".to_string())
            .spawn(move || {
                for frame in queued {
                    for (&channel, samples) in channels.iter().zip(&frame) {
                        writer.write_samples(channel, samples)?;
                    }
                    // The simulation may have stopped taking frames back; then this one is
                    // simply dropped.
                    let _ = give_back.try_send(frame);
                }
                Ok(writer)
            })?;
        Ok(Self {
            frames: Some(frames),
            spare,
            thread: Some(thread),
        })
    }

    /// Queues one block of every channel (in the order of the handles given to
    /// [`LogThread::spawn`]); waits while [`FRAMES_IN_FLIGHT`] frames are queued. Fails once
    /// the writer thread has stopped on an error.
    pub fn write(&mut self, channels: &[&[f64]]) -> Result<(), WriterStopped> {
        let mut frame = self.spare.try_recv().unwrap_or_default();
        frame.resize_with(channels.len(), Vec::new);
        for (kept, samples) in frame.iter_mut().zip(channels) {
            kept.clear();
            kept.extend_from_slice(samples);
        }
        let frames = self.frames.as_ref().ok_or(WriterStopped)?;
        frames.send(frame).map_err(|_| WriterStopped)
    }

    /// Waits for every queued frame to be written and returns the writer, or the error that
    /// stopped the thread. A panic of the thread is resumed here.
    pub fn finish(mut self) -> Result<LogWriter, McapError> {
        self.join()
    }

    fn join(&mut self) -> Result<LogWriter, McapError> {
        drop(self.frames.take());
        let thread = self
            .thread
            .take()
            .expect("the writer thread is joined once");
        match thread.join() {
            Ok(result) => result,
            Err(panic) => std::panic::resume_unwind(panic),
        }
    }
}

impl Drop for LogThread {
    /// Without [`LogThread::finish`] (an error elsewhere), the thread ends and drops its writer,
    /// which removes the temporary file: nothing is left under the log's name.
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.join();
        }
    }
}
