//! The dashboard layouts of `dashboards/` (Foxglove and Lichtblick), built from the topic
//! contract and the feature names of the row definition.

use serde_json::{Map, Value, json};

use super::topics::{
    LEVEL_FIELD, SCORE_FIELD, Shaft, TOPIC_FLAGS, deviation_topic, features_topic, spectrum_topic,
    tsa_topic,
};
use crate::features::{WindowFeatureNames, WindowFeatures};
use crate::flags::Thresholds;
use crate::io::mcap::vibration_topic;

/// The feature names, from the row definition.
const N: WindowFeatureNames = WindowFeatures::NAMES;

/// Features of the dashboards' amplitude panel.
pub const DASHBOARD_AMPLITUDES: [&str; 2] = [N.rms, N.mesh_amplitude_h1];

/// Features of the dashboards' shape panel.
pub const DASHBOARD_SHAPE: [&str; 4] = [N.kurtosis, N.fm4, N.na4, N.ser_h1];

/// Features the dashboards plot (the deviation panel, in its order): those of
/// [`DASHBOARD_AMPLITUDES`] and [`DASHBOARD_SHAPE`], all columns of the feature table.
pub const DASHBOARD_FEATURES: [&str; 6] = [
    N.rms,
    N.kurtosis,
    N.fm4,
    N.na4,
    N.ser_h1,
    N.mesh_amplitude_h1,
];

/// Channels of the committed dashboards: the vibration sensor of the bundled scenarios
/// (`sensor = "housing"` in `datasets/scenarios/*.toml`, also the scenario default).
pub const DASHBOARD_CHANNELS: [&str; 1] = ["housing"];

/// A viewer whose layout file gearcm generates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dashboard {
    /// Foxglove (layout format of Foxglove Studio's open source `studio-base`).
    Foxglove,
    /// Lichtblick (the fork of Foxglove Studio, `suite-base`).
    Lichtblick,
}

impl Dashboard {
    /// Both viewers.
    pub const ALL: [Dashboard; 2] = [Dashboard::Foxglove, Dashboard::Lichtblick];

    /// File name of the committed layout in `dashboards/`.
    pub fn file_name(self) -> &'static str {
        match self {
            Dashboard::Foxglove => "foxglove-gearcm.json",
            Dashboard::Lichtblick => "lichtblick-gearcm.json",
        }
    }

    /// The panel-config key of a user-chosen panel title (`PANEL_TITLE_CONFIG_KEY` of each
    /// viewer's `util/layout.ts`).
    pub fn title_key(self) -> &'static str {
        match self {
            Dashboard::Foxglove => "foxglovePanelTitle",
            Dashboard::Lichtblick => "lichtblickPanelTitle",
        }
    }

    /// The layout for these channels ([`foxglove_layout`], [`lichtblick_layout`]).
    pub fn layout(self, channels: &[&str]) -> Value {
        dashboard_layout(self, channels)
    }
}

/// The Foxglove layout for `channels` (import it with "Import from file…" in the Layouts
/// menu). See [`dashboard_layout`] for the panels.
pub fn foxglove_layout(channels: &[&str]) -> Value {
    dashboard_layout(Dashboard::Foxglove, channels)
}

/// The Lichtblick layout for `channels`. See [`dashboard_layout`] for the panels.
pub fn lichtblick_layout(channels: &[&str]) -> Value {
    dashboard_layout(Dashboard::Lichtblick, channels)
}

/// The text of a layout file: pretty-printed JSON with a final newline (what
/// `dashboards/*.json` hold).
pub fn layout_file_text(layout: &Value) -> String {
    let mut text = serde_json::to_string_pretty(layout)
        .unwrap_or_else(|_| unreachable!("a serde_json::Value always serializes"));
    text.push('\n');
    text
}

/// Per channel, left column: feature trends (`rms`, `mesh_amplitude_h1`; `kurtosis`, `fm4`,
/// `na4`, `ser_h1` from `/features/<ch>`), the robust deviations `z` of the same features from
/// `/deviation/<ch>` with reference lines at ±alert and ±danger of the default thresholds
/// ([`Thresholds::default`], 4 and 8) and the window's score, and the flag level of each window
/// (State Transitions on `/features/<ch>.level`); right column: the latest spectrum (XY plot of
/// `amplitude[:]` over `frequency_hz[:]`), the pinion and gear TSA waveforms (over
/// `angle_deg[:]`) and the latest vibration block (`/vibration/<ch>.samples[:]` over its index,
/// from the vibration log opened beside the analysis log). Below all channels: the Log panel on
/// `/flags`. Several channels go into one tab each.
///
/// The format is the `LayoutData` of both viewers: `configById` (panel id `Type!name` → config),
/// `layout` (a binary tree of `{direction, first, second, splitPercentage}` splits),
/// `globalVariables`, `userNodes`, `playbackConfig`. Panel configs follow `PlotConfig`
/// (`paths`, `xAxisVal`, `xAxisPath`), the Log panel's `Config` (`topicToRender`,
/// `minLogLevel`, `searchTerms`) and `StateTransitionConfig` (`paths`, `isSynced`).
pub fn dashboard_layout(app: Dashboard, channels: &[&str]) -> Value {
    let mut config_by_id = Map::new();
    let mut channel_trees = Vec::with_capacity(channels.len());
    for &channel in channels {
        channel_trees.push(channel_panels(app, channel, &mut config_by_id));
    }
    let flags_id = "RosOut!flags".to_string();
    config_by_id.insert(
        flags_id.clone(),
        json!({
            app.title_key(): "Flag log",
            "topicToRender": TOPIC_FLAGS,
            "minLogLevel": 1,
            "searchTerms": [],
        }),
    );
    let body = match channel_trees.len() {
        0 => None,
        1 => channel_trees.pop(),
        _ => {
            let tabs: Vec<Value> = channels
                .iter()
                .zip(channel_trees)
                .map(|(channel, layout)| json!({ "title": channel, "layout": layout }))
                .collect();
            let tab_id = "Tab!channels".to_string();
            config_by_id.insert(tab_id.clone(), json!({ "activeTabIdx": 0, "tabs": tabs }));
            Some(Value::from(tab_id))
        }
    };
    let layout = match body {
        Some(body) => split("column", body, Value::from(flags_id), 80.0),
        None => Value::from(flags_id),
    };
    json!({
        "configById": config_by_id,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": layout,
    })
}

/// Adds the panels of one channel to `config_by_id` and returns their layout tree.
fn channel_panels(app: Dashboard, channel: &str, config_by_id: &mut Map<String, Value>) -> Value {
    let features = features_topic(channel);
    let deviation = deviation_topic(channel);
    let spectrum = spectrum_topic(channel);
    let vibration = vibration_topic(channel);
    let thresholds = Thresholds::default();
    let title = |text: &str| format!("{channel}: {text}");
    let field = |topic: &str, name: &str| format!("{topic}.{name}");

    let mut left = Vec::new();
    let mut right = Vec::new();
    let mut add = |column: &mut Vec<Value>, id: String, config: Value| {
        config_by_id.insert(id.clone(), config);
        column.push(Value::from(id));
    };

    let amplitude_paths: Vec<Value> = DASHBOARD_AMPLITUDES
        .iter()
        .map(|name| series(&field(&features, name), name, None))
        .collect();
    add(
        &mut left,
        format!("Plot!{channel}-amplitudes"),
        time_plot(app, &title("rms and mesh amplitude"), amplitude_paths),
    );
    let shape_paths: Vec<Value> = DASHBOARD_SHAPE
        .iter()
        .map(|name| series(&field(&features, name), name, None))
        .collect();
    add(
        &mut left,
        format!("Plot!{channel}-shape"),
        time_plot(app, &title("kurtosis, FM4, NA4, SER"), shape_paths),
    );
    let mut deviation_paths: Vec<Value> = DASHBOARD_FEATURES
        .iter()
        .map(|name| series(&field(&deviation, name), &format!("z {name}"), None))
        .collect();
    deviation_paths.push(series(&field(&deviation, SCORE_FIELD), SCORE_FIELD, None));
    for (value, label, color) in [
        (thresholds.alert, "alert", "#f5a623"),
        (-thresholds.alert, "alert", "#f5a623"),
        (thresholds.danger, "danger", "#d0021b"),
        (-thresholds.danger, "danger", "#d0021b"),
    ] {
        deviation_paths.push(series(&value.to_string(), label, Some(color)));
    }
    add(
        &mut left,
        format!("Plot!{channel}-deviation"),
        time_plot(
            app,
            &title("deviation z from the baseline"),
            deviation_paths,
        ),
    );
    add(
        &mut left,
        format!("StateTransitions!{channel}-level"),
        json!({
            app.title_key(): title("flag level"),
            "paths": [series(&field(&features, LEVEL_FIELD), LEVEL_FIELD, None)],
            "isSynced": true,
        }),
    );

    add(
        &mut right,
        format!("Plot!{channel}-spectrum"),
        xy_plot(
            app,
            &title("latest spectrum (Hz)"),
            &field(&spectrum, "frequency_hz[:]"),
            &field(&spectrum, "amplitude[:]"),
            "amplitude",
        ),
    );
    for shaft in Shaft::ALL {
        let topic = tsa_topic(channel, shaft);
        add(
            &mut right,
            format!("Plot!{channel}-tsa-{}", shaft.name()),
            xy_plot(
                app,
                &title(&format!("TSA of the {} shaft (deg)", shaft.name())),
                &field(&topic, "angle_deg[:]"),
                &field(&topic, "amplitude[:]"),
                shaft.name(),
            ),
        );
    }
    add(
        &mut right,
        format!("Plot!{channel}-vibration"),
        json!({
            app.title_key(): title("latest vibration block (sample index)"),
            "paths": [series(&field(&vibration, "samples[:]"), "acceleration", None)],
            "showXAxisLabels": true,
            "showYAxisLabels": true,
            "showLegend": true,
            "legendDisplay": "floating",
            "showPlotValuesInLegend": false,
            "isSynced": false,
            "xAxisVal": "index",
            "sidebarDimension": 240,
        }),
    );
    split("row", stack("column", left), stack("column", right), 50.0)
}

/// One series of a Plot or State Transitions panel (`PlotPath`): a message path, or a number
/// for a reference line.
fn series(value: &str, label: &str, color: Option<&str>) -> Value {
    let mut path = json!({
        "value": value,
        "enabled": true,
        "timestampMethod": "receiveTime",
        "label": label,
    });
    if let (Some(color), Value::Object(map)) = (color, &mut path) {
        map.insert("color".into(), Value::from(color));
    }
    path
}

/// A time-series Plot panel synced with the other time-series panels.
fn time_plot(app: Dashboard, title: &str, paths: Vec<Value>) -> Value {
    json!({
        app.title_key(): title,
        "paths": paths,
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "showPlotValuesInLegend": true,
        "isSynced": true,
        "xAxisVal": "timestamp",
        "sidebarDimension": 240,
    })
}

/// An XY Plot panel of the message at playback time: `y_path` over `x_path`
/// (`xAxisVal = "currentCustom"`).
fn xy_plot(app: Dashboard, title: &str, x_path: &str, y_path: &str, label: &str) -> Value {
    json!({
        app.title_key(): title,
        "paths": [series(y_path, label, None)],
        "xAxisVal": "currentCustom",
        "xAxisPath": { "value": x_path, "enabled": true },
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "showPlotValuesInLegend": false,
        "isSynced": false,
        "sidebarDimension": 240,
    })
}

/// A split of the mosaic tree.
fn split(direction: &str, first: Value, second: Value, percentage: f64) -> Value {
    json!({
        "direction": direction,
        "first": first,
        "second": second,
        "splitPercentage": percentage,
    })
}

/// Panels stacked in `direction` with equal shares: `n` panels give a first split at `100/n` %.
fn stack(direction: &str, mut items: Vec<Value>) -> Value {
    match items.len() {
        0 => Value::Null,
        1 => items.remove(0),
        n => {
            let first = items.remove(0);
            let percentage = (1000.0 / n as f64).round() / 10.0;
            split(direction, first, stack(direction, items), percentage)
        }
    }
}
