//! Where the feature stage reads a log from: an MCAP file ([`LogReader`]) or a run kept in
//! memory ([`Recording`]), behind one [`LogSource`] trait, so that both go through the same
//! windows and extractor.

use crate::io::mcap::{ChannelInfo, LogMetadata, LogReader, McapError};

use super::recording::Recording;

/// A log of `gearcm.VibrationBlock` channels: names, metadata and the samples block by block.
pub trait LogSource {
    /// The log's name in feature tables and verdicts (its path for a file).
    fn name(&self) -> String;
    /// The sampled channels.
    fn channels(&self) -> &[ChannelInfo];
    /// Topics of other schemas (named in messages).
    fn other_topics(&self) -> &[String];
    /// The `gearcm` metadata record, if any.
    fn metadata(&self) -> Option<&LogMetadata>;
    /// Time of sample 0 (ns since the Unix epoch), where the log gives it.
    fn start_time_ns(&self) -> Option<u64>;
    /// Hands every block, in log order, to `block(channel, first_sample_index, samples)`; a
    /// gap or overlap is handed to `gap` (and reading goes on); any other error ends it.
    fn for_each_block<E: From<McapError>>(
        &self,
        block: impl FnMut(usize, u64, &[f32]) -> Result<(), E>,
        gap: impl FnMut(&McapError),
    ) -> Result<(), E>;

    /// Index of the channel with `topic`.
    fn channel_index(&self, topic: &str) -> Option<usize> {
        self.channels().iter().position(|c| c.topic == topic)
    }
}

impl LogSource for LogReader {
    fn name(&self) -> String {
        self.path().display().to_string()
    }
    fn channels(&self) -> &[ChannelInfo] {
        LogReader::channels(self)
    }
    fn other_topics(&self) -> &[String] {
        LogReader::other_topics(self)
    }
    fn metadata(&self) -> Option<&LogMetadata> {
        LogReader::metadata(self)
    }
    fn start_time_ns(&self) -> Option<u64> {
        LogReader::start_time_ns(self)
    }
    fn for_each_block<E: From<McapError>>(
        &self,
        mut block: impl FnMut(usize, u64, &[f32]) -> Result<(), E>,
        mut gap: impl FnMut(&McapError),
    ) -> Result<(), E> {
        for b in self.blocks()? {
            match b {
                Ok(b) => block(b.channel, b.first_sample_index, &b.samples)?,
                Err(e) if e.is_discontinuity() => gap(&e),
                Err(e) => return Err(e.into()),
            }
        }
        Ok(())
    }
}

impl LogSource for Recording {
    fn name(&self) -> String {
        Recording::name(self).to_string()
    }
    fn channels(&self) -> &[ChannelInfo] {
        Recording::channels(self)
    }
    fn other_topics(&self) -> &[String] {
        &[]
    }
    fn metadata(&self) -> Option<&LogMetadata> {
        Some(Recording::metadata(self))
    }
    fn start_time_ns(&self) -> Option<u64> {
        Some(0)
    }
    fn for_each_block<E: From<McapError>>(
        &self,
        mut block: impl FnMut(usize, u64, &[f32]) -> Result<(), E>,
        _gap: impl FnMut(&McapError),
    ) -> Result<(), E> {
        for (channel, samples) in self.samples().iter().enumerate() {
            block(channel, 0, samples)?;
        }
        Ok(())
    }
}
