//! Analysis logs (`gearcm::io::mcap::analysis`) and the dashboard layouts in `dashboards/`.
//!
//! Expected values come from: the layout generator itself only for the check that the committed
//! files were generated (so they can never drift from the writer's topic names); the analysis
//! log this test writes and reads back with the mcap crate's own reader (every message path of
//! the dashboards must name a topic and a field found in it); the vibration topics of the
//! simulate writer (`/vibration/<sensor>`, `/tacho`, `/dte`, `/mesh_force`, README `gearcm simulate`) with
//! the field names of the `gearcm.VibrationBlock` descriptor; the bundled scenarios
//! (`datasets/scenarios/*.toml`, `signal.sensor`); the panel types and `foxglove.Log` schema
//! name the viewers' sources accept (quoted where used); closed forms for log times
//! (`start + round(t · 10⁹)` ns) and TSA angles (`360° · j / L`); and the official Python `mcap`
//! reader (`tests/python/read_analysis_mcap.py`) when `GEARCM_PYTHON` is set.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use gearcm::features::{FeatureValue, WindowFeatures};
use gearcm::flags::Level;
use gearcm::io::mcap::analysis::{
    self, AnalysisError, AnalysisWriter, DASHBOARD_CHANNELS, DASHBOARD_FEATURES, Dashboard, Shaft,
};
use gearcm::io::mcap::{self as log, LogMetadata, schema};
use serde_json::Value;

/// A fresh, empty folder for one test under Cargo's per-target temporary folder.
fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("dashboards-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn repo_path(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// Start time of the test logs: 2023-11-14T22:13:20.123456789Z in ns since the Unix epoch.
const START_NS: u64 = 1_700_000_000_123_456_789;

/// Window length of the test log (s); windows start at 0, 0.5, 1.0, ...
const WINDOW_S: f64 = 0.5;

/// Windows written per channel.
const WINDOWS: usize = 3;

/// The float columns of the feature table: what `gearcm compare` passes to `write_features`.
fn float_feature_names() -> Vec<&'static str> {
    WindowFeatures::default()
        .columns()
        .into_iter()
        .filter(|(_, value)| matches!(value, FeatureValue::Float(_)))
        .map(|(name, _)| name)
        .collect()
}

/// Writes the analysis log `gearcm compare` would write for `channels`: `WINDOWS` windows of
/// every float feature (one of them `None`), deviations, a flag per window, one spectrum and
/// both TSA waveforms.
fn write_sample_log(path: &Path, channels: &[&str]) -> analysis::AnalysisSummary {
    let metadata = LogMetadata::new("root_crack", 99, "name = \"pair\"\n").with("baseline", "b");
    let mut writer = AnalysisWriter::create(path, &metadata, START_NS).unwrap();
    let names = float_feature_names();
    let levels = [Level::Ok, Level::Alert, Level::Danger];
    for channel in channels {
        for (w, level) in levels.iter().enumerate().take(WINDOWS) {
            let t = w as f64 * WINDOW_S;
            let values: Vec<(&str, Option<f64>)> = names
                .iter()
                .enumerate()
                .map(|(k, &name)| (name, (k != 1).then_some(k as f64 + 0.25 * w as f64)))
                .collect();
            let z: Vec<(&str, Option<f64>)> = names
                .iter()
                .map(|&name| (name, Some(4.0 * w as f64 - 1.0)))
                .collect();
            let score = 2.0 * w as f64;
            writer
                .write_features(channel, t, score, *level, &values)
                .unwrap();
            writer
                .write_deviations(channel, t, score, *level, &z)
                .unwrap();
            writer
                .write_flag(t, *level, channel, &format!("window {w}: {}", level.name()))
                .unwrap();
        }
        let frequency_hz: Vec<f64> = (0..9).map(|k| k as f64 * 12.5).collect();
        let amplitude: Vec<f64> = (0..9).map(|k| 1.0 / (k as f64 + 1.0)).collect();
        writer
            .write_spectrum(channel, 1.0, &frequency_hz, &amplitude, "m/s^2")
            .unwrap();
        for (shaft, points) in [(Shaft::Pinion, 8), (Shaft::Gear, 12)] {
            let samples: Vec<f64> = (0..points).map(|j| (j as f64).sin()).collect();
            writer
                .write_tsa(channel, shaft, 1.0, &samples, "m/s^2")
                .unwrap();
        }
    }
    writer.finish().unwrap()
}

/// One channel of a log as read back by the mcap crate.
#[derive(Debug)]
struct ReadChannel {
    schema_name: String,
    schema_encoding: String,
    schema: Value,
    message_encoding: String,
    metadata: BTreeMap<String, String>,
    /// (log_time, message) in file order.
    messages: Vec<(u64, Value)>,
}

/// Every channel of an analysis log, read with `mcap::MessageStream` (which checks the CRCs).
fn read_log(path: &Path) -> BTreeMap<String, ReadChannel> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, ReadChannel> = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let channel = &message.channel;
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        let entry = out
            .entry(channel.topic.clone())
            .or_insert_with(|| ReadChannel {
                schema_name: schema.name.clone(),
                schema_encoding: schema.encoding.clone(),
                schema: serde_json::from_slice(&schema.data).unwrap(),
                message_encoding: channel.message_encoding.clone(),
                metadata: channel.metadata.clone(),
                messages: Vec::new(),
            });
        let value: Value = serde_json::from_slice(&message.data).unwrap();
        entry.messages.push((message.log_time, value));
    }
    out
}

/// The `gearcm` metadata record of a log, from its summary's metadata index.
fn gearcm_metadata(path: &Path) -> BTreeMap<String, String> {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let index = summary
        .metadata_indexes
        .iter()
        .find(|index| index.name == log::METADATA_NAME)
        .expect("a gearcm metadata record");
    mcap::read::metadata(&bytes, index).unwrap().metadata
}

/// Every string in a JSON value, with the key it sits under (`None` for array items).
fn strings<'a>(value: &'a Value, key: Option<&'a str>, out: &mut Vec<(Option<&'a str>, &'a str)>) {
    match value {
        Value::String(s) => out.push((key, s)),
        Value::Array(items) => items.iter().for_each(|item| strings(item, key, out)),
        Value::Object(map) => map.iter().for_each(|(k, v)| strings(v, Some(k), out)),
        _ => {}
    }
}

/// Whether `text` is an `id` of the viewers' message-path grammar (`id -> [a-zA-Z0-9_-]:+`,
/// Lichtblick packages/message-path/src/grammar.ne, from Foxglove Studio's).
fn is_grammar_id(text: &str) -> bool {
    !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// A message path `/topic.field[:]` split into the topic and its field segments
/// (`("field", true)` for a segment with an array slice), checked against the subset of the
/// message-path grammar gearcm uses: a topic of `/id` parts, then `.id` names, each optionally
/// followed by the whole-array slice `[:]`.
fn parse_path(path: &str) -> (String, Vec<(String, bool)>) {
    let mut parts = path.split('.');
    let topic = parts.next().unwrap().to_string();
    assert!(
        topic.starts_with('/') && topic[1..].split('/').all(is_grammar_id),
        "topic of {path} is not `/id/id...`"
    );
    let fields = parts
        .map(|segment| match segment.find('[') {
            Some(at) => {
                assert_eq!(
                    &segment[at..],
                    "[:]",
                    "only whole-array slices are used: {path}"
                );
                (segment[..at].to_string(), true)
            }
            None => (segment.to_string(), false),
        })
        .collect::<Vec<(String, bool)>>();
    for (name, _) in &fields {
        assert!(is_grammar_id(name), "field `{name}` of {path} is not an id");
    }
    (topic, fields)
}

/// The committed layout files, parsed.
fn committed_layouts() -> Vec<(Dashboard, Value)> {
    Dashboard::ALL
        .iter()
        .map(|&app| {
            let path = repo_path("dashboards").join(app.file_name());
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
            (app, serde_json::from_str(&text).unwrap())
        })
        .collect()
}

#[test]
fn committed_layouts_are_what_the_generator_makes() {
    // The files are generated from the writer's topic functions; run with
    // GEARCM_UPDATE_DASHBOARDS=1 to write them again after changing the generator.
    for app in Dashboard::ALL {
        let expected = analysis::layout_file_text(&app.layout(&DASHBOARD_CHANNELS));
        let path = repo_path("dashboards").join(app.file_name());
        if std::env::var_os("GEARCM_UPDATE_DASHBOARDS").is_some() {
            std::fs::write(&path, &expected).unwrap();
        }
        let committed = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        assert!(
            committed == expected,
            "{} differs from the generator's output; regenerate it with \
             GEARCM_UPDATE_DASHBOARDS=1 cargo test --test integration dashboards::",
            path.display()
        );
    }
}

#[test]
fn dashboard_channels_are_the_sensors_of_the_bundled_scenarios() {
    // Each bundled scenario names its sensor in `[signal] sensor = ...` (the vibration topic is
    // `/vibration/<sensor>`); the committed dashboards must show exactly those channels.
    let mut sensors = BTreeSet::new();
    for entry in std::fs::read_dir(repo_path("datasets/scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            let file: toml::Table = text.parse().unwrap();
            let sensor = file["signal"]["sensor"].as_str().unwrap().to_string();
            sensors.insert(sensor);
        }
    }
    assert!(!sensors.is_empty(), "no scenario found");
    let shown: BTreeSet<String> = DASHBOARD_CHANNELS.iter().map(|s| s.to_string()).collect();
    assert_eq!(shown, sensors);
    // The features plotted are columns of the feature table (README `gearcm features`).
    for name in DASHBOARD_FEATURES {
        assert!(
            WindowFeatures::COLUMNS.iter().any(|c| c.name == name),
            "{name} is not a feature column"
        );
    }
}

#[test]
fn every_dashboard_path_names_a_topic_and_field_gearcm_writes() {
    let dir = test_dir("paths");
    let path = dir.join("analysis.mcap");
    write_sample_log(&path, &DASHBOARD_CHANNELS);
    let written = read_log(&path);

    // Topics of a simulate log (src/pipeline/simulate.rs adds exactly these) and the fields of their
    // message, from the descriptor the vibration log carries as its schema.
    let descriptor = schema::file_descriptor_set();
    let block_fields: BTreeMap<String, bool> = descriptor.file[0].message_type[0]
        .field
        .iter()
        .map(|f| {
            let repeated = f.label() == prost_types::field_descriptor_proto::Label::Repeated;
            (f.name().to_string(), repeated)
        })
        .collect();
    let mut vibration_topics: BTreeSet<String> = DASHBOARD_CHANNELS
        .iter()
        .map(|ch| log::vibration_topic(ch))
        .collect();
    vibration_topics
        .extend([log::TOPIC_TACHO, log::TOPIC_DTE, log::TOPIC_MESH_FORCE].map(String::from));

    for (app, layout) in committed_layouts() {
        let mut found = Vec::new();
        strings(&layout, None, &mut found);
        // A series value is a message path (starts with `/`) or a number (a reference line,
        // `isReferenceLinePlotPathType` of both viewers' Plot panels); nothing else.
        for &(key, text) in &found {
            if key == Some("value") {
                assert!(
                    text.starts_with('/') || text.parse::<f64>().is_ok(),
                    "{app:?}: series value `{text}` is neither a path nor a number"
                );
            }
        }
        let paths: Vec<&str> = found
            .iter()
            .map(|&(_, text)| text)
            .filter(|text| text.starts_with('/'))
            .collect();
        assert!(paths.len() > 20, "{app:?}: only {} paths", paths.len());
        let mut topics_shown = BTreeSet::new();
        for path in paths {
            let (topic, fields) = parse_path(path);
            topics_shown.insert(topic.clone());
            if let Some(channel) = written.get(&topic) {
                assert!(
                    fields.len() <= 1,
                    "{app:?}: {path} goes deeper than gearcm's flat messages"
                );
                for (name, sliced) in &fields {
                    // The schema declares the field (the viewers build the path's datatype from
                    // it) and the messages carry it (a window may leave a value out).
                    assert!(
                        channel.schema["properties"].get(name).is_some(),
                        "{app:?}: {path}: `{name}` is not in the schema"
                    );
                    let values: Vec<&Value> = channel
                        .messages
                        .iter()
                        .filter_map(|(_, m)| m.get(name))
                        .collect();
                    assert!(
                        !values.is_empty(),
                        "{app:?}: {path}: no message has `{name}`"
                    );
                    for value in values {
                        assert_eq!(value.is_array(), *sliced, "{app:?}: {path} vs {value}");
                    }
                }
            } else if vibration_topics.contains(&topic) {
                for (name, sliced) in &fields {
                    let repeated = block_fields
                        .get(name)
                        .unwrap_or_else(|| panic!("{app:?}: {path}: no field `{name}`"));
                    assert_eq!(repeated, sliced, "{app:?}: {path}");
                }
            } else {
                panic!("{app:?}: {path} names topic {topic}, which gearcm does not write");
            }
        }
        // And the other way round: every analysis topic is shown by some panel.
        for topic in written.keys() {
            assert!(
                topics_shown.contains(topic),
                "{app:?}: {topic} is not shown"
            );
        }
        // The Log panel shows only schemas it knows; `foxglove.Log` is one of them
        // (SUPPORTED_DATATYPES in Lichtblick's panels/Log/index.tsx).
        assert_eq!(written[analysis::TOPIC_FLAGS].schema_name, "foxglove.Log");
        assert_eq!(
            layout["configById"]["RosOut!flags"]["topicToRender"],
            analysis::TOPIC_FLAGS
        );
    }
}

/// Leaves of a mosaic tree (panel ids).
fn leaves(node: &Value, out: &mut Vec<String>) {
    match node {
        Value::String(id) => out.push(id.clone()),
        Value::Object(split) => {
            assert!(
                split["direction"] == "row" || split["direction"] == "column",
                "bad split {split:?}"
            );
            let percentage = split["splitPercentage"].as_f64().unwrap();
            assert!(percentage > 0.0 && percentage < 100.0);
            leaves(&split["first"], out);
            leaves(&split["second"], out);
        }
        other => panic!("not a mosaic node: {other}"),
    }
}

#[test]
fn layouts_have_the_structure_both_viewers_load() {
    // `LayoutData` of both viewers (context/CurrentLayoutContext/actions.ts): configById,
    // layout, globalVariables, playbackConfig, userNodes. Panel types from the built-in panel
    // list (Lichtblick panels/index.ts; the same names in Foxglove Studio): the Log panel keeps
    // its legacy type `RosOut`.
    let known_types = ["Plot", "RosOut", "StateTransitions", "Tab"];
    let layouts: Vec<(Dashboard, Value)> = committed_layouts()
        .into_iter()
        .chain(Dashboard::ALL.map(|app| (app, app.layout(&["housing", "bearing"]))))
        .collect();
    for (app, layout) in layouts {
        for key in [
            "configById",
            "globalVariables",
            "userNodes",
            "playbackConfig",
            "layout",
        ] {
            assert!(layout.get(key).is_some(), "{app:?}: no {key}");
        }
        let config_by_id = layout["configById"].as_object().unwrap();
        let mut placed = Vec::new();
        leaves(&layout["layout"], &mut placed);
        for (id, config) in config_by_id {
            let panel_type = id.split('!').next().unwrap();
            assert!(known_types.contains(&panel_type), "{app:?}: panel {id}");
            if panel_type == "Tab" {
                for tab in config["tabs"].as_array().unwrap() {
                    leaves(&tab["layout"], &mut placed);
                }
            } else {
                // Each viewer's own title key (`PANEL_TITLE_CONFIG_KEY` of its util/layout.ts).
                assert!(
                    config.get(app.title_key()).is_some(),
                    "{app:?}: {id} untitled"
                );
            }
        }
        let placed_set: BTreeSet<&String> = placed.iter().collect();
        assert_eq!(
            placed_set.len(),
            placed.len(),
            "{app:?}: a panel placed twice"
        );
        let ids: BTreeSet<&String> = config_by_id.keys().collect();
        assert_eq!(
            placed_set, ids,
            "{app:?}: placed panels differ from configured ones"
        );
    }
}

/// Whether the viewers' JSON Schema parser accepts `schema` as a message type: the rules of
/// `parseJsonSchema` in `@foxglove/mcap-support` (Foxglove Studio and Lichtblick,
/// packages/mcap-support/src/parseJsonSchema.ts): the root is `"type": "object"`; each property
/// is a `oneOf` of numeric `const`s or has one `type` among boolean, string (no
/// `contentEncoding` but base64), number, integer, object (recursively) and array, whose
/// `items` have one `type` among boolean, string, number, integer and object. Anything else
/// (a list of types, `null`) throws, and the viewer drops the channel.
fn viewer_accepts(schema: &Value) -> Result<(), String> {
    if schema["type"] != "object" {
        return Err(format!("not an object: {schema}"));
    }
    let Some(properties) = schema["properties"].as_object() else {
        return Err("no properties".into());
    };
    for (name, property) in properties {
        if let Some(options) = property.get("oneOf") {
            let numeric = options
                .as_array()
                .is_some_and(|o| o.iter().all(|alt| alt["const"].is_number()));
            if !numeric {
                return Err(format!("{name}: oneOf without numeric consts"));
            }
            continue;
        }
        match property["type"].as_str() {
            Some("boolean" | "number" | "integer") => {}
            Some("string") => {
                if property
                    .get("contentEncoding")
                    .is_some_and(|e| e != "base64")
                {
                    return Err(format!("{name}: contentEncoding"));
                }
            }
            Some("object") => viewer_accepts(property).map_err(|e| format!("{name}.{e}"))?,
            Some("array") => match property["items"]["type"].as_str() {
                Some("boolean" | "string" | "number" | "integer") => {}
                Some("object") => {
                    viewer_accepts(&property["items"]).map_err(|e| format!("{name}[].{e}"))?
                }
                _ => return Err(format!("{name}: array items {}", property["items"])),
            },
            _ => return Err(format!("{name}: type {}", property["type"])),
        }
    }
    Ok(())
}

/// Whether `value` has the JSON Schema `type` (a name or a list of names).
fn has_type(value: &Value, ty: &Value) -> bool {
    let one = |name: &str| match name {
        "number" => value.is_number(),
        "integer" => value.is_u64() || value.is_i64(),
        "string" => value.is_string(),
        "array" => value.is_array(),
        "object" => value.is_object(),
        "null" => value.is_null(),
        "boolean" => value.is_boolean(),
        other => panic!("type {other} not handled"),
    };
    match ty {
        Value::String(name) => one(name),
        Value::Array(names) => names.iter().any(|n| one(n.as_str().unwrap())),
        other => panic!("bad type {other}"),
    }
}

#[test]
fn messages_satisfy_their_json_schemas() {
    // A light JSON Schema check written here: the required keys exist, each property has its
    // declared type, array items theirs, and `enum` / `oneOf const` values are among those
    // allowed.
    let dir = test_dir("schemas");
    let path = dir.join("analysis.mcap");
    write_sample_log(&path, &["housing", "bearing"]);
    let written = read_log(&path);
    // Per channel features, deviation, spectrum, pinion and gear TSA; one flag log.
    assert_eq!(written.len(), 2 * 5 + 1, "topics: {:?}", written.keys());
    for (topic, channel) in &written {
        assert_eq!(channel.message_encoding, "json", "{topic}");
        assert_eq!(channel.schema_encoding, "jsonschema", "{topic}");
        let schema = &channel.schema;
        if let Err(reason) = viewer_accepts(schema) {
            panic!("{topic}: the viewers would refuse the schema: {reason}");
        }
        assert_eq!(schema["title"], channel.schema_name.as_str());
        let properties = schema["properties"].as_object().unwrap();
        for (_, message) in &channel.messages {
            for required in schema["required"].as_array().unwrap() {
                let key = required.as_str().unwrap();
                assert!(
                    message.get(key).is_some(),
                    "{topic}: {key} missing in {message}"
                );
            }
            for (key, value) in message.as_object().unwrap() {
                let property = properties
                    .get(key)
                    .unwrap_or_else(|| panic!("{topic}: {key} not in the schema"));
                if let Some(ty) = property.get("type") {
                    assert!(has_type(value, ty), "{topic}.{key} = {value} is not {ty}");
                }
                if let Some(items) = property.get("items") {
                    for item in value.as_array().unwrap() {
                        assert!(has_type(item, &items["type"]), "{topic}.{key}: {item}");
                    }
                }
                if let Some(allowed) = property.get("enum") {
                    assert!(allowed.as_array().unwrap().contains(value), "{topic}.{key}");
                }
                if let Some(options) = property.get("oneOf") {
                    let consts: Vec<&Value> = options
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|o| &o["const"])
                        .collect();
                    assert!(consts.contains(&value), "{topic}.{key} = {value}");
                }
                if let Some(nested) = property.get("properties") {
                    for (inner, inner_schema) in nested.as_object().unwrap() {
                        let inner_value = &value[inner];
                        assert!(
                            has_type(inner_value, &inner_schema["type"]),
                            "{topic}.{key}"
                        );
                    }
                }
            }
        }
        // Every feature column the writer was given is a property of the features schema.
        if topic.starts_with(analysis::FEATURES_TOPIC_PREFIX) {
            for name in float_feature_names() {
                assert!(properties.contains_key(name), "{topic}: {name}");
            }
        }
    }
}

#[test]
fn float_columns_are_the_numeric_feature_columns() {
    // The test's own filter of `WindowFeatures::columns()` (float_feature_names) and the
    // library's helper name the same columns, in the same order, with the row's values.
    let row = WindowFeatures {
        rms: Some(0.5),
        fm4: Some(3.25),
        ..Default::default()
    };
    let pairs = analysis::float_columns(&row);
    let names: Vec<&str> = pairs.iter().map(|(name, _)| *name).collect();
    assert_eq!(names, float_feature_names());
    let value = |name: &str| pairs.iter().find(|(n, _)| *n == name).unwrap().1;
    assert_eq!(value("rms"), Some(0.5));
    assert_eq!(value("fm4"), Some(3.25));
    assert_eq!(value("kurtosis"), None);
    for name in DASHBOARD_FEATURES {
        assert!(names.contains(&name), "{name} is not a numeric column");
    }
}

#[test]
fn log_times_values_and_metadata_are_as_written() {
    let dir = test_dir("values");
    let path = dir.join("analysis.mcap");
    let summary = write_sample_log(&path, &["housing"]);
    assert_eq!(summary.path, path);
    assert_eq!(summary.file_bytes, std::fs::metadata(&path).unwrap().len());
    let written = read_log(&path);
    let counts: Vec<(String, u64)> = written
        .iter()
        .map(|(topic, c)| (topic.clone(), c.messages.len() as u64))
        .collect();
    assert_eq!(summary.topics, counts);

    // log_time = start + round(t · 10⁹) ns for windows at t = 0, 0.5, 1.0 s.
    let expected_times: Vec<u64> = (0..WINDOWS as u64)
        .map(|w| START_NS + w * 500_000_000)
        .collect();
    let features = &written["/features/housing"];
    let times: Vec<u64> = features.messages.iter().map(|(t, _)| *t).collect();
    assert_eq!(times, expected_times);
    assert_eq!(features.metadata["channel"], "housing");
    let names = float_feature_names();
    for (w, (_, message)) in features.messages.iter().enumerate() {
        assert_eq!(message["window_start_s"], w as f64 * WINDOW_S);
        assert_eq!(message["score"], 2.0 * w as f64);
        assert_eq!(message["level"], ["ok", "alert", "danger"][w]);
        // The values the test passed: k + 0.25 w; the second feature is None and left out.
        for (k, name) in names.iter().enumerate() {
            if k == 1 {
                assert!(message.get(name).is_none(), "{name}");
            } else {
                assert_eq!(message[name], k as f64 + 0.25 * w as f64, "{name}");
            }
        }
        assert_eq!(message.as_object().unwrap().len(), names.len() - 1 + 3);
    }
    let deviation = &written["/deviation/housing"];
    assert_eq!(deviation.messages[2].1["fm4"], 7.0); // 4 · 2 − 1

    // foxglove.Log: timestamp = log time split into whole seconds and nanoseconds; levels ok,
    // alert, danger -> INFO 2, WARNING 3, ERROR 4 (foxglove.LogLevel).
    let flags = &written["/flags"];
    for (w, (time, message)) in flags.messages.iter().enumerate() {
        assert_eq!(*time, expected_times[w]);
        assert_eq!(message["timestamp"]["sec"], time / 1_000_000_000);
        assert_eq!(message["timestamp"]["nsec"], time % 1_000_000_000);
        assert_eq!(message["level"], [2, 3, 4][w]);
        assert_eq!(message["name"], "housing");
        assert_eq!(message["file"], "");
        assert_eq!(message["line"], 0);
    }
    assert_eq!(flags.messages[1].1["message"], "window 1: alert");

    // Spectrum: the arrays as given.
    let (time, spectrum) = &written["/spectrum/housing"].messages[0];
    assert_eq!(*time, START_NS + 1_000_000_000);
    assert_eq!(spectrum["frequency_hz"][3], 37.5);
    assert_eq!(spectrum["amplitude"][3], 0.25);
    assert_eq!(spectrum["amplitude"][8], 1.0 / 9.0);
    assert_eq!(spectrum["unit"], "m/s^2");

    // TSA: L points at 360° · j / L; pinion L = 8 -> 45° steps, gear L = 12 -> 30° steps.
    let pinion = &written["/tsa/housing/pinion"].messages[0].1;
    let angles: Vec<f64> = serde_json::from_value(pinion["angle_deg"].clone()).unwrap();
    assert_eq!(angles, [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]);
    // sin(2) as written; serde_json's default parser (this crate does not enable its
    // `float_roundtrip` feature) may read the writer's shortest round-trip decimal one ulp off,
    // hence the tolerance of one ulp.
    let sin_2 = pinion["amplitude"][2].as_f64().unwrap();
    assert!(
        (sin_2 - 2.0_f64.sin()).abs() <= f64::EPSILON * 2.0_f64.sin(),
        "{sin_2}"
    );
    let gear = &written["/tsa/housing/gear"].messages[0].1;
    assert_eq!(gear["angle_deg"][11], 330.0);
    assert_eq!(written["/tsa/housing/gear"].metadata["shaft"], "gear");

    // Metadata: the vibration log's keys plus kind = analysis.
    let meta = gearcm_metadata(&path);
    assert_eq!(meta["label"], "root_crack");
    assert_eq!(meta["seed"], "99");
    assert_eq!(meta["gear"], "name = \"pair\"\n");
    assert_eq!(meta["gearcm_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(meta["start_time_ns"], START_NS.to_string());
    assert_eq!(meta["kind"], "analysis");
    assert_eq!(meta["baseline"], "b");

    // lz4 chunks (the log contract: zstd or lz4 chunks with a summary section).
    let bytes = std::fs::read(&path).unwrap();
    let mut compressions = BTreeSet::new();
    for record in mcap::read::LinearReader::new(&bytes).unwrap() {
        if let mcap::records::Record::Chunk { header, .. } = record.unwrap() {
            compressions.insert(header.compression);
        }
    }
    assert_eq!(compressions, BTreeSet::from(["lz4".to_string()]));
    assert!(mcap::Summary::read(&bytes).unwrap().is_some());
    // Nothing but the log in the folder: the temporary file was renamed.
    let files: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(files.len(), 1);
}

#[test]
fn writer_refuses_bad_input_and_a_dropped_writer_leaves_nothing() {
    let dir = test_dir("errors");
    let path = dir.join("analysis.mcap");
    let metadata = LogMetadata::new("healthy", 1, "g");
    let mut writer = AnalysisWriter::create(&path, &metadata, 0).unwrap();
    let ok = [("rms", Some(1.0))];
    // A `.` in a channel would split the message path `/features/a.b.rms` in the wrong place.
    let err = writer
        .write_features("a.b", 0.0, 0.0, Level::Ok, &ok)
        .unwrap_err();
    assert!(matches!(err, AnalysisError::BadChannel { .. }), "{err}");
    let err = writer
        .write_features("housing", 0.0, 0.0, Level::Ok, &[("score", Some(1.0))])
        .unwrap_err();
    assert!(matches!(err, AnalysisError::BadFeatureName { .. }), "{err}");
    let err = writer
        .write_features(
            "housing",
            0.0,
            0.0,
            Level::Ok,
            &[("rms", None), ("rms", None)],
        )
        .unwrap_err();
    assert!(
        matches!(err, AnalysisError::DuplicateFeature { .. }),
        "{err}"
    );
    writer
        .write_features("housing", 0.0, 0.0, Level::Ok, &ok)
        .unwrap();
    let err = writer
        .write_features("housing", 1.0, 0.0, Level::Ok, &[("fm4", Some(3.0))])
        .unwrap_err();
    assert!(
        matches!(err, AnalysisError::FeatureSetChanged { .. }),
        "{err}"
    );
    let err = writer
        .write_flag(-1.0, Level::Ok, "housing", "m")
        .unwrap_err();
    assert!(matches!(err, AnalysisError::BadTime { .. }), "{err}");
    let err = writer
        .write_flag(f64::NAN, Level::Ok, "housing", "m")
        .unwrap_err();
    assert!(matches!(err, AnalysisError::BadTime { .. }), "{err}");
    let err = writer
        .write_spectrum("housing", 0.0, &[0.0, 1.0], &[1.0], "m/s^2")
        .unwrap_err();
    assert!(matches!(err, AnalysisError::LengthMismatch { .. }), "{err}");
    let err = writer
        .write_spectrum("housing", 0.0, &[0.0, f64::NAN], &[1.0, 1.0], "m/s^2")
        .unwrap_err();
    assert!(matches!(err, AnalysisError::NonFinite { .. }), "{err}");
    let err = writer
        .write_tsa("housing", Shaft::Pinion, 0.0, &[1.0, f64::NAN], "m/s^2")
        .unwrap_err();
    assert!(matches!(err, AnalysisError::NonFinite { .. }), "{err}");
    // A non-finite score or feature value is left out, not refused.
    writer
        .write_features(
            "housing",
            0.5,
            f64::NAN,
            Level::Ok,
            &[("rms", Some(f64::INFINITY))],
        )
        .unwrap();
    let err = writer
        .write_tsa("housing", Shaft::Gear, 0.0, &[1.0], " ")
        .unwrap_err();
    assert!(matches!(err, AnalysisError::EmptyUnit { .. }), "{err}");
    drop(writer);
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "a file was left behind"
    );

    let reserved = LogMetadata::new("healthy", 1, "g").with("kind", "vibration");
    let err = AnalysisWriter::create(&path, &reserved, 0).err().unwrap();
    assert!(
        matches!(err, AnalysisError::ReservedMetadataKey { .. }),
        "{err}"
    );
}

#[test]
fn python_reader_reads_analysis_log() {
    let Some(python) = crate::support::reference_python("python_reader_reads_analysis_log") else {
        return;
    };
    let dir = test_dir("python");
    let path = dir.join("analysis.mcap");
    write_sample_log(&path, &DASHBOARD_CHANNELS);
    let script = repo_path("tests/python/read_analysis_mcap.py");
    let output = Command::new(&python)
        .arg(&script)
        .arg(&path)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {python}: {e}"));
    assert!(
        output.status.success(),
        "read_analysis_mcap.py failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let seen: Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(seen["chunk_compressions"], serde_json::json!(["lz4"]));
    assert_eq!(seen["metadata"]["gearcm"]["kind"], "analysis");
    let written = read_log(&path);
    let topics = seen["topics"].as_object().unwrap();
    assert_eq!(topics.len(), written.len());
    for (topic, channel) in &written {
        let t = &topics[topic.as_str()];
        assert_eq!(t["schema_name"], channel.schema_name.as_str(), "{topic}");
        assert_eq!(t["schema_encoding"], "jsonschema");
        assert_eq!(t["message_encoding"], "json");
        let messages: Vec<Value> = channel.messages.iter().map(|(_, m)| m.clone()).collect();
        assert_eq!(t["messages"], Value::from(messages), "{topic}");
        let times: Vec<u64> = channel.messages.iter().map(|(t, _)| *t).collect();
        assert_eq!(t["log_times_ns"], serde_json::json!(times), "{topic}");
    }
}
