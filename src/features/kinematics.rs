//! The gear pair and shaft speed known for a window, and tacholess speed detection.

use super::FeatureError;
use super::tsa::check_pulses;
use crate::spectrum::{WelchSpectrum, hann_peak};

/// How the pinion shaft speed is known.
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedSource {
    /// The pinion shaft turns at a constant frequency (Hz).
    Constant {
        /// Pinion shaft rotation frequency `f_p` (Hz).
        pinion_shaft_hz: f64,
    },
    /// A tachometer gives one pulse per pinion revolution.
    Tacho {
        /// Pulse times (s) on the run's clock (the run's first sample at 0), strictly increasing.
        pulse_times_s: Vec<f64>,
    },
    /// Neither: the speed is detected in each window's spectrum.
    Tacholess,
}

/// The gear pair (when known) and the source of the pinion shaft speed.
///
/// The pinion carries `z_p` teeth and turns at `f_p`; the gear carries `z_g` teeth and turns at
/// `f_g = f_p z_p / z_g`; the mesh frequency is `f_m = z_p f_p` (Hz). Without `z_p` the mesh
/// is unknown and the features are given in orders of the shaft (or of a detected line).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    pinion_teeth: Option<u32>,
    gear_teeth: Option<u32>,
    speed: SpeedSource,
}

/// The fewest teeth accepted: with fewer, the sidebands `h z +- 1` coincide with mesh orders.
pub const MIN_TEETH: u32 = 3;

impl Kinematics {
    /// Validated kinematics: tooth counts at least [`MIN_TEETH`], a constant speed finite and
    /// positive, tacho pulses finite and strictly increasing (at least two).
    ///
    /// ```
    /// use gearcm::features::{Kinematics, SpeedSource};
    /// let ok = Kinematics::new(Some(22), Some(133), SpeedSource::Constant { pinion_shaft_hz: 25.0 });
    /// assert!(ok.is_ok());
    /// let bad = Kinematics::new(Some(22), Some(133), SpeedSource::Constant { pinion_shaft_hz: -1.0 });
    /// assert!(bad.is_err());
    /// ```
    pub fn new(
        pinion_teeth: Option<u32>,
        gear_teeth: Option<u32>,
        speed: SpeedSource,
    ) -> Result<Self, FeatureError> {
        for (member, teeth) in [("pinion", pinion_teeth), ("gear", gear_teeth)] {
            if let Some(t) = teeth
                && t < MIN_TEETH
            {
                return Err(FeatureError::Teeth {
                    member,
                    teeth: t,
                    min: MIN_TEETH,
                });
            }
        }
        match &speed {
            SpeedSource::Constant { pinion_shaft_hz } => {
                if !(pinion_shaft_hz.is_finite() && *pinion_shaft_hz > 0.0) {
                    return Err(FeatureError::ShaftSpeed {
                        pinion_shaft_hz: *pinion_shaft_hz,
                    });
                }
            }
            SpeedSource::Tacho { pulse_times_s } => check_pulses(pulse_times_s)?,
            SpeedSource::Tacholess => {}
        }
        Ok(Self {
            pinion_teeth,
            gear_teeth,
            speed,
        })
    }

    /// Pinion tooth count `z_p`, if known.
    pub fn pinion_teeth(&self) -> Option<u32> {
        self.pinion_teeth
    }

    /// Gear tooth count `z_g`, if known.
    pub fn gear_teeth(&self) -> Option<u32> {
        self.gear_teeth
    }

    /// The speed source.
    pub fn speed(&self) -> &SpeedSource {
        &self.speed
    }

    /// Mesh frequency `z_p f_p` (Hz) for a pinion shaft frequency, when `z_p` is known.
    pub fn mesh_frequency_hz(&self, pinion_shaft_hz: f64) -> Option<f64> {
        self.pinion_teeth.map(|z| z as f64 * pinion_shaft_hz)
    }

    /// Gear shaft frequency `f_p z_p / z_g` (Hz), when both tooth counts are known.
    pub fn gear_shaft_hz(&self, pinion_shaft_hz: f64) -> Option<f64> {
        match (self.pinion_teeth, self.gear_teeth) {
            (Some(zp), Some(zg)) => Some(pinion_shaft_hz * zp as f64 / zg as f64),
            _ => None,
        }
    }
}

/// A harmonic family found in an amplitude spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectedLine {
    /// Frequency of the family's fundamental (Hz), fitted to the lines it explains; the
    /// fundamental itself need not carry a line.
    pub frequency_hz: f64,
    /// Interpolated amplitude of the family's strongest line (units).
    pub amplitude: f64,
    /// That amplitude over the median amplitude of the searched band.
    pub prominence: f64,
    /// Harmonic number of the strongest line (1: the fundamental).
    pub strongest_harmonic: u32,
    /// Lines of the spectrum the family explains.
    pub lines_matched: usize,
    /// Lines found in the spectrum (local maxima at least [`MIN_LINE_PROMINENCE`] times the
    /// band median).
    pub lines_found: usize,
}

/// Lowest prominence (amplitude over the median amplitude of the searched band) of a spectral
/// line taken as evidence: 4, i.e. 12 dB above the floor. For Gaussian noise a Welch power bin
/// averaged over `K` segments is `chi^2_{2K} / (2K)` times its mean, so a noise bin passes 16 times
/// the median power with probability `exp(-16 ln 2) = 1.5e-5` for `K = 1` (an exponential) and
/// below `1e-20` for the three or more segments of [`super::ExtractorConfig::for_window`].
pub const MIN_LINE_PROMINENCE: f64 = 4.0;

/// Largest distance (Welch bins) between a line's interpolated frequency and the nearest
/// harmonic `h f` for the line to count as explained by `f`.
const MATCH_TOLERANCE_BINS: f64 = 0.25;
/// Extra weight `mu` on the evidence a family would explain by chance (see [`detect_fundamental`]).
const CHANCE_MARGIN: f64 = 0.5;
/// Standard deviations `lambda` of chance evidence a family must exceed.
const CHANCE_SIGMAS: f64 = 3.0;
/// The strongest lines whose subharmonics `F/n` are tried as fundamentals.
const SEED_LINES: usize = 8;

/// A line of the spectrum: interpolated frequency (bins), amplitude and weight `ln(A/floor)`.
#[derive(Debug, Clone, Copy)]
struct Line {
    bin: f64,
    amplitude: f64,
    weight: f64,
}

/// Evidence sums of a set of lines: `W = sum w`, `W2 = sum w^2`.
#[derive(Debug, Clone, Copy, Default)]
struct Evidence {
    sum: f64,
    sum_sq: f64,
}

impl Evidence {
    fn of<'a>(lines: impl Iterator<Item = &'a Line>) -> Self {
        lines.fold(Self::default(), |e, l| Self {
            sum: e.sum + l.weight,
            sum_sq: e.sum_sq + l.weight * l.weight,
        })
    }
}

/// The harmonic number of `line` under the fundamental `f` (bins) when it explains it.
///
/// `h = max(1, round(F / f))` with `1/f` given as `inv_f`, rounded by adding and subtracting
/// `2^52` (nearest, ties to even; exact for `0 <= F/f < 2^51`), which is cheaper than
/// `f64::round` on the baseline target.
#[inline(always)]
fn harmonic_of(line: &Line, f: f64, inv_f: f64) -> Option<f64> {
    const MAGIC: f64 = 4_503_599_627_370_496.0; // 2^52
    let h = ((line.bin * inv_f + MAGIC) - MAGIC).max(1.0);
    ((line.bin - h * f).abs() <= MATCH_TOLERANCE_BINS).then_some(h)
}

/// The family of the fundamental `f` (bins) on `lines`: the weight it explains, the lines it
/// explains, and their least-squares fundamental `sum w h F / sum w h^2` (`f` when none).
#[derive(Debug, Clone, Copy)]
struct Family {
    explained: f64,
    matched: usize,
    fitted: f64,
}

fn family(lines: &[Line], f: f64) -> Family {
    let (mut explained, mut num, mut den, mut matched) = (0.0, 0.0, 0.0, 0);
    let inv_f = 1.0 / f;
    for l in lines {
        if let Some(h) = harmonic_of(l, f, inv_f) {
            explained += l.weight;
            num += l.weight * h * l.bin;
            den += l.weight * h * h;
            matched += 1;
        }
    }
    Family {
        explained,
        matched,
        fitted: if den > 0.0 { num / den } else { f },
    }
}

/// Chance-corrected score of the fundamental `f` (bins) explaining the weight `explained` of
/// lines with evidence `all`.
fn score_of(explained: f64, all: Evidence, f: f64) -> f64 {
    let c = (2.0 * MATCH_TOLERANCE_BINS / f).min(1.0);
    explained
        - (1.0 + CHANCE_MARGIN) * c * all.sum
        - CHANCE_SIGMAS * (c * (1.0 - c) * all.sum_sq).sqrt()
}

/// Chance-corrected score of the fundamental `f` (bins) on `lines` with evidence `all`.
fn family_score(lines: &[Line], all: Evidence, f: f64) -> f64 {
    score_of(family(lines, f).explained, all, f)
}

/// The fundamental of the harmonic family that best explains the lines of a Hann amplitude
/// spectrum, searched between `min_hz` and `max_hz`; `None` when no line stands out.
///
/// 1. Lines: local maxima between `min_hz` and the last bin at least [`MIN_LINE_PROMINENCE`]
///    times the median amplitude `m` of those bins, each refined by Hann interpolation
///    ([`hann_peak`]) to a frequency `F_i` (bins) and an amplitude `A_i`, weighted
///    `w_i = ln(A_i / m)`.
/// 2. Families: for each of the eight strongest lines and `n = 1, 2, ...` while `F/n` is at
///    least `min_hz`, the candidate `f = F/n`. A line is explained by `f` when it lies within
///    `tau = 1/4` bin of a harmonic `h f`. With `E(f)` the weight explained, `W = sum w_i`,
///    `W2 = sum w_i^2` and `c = 2 tau / f` the share of the axis a comb of spacing `f` covers
///    (the probability that an unrelated line is explained by chance), the score is
///    `s(f) = E(f) - (1 + mu) c W - lambda sqrt(c (1 - c) W2)`, `mu = 1/2`, `lambda = 3`: the
///    evidence above what chance would explain, less three standard deviations of that chance
///    evidence. Low fundamentals cover more of the axis, so a comb of many weak, scattered lines
///    does not win on noise; a pure mesh family `f_m, 2 f_m, ...` is explained as well by `f_m`
///    as by any `f_m / k`, and `f_m` wins (its coverage is the smallest). Each candidate is refitted
///    once by least squares over the lines it explains (`f = sum w h F / sum w h^2`) and the better
///    of the two kept; ties go to the higher frequency.
/// 3. Subharmonic check: with `f_1` the best family and `R` the lines it leaves unexplained,
///    each `f_1 / k` (`k >= 2`, down to `min_hz`) is scored on `R` alone with the same formula
///    (`E`, `W`, `W2` over `R`); the best positive score replaces `f_1` by `f_1 / k`. So a shaft
///    line at `f_s` beside mesh lines at `32 f_s` and `64 f_s` gives `f_s`, while a mesh family
///    with nothing between its harmonics keeps `f_m`.
/// 4. The result is refitted over every line it explains.
///
/// Only candidates up to `max_hz` are kept. The search is for the shaft: a fundamental whose
/// family explains the strong lines, not the strongest line.
pub fn detect_fundamental(
    spectrum: &WelchSpectrum,
    min_hz: f64,
    max_hz: f64,
) -> Option<DetectedLine> {
    let a = &spectrum.amplitude;
    let df = spectrum.frequency_step_hz;
    if spectrum.segments_used == 0 || a.len() < 8 {
        return None;
    }
    let last = a.len() - 1;
    let k_min = ((min_hz / df).ceil() as usize).max(1);
    let k_max = ((max_hz / df).floor() as usize).min(last);
    if k_min >= k_max {
        return None;
    }
    let mut band: Vec<f64> = a[k_min..=last].to_vec();
    let top = band.iter().copied().fold(0.0, f64::max);
    if !(top > 0.0 && top.is_finite()) {
        return None;
    }
    let mid = band.len() / 2;
    let median = *band.select_nth_unstable_by(mid, f64::total_cmp).1;
    // A floor of 1e-12 of the largest bin stands for round-off on noiseless signals.
    let floor = median.max(1e-12 * top);
    let threshold = MIN_LINE_PROMINENCE * floor;
    let mut lines: Vec<Line> = Vec::new();
    for j in k_min..last {
        if a[j] >= threshold && a[j] > a[j - 1] && a[j] >= a[j + 1] {
            let p = hann_peak(a, df, j as f64 * df, 0)?;
            lines.push(Line {
                bin: p.frequency_hz / df,
                amplitude: p.amplitude,
                weight: (p.amplitude / floor).ln(),
            });
        }
    }
    if lines.is_empty() {
        return None;
    }
    let all = Evidence::of(lines.iter());
    let mut seeds: Vec<&Line> = lines.iter().collect();
    seeds.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
    seeds.truncate(SEED_LINES);
    let (lo, hi) = (k_min as f64, k_max as f64);
    let mut best: Option<(f64, f64)> = None; // (score, fundamental in bins)
    for seed in seeds {
        let mut n = 1.0;
        while seed.bin / n >= lo {
            let f = seed.bin / n;
            n += 1.0;
            if f > hi {
                continue;
            }
            let fam = family(&lines, f);
            let mut cand = (score_of(fam.explained, all, f), f);
            let g = fam.fitted;
            if fam.matched >= 2 && g >= lo && g <= hi {
                let s = family_score(&lines, all, g);
                if s >= cand.0 {
                    cand = (s, g);
                }
            }
            best = match best {
                Some(b) if !(cand.0 > b.0 || (cand.0 == b.0 && cand.1 > b.1)) => Some(b),
                _ => Some(cand),
            };
        }
    }
    let (score, mut f) = best?;
    if score <= 0.0 {
        return None;
    }
    // Subharmonic check on the lines the family leaves unexplained.
    let rest: Vec<Line> = lines
        .iter()
        .filter(|l| harmonic_of(l, f, 1.0 / f).is_none())
        .copied()
        .collect();
    if !rest.is_empty() {
        let rest_ev = Evidence::of(rest.iter());
        let mut sub: Option<(f64, f64)> = None;
        let mut k = 2.0;
        while f / k >= lo {
            let s = family_score(&rest, rest_ev, f / k);
            if s > 0.0 && sub.is_none_or(|b| s > b.0) {
                sub = Some((s, k));
            }
            k += 1.0;
        }
        if let Some((_, k)) = sub {
            f /= k;
        }
    }
    let fam = family(&lines, f);
    let (f, matched) = (fam.fitted, fam.matched);
    let strongest = lines
        .iter()
        .filter_map(|l| harmonic_of(l, f, 1.0 / f).map(|h| (l, h)))
        .max_by(|x, y| x.0.amplitude.total_cmp(&y.0.amplitude))?;
    Some(DetectedLine {
        frequency_hz: f * df,
        amplitude: strongest.0.amplitude,
        prominence: strongest.0.amplitude / floor,
        strongest_harmonic: strongest.1 as u32,
        lines_matched: matched,
        lines_found: lines.len(),
    })
}

/// Harmonics summed by [`harmonic_sum`].
const SEARCH_HARMONICS: usize = 3;

/// Sum of the amplitudes of harmonics 1..=3 of `f_hz` read within a search radius growing with
/// the harmonic number (`1 + h * extra` bins).
pub(crate) fn harmonic_sum(spectrum: &WelchSpectrum, f_hz: f64, extra: usize) -> f64 {
    (1..=SEARCH_HARMONICS)
        .filter_map(|h| spectrum.peak_near(h as f64 * f_hz, 1 + h * extra))
        .map(|p| p.amplitude)
        .sum()
}
