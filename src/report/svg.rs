//! Inline SVG plots of the report: trend of deviations, spectrum with markers, TSA waveform.
//!
//! Every plot is one `<svg class="plot ...">` element with a `viewBox` (it scales with the page),
//! drawn from finite values only: a non-finite value is a gap in a line, never a `NaN` inside an
//! attribute. Long series are decimated before drawing (see [`decimate_max`]).

use std::fmt::Write as _;

use super::format::{coord, escape, format_number};
use super::{MarkerKind, SpectrumPlot, ThresholdInfo, Trend, Waveform};

/// Appends formatted text to a `String` (writing to a `String` cannot fail).
macro_rules! out {
    ($dst:expr, $($arg:tt)*) => {
        let _ = write!($dst, $($arg)*);
    };
}

/// Columns of the peak-preserving decimation of a spectrum: at most this many points are drawn.
pub const MAX_PLOT_POINTS: usize = 2000;

/// Width of every plot in SVG user units (the `viewBox`; the page scales it).
const WIDTH: f64 = 960.0;
/// Height of every plot in SVG user units.
const HEIGHT: f64 = 320.0;
/// Margins around the plotting area: left, right, top, bottom (room for tick labels).
const LEFT: f64 = 78.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 30.0;
const BOTTOM: f64 = 48.0;

/// Colours of the trend series, cycled.
const SERIES_COLOURS: [&str; 8] = [
    "#1f77b4", "#9467bd", "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#2ca02c",
];
/// Colour of the alert threshold lines (amber, as the alert badge).
const ALERT_COLOUR: &str = "#d48806";
/// Colour of the danger threshold lines (red, as the danger badge).
const DANGER_COLOUR: &str = "#c62828";

/// Reduces a curve to at most `columns` points, keeping the largest `y` of each column.
///
/// The `x` range of the finite points is cut into `columns` equal columns (a column is a pixel
/// column when `columns` is the plot width); each column keeps its point of largest `y`, so a
/// narrow peak (one tall line among 10^5 spectrum bins) survives. Points whose `x` or `y` is
/// not finite are dropped; `x` and `y` are paired up to the shorter length. A curve with at
/// most `columns` finite points is returned whole. The result is ordered by column.
pub fn decimate_max(x: &[f64], y: &[f64], columns: usize) -> Vec<(f64, f64)> {
    let finite: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect();
    if finite.len() <= columns || columns == 0 {
        return finite;
    }
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(a, _)| {
            (lo.min(a), hi.max(a))
        });
    if !(hi > lo) {
        // All points share one x: the column is the single tallest point.
        let best = finite
            .iter()
            .copied()
            .fold(finite[0], |best, p| if p.1 > best.1 { p } else { best });
        return vec![best];
    }
    let mut best: Vec<Option<(f64, f64)>> = vec![None; columns];
    for &(a, b) in &finite {
        let column = column_of(a, lo, hi, columns);
        match best[column] {
            Some((_, kept)) if kept >= b => {}
            _ => best[column] = Some((a, b)),
        }
    }
    best.into_iter().flatten().collect()
}

/// A point in data coordinates `(x, y)`.
type Point = (f64, f64);

/// A run of consecutive points in one column: `(column, lowest point, highest point)`.
type ColumnRun = (usize, Point, Point);

/// Column index of `x` in `[lo, hi]` cut into `columns` equal columns.
fn column_of(x: f64, lo: f64, hi: f64, columns: usize) -> usize {
    let position = ((x - lo) / (hi - lo) * columns as f64).floor();
    (position.max(0.0) as usize).min(columns - 1)
}

/// Reduces a polyline with gaps (`None`) to at most two points per column and gap: the lowest
/// and the highest point of each run of points sharing a column, in `x` order, so positive
/// and negative excursions both survive. Input in `x` order; returned whole when it has at
/// most `2 * columns` points.
pub(crate) fn decimate_min_max(
    points: &[Option<(f64, f64)>],
    columns: usize,
) -> Vec<Option<(f64, f64)>> {
    if points.len() <= 2 * columns || columns == 0 {
        return points.to_vec();
    }
    let (lo, hi) = points
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(a, _)| {
            (lo.min(a), hi.max(a))
        });
    if !(hi > lo) {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * columns + 1);
    // Current run: its column, lowest and highest point.
    let mut run: Option<ColumnRun> = None;
    let flush = |run: &mut Option<ColumnRun>, out: &mut Vec<Option<Point>>| {
        if let Some((_, low, high)) = run.take() {
            let (first, second) = if low.0 <= high.0 {
                (low, high)
            } else {
                (high, low)
            };
            out.push(Some(first));
            if second != first {
                out.push(Some(second));
            }
        }
    };
    for point in points {
        match *point {
            None => {
                flush(&mut run, &mut out);
                if out.last().is_some_and(Option::is_some) {
                    out.push(None);
                }
            }
            Some(p) => {
                let column = column_of(p.0, lo, hi, columns);
                match &mut run {
                    Some((c, low, high)) if *c == column => {
                        if p.1 < low.1 {
                            *low = p;
                        }
                        if p.1 > high.1 {
                            *high = p;
                        }
                    }
                    _ => {
                        flush(&mut run, &mut out);
                        run = Some((column, p, p));
                    }
                }
            }
        }
    }
    flush(&mut run, &mut out);
    out
}

/// A linear or decadic-logarithmic axis mapping data values to SVG coordinates.
#[derive(Debug, Clone, Copy)]
struct Axis {
    /// Data value at the start of the axis (for a log axis: its decade exponent).
    lo: f64,
    /// Data value at the end of the axis (for a log axis: its decade exponent).
    hi: f64,
    /// SVG coordinate of `lo`.
    from: f64,
    /// SVG coordinate of `hi`.
    to: f64,
    /// Whether values are mapped through `log10`.
    log: bool,
    /// Fixed tick step of a linear axis (data units); `None` picks a "nice" step.
    step: Option<f64>,
}

impl Axis {
    /// SVG coordinate of a data value (a log axis takes positive values).
    fn map(&self, value: f64) -> f64 {
        let v = if self.log { value.log10() } else { value };
        self.from + (v - self.lo) / (self.hi - self.lo) * (self.to - self.from)
    }

    /// Tick positions (data values) and their labels.
    fn ticks(&self, target: usize) -> Vec<(f64, String)> {
        if self.log {
            let lo = self.lo.round() as i32;
            let hi = self.hi.round() as i32;
            let mut ticks: Vec<(f64, String)> = Vec::new();
            for exponent in lo..=hi {
                let decade = 10f64.powi(exponent);
                ticks.push((decade, format_number(decade)));
                if hi - lo <= 2 && exponent < hi {
                    for factor in [2.0, 5.0] {
                        ticks.push((factor * decade, format_number(factor * decade)));
                    }
                }
            }
            // With many decades, label every other one so the labels do not collide.
            let stride = ((hi - lo) as usize).div_ceil(8).max(1);
            ticks
                .into_iter()
                .enumerate()
                .filter(|(i, _)| i % stride == 0)
                .map(|(_, t)| t)
                .collect()
        } else if let Some(step) = self.step {
            let count = ((self.hi - self.lo) / step).floor() as usize;
            (0..=count.min(100))
                .map(|k| self.lo + step * k as f64)
                .map(|t| (t, format_number(t)))
                .collect()
        } else {
            nice_ticks(self.lo, self.hi, target)
                .into_iter()
                .map(|t| (t, format_number(t)))
                .collect()
        }
    }
}

/// Tick values at a "nice" step (1, 2 or 5 times a power of ten) covering `[lo, hi]` with about
/// `target` intervals.
fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let range = hi - lo;
    if !(range > 0.0) || !range.is_finite() {
        return vec![lo];
    }
    let raw = range / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|f| f * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil();
    let last = (hi / step).floor();
    let mut ticks = Vec::new();
    let mut k = first;
    while k <= last && ticks.len() < 100 {
        // Multiply rather than accumulate, so 0.1 + 0.2 rounding does not creep in; snap
        // -0.0 and tiny residues to exact zero.
        let t = k * step;
        ticks.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        k += 1.0;
    }
    ticks
}

/// Extends a data range that is empty or a single value so an axis can be drawn over it, and
/// pads it by `pad` of its width on each side.
fn padded_range(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    if hi > lo {
        let margin = (hi - lo) * pad;
        (lo - margin, hi + margin)
    } else {
        let half = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - half, hi + half)
    }
}

/// The plotting area's x (horizontal) axis over `[lo, hi]`.
fn x_axis(lo: f64, hi: f64) -> Axis {
    Axis {
        lo,
        hi,
        from: LEFT,
        to: WIDTH - RIGHT,
        log: false,
        step: None,
    }
}

/// The plotting area's y (vertical) axis over `[lo, hi]` (values, or decade exponents if `log`).
fn y_axis(lo: f64, hi: f64, log: bool) -> Axis {
    Axis {
        lo,
        hi,
        from: HEIGHT - BOTTOM,
        to: TOP,
        log,
        step: None,
    }
}

/// Opening tag, title, frame, grid, ticks and axis labels of a plot.
fn open_plot(class: &str, title: &str, x: &Axis, y: &Axis, x_label: &str, y_label: &str) -> String {
    let mut s = String::new();
    out!(
        s,
        "<svg class=\"plot {class}\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" \
         role=\"img\" aria-label=\"{t}\" font-family=\"sans-serif\" font-size=\"12\">\
         <title>{t}</title>",
        w = coord(WIDTH),
        h = coord(HEIGHT),
        t = escape(title),
    );
    out!(
        s,
        "<text x=\"{}\" y=\"18\" font-size=\"14\" font-weight=\"bold\">{}</text>",
        coord(LEFT),
        escape(title)
    );
    out!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\" stroke=\"#444444\"/>",
        coord(LEFT),
        coord(TOP),
        coord(WIDTH - LEFT - RIGHT),
        coord(HEIGHT - TOP - BOTTOM)
    );
    s.push_str("<g class=\"ticks\" stroke=\"#e0e0e0\" stroke-width=\"1\">");
    let x_ticks = x.ticks(8);
    let y_ticks = y.ticks(6);
    for (value, _) in &x_ticks {
        let px = x.map(*value);
        out!(
            s,
            "<line x1=\"{p}\" y1=\"{}\" x2=\"{p}\" y2=\"{}\"/>",
            coord(TOP),
            coord(HEIGHT - BOTTOM),
            p = coord(px)
        );
    }
    for (value, _) in &y_ticks {
        let py = y.map(*value);
        out!(
            s,
            "<line x1=\"{}\" y1=\"{p}\" x2=\"{}\" y2=\"{p}\"/>",
            coord(LEFT),
            coord(WIDTH - RIGHT),
            p = coord(py)
        );
    }
    s.push_str("</g><g class=\"tick-labels\" fill=\"#222222\">");
    for (value, label) in &x_ticks {
        out!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            coord(x.map(*value)),
            coord(HEIGHT - BOTTOM + 16.0),
            escape(label)
        );
    }
    for (value, label) in &y_ticks {
        out!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
            coord(LEFT - 6.0),
            coord(y.map(*value) + 4.0),
            escape(label)
        );
    }
    out!(
        s,
        "</g><text class=\"x-label\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
        coord((LEFT + WIDTH - RIGHT) / 2.0),
        coord(HEIGHT - 8.0),
        escape(x_label)
    );
    let yc = (TOP + HEIGHT - BOTTOM) / 2.0;
    out!(
        s,
        "<text class=\"y-label\" x=\"16\" y=\"{y}\" text-anchor=\"middle\" \
         transform=\"rotate(-90 16 {y})\">{}</text>",
        escape(y_label),
        y = coord(yc)
    );
    s
}

/// A plot that has nothing to draw: frame, title and a "no data" note.
fn empty_plot(class: &str, title: &str, note: &str) -> String {
    let x = x_axis(0.0, 1.0);
    let y = y_axis(0.0, 1.0, false);
    let mut s = open_plot(class, title, &x, &y, "", "");
    out!(
        s,
        "<text class=\"no-data\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#666666\">{}</text></svg>",
        coord(WIDTH / 2.0),
        coord(HEIGHT / 2.0),
        escape(note)
    );
    s
}

/// SVG path data of a polyline with gaps, points in data coordinates.
fn path_data(points: &[Option<(f64, f64)>], x: &Axis, y: &Axis) -> String {
    let mut d = String::new();
    let mut pen_down = false;
    for point in points {
        match point {
            Some((a, b)) => {
                let (px, py) = (x.map(*a), y.map(*b));
                if !(px.is_finite() && py.is_finite()) {
                    pen_down = false;
                    continue;
                }
                out!(
                    d,
                    "{}{} {} ",
                    if pen_down { "L" } else { "M" },
                    coord(px),
                    coord(py)
                );
                pen_down = true;
            }
            None => pen_down = false,
        }
    }
    d.trim_end().to_string()
}

/// A legend of coloured entries along the top right of the plot: `(colour, dashed, label)`.
fn legend(entries: &[(&str, bool, String)]) -> String {
    let mut s = String::from("<g class=\"legend\">");
    // Right-aligned: measure with an approximate 7 units per character at font size 12.
    let widths: Vec<f64> = entries
        .iter()
        .map(|(_, _, label)| 30.0 + 7.0 * label.chars().count() as f64)
        .collect();
    let mut px = WIDTH - RIGHT - widths.iter().sum::<f64>();
    px = px.max(LEFT + 200.0);
    for ((colour, dashed, label), width) in entries.iter().zip(&widths) {
        out!(
            s,
            "<line x1=\"{}\" y1=\"14\" x2=\"{}\" y2=\"14\" stroke=\"{colour}\" stroke-width=\"2\"{}/>\
             <text x=\"{}\" y=\"18\">{}</text>",
            coord(px),
            coord(px + 20.0),
            if *dashed {
                " stroke-dasharray=\"6 4\""
            } else {
                ""
            },
            coord(px + 24.0),
            escape(label)
        );
        px += width;
    }
    s.push_str("</g>");
    s
}

/// Trend plot: each series' robust deviation `z` against window start time, with dashed
/// horizontal lines at `±alert` (amber) and `±danger` (red).
pub(crate) fn trend_svg(trend: &Trend, thresholds: &ThresholdInfo, title: &str) -> String {
    let series: Vec<(String, Vec<Option<Point>>)> = trend
        .series
        .iter()
        .map(|s| {
            let points = trend
                .window_start_s
                .iter()
                .zip(&s.values)
                .map(|(&t, v)| match v {
                    Some(z) if t.is_finite() && z.is_finite() => Some((t, *z)),
                    _ => None,
                })
                .collect::<Vec<_>>();
            (
                s.name.clone(),
                decimate_min_max(&points, MAX_PLOT_POINTS / 2),
            )
        })
        .collect();
    let all = series.iter().flat_map(|(_, p)| p.iter().flatten());
    let (mut t_lo, mut t_hi, mut z_lo, mut z_hi) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(t, z) in all {
        t_lo = t_lo.min(t);
        t_hi = t_hi.max(t);
        z_lo = z_lo.min(z);
        z_hi = z_hi.max(z);
    }
    if !t_lo.is_finite() {
        return empty_plot("plot-trend", title, "no trend data");
    }
    let mut threshold_lines: Vec<(f64, &str)> = Vec::new();
    for (level, colour) in [
        (thresholds.alert, ALERT_COLOUR),
        (thresholds.danger, DANGER_COLOUR),
    ] {
        if level.is_finite() && level > 0.0 {
            threshold_lines.push((level, colour));
            z_lo = z_lo.min(-level);
            z_hi = z_hi.max(level);
        }
    }
    let (t_lo, t_hi) = if t_hi > t_lo {
        (t_lo, t_hi)
    } else {
        padded_range(t_lo, t_hi, 0.0)
    };
    let (z_lo, z_hi) = padded_range(z_lo, z_hi, 0.05);
    let x = x_axis(t_lo, t_hi);
    let y = y_axis(z_lo, z_hi, false);
    let mut s = open_plot(
        "plot-trend",
        title,
        &x,
        &y,
        "window start time (s)",
        "robust deviation z (-)",
    );
    for (level, colour) in &threshold_lines {
        for sign in [1.0, -1.0] {
            let py = coord(y.map(sign * level));
            out!(
                s,
                "<line class=\"threshold\" x1=\"{}\" y1=\"{py}\" x2=\"{}\" y2=\"{py}\" \
                 stroke=\"{colour}\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>",
                coord(LEFT),
                coord(WIDTH - RIGHT)
            );
        }
    }
    let mut entries: Vec<(&str, bool, String)> = Vec::new();
    for (i, (name, points)) in series.iter().enumerate() {
        let colour = SERIES_COLOURS[i % SERIES_COLOURS.len()];
        let d = path_data(points, &x, &y);
        if !d.is_empty() {
            out!(
                s,
                "<path class=\"series\" d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\"/>"
            );
            // A lone point between gaps draws no line: mark every point when there are few.
            if points.len() <= 200 {
                for (a, b) in points.iter().flatten() {
                    out!(
                        s,
                        "<circle cx=\"{}\" cy=\"{}\" r=\"2\" fill=\"{colour}\"/>",
                        coord(x.map(*a)),
                        coord(y.map(*b))
                    );
                }
            }
        }
        entries.push((colour, false, name.clone()));
    }
    if threshold_lines.iter().any(|(_, c)| *c == ALERT_COLOUR) {
        entries.push((
            ALERT_COLOUR,
            true,
            format!("alert ±{}", format_number(thresholds.alert)),
        ));
    }
    if threshold_lines.iter().any(|(_, c)| *c == DANGER_COLOUR) {
        entries.push((
            DANGER_COLOUR,
            true,
            format!("danger ±{}", format_number(thresholds.danger)),
        ));
    }
    s.push_str(&legend(&entries));
    s.push_str("</svg>");
    s
}

/// Colour and legend name of a spectrum marker kind.
fn marker_style(kind: &MarkerKind) -> (&'static str, &'static str) {
    match kind {
        MarkerKind::Mesh => ("#6a3d9a", "mesh"),
        MarkerKind::Harmonic => ("#1f77b4", "mesh harmonic"),
        MarkerKind::Sideband => ("#2ca02c", "sideband"),
        MarkerKind::Shaft => ("#8c564b", "shaft"),
    }
}

/// Smallest amplitude drawn on the log axis, as a fraction of the largest: 10^-6 (120 dB).
/// Lower amplitudes (and zeros) are drawn on the floor of the plot.
const LOG_FLOOR_RATIO: f64 = 1e-6;

/// Spectrum plot: amplitude on a decadic log axis against frequency, decimated by
/// [`decimate_max`] to [`MAX_PLOT_POINTS`] columns, with vertical marker lines coloured by
/// kind, labels on mesh and harmonic markers, and a legend of the kinds present.
pub(crate) fn spectrum_svg(spectrum: &SpectrumPlot, title: &str) -> String {
    let points = decimate_max(&spectrum.frequency_hz, &spectrum.amplitude, MAX_PLOT_POINTS);
    let top = points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    if points.is_empty() || !(top > 0.0) {
        return empty_plot("plot-spectrum", title, "no spectrum data");
    }
    let smallest = points
        .iter()
        .map(|p| p.1)
        .filter(|a| *a > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = smallest.max(top * LOG_FLOOR_RATIO);
    let lo_exp = floor.log10().floor();
    let mut hi_exp = top.log10().ceil();
    if hi_exp <= lo_exp {
        hi_exp = lo_exp + 1.0;
    }
    // The frequency range of all drawable bins, not of the decimated points (a column keeps
    // its tallest bin, which is rarely the first or last one).
    let (f_lo, f_hi) = spectrum
        .frequency_hz
        .iter()
        .zip(&spectrum.amplitude)
        .filter(|(f, a)| f.is_finite() && a.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (f, _)| {
            (lo.min(*f), hi.max(*f))
        });
    let (f_lo, f_hi) = if f_hi > f_lo {
        (f_lo, f_hi)
    } else {
        padded_range(f_lo, f_hi, 0.0)
    };
    let x = x_axis(f_lo, f_hi);
    let y = y_axis(lo_exp, hi_exp, true);
    let bottom_value = 10f64.powf(lo_exp);
    let unit = if spectrum.unit.is_empty() {
        String::from("amplitude")
    } else {
        format!("amplitude ({})", spectrum.unit)
    };
    let mut s = open_plot("plot-spectrum", title, &x, &y, "frequency (Hz)", &unit);
    let line: Vec<Option<(f64, f64)>> = points
        .iter()
        .map(|&(f, a)| Some((f, a.max(bottom_value))))
        .collect();
    out!(
        s,
        "<path class=\"spectrum\" d=\"{}\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>",
        path_data(&line, &x, &y)
    );
    let mut kinds_present: Vec<&MarkerKind> = Vec::new();
    s.push_str("<g class=\"markers\">");
    for marker in &spectrum.markers {
        let f = marker.frequency_hz;
        if !(f.is_finite() && f_lo <= f && f <= f_hi) {
            continue;
        }
        if !kinds_present.contains(&&marker.kind) {
            kinds_present.push(&marker.kind);
        }
        let (colour, kind_name) = marker_style(&marker.kind);
        let px = coord(x.map(f));
        out!(
            s,
            "<line class=\"marker marker-{kind_name_class}\" x1=\"{px}\" y1=\"{}\" x2=\"{px}\" y2=\"{}\" \
             stroke=\"{colour}\" stroke-width=\"1\" stroke-opacity=\"0.8\"{dash}>\
             <title>{} at {} Hz</title></line>",
            coord(TOP),
            coord(HEIGHT - BOTTOM),
            escape(&marker.label),
            format_number(f),
            kind_name_class = kind_name.replace(' ', "-"),
            dash = if matches!(marker.kind, MarkerKind::Sideband) {
                " stroke-dasharray=\"3 3\""
            } else {
                ""
            },
        );
        if matches!(marker.kind, MarkerKind::Mesh | MarkerKind::Harmonic) {
            let lx = x.map(f) + 4.0;
            let ly = TOP + 6.0;
            out!(
                s,
                "<text class=\"marker-label\" x=\"{lx}\" y=\"{ly}\" fill=\"{colour}\" \
                 font-size=\"11\" text-anchor=\"end\" transform=\"rotate(-90 {lx} {ly})\">{}</text>",
                escape(&marker.label),
                lx = coord(lx),
                ly = coord(ly)
            );
        }
    }
    s.push_str("</g>");
    let mut entries: Vec<(&str, bool, String)> = vec![("#333333", false, "spectrum".to_string())];
    for kind in [
        MarkerKind::Mesh,
        MarkerKind::Harmonic,
        MarkerKind::Sideband,
        MarkerKind::Shaft,
    ] {
        if kinds_present.contains(&&kind) {
            let (colour, name) = marker_style(&kind);
            entries.push((
                colour,
                matches!(kind, MarkerKind::Sideband),
                name.to_string(),
            ));
        }
    }
    s.push_str(&legend(&entries));
    s.push_str("</svg>");
    s
}

/// TSA waveform over one revolution: sample `i` of `n` at angle `360 i / n` degrees, with
/// ticks every 45 degrees and tooth-pitch ticks (every `360 / teeth` degrees) when the number
/// of teeth is known.
pub(crate) fn waveform_svg(waveform: &Waveform, unit: &str, title: &str) -> String {
    let n = waveform.samples.len();
    let points: Vec<Option<(f64, f64)>> = waveform
        .samples
        .iter()
        .enumerate()
        .map(|(i, &v)| v.is_finite().then(|| (360.0 * i as f64 / n as f64, v)))
        .collect();
    let points = decimate_min_max(&points, MAX_PLOT_POINTS / 2);
    let (lo, hi) = points
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    if !lo.is_finite() {
        return empty_plot("plot-tsa", title, "no TSA data");
    }
    let (lo, hi) = padded_range(lo, hi, 0.05);
    // Ticks every 45 degrees (automatic ticks over 0..360 would step by 50).
    let x = Axis {
        step: Some(45.0),
        ..x_axis(0.0, 360.0)
    };
    let y = y_axis(lo, hi, false);
    let y_label = if unit.is_empty() {
        String::from("TSA")
    } else {
        format!("TSA ({unit})")
    };
    let mut s = open_plot("plot-tsa", title, &x, &y, "shaft angle (deg)", &y_label);
    if let Some(teeth) = waveform.teeth.filter(|t| *t > 0) {
        s.push_str("<g class=\"tooth-ticks\" stroke=\"#555555\" stroke-width=\"1\">");
        for j in 0..=teeth {
            let px = coord(x.map(360.0 * f64::from(j) / f64::from(teeth)));
            out!(
                s,
                "<line x1=\"{px}\" y1=\"{}\" x2=\"{px}\" y2=\"{}\"/>",
                coord(HEIGHT - BOTTOM - 7.0),
                coord(HEIGHT - BOTTOM)
            );
        }
        s.push_str("</g>");
    }
    out!(
        s,
        "<path class=\"tsa\" d=\"{}\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.2\"/>",
        path_data(&points, &x, &y)
    );
    let mut entries = vec![("#1f77b4", false, format!("{} TSA", waveform.shaft))];
    if let Some(teeth) = waveform.teeth.filter(|t| *t > 0) {
        entries.push((
            "#555555",
            false,
            format!(
                "tooth pitch {} deg (z = {teeth})",
                format_number(360.0 / f64::from(teeth))
            ),
        ));
    }
    s.push_str(&legend(&entries));
    s.push_str("</svg>");
    s
}
