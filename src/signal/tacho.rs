//! A once-per-revolution tachometer.

use std::f64::consts::TAU;

/// Emits one pulse per pinion revolution, when the unwrapped pinion angle crosses
/// `phase + 2 pi n`. The crossing time is interpolated linearly between the two samples that
/// bracket it: with angles theta_0, theta_1 at times t_0, t_1 the pulse is at
/// `t_0 + (theta* - theta_0)/(theta_1 - theta_0) (t_1 - t_0)`. Under a constant angular
/// acceleration alpha at speed omega this is off by at most about `alpha dt^2 / (8 omega)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tachometer {
    phase_rad: f64,
    previous: Option<(f64, f64)>,
    next_revolution: f64,
}

impl Tachometer {
    /// A tachometer whose mark passes at pinion angle `phase_rad` (rad, modulo one turn).
    pub fn new(phase_rad: f64) -> Self {
        Self {
            phase_rad,
            previous: None,
            next_revolution: f64::NAN,
        }
    }

    /// Feeds the sample at `time_s` with pinion angle `angle_rad` (unwrapped) and appends the
    /// pulse times passed since the previous sample to `pulses_s`.
    #[inline]
    pub fn push(&mut self, time_s: f64, angle_rad: f64, pulses_s: &mut Vec<f64>) {
        match self.previous {
            None => {
                // First mark strictly after the first angle.
                self.next_revolution = ((angle_rad - self.phase_rad) / TAU).floor() + 1.0;
            }
            Some((t0, a0)) => loop {
                let mark = self.phase_rad + TAU * self.next_revolution;
                if angle_rad < mark || angle_rad <= a0 {
                    break;
                }
                let fraction = (mark - a0) / (angle_rad - a0);
                pulses_s.push(t0 + fraction * (time_s - t0));
                self.next_revolution += 1.0;
            },
        }
        self.previous = Some((time_s, angle_rad));
    }
}
