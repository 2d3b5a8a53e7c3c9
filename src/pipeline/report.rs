//! verdicts -> report and analysis logs: the self-contained HTML report of a comparison and
//! the analysis MCAP logs the dashboards show.

use std::path::{Path, PathBuf};

use crate::baseline::Baseline;
use crate::flags::{ChannelVerdict, CompareOptions, Level};
use crate::io::atomic::AtomicError;
use crate::io::mcap::LogMetadata;
use crate::io::mcap::analysis::{AnalysisError, AnalysisWriter, Shaft};
use crate::report::{
    BaselineInfo, ChannelReport, FeatureDeviation, LogReport, Marker, MarkerKind, ReportData,
    Series, SpectrumPlot, ThresholdInfo, Trend, Waveform, render_html,
};

use super::compare::Compared;
use super::extract::ChannelPlot;

/// Why a report or an analysis log cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The folder of the analysis logs cannot be made.
    #[error("cannot create the folder {path}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// An analysis log cannot be written.
    #[error("writing {path}")]
    Analysis {
        /// The log.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: Box<AnalysisError>,
    },
    /// The HTML file cannot be written.
    #[error("writing the report {path}")]
    Html {
        /// The report.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: AtomicError,
    },
}

fn analysis(path: &Path) -> impl Fn(AnalysisError) -> ReportError + '_ {
    move |source| ReportError::Analysis {
        path: path.to_path_buf(),
        source: Box::new(source),
    }
}

/// Features drawn in a channel's trend besides its window score: the most deviating ones.
const TREND_SERIES: usize = 4;

/// The sensor name of a channel (`/vibration/housing` -> `housing`), as the analysis topics use.
fn sensor_name(channel: &str) -> String {
    let s = channel
        .strip_prefix(crate::io::mcap::VIBRATION_TOPIC_PREFIX)
        .unwrap_or(channel);
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn level_name(l: Option<Level>) -> String {
    l.map_or("n/a".into(), |l| l.name().into())
}

fn trend(c: &ChannelVerdict) -> Trend {
    let mut ranked: Vec<&crate::flags::Deviation> =
        c.typical.iter().filter(|d| d.z.is_some()).collect();
    ranked.sort_by(|a, b| {
        b.z.unwrap_or(0.0)
            .abs()
            .total_cmp(&a.z.unwrap_or(0.0).abs())
    });
    let mut series = vec![Series {
        name: "window score max|z|".into(),
        values: c
            .windows
            .iter()
            .map(|w| Some(w.score).filter(|s| s.is_finite()))
            .collect(),
    }];
    for d in ranked.iter().take(TREND_SERIES) {
        series.push(Series {
            name: format!("z {}", d.name),
            values: c
                .windows
                .iter()
                .map(|w| {
                    w.deviations
                        .iter()
                        .find(|x| x.name == d.name)
                        .and_then(|x| x.z)
                })
                .collect(),
        });
    }
    Trend {
        window_start_s: c.windows.iter().map(|w| w.window_start_s).collect(),
        series,
    }
}

fn spectrum(p: &ChannelPlot) -> Option<SpectrumPlot> {
    if p.amplitude.is_empty() || p.amplitude.iter().all(|a| !a.is_finite()) {
        return None;
    }
    let nyquist = p.frequency_step_hz * (p.amplitude.len() - 1) as f64;
    // Up to 3.5 mesh harmonics when the mesh is known (the marked lines fill the plot).
    let top = p.mesh_hz.map_or(nyquist, |m| (3.5 * m).min(nyquist));
    let n = ((top / p.frequency_step_hz).floor() as usize + 1).min(p.amplitude.len());
    let mut markers = Vec::new();
    if let Some(f_s) = p.shaft_hz {
        markers.push(Marker {
            frequency_hz: f_s,
            kind: MarkerKind::Shaft,
            label: "shaft".into(),
        });
    }
    if let Some(f_g) = p.gear_shaft_hz {
        markers.push(Marker {
            frequency_hz: f_g,
            kind: MarkerKind::Shaft,
            label: "gear shaft".into(),
        });
    }
    if let Some(f_m) = p.mesh_hz {
        for h in 1..=3 {
            let f = h as f64 * f_m;
            if f > top {
                break;
            }
            markers.push(Marker {
                frequency_hz: f,
                kind: if h == 1 {
                    MarkerKind::Mesh
                } else {
                    MarkerKind::Harmonic
                },
                label: format!("{h}x mesh"),
            });
            if let Some(f_s) = p.shaft_hz {
                for k in 1..=3 {
                    for sign in [-1.0, 1.0] {
                        markers.push(Marker {
                            frequency_hz: f + sign * k as f64 * f_s,
                            kind: MarkerKind::Sideband,
                            label: format!(
                                "{h}x mesh {}{k} shaft",
                                if sign < 0.0 { "-" } else { "+" }
                            ),
                        });
                    }
                }
            }
        }
    }
    Some(SpectrumPlot {
        frequency_hz: (0..n).map(|k| k as f64 * p.frequency_step_hz).collect(),
        amplitude: p.amplitude[..n].to_vec(),
        unit: p.unit.clone(),
        markers,
    })
}

fn channel_report(
    c: &ChannelVerdict,
    plot: Option<&ChannelPlot>,
    o: &CompareOptions,
) -> ChannelReport {
    let mut tsa = Vec::new();
    if let Some(p) = plot {
        for (i, shaft) in ["pinion", "gear"].iter().enumerate() {
            if !p.tsa[i].is_empty() {
                tsa.push(Waveform {
                    shaft: shaft.to_string(),
                    teeth: p.teeth.map(|(zp, zg)| if i == 0 { zp } else { zg }),
                    samples: p.tsa[i].clone(),
                });
            }
        }
    }
    ChannelReport {
        channel: c.channel.clone(),
        unit: c.unit.clone(),
        status: c.status.name().into(),
        score: c.score,
        trend: trend(c),
        spectrum: plot.and_then(spectrum),
        tsa,
        features: c
            .typical
            .iter()
            .map(|d| FeatureDeviation {
                name: d.name.clone(),
                value: d.value,
                baseline_median: Some(d.median).filter(|m| m.is_finite()),
                baseline_sigma: Some(d.scale).filter(|m| m.is_finite()),
                z: d.z,
                level: level_name(d.z.and_then(|z| o.thresholds.level(z))),
            })
            .collect(),
    }
}

/// The report data of a comparison.
pub fn report_data(
    title: &str,
    note: &str,
    baseline: &Baseline,
    baseline_path: &Path,
    compared: &Compared,
) -> ReportData {
    let o = &compared.options;
    let logs = compared
        .verdicts
        .iter()
        .map(|v| LogReport {
            file: v.file.clone(),
            status: v.status.name().into(),
            analysed: v.analysed,
            score: v.score,
            diagnosis: v.diagnosis.text.clone(),
            evidence: v.diagnosis.evidence.clone(),
            channels: v
                .channels
                .iter()
                .map(|c| {
                    let plot = compared
                        .plots
                        .iter()
                        .find(|p| p.file == c.file && p.channel == c.channel);
                    channel_report(c, plot, o)
                })
                .collect(),
        })
        .collect();
    ReportData {
        title: title.into(),
        generated_by: format!("gearcm {}", crate::VERSION),
        generated_note: note.into(),
        baseline: BaselineInfo {
            kind: baseline.kind.name().into(),
            source: format!(
                "{} (from {})",
                baseline_path.display(),
                baseline.sources.join(", ")
            ),
            gear: baseline.gear.as_ref().map_or("not recorded".into(), |g| {
                format!("{} ({}/{} teeth)", g.name, g.pinion_teeth, g.gear_teeth)
            }),
            windows: baseline.windows,
            schema_version: baseline.schema_version,
        },
        thresholds: ThresholdInfo {
            alert: o.thresholds.alert,
            danger: o.thresholds.danger,
            persistence_k: o.persistence.k,
            persistence_n: o.persistence.n,
        },
        logs,
    }
}

/// Writes one analysis MCAP log per analysed log into `dir`; returns the paths.
pub fn write_analysis_logs(dir: &Path, compared: &Compared) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Folder {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut out = Vec::new();
    for (i, v) in compared.verdicts.iter().enumerate() {
        if !v.analysed {
            continue;
        }
        let stem = Path::new(&v.file)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("log");
        let path = dir.join(format!("{i:03}-{stem}-analysis.mcap"));
        let meta = LogMetadata::new(v.diagnosis.finding.name(), 0, String::new())
            .with("source", v.file.clone())
            .with("status", v.status.name());
        let mut w = AnalysisWriter::create(&path, &meta, 0).map_err(analysis(&path))?;
        for c in &v.channels {
            let ch = sensor_name(&c.channel);
            for win in &c.windows {
                let values: Vec<(&str, Option<f64>)> = win
                    .deviations
                    .iter()
                    .map(|d| (d.name.as_str(), d.value))
                    .collect();
                let zs: Vec<(&str, Option<f64>)> = win
                    .deviations
                    .iter()
                    .map(|d| (d.name.as_str(), d.z))
                    .collect();
                let score = if win.score.is_finite() {
                    win.score
                } else {
                    f64::NAN
                };
                w.write_features(
                    &ch,
                    win.window_start_s,
                    score,
                    win.persistent_level,
                    &values,
                )
                .map_err(analysis(&path))?;
                w.write_deviations(&ch, win.window_start_s, score, win.persistent_level, &zs)
                    .map_err(analysis(&path))?;
            }
            let t_end = c.windows.last().map_or(0.0, |w| w.window_start_s);
            w.write_flag(t_end, c.status, &ch, &c.diagnosis.text)
                .map_err(analysis(&path))?;
            if let Some(p) = compared
                .plots
                .iter()
                .find(|p| p.file == c.file && p.channel == c.channel)
            {
                if let Some(s) = spectrum(p)
                    && s.amplitude.iter().all(|a| a.is_finite())
                {
                    w.write_spectrum(
                        &ch,
                        p.window_start_s,
                        &s.frequency_hz,
                        &s.amplitude,
                        &p.unit,
                    )
                    .map_err(analysis(&path))?;
                }
                for (k, shaft) in Shaft::ALL.iter().enumerate() {
                    if !p.tsa[k].is_empty() && p.tsa[k].iter().all(|x| x.is_finite()) {
                        w.write_tsa(&ch, *shaft, p.window_start_s, &p.tsa[k], &p.unit)
                            .map_err(analysis(&path))?;
                    }
                }
            }
        }
        out.push(w.finish().map_err(analysis(&path))?.path);
    }
    Ok(out)
}

/// Writes the HTML report atomically; returns its path.
pub fn write_report(data: &ReportData, out: &Path) -> Result<PathBuf, ReportError> {
    crate::io::atomic::write_bytes(out, render_html(data).as_bytes()).map_err(|source| {
        ReportError::Html {
            path: out.to_path_buf(),
            source,
        }
    })
}
