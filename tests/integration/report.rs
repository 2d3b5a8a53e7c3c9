//! Report: the HTML page rendered from a hand-built `ReportData`.
//!
//! Every expected value below comes from the hand-built input of `sample_report` (how many
//! logs, channels, plots, markers and teeth it has, which strings and numbers it holds) or from
//! a hand calculation written beside it; none is copied from the output of the code under test.

use gearcm::report::{
    BaselineInfo, ChannelReport, FeatureDeviation, LogReport, MAX_PLOT_POINTS, Marker, MarkerKind,
    ReportData, Series, SpectrumPlot, ThresholdInfo, Trend, Waveform, decimate_max, escape,
    format_number, render_html,
};

/// A string that must come out escaped wherever it is shown.
pub const HOSTILE: &str = "<script>alert(\"x\")</script> & 'q'";

/// Bins of the first log's spectrum: 10^5, as a long FFT gives.
const SPECTRUM_BINS: usize = 100_000;
/// The one bin of the first spectrum holding a tall line, and its amplitude (an exact decade,
/// so on the log axis it sits exactly at the top of the frame).
const PEAK_BIN: usize = 54_321;
const PEAK_AMPLITUDE: f64 = 10.0;
/// Bin width of the spectra (Hz).
const BIN_HZ: f64 = 0.05;

/// The report used by this module and by the browser test: three logs (ok, danger, and one that
/// could not be analysed), non-finite values in the danger log, one hostile string.
pub fn sample_report() -> ReportData {
    let windows: Vec<f64> = (0..10).map(|i| f64::from(i) * 2.0).collect();
    // Noise floor 1e-3..1.5e-3 (deterministic ripple) with one tall line at PEAK_BIN.
    let frequency_hz: Vec<f64> = (0..SPECTRUM_BINS).map(|i| i as f64 * BIN_HZ).collect();
    let amplitude: Vec<f64> = (0..SPECTRUM_BINS)
        .map(|i| {
            if i == PEAK_BIN {
                PEAK_AMPLITUDE
            } else {
                1e-3 * (1.25 + 0.25 * (i as f64 * 0.7).sin())
            }
        })
        .collect();
    let markers = vec![
        Marker {
            frequency_hz: 20.0,
            kind: MarkerKind::Shaft,
            label: "f_pinion".into(),
        },
        Marker {
            frequency_hz: 460.0,
            kind: MarkerKind::Mesh,
            label: "f_m".into(),
        },
        Marker {
            frequency_hz: 480.0,
            kind: MarkerKind::Sideband,
            label: "f_m + f_pinion".into(),
        },
        Marker {
            frequency_hz: 920.0,
            kind: MarkerKind::Harmonic,
            label: "2 f_m".into(),
        },
    ];
    let sine = |n: usize, cycles: f64| -> Vec<f64> {
        (0..n)
            .map(|i| (std::f64::consts::TAU * cycles * i as f64 / n as f64).sin())
            .collect()
    };
    let healthy = LogReport {
        file: "healthy_run.mcap".into(),
        status: "ok".into(),
        analysed: true,
        score: 1.2,
        diagnosis: "No deviation from the baseline. All features stay within the alert band."
            .into(),
        evidence: vec!["RMS is 1.0 sigma above the baseline median.".into()],
        channels: vec![ChannelReport {
            channel: "accel_x".into(),
            unit: "m/s^2".into(),
            status: "ok".into(),
            score: 1.2,
            trend: Trend {
                window_start_s: windows.clone(),
                series: vec![
                    Series {
                        name: "rms".into(),
                        values: (0..10).map(|i| Some(0.1 * f64::from(i) - 0.5)).collect(),
                    },
                    Series {
                        name: "kurtosis".into(),
                        values: (0..10)
                            .map(|i| if i == 4 { None } else { Some(1.0) })
                            .collect(),
                    },
                ],
            },
            spectrum: Some(SpectrumPlot {
                frequency_hz,
                amplitude,
                unit: "m/s^2".into(),
                markers,
            }),
            tsa: vec![
                Waveform {
                    shaft: "pinion".into(),
                    teeth: Some(23),
                    samples: sine(1024, 23.0),
                },
                Waveform {
                    shaft: "gear".into(),
                    teeth: Some(47),
                    samples: sine(2048, 47.0),
                },
            ],
            features: vec![FeatureDeviation {
                name: "rms".into(),
                value: Some(1.0),
                baseline_median: Some(0.98),
                baseline_sigma: Some(0.02),
                z: Some(1.0),
                level: "ok".into(),
            }],
        }],
    };
    let cracked = LogReport {
        file: "cracked_pinion.mcap".into(),
        status: "danger".into(),
        analysed: true,
        score: 14.5,
        diagnosis: "Pinion tooth crack likely. FM4 and NA4 of the pinion are far above the \
                    healthy values."
            .into(),
        evidence: vec!["FM4 is 12 sigma above the baseline.".into(), HOSTILE.into()],
        channels: vec![ChannelReport {
            channel: "accel_y".into(),
            unit: "m/s^2".into(),
            status: "danger".into(),
            score: 14.5,
            trend: Trend {
                window_start_s: windows,
                series: vec![Series {
                    name: HOSTILE.into(),
                    values: (0..10)
                        .map(|i| match i {
                            3 => Some(f64::NAN),
                            6 => Some(f64::INFINITY),
                            _ => Some(1.5 * f64::from(i)),
                        })
                        .collect(),
                }],
            },
            spectrum: Some(SpectrumPlot {
                frequency_hz: vec![0.0, 10.0, 20.0, f64::NAN, 40.0],
                amplitude: vec![1e-3, f64::NAN, 2e-2, 1.0, 0.0],
                unit: "m/s^2".into(),
                markers: vec![Marker {
                    frequency_hz: f64::NAN,
                    kind: MarkerKind::Mesh,
                    label: "f_m".into(),
                }],
            }),
            tsa: vec![Waveform {
                shaft: "pinion".into(),
                teeth: None,
                samples: vec![0.0, 1.0, f64::NAN, -1.0, 0.5, f64::NEG_INFINITY, 0.0, 0.25],
            }],
            features: vec![
                FeatureDeviation {
                    name: "fm4".into(),
                    value: Some(9.1),
                    baseline_median: Some(3.0),
                    baseline_sigma: Some(0.5),
                    z: Some(12.2),
                    level: "danger".into(),
                },
                FeatureDeviation {
                    name: HOSTILE.into(),
                    value: Some(4.5),
                    baseline_median: Some(1.0),
                    baseline_sigma: Some(0.5),
                    z: Some(7.0),
                    level: "alert".into(),
                },
                FeatureDeviation {
                    name: "nan_feature".into(),
                    value: Some(f64::NAN),
                    baseline_median: None,
                    baseline_sigma: Some(f64::INFINITY),
                    z: None,
                    level: "n/a".into(),
                },
            ],
        }],
    };
    let unanalysed = LogReport {
        file: "truncated.mcap".into(),
        status: "alert".into(),
        analysed: false,
        score: f64::NAN,
        diagnosis: "The log could not be read: the MCAP footer is missing.".into(),
        evidence: vec![],
        channels: vec![],
    };
    ReportData {
        title: "Gearbox condition report".into(),
        generated_by: "gearcm 0.1.0".into(),
        generated_note: "Reproduce with gearcm demo --seed 7 (config demo.toml).".into(),
        baseline: BaselineInfo {
            kind: "data-driven".into(),
            source: "healthy_baseline.json".into(),
            gear: "spur 23/47, m 3 mm".into(),
            windows: 240,
            schema_version: 1,
        },
        thresholds: ThresholdInfo {
            alert: 4.0,
            danger: 8.0,
            persistence_k: 3,
            persistence_n: 5,
        },
        logs: vec![healthy, cracked, unanalysed],
    }
}

/// The `<svg ...>...</svg>` elements of a page, in order; panics if they are not balanced and
/// unnested (each opening followed by its closing before the next opening).
fn svg_elements(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(start) = rest.find("<svg") {
        let after = &rest[start..];
        let end = after.find("</svg>").expect("an <svg> without </svg>") + "</svg>".len();
        let element = &after[..end];
        assert_eq!(
            element.matches("<svg").count(),
            1,
            "nested or unclosed <svg>: {}",
            &element[..element.len().min(200)]
        );
        out.push(element);
        rest = &after[end..];
    }
    assert!(!rest.contains("</svg>"), "a </svg> without <svg>");
    out
}

/// The SVG elements whose class list contains `class`.
fn plots<'a>(svgs: &[&'a str], class: &str) -> Vec<&'a str> {
    svgs.iter()
        .copied()
        .filter(|s| s.starts_with(&format!("<svg class=\"plot {class}\"")))
        .collect()
}

/// The value of attribute `name` in the first tag of `element` containing `tag_start`.
fn attribute<'a>(element: &'a str, tag_start: &str, name: &str) -> &'a str {
    let tag = &element[element.find(tag_start).expect("tag present")..];
    let tag = &tag[..tag.find('>').expect("tag closed")];
    let key = format!(" {name}=\"");
    let value = &tag[tag.find(&key).expect("attribute present") + key.len()..];
    &value[..value.find('"').expect("attribute closed")]
}

#[test]
fn escape_replaces_the_five_html_special_characters() {
    // Expected: the HTML character references of & < > " ' (HTML Living Standard, named
    // references amp, lt, gt, quot and the numeric reference &#39; for the apostrophe).
    assert_eq!(escape("<script>&\"'"), "&lt;script&gt;&amp;&quot;&#39;");
    assert_eq!(
        escape("a &amp; b"),
        "a &amp;amp; b",
        "escaping is not idempotent by design"
    );
    assert_eq!(escape("plain m/s^2 ±"), "plain m/s^2 ±");
}

#[test]
fn format_number_gives_three_significant_digits_and_engineering_exponents() {
    // Expected values worked by hand from the documented rule: round to 3 significant digits;
    // fixed notation for 1e-2 <= |r| < 1e4 (integers keep their digits), otherwise an exponent
    // that is a multiple of 3; trailing zeros dropped; non-finite is "n/a".
    let cases: [(f64, &str); 16] = [
        (0.0, "0"),
        (4.5678, "4.57"),
        (-2.5, "-2.5"),
        (1234.6, "1235"),
        (999.96, "1000"),
        (9999.7, "10e3"),
        (12345.0, "12.3e3"),
        (1.0e6, "1e6"),
        (0.012345, "0.0123"),
        (0.01, "0.01"),
        (0.0099996, "0.01"),
        (0.00999, "9.99e-3"),
        (0.000123, "123e-6"),
        (1.5e-9, "1.5e-9"),
        (-4.0e-3, "-4e-3"),
        (100.0, "100"),
    ];
    for (value, expected) in cases {
        assert_eq!(format_number(value), expected, "format_number({value:e})");
    }
    assert_eq!(format_number(f64::NAN), "n/a");
    assert_eq!(format_number(f64::INFINITY), "n/a");
    assert_eq!(format_number(f64::NEG_INFINITY), "n/a");
}

#[test]
fn decimate_max_keeps_the_largest_point_of_each_column() {
    // 10 points on x = 0..9 in 5 columns of width 9/5 = 1.8: columns hold x {0,1}, {2,3},
    // {4,5}, {6,7}, {8,9} (floor(x / 1.8) for x = 0..9 gives 0,0,1,1,2,2,3,3,4,5 -> clamped
    // to 4). Their maxima by hand: (1,5), (2,7), (5,9), (6,4), (9,8).
    let x: Vec<f64> = (0..10).map(f64::from).collect();
    let y = [1.0, 5.0, 7.0, 2.0, 0.0, 9.0, 4.0, 3.0, 6.0, 8.0];
    assert_eq!(
        decimate_max(&x, &y, 5),
        vec![(1.0, 5.0), (2.0, 7.0), (5.0, 9.0), (6.0, 4.0), (9.0, 8.0)]
    );
    // Short curves and non-finite points: kept whole, NaN/inf pairs dropped.
    assert_eq!(
        decimate_max(
            &[0.0, 1.0, f64::NAN, 3.0],
            &[1.0, f64::INFINITY, 2.0, 4.0],
            10
        ),
        vec![(0.0, 1.0), (3.0, 4.0)]
    );
}

#[test]
fn decimate_max_keeps_a_single_tall_line_among_1e5_bins() {
    let report = sample_report();
    let spectrum = report.logs[0].channels[0].spectrum.as_ref().unwrap();
    let kept = decimate_max(&spectrum.frequency_hz, &spectrum.amplitude, MAX_PLOT_POINTS);
    assert!(kept.len() <= MAX_PLOT_POINTS, "{} points kept", kept.len());
    // Expected: the input's one tall line, at PEAK_BIN * BIN_HZ with PEAK_AMPLITUDE.
    let peak = (PEAK_BIN as f64 * BIN_HZ, PEAK_AMPLITUDE);
    assert!(kept.contains(&peak), "the tall line at {peak:?} was lost");
}

#[test]
fn report_is_self_contained_and_loads_nothing() {
    let html = render_html(&sample_report());
    assert!(html.starts_with("<!DOCTYPE html>"));
    // Any of these would make the browser fetch something or run a script.
    for forbidden in [
        "http://",
        "https://",
        "<script",
        "<link",
        "@import",
        "url(",
        "javascript:",
        "<img",
        "<iframe",
    ] {
        assert!(
            !html.contains(forbidden),
            "the report contains {forbidden:?}"
        );
    }
    assert_eq!(html.matches("<style>").count(), 1, "one inline stylesheet");
    // A 10^5-bin spectrum written point by point would take over 1.5 MB (100 000 points of
    // about 16 characters); decimated to 2000 columns the whole page stays far below 400 kB.
    assert!(html.len() < 400_000, "report is {} bytes", html.len());
}

#[test]
fn report_has_the_header_summary_and_one_section_per_log() {
    let data = sample_report();
    let html = render_html(&data);
    // Header facts, from the hand-built input.
    for text in [
        "<h1>Gearbox condition report</h1>",
        "gearcm 0.1.0",
        "Reproduce with gearcm demo --seed 7 (config demo.toml).",
        "data-driven from healthy_baseline.json",
        "<dd>240</dd>",
        "|z| &ge; 4</dd>",
        "|z| &ge; 8</dd>",
        "3 of the last 5 windows",
    ] {
        assert!(html.contains(text), "header lacks {text:?}");
    }
    assert_eq!(html.matches("id=\"summary\"").count(), 1);
    let summary_at = html.find("id=\"summary\"").unwrap();
    let first_log_at = html.find("<section class=\"log\"").unwrap();
    assert!(summary_at < first_log_at, "summary comes before the logs");
    // Three logs in the input: three summary rows and three log sections, with the badges of
    // their statuses (ok, danger, alert), in input order.
    let summary = &html[summary_at..first_log_at];
    assert_eq!(summary.matches("<tr class=\"status-").count(), 3);
    let ok = summary.find("badge-ok").unwrap();
    let danger = summary.find("badge-danger").unwrap();
    let alert = summary.find("badge-alert").unwrap();
    assert!(ok < danger && danger < alert);
    assert_eq!(html.matches("<section class=\"log\"").count(), 3);
    for id in [
        "id=\"log-1\" data-status=\"ok\"",
        "id=\"log-2\" data-status=\"danger\"",
        "id=\"log-3\" data-status=\"alert\"",
    ] {
        assert!(html.contains(id), "missing {id}");
    }
    // The summary shows the first sentence of a diagnosis only.
    assert!(summary.contains("Pinion tooth crack likely."));
    assert!(!summary.contains("FM4 and NA4"));
    // The unanalysed log (only the third) is flagged in the summary and in its section.
    assert_eq!(summary.matches("not analysed").count(), 1);
    assert_eq!(html.matches("class=\"not-analysed\"").count(), 1);
    let third = &html[html.find("id=\"log-3\"").unwrap()..];
    assert!(third.contains("class=\"not-analysed\""));
    // Its NaN score is shown as n/a: in the summary row and the section.
    assert!(summary.contains("<td class=\"num\">n/a</td>"));
    assert!(third.contains("Score n/a"));
    // Diagnoses and evidence.
    assert!(html.contains("FM4 is 12 sigma above the baseline."));
    assert!(html.contains("<ul class=\"evidence\">"));
    // Two channels in total (one per analysed log).
    assert_eq!(html.matches("<section class=\"channel\"").count(), 2);
}

#[test]
fn user_strings_are_escaped() {
    let html = render_html(&sample_report());
    // HOSTILE sits three times in the second log: an evidence sentence, a feature name (table
    // cell) and a trend series name (SVG legend text). Each comes out as the character
    // references of escape_replaces_the_five_html_special_characters.
    let escaped = "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;q&#39;";
    assert_eq!(html.matches(escaped).count(), 3);
    assert!(!html.contains(HOSTILE));
    assert!(!html.contains("<script"));
}

#[test]
fn every_plot_is_one_well_formed_svg() {
    let html = render_html(&sample_report());
    let svgs = svg_elements(&html);
    // From the input: log 1 has a trend, a spectrum and 2 TSA waveforms (4 plots), log 2 a
    // trend, a spectrum and 1 waveform (3), log 3 no channel: 7 plots.
    assert_eq!(svgs.len(), 7);
    assert_eq!(plots(&svgs, "plot-trend").len(), 2);
    assert_eq!(plots(&svgs, "plot-spectrum").len(), 2);
    assert_eq!(plots(&svgs, "plot-tsa").len(), 3);
    for svg in &svgs {
        assert!(svg.contains("viewBox=\"0 0 "), "plot without viewBox");
        assert!(
            svg.contains("class=\"x-label\""),
            "plot without x axis label"
        );
        assert!(
            svg.contains("class=\"y-label\""),
            "plot without y axis label"
        );
    }
}

#[test]
fn trend_plots_draw_the_alert_and_danger_lines_on_both_sides() {
    let html = render_html(&sample_report());
    let svgs = svg_elements(&html);
    for trend in plots(&svgs, "plot-trend") {
        // +alert, -alert, +danger, -danger: four dashed lines.
        assert_eq!(trend.matches("class=\"threshold\"").count(), 4);
        assert!(trend.contains("window start time (s)"));
        assert!(trend.contains("robust deviation z"));
    }
    // The first log's trend has the input's two series, the second's one.
    let trends = plots(&svgs, "plot-trend");
    assert_eq!(trends[0].matches("class=\"series\"").count(), 2);
    assert_eq!(trends[1].matches("class=\"series\"").count(), 1);
    assert!(trends[0].contains(">kurtosis</text>") && trends[0].contains(">rms</text>"));
}

#[test]
fn spectrum_plot_keeps_the_peak_and_marks_frequencies() {
    let html = render_html(&sample_report());
    let svgs = svg_elements(&html);
    let spectrum = plots(&svgs, "plot-spectrum")[0];
    let path = attribute(spectrum, "<path class=\"spectrum\"", "d");
    let vertices: Vec<(f64, f64)> = path
        .split(['M', 'L'])
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let mut xy = p.split_whitespace().map(|v| v.parse::<f64>().unwrap());
            (xy.next().unwrap(), xy.next().unwrap())
        })
        .collect();
    assert!(
        vertices.len() <= MAX_PLOT_POINTS,
        "{} vertices",
        vertices.len()
    );
    // The tall line's amplitude 10 is an exact decade and the largest value, so on the log axis
    // it sits at the top edge of the frame (the frame rect's y). Of the 10^5 bins it is the
    // only one that high (the floor is below 1.5e-3): a decimation that lost it would leave no
    // vertex there.
    let frame_top: f64 = attribute(spectrum, "<rect", "y").parse().unwrap();
    let at_top = vertices.iter().filter(|v| v.1 == frame_top).count();
    assert_eq!(at_top, 1, "vertices at the frame top {frame_top}");
    // Four markers in the input, one of each kind, all inside 0..5000 Hz; labels on the mesh
    // and the harmonic marker only; one legend entry per kind plus the spectrum line.
    assert_eq!(spectrum.matches("<line class=\"marker ").count(), 4);
    assert_eq!(spectrum.matches("class=\"marker-label\"").count(), 2);
    assert!(spectrum.contains(">f_m</text>") && spectrum.contains(">2 f_m</text>"));
    for entry in [
        ">mesh<",
        ">mesh harmonic<",
        ">sideband<",
        ">shaft<",
        ">spectrum<",
    ] {
        assert!(spectrum.contains(entry), "legend lacks {entry}");
    }
    assert!(spectrum.contains("frequency (Hz)") && spectrum.contains("amplitude (m/s^2)"));
    // The second spectrum's only marker has a NaN frequency: it is left out.
    let second = plots(&svgs, "plot-spectrum")[1];
    assert_eq!(second.matches("<line class=\"marker ").count(), 0);
}

#[test]
fn tsa_plots_have_an_angle_axis_and_tooth_pitch_ticks() {
    let html = render_html(&sample_report());
    let svgs = svg_elements(&html);
    let tsa = plots(&svgs, "plot-tsa");
    assert!(tsa.iter().all(|s| s.contains("shaft angle (deg)")));
    assert!(
        tsa.iter()
            .all(|s| s.contains(">0</text>") && s.contains(">360</text>"))
    );
    // Teeth from the input: pinion 23, gear 47, unknown for the cracked pinion. One tick per
    // tooth boundary from 0 to 360 degrees: z + 1 ticks.
    let ticks = |s: &str| match s.find("class=\"tooth-ticks\"") {
        Some(at) => {
            let group = &s[at..];
            group[..group.find("</g>").unwrap()]
                .matches("<line")
                .count()
        }
        None => 0,
    };
    assert_eq!(ticks(tsa[0]), 24);
    assert_eq!(ticks(tsa[1]), 48);
    assert_eq!(ticks(tsa[2]), 0);
}

#[test]
fn non_finite_values_show_as_na_and_never_as_nan() {
    let html = render_html(&sample_report());
    // The second log carries NaN and infinity in its trend, spectrum, TSA and features.
    for bad in ["NaN", "inf", "Infinity"] {
        assert!(!html.contains(bad), "the report contains {bad:?}");
    }
    // The feature row with value NaN, median None, sigma infinity and z None: four n/a.
    let row_at = html.find("<td>nan_feature</td>").expect("row present");
    let row = &html[row_at..row_at + html[row_at..].find("</tr>").unwrap()];
    assert_eq!(
        row.matches(">n/a<").count(),
        5,
        "four numbers and the level: {row}"
    );
    assert!(html[..row_at].ends_with("<tr class=\"level-na\">"));
    // The danger feature row is coloured as danger.
    assert!(html.contains("<tr class=\"level-danger\"><td>fm4</td>"));
    assert!(html.contains("<tr class=\"level-alert\"><td>&lt;script&gt;"));
}

#[test]
fn report_data_round_trips_through_json_with_snake_case_kinds() {
    let mut data = sample_report();
    // JSON has no NaN, and only exactly representable numbers survive any JSON parser bit
    // for bit: keep the first log and give its plots binary fractions.
    data.logs.truncate(1);
    let channel = &mut data.logs[0].channels[0];
    channel.trend.window_start_s = vec![0.0, 0.5, 1.0];
    channel.trend.series[0].values = vec![Some(0.25), None, Some(-1.5)];
    channel.trend.series.truncate(1);
    let spectrum = channel.spectrum.as_mut().unwrap();
    spectrum.frequency_hz = vec![0.0, 0.5, 1.0];
    spectrum.amplitude = vec![0.125, 2.0, 0.0];
    for waveform in &mut channel.tsa {
        waveform.samples = vec![0.5, -0.75];
    }
    let json = serde_json::to_string(&data).unwrap();
    // The interface names marker kinds in snake case.
    assert!(json.contains("\"kind\":\"mesh\"") && json.contains("\"kind\":\"sideband\""));
    let back: ReportData = serde_json::from_str(&json).unwrap();
    assert_eq!(back, data);
}

#[test]
fn long_tsa_is_decimated_keeping_both_extremes() {
    // 10^5 samples of zero with one +1 at sample 30 000 and one -1 at sample 70 000: a
    // decimation to at most two points (lowest, highest) per column must keep all three
    // values, where keeping one point per column (or every k-th sample) would lose a spike.
    let mut data = sample_report();
    let mut samples = vec![0.0; 100_000];
    samples[30_000] = 1.0;
    samples[70_000] = -1.0;
    data.logs[0].channels[0].tsa[0].samples = samples;
    let html = render_html(&data);
    let svgs = svg_elements(&html);
    let tsa = plots(&svgs, "plot-tsa")[0];
    let path = attribute(tsa, "<path class=\"tsa\"", "d");
    let ys: Vec<f64> = path
        .split(['M', 'L'])
        .filter(|p| !p.trim().is_empty())
        .map(|p| p.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(ys.len() <= MAX_PLOT_POINTS, "{} vertices", ys.len());
    let mut distinct = ys.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    assert_eq!(distinct.len(), 3, "vertex heights {distinct:?}");
    // SVG y grows downwards: +1 is the smallest y, 0 the middle, -1 the largest.
    let zero_y = ys[0];
    assert!(distinct[0] < zero_y && zero_y < distinct[2]);
}
