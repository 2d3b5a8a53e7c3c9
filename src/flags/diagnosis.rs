//! The diagnosis: which gear, which indicators moved and by how much, and what the pattern is
//! consistent with, in plain words.
//!
//! The rules work on the *typical* deviation of each monitored feature over a channel's
//! windows (its median `z`) and were set on labelled logs of `gearcm generate` (the detection
//! study, `gearcm study detection`, reports how well they tell the classes apart):
//!
//! * **Local tooth fault** (crack, spall, broken tooth): a local fault adds a once-per-revolution
//!   event to the synchronous average of its gear, so the TSA difference-signal kurtosis `FM4`,
//!   `NA4` and `M6A` of that shaft rise (Zakrajsek, Townsend and Decker 1993). The faulty gear
//!   is the shaft whose TSA metrics and sidebands (spaced at its shaft frequency around the mesh
//!   harmonics) rose most.
//! * **Broken tooth** against crack or spall: losing tooth height takes load off the tooth for
//!   its whole mesh, amplitude-modulating the mesh at the shaft frequency, so the envelope line
//!   at the shaft frequency (`envelope_amplitude_o1`) rises to the danger level, which cracks
//!   and spalls of the labelled sets never reach. This is checked before the modification
//!   rule: a broken tooth also raises the energy ratio far above FM4.
//! * **Root crack** against **spall**: a crack weakens its tooth over the whole engagement, so
//!   the strongest event of the difference signal reaches into the neighbouring tooth pitch
//!   (`event_spread` from [`CRACK_SPREAD`]); a spall weakens it only where the contact crosses
//!   the spall (below). A value above [`BACKGROUND_SPREAD`] is the healthy background's and
//!   leaves the kind undecided.
//! * **Modification deviation** (shift or relief differing from design): the tooth-mesh
//!   excitation changes on every tooth alike, so the mesh harmonics, RMS, crest factor or FM0
//!   move, and the non-mesh (difference) energy relative to the regular signal changes far more
//!   than FM4: `energy_ratio` deviates by more than [`MODIFICATION_RATIO`] times the largest
//!   local-fault deviation, or the local indicators stay below the alert level.
//!
//! * **Without tooth counts** (measured logs whose features are in orders of a detected shaft
//!   line, or of a given shaft speed; the baseline's [`ChannelBasis::teeth`] is `None`), the mesh
//!   and gear-shaft columns are null and neither gear can be named. The verdict then says what
//!   moved (the indicators, their direction and size against the baseline at the window's
//!   operating point) and whether the pattern is **once per revolution** of that shaft or
//!   **broadband**. The synchronous average keeps what repeats every revolution and averages the
//!   rest down (by the square root of the revolutions averaged), so a local fault on something
//!   turning with the shaft (a gear tooth, a bearing race) moves its kurtosis indicators `FM4`,
//!   `NA4`, `NA4*`, `M6A` (or the envelope line at its first order) beyond the alert level and
//!   further than it moves the raw signal's RMS, crest factor and kurtosis: once per revolution.
//!   A broadband change (load path, lubrication, distributed wear, sensor mounting) moves the raw
//!   signal's indicators at least as far. (Without tooth counts the mesh harmonics stay in the
//!   difference signal, so added noise also moves `FM4`: a sinusoid's kurtosis of 1.5 drifts
//!   toward the Gaussian 3. Hence the comparison, not a level alone.) The modification rule above
//!   needs the mesh harmonics, so it is never applied without tooth counts.
//!
//! Confidence figures are not given: the study reports the confusion table of these rules.

use super::compare::{ChannelVerdict, Deviation, LogVerdict};
use super::{CompareOptions, Level};
use crate::baseline::{Baseline, ChannelBasis};
use crate::features::{WindowFeatureNames, WindowFeatures};

/// Energy-ratio deviation over the largest local-fault deviation above which a pattern is read
/// as a modification deviation: 18 to 40 for the relief and shift deviations of the labelled
/// sets, 0.3 to 4.2 for cracks, spalls and broken teeth.
pub const MODIFICATION_RATIO: f64 = 8.0;

/// `event_spread` at and above which a local fault reads as a root crack, below which as a
/// spall: midway between the simulated 2 to 6 mm cracks (per-log medians 0.28 to 0.33) and the
/// 10 x 1 to 40 x 3 mm spalls (0.06 to 0.18) of `datasets/sweeps/crack-spall-spread.toml`
/// (seed 000 pair, 1500 rpm, one seed; the commands are in that file).
pub const CRACK_SPREAD: f64 = 0.23;

/// `event_spread` above which the measure is the background's, not the fault's (a weak fault
/// against the healthy difference signal): crack or spall is then not decided.
pub const BACKGROUND_SPREAD: f64 = 0.6;

/// What a pattern is consistent with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Finding {
    /// Within the baseline.
    #[default]
    Healthy,
    /// A root crack.
    RootCrack,
    /// A spall.
    Spall,
    /// A local tooth fault whose kind the indicators do not separate further (crack or spall).
    CrackOrSpall,
    /// A broken tooth.
    BrokenTooth,
    /// Shift or relief differ from design.
    ModificationDeviation,
    /// A deviation matching none of the patterns.
    Unclassified,
    /// The log could not be judged.
    Unanalysed,
    /// The log's operating point lies outside the range the baseline covers.
    OutsideBaselineRange,
    /// Without tooth counts: a once-per-revolution event on the shaft the features are ordered
    /// by (a local fault on a gear or bearing turning with it; which gear is not known).
    OncePerRevolution,
    /// Without tooth counts: a broadband change without a once-per-revolution event.
    BroadbandDeviation,
}

impl Finding {
    /// Short name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Finding::Healthy => "healthy",
            Finding::RootCrack => "root_crack",
            Finding::Spall => "spall",
            Finding::CrackOrSpall => "local_fault",
            Finding::BrokenTooth => "broken_tooth",
            Finding::ModificationDeviation => "modification_deviation",
            Finding::Unclassified => "unclassified_deviation",
            Finding::Unanalysed => "unanalysed",
            Finding::OutsideBaselineRange => "outside_baseline_range",
            Finding::OncePerRevolution => "once_per_revolution",
            Finding::BroadbandDeviation => "broadband_deviation",
        }
    }
}

/// A diagnosis: the finding, the gear it concerns, a verdict sentence and evidence.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Diagnosis {
    /// The pattern found.
    pub finding: Finding,
    /// `pinion` or `gear` for a local fault.
    pub gear: Option<&'static str>,
    /// The verdict in one paragraph.
    pub text: String,
    /// Evidence sentences.
    pub evidence: Vec<String>,
}

impl Diagnosis {
    /// The diagnosis of a log that could not be judged.
    pub fn unanalysed(reason: &str) -> Self {
        Diagnosis {
            finding: Finding::Unanalysed,
            gear: None,
            text: format!(
                "Not analysed: {reason}. The log is flagged (alert) because it could not be judged."
            ),
            evidence: vec![reason.to_string()],
        }
    }
}

impl Diagnosis {
    /// The diagnosis of a log or channel whose operating point the baseline does not cover.
    pub fn outside_range(reason: &str) -> Self {
        Diagnosis {
            finding: Finding::OutsideBaselineRange,
            gear: None,
            text: format!(
                "Outside the baseline's operating range: {reason}. The log is flagged (alert) because it could not be judged: build the baseline from healthy logs that cover this operating point."
            ),
            evidence: vec![reason.to_string()],
        }
    }
}

fn z_of(typical: &[Deviation], name: &str) -> f64 {
    typical
        .iter()
        .find(|d| d.name == name)
        .and_then(|d| d.z)
        .unwrap_or(f64::NAN)
}

fn max_of(typical: &[Deviation], names: &[&str]) -> f64 {
    names
        .iter()
        .map(|n| z_of(typical, n))
        .filter(|z| z.is_finite())
        .fold(f64::NAN, f64::max)
}

fn max_abs_of(typical: &[Deviation], names: &[&str]) -> f64 {
    names
        .iter()
        .map(|n| z_of(typical, n).abs())
        .filter(|z| z.is_finite())
        .fold(f64::NAN, f64::max)
}

fn pos(x: f64) -> f64 {
    if x.is_finite() { x.max(0.0) } else { 0.0 }
}

/// Number in a sentence: 3 significant digits.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.2e}")
    } else {
        let digits = if a == 0.0 {
            2
        } else {
            (2 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{x:.digits$}")
    }
}

fn sentence(d: &Deviation) -> String {
    let z = d.z.unwrap_or(f64::NAN);
    let verb = if z >= 0.0 { "rose" } else { "fell" };
    format!(
        "{} {verb} to {} against a baseline median of {} (z = {:+.1})",
        d.name,
        d.value.map_or("n/a".into(), num),
        num(d.median),
        z
    )
}

/// The feature names, from the row definition.
const N: WindowFeatureNames = WindowFeatures::NAMES;

/// Local-fault indicators of each shaft's synchronous average.
const LOCAL_PINION: &[&str] = &[N.fm4, N.na4, N.na4_star, N.m6a];
/// The same for the gear shaft.
const LOCAL_GEAR: &[&str] = &[N.fm4_gear, N.na4_gear, N.na4_star_gear, N.m6a_gear];
/// Sideband energy ratios at the pinion shaft spacing.
const SIDEBANDS_PINION: &[&str] = &[N.ser_h1, N.ser_h2, N.ser_h3];
/// Sideband energy ratios at the gear shaft spacing.
const SIDEBANDS_GEAR: &[&str] = &[N.ser_gear_h1, N.ser_gear_h2, N.ser_gear_h3];
/// Indicators of the mesh as a whole: its harmonics, the RMS, the crest factor and FM0.
const MESH: &[&str] = &[
    N.mesh_amplitude_h1,
    N.mesh_amplitude_h2,
    N.mesh_amplitude_h3,
    N.rms,
    N.crest_factor,
    N.fm0,
];

/// The diagnosis of one channel.
pub fn diagnose_channel(
    c: &ChannelVerdict,
    baseline: &Baseline,
    options: &CompareOptions,
) -> Diagnosis {
    let alert = options.thresholds.alert;
    let danger = options.thresholds.danger;
    let kind = baseline.kind.name();
    if !c.analysed {
        let reason = format!("channel `{}`: {}", c.channel, c.notes.join("; "));
        return if c.outside_range > 0 {
            Diagnosis::outside_range(&reason)
        } else {
            Diagnosis::unanalysed(&reason)
        };
    }
    let t = &c.typical;
    let mut ranked: Vec<&Deviation> = t.iter().filter(|d| d.z.is_some()).collect();
    ranked.sort_by(|a, b| {
        b.z.unwrap_or(0.0)
            .abs()
            .total_cmp(&a.z.unwrap_or(0.0).abs())
    });
    let mut evidence: Vec<String> = ranked
        .iter()
        .take(4)
        .filter(|d| d.z.is_some_and(|z| z.abs() >= alert) || c.status == Level::Ok)
        .map(|d| sentence(d))
        .collect();
    evidence.extend(c.notes.iter().cloned());
    if c.status == Level::Ok {
        let top = ranked.first().map_or("no indicator".into(), |d| {
            format!("largest: {}", sentence(d))
        });
        return Diagnosis {
            finding: Finding::Healthy,
            gear: None,
            text: format!(
                "Within the {kind} baseline. Channel `{}`: no indicator stays beyond |z| = {} in {} of {} windows ({top}).",
                c.channel, alert, c.persistence.k, c.persistence.n
            ),
            evidence,
        };
    }
    let no_teeth = baseline
        .basis
        .channels
        .iter()
        .find(|b| b.channel == c.channel)
        .is_some_and(|b: &ChannelBasis| b.teeth.is_none());
    if no_teeth {
        return diagnose_without_teeth(c, kind, alert, evidence);
    }
    let local_p = pos(max_of(t, LOCAL_PINION));
    let local_g = pos(max_of(t, LOCAL_GEAR));
    let side_p = pos(max_of(t, SIDEBANDS_PINION));
    let side_g = pos(max_of(t, SIDEBANDS_GEAR));
    let local = local_p.max(local_g);
    let er = pos(max_of(t, &[N.energy_ratio, N.energy_ratio_gear]));
    let env = pos(max_of(
        t,
        &[N.envelope_amplitude_o1, N.envelope_amplitude_gear_o1],
    ));
    let mesh = max_abs_of(t, MESH);
    let level = c.status.name();

    if local >= alert && (er < MODIFICATION_RATIO * local || env >= danger) {
        let pinion = local_p + side_p >= local_g + side_g;
        let (gear, side, local_names, sb_names) = if pinion {
            ("pinion", side_p, LOCAL_PINION, SIDEBANDS_PINION)
        } else {
            ("gear", side_g, LOCAL_GEAR, SIDEBANDS_GEAR)
        };
        let (gz, oz) = if pinion {
            (local_p, local_g)
        } else {
            (local_g, local_p)
        };
        let other = if pinion { "gear" } else { "pinion" };
        evidence.insert(
            0,
            format!(
                "the synchronous average of the {gear} shaft carries a once-per-revolution event: its local-fault indicators ({}) reach z = {gz:+.1}, the {other}'s {oz:+.1}",
                local_names.join(", ")
            ),
        );
        if side >= alert {
            evidence.insert(
                1,
                format!(
                    "sidebands spaced at the {gear} shaft frequency around the mesh harmonics grew ({} up to z = {side:+.1})",
                    sb_names.join(", ")
                ),
            );
        }
        let (finding, what) = if env >= danger {
            (
                Finding::BrokenTooth,
                format!(
                    "a broken tooth on the {gear}: the envelope line at the shaft frequency rose to z = {env:+.1} (cracks and spalls stay below {danger})"
                ),
            )
        } else {
            let key = if pinion {
                N.event_spread
            } else {
                N.event_spread_gear
            };
            match c.shape.get(key).copied().filter(|s| s.is_finite()) {
                Some(s) if s < CRACK_SPREAD => {
                    evidence.push(format!(
                        "the event of the {gear}'s difference signal stays within one tooth pitch ({key} {}, below {CRACK_SPREAD}): the tooth is weakened where the contact crosses one spot of the flank",
                        num(s)
                    ));
                    (Finding::Spall, format!("a spall on a tooth of the {gear}"))
                }
                Some(s) if s < BACKGROUND_SPREAD => {
                    evidence.push(format!(
                        "the event of the {gear}'s difference signal reaches into the neighbouring tooth pitch ({key} {}, from {CRACK_SPREAD}): the tooth is weakened over its whole engagement",
                        num(s)
                    ));
                    (
                        Finding::RootCrack,
                        format!("a root crack on a tooth of the {gear}"),
                    )
                }
                other => (
                    Finding::CrackOrSpall,
                    format!(
                        "a local tooth fault on the {gear}, a root crack or a spall: the event is too weak against the healthy background to tell which ({key} {})",
                        other.map_or("n/a".into(), num)
                    ),
                ),
            }
        };
        return Diagnosis {
            finding,
            gear: Some(gear),
            text: format!(
                "Consistent with {what}. Channel `{}`: {level}, score {} against the {kind} baseline.",
                c.channel,
                num(c.score)
            ),
            evidence,
        };
    }
    if er >= MODIFICATION_RATIO * local.max(1.0) || (mesh >= alert && local < alert) {
        evidence.insert(
            0,
            format!(
                "the mesh excitation changed on every tooth alike: mesh harmonics, RMS, crest factor or FM0 deviate up to |z| = {}, the energy ratio by z = {er:+.1}, while the local-fault indicators reach only z = {local:+.1}",
                num(mesh)
            ),
        );
        return Diagnosis {
            finding: Finding::ModificationDeviation,
            gear: None,
            text: format!(
                "Consistent with a tooth modification that differs from design (profile shift or tip relief), not with a local fault: the mesh harmonics changed without a once-per-revolution event. Channel `{}`: {level}, score {} against the {kind} baseline.",
                c.channel,
                num(c.score)
            ),
            evidence,
        };
    }
    Diagnosis {
        finding: Finding::Unclassified,
        gear: None,
        text: format!(
            "A deviation that matches neither a local tooth fault nor a modification deviation. Channel `{}`: {level}, score {} against the {kind} baseline.",
            c.channel,
            num(c.score)
        ),
        evidence,
    }
}

/// The diagnosis of a flagged channel whose features have no tooth counts (see the module
/// documentation): once per revolution of the shaft the features are ordered by, or broadband.
fn diagnose_without_teeth(
    c: &ChannelVerdict,
    kind: &str,
    alert: f64,
    mut evidence: Vec<String>,
) -> Diagnosis {
    let t = &c.typical;
    let local = pos(max_of(t, LOCAL_PINION));
    let env = pos(max_of(t, &[N.envelope_amplitude_o1]));
    let broadband = max_abs_of(t, &[N.rms, N.crest_factor, N.kurtosis, N.fm0]);
    let mut speeds: Vec<f64> = c.windows.iter().filter_map(|w| w.shaft_hz).collect();
    speeds.sort_by(f64::total_cmp);
    let shaft = speeds
        .get(speeds.len() / 2)
        .map_or("the shaft".to_string(), |f| {
            format!("the {} Hz shaft", num(*f))
        });
    let level = c.status.name();
    let score = num(c.score);
    let channel = &c.channel;
    let synchronous = local.max(env);
    if synchronous >= alert && !(synchronous < broadband) {
        evidence.insert(
            0,
            format!(
                "the synchronous average of {shaft} carries a once-per-revolution event: its local-fault indicators ({}) reach z = {local:+.1}, the envelope line at its first order z = {env:+.1}, further than the raw signal's RMS, crest factor and kurtosis (|z| up to {})",
                LOCAL_PINION.join(", "),
                num(broadband)
            ),
        );
        return Diagnosis {
            finding: Finding::OncePerRevolution,
            gear: None,
            text: format!(
                "Consistent with a local fault on something that turns with {shaft} (a gear tooth or a bearing race): a once-per-revolution event. Without tooth counts the gear cannot be named: compute the features with `--gear` (the pair's gear file) for a gear-level diagnosis. Channel `{channel}`: {level}, score {score} against the {kind} baseline."
            ),
            evidence,
        };
    }
    evidence.insert(
        0,
        format!(
            "RMS, crest factor, kurtosis or FM0 of the raw signal deviate up to |z| = {}, while the once-per-revolution indicators of the synchronous average of {shaft} {} (up to z = {synchronous:+.1})",
            num(broadband),
            if synchronous < alert {
                "stay below the alert level"
            } else {
                "move less far"
            }
        ),
    );
    Diagnosis {
        finding: Finding::BroadbandDeviation,
        gear: None,
        text: format!(
            "A broadband change without a once-per-revolution event: consistent with a change of load path, lubrication, distributed wear or sensor mounting rather than a local fault on {shaft}. Without tooth counts the mesh cannot be examined. Channel `{channel}`: {level}, score {score} against the {kind} baseline."
        ),
        evidence,
    }
}

/// The diagnosis of a log: that of its highest-scoring analysed channel, noting how many of the
/// other flagged channels agree.
pub fn diagnose_log(log: &LogVerdict) -> Diagnosis {
    let analysed: Vec<&ChannelVerdict> = log.channels.iter().filter(|c| c.analysed).collect();
    let Some(worst) = analysed
        .iter()
        .max_by(|a, b| a.status.cmp(&b.status).then(a.score.total_cmp(&b.score)))
    else {
        let reasons: Vec<String> = log
            .channels
            .iter()
            .map(|c| format!("channel `{}`: {}", c.channel, c.notes.join("; ")))
            .collect();
        let reason = if reasons.is_empty() {
            "no channel".to_string()
        } else {
            reasons.join("; ")
        };
        let outside = !log.channels.is_empty()
            && log
                .channels
                .iter()
                .all(|c| c.diagnosis.finding == Finding::OutsideBaselineRange);
        return if outside {
            Diagnosis::outside_range(&reason)
        } else {
            Diagnosis::unanalysed(&reason)
        };
    };
    let mut d = worst.diagnosis.clone();
    let flagged: Vec<&&ChannelVerdict> = analysed
        .iter()
        .filter(|c| c.status != Level::Ok && c.channel != worst.channel)
        .collect();
    if !flagged.is_empty() {
        let agree = flagged
            .iter()
            .filter(|c| c.diagnosis.finding == d.finding)
            .count();
        d.text.push_str(&format!(
            " {agree} of the {} other flagged channel(s) show the same pattern.",
            flagged.len()
        ));
    }
    let unanalysed = log.channels.len() - analysed.len();
    if unanalysed > 0 {
        d.text
            .push_str(&format!(" {unanalysed} channel(s) could not be analysed."));
    }
    d
}
