//! A run kept in memory: what an MCAP log of it would hold for the feature stage (channels of
//! `f32` samples and the `gearcm` metadata), without a file.

use crate::io::mcap::{ChannelInfo, LogMetadata, SCHEMA_NAME};

/// The channels and metadata of a simulated run, in memory.
#[derive(Debug, Clone)]
pub struct Recording {
    name: String,
    metadata: LogMetadata,
    channels: Vec<ChannelInfo>,
    samples: Vec<Vec<f32>>,
}

impl Recording {
    /// An empty recording called `name` (its name in feature tables).
    pub fn new(name: &str, metadata: LogMetadata) -> Self {
        Self {
            name: name.to_string(),
            metadata,
            channels: Vec::new(),
            samples: Vec::new(),
        }
    }

    /// Adds a channel; returns its index.
    pub fn add_channel(&mut self, topic: &str, unit: &str, sample_rate_hz: f64) -> usize {
        self.channels.push(ChannelInfo {
            topic: topic.to_string(),
            unit: unit.to_string(),
            sample_rate_hz,
            schema_name: SCHEMA_NAME.to_string(),
            message_count: None,
        });
        self.samples.push(Vec::new());
        self.channels.len() - 1
    }

    /// Appends samples to `channel`, each rounded to the nearest `f32` as a log stores it. A
    /// sample that is not finite as `f32` is refused (its index and value) and nothing of the
    /// call is kept, as in a log.
    pub fn push(&mut self, channel: usize, samples: &[f64]) -> Result<(), (u64, f64)> {
        let stored = &mut self.samples[channel];
        if let Some(k) = samples.iter().position(|&s| !(s as f32).is_finite()) {
            return Err((stored.len() as u64 + k as u64, samples[k]));
        }
        stored.extend(samples.iter().map(|&s| s as f32));
        Ok(())
    }

    /// The recording's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its metadata.
    pub fn metadata(&self) -> &LogMetadata {
        &self.metadata
    }

    /// Its channels.
    pub fn channels(&self) -> &[ChannelInfo] {
        &self.channels
    }

    /// The samples of each channel.
    pub fn samples(&self) -> &[Vec<f32>] {
        &self.samples
    }
}
