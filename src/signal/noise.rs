//! Sensor noise.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::SignalError;
use crate::range::non_negative;

/// White Gaussian sensor noise of a given RMS level, reproducible from its seed.
#[derive(Debug, Clone)]
pub struct SensorNoise {
    rng: ChaCha8Rng,
    rms_m_per_s2: f64,
}

impl SensorNoise {
    /// Noise of RMS `rms_m_per_s2` (m/s^2, finite, not negative; 0 gives silence) drawn from a
    /// `ChaCha8Rng` seeded with `seed`.
    ///
    /// ```
    /// use gearcm::signal::SensorNoise;
    /// assert!(SensorNoise::new(0.1, 7).is_ok());
    /// assert!(SensorNoise::new(-0.1, 7).is_err());
    /// ```
    pub fn new(rms_m_per_s2: f64, seed: u64) -> Result<Self, SignalError> {
        non_negative("sensor noise level", rms_m_per_s2)?;
        Ok(Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            rms_m_per_s2,
        })
    }

    /// The RMS level (m/s^2).
    pub fn rms_m_per_s2(&self) -> f64 {
        self.rms_m_per_s2
    }

    /// The next noise sample (m/s^2).
    #[inline]
    pub fn sample(&mut self) -> f64 {
        let z: f64 = StandardNormal.sample(&mut self.rng);
        self.rms_m_per_s2 * z
    }
}
