//! Block-wise generation of the synthetic channels.

use super::noise::SensorNoise;
use super::tacho::Tachometer;
use super::transfer::{ForceMix, TransferPath};
use crate::dynamics::{Drive, DteAccumulator, DteStatistics, MeshExcitation, Simulator};
use crate::range::non_negative;

/// One block of generated channels, all of the same length except the tachometer pulses.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Block {
    /// Index of the first sample of the block since the start of the run.
    pub first_sample_index: u64,
    /// Housing acceleration at the sensor, noise included (m/s^2).
    pub accel_m_per_s2: Vec<f64>,
    /// Dynamic transmission error (m).
    pub dte_m: Vec<f64>,
    /// Mesh force (N).
    pub mesh_force_n: Vec<f64>,
    /// Pinion angle (rad, unwrapped).
    pub pinion_angle_rad: Vec<f64>,
    /// Tachometer pulse times that fell inside the block (s).
    pub tacho_pulse_times_s: Vec<f64>,
}

impl Block {
    /// Number of samples in the block.
    pub fn len(&self) -> usize {
        self.dte_m.len()
    }

    /// Whether the block holds no sample.
    pub fn is_empty(&self) -> bool {
        self.dte_m.is_empty()
    }

    fn clear(&mut self) {
        self.accel_m_per_s2.clear();
        self.dte_m.clear();
        self.mesh_force_n.clear();
        self.pinion_angle_rad.clear();
        self.tacho_pulse_times_s.clear();
    }
}

/// What a sensor would see, generated block by block from a running [`Simulator`]:
/// housing acceleration = transfer path (force mix of the bearing forces) + sensor noise, plus
/// the DTE, mesh force, pinion angle and tachometer channels. The generator holds only the
/// simulator state and filter memories; memory does not grow with the duration.
pub struct SignalGenerator<E: MeshExcitation, D: Drive> {
    simulator: Simulator<E, D>,
    mix: ForceMix,
    path: TransferPath,
    noise: SensorNoise,
    tacho: Tachometer,
    transient_s: f64,
    dte: DteAccumulator,
    next_index: u64,
    /// Scratch of one block: the force into the transfer path (N) and the sample times (s).
    force_n: Vec<f64>,
    time_s: Vec<f64>,
}

impl<E: MeshExcitation, D: Drive> SignalGenerator<E, D> {
    /// A generator over `simulator`. `path` must be designed for the simulator's sample rate
    /// (checked: the rates must agree to 1e-9 relative). DTE statistics skip the first
    /// `transient_s` seconds (start-up transient).
    pub fn new(
        simulator: Simulator<E, D>,
        mix: ForceMix,
        path: TransferPath,
        noise: SensorNoise,
        tacho: Tachometer,
        transient_s: f64,
    ) -> Result<Self, super::SignalError> {
        let fs = simulator.sample_rate_hz();
        if ((path.sample_rate_hz() - fs) / fs).abs() > 1e-9 {
            return Err(super::SignalError::SampleRateMismatch {
                path_hz: path.sample_rate_hz(),
                simulator_hz: fs,
            });
        }
        non_negative("start-up transient", transient_s)?;
        Ok(Self {
            simulator,
            mix,
            path,
            noise,
            tacho,
            transient_s,
            dte: DteAccumulator::new(),
            next_index: 0,
            force_n: Vec::new(),
            time_s: Vec::new(),
        })
    }

    /// Fills `block` with the next `len` samples, reusing its buffers.
    ///
    /// The work is done stage by stage over the block (dynamics, transfer path, noise,
    /// tachometer, DTE statistics) rather than all stages per sample: each stage runs in its own
    /// tight loop and the results are bit for bit those of the per-sample order, since every
    /// stage sees its inputs in the same order and does the same arithmetic on them.
    pub fn next_block(&mut self, block: &mut Block, len: usize) {
        block.clear();
        block.first_sample_index = self.next_index;
        self.force_n.clear();
        self.time_s.clear();
        for _ in 0..len {
            let s = self.simulator.step();
            self.force_n.push(self.mix.force_n(&s));
            self.time_s.push(s.time_s);
            block.dte_m.push(s.dte_m);
            block.mesh_force_n.push(s.mesh_force_n);
            block.pinion_angle_rad.push(s.pinion_angle_rad);
        }
        self.path
            .process_block(&self.force_n, &mut block.accel_m_per_s2);
        for accel in &mut block.accel_m_per_s2 {
            *accel += self.noise.sample();
        }
        for (&t, &angle) in self.time_s.iter().zip(&block.pinion_angle_rad) {
            self.tacho.push(t, angle, &mut block.tacho_pulse_times_s);
        }
        // Time only grows, so the samples after the transient are a tail of the block.
        let settled = self.time_s.partition_point(|&t| !(t >= self.transient_s));
        for &dte in &block.dte_m[settled..] {
            self.dte.push(dte);
        }
        self.next_index += len as u64;
    }

    /// DTE statistics after the transient so far; `None` before the transient has passed.
    pub fn dte_statistics(&self) -> Option<DteStatistics> {
        self.dte.statistics()
    }

    /// The simulator.
    pub fn simulator(&self) -> &Simulator<E, D> {
        &self.simulator
    }
}
