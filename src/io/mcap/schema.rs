//! The one message type of gearcm logs, `gearcm.VibrationBlock`, and its protobuf descriptor.
//!
//! The message is derived with `prost` ([`VibrationBlock`]); its descriptor
//! ([`file_descriptor_set`]) is built by hand because the machine has no `protoc`. The text in
//! [`PROTO_TEXT`] (the file `src/io/gearcm.proto`) describes the same message; the integration
//! test `mcap_io::proto_text_matches_descriptor` parses that text and compares it field by
//! field with the descriptor, and the Python check decodes messages through the descriptor.

use prost::Message as _;
use prost_types::field_descriptor_proto::{Label, Type};
use prost_types::{DescriptorProto, FieldDescriptorProto, FileDescriptorProto, FileDescriptorSet};

/// Fully qualified message name, used as the MCAP schema name.
pub const SCHEMA_NAME: &str = "gearcm.VibrationBlock";

/// MCAP schema encoding: the schema data is a serialized `google.protobuf.FileDescriptorSet`.
pub const SCHEMA_ENCODING: &str = "protobuf";

/// MCAP message encoding of every gearcm channel.
pub const MESSAGE_ENCODING: &str = "protobuf";

/// Protobuf package of the message.
pub const PROTO_PACKAGE: &str = "gearcm";

/// Unqualified message name.
pub const PROTO_MESSAGE: &str = "VibrationBlock";

/// File name of the message definition inside the descriptor set.
pub const PROTO_FILE_NAME: &str = "gearcm.proto";

/// The protobuf text of the message (`src/io/gearcm.proto`).
pub const PROTO_TEXT: &str = include_str!("../gearcm.proto");

/// One block of consecutive samples of one channel: the payload of every gearcm MCAP message.
///
/// The MCAP `log_time` of the message is the time of sample `first_sample_index`:
/// `log_time = t0 + round(first_sample_index / sample_rate_hz · 10⁹)` nanoseconds, with `t0`
/// the log's start time.
#[derive(Clone, PartialEq, prost::Message)]
pub struct VibrationBlock {
    /// Index of the block's first sample in its channel, counted from 0 at the log start.
    #[prost(uint64, tag = "1")]
    pub first_sample_index: u64,
    /// Sampling rate of the channel, in Hz.
    #[prost(double, tag = "2")]
    pub sample_rate_hz: f64,
    /// Unit of the samples, an SI symbol (`m/s^2`, `m`, `N`, `V`).
    #[prost(string, tag = "3")]
    pub unit: String,
    /// The samples in order (packed, as proto3 packs repeated scalars).
    #[prost(float, repeated, tag = "4")]
    pub samples: Vec<f32>,
}

/// One field of the message as the descriptor states it: name, number, type and label.
struct FieldSpec {
    name: &'static str,
    number: i32,
    ty: Type,
    label: Label,
}

/// The fields of [`VibrationBlock`], in the order of `gearcm.proto`.
const FIELDS: [FieldSpec; 4] = [
    FieldSpec {
        name: "first_sample_index",
        number: 1,
        ty: Type::Uint64,
        label: Label::Optional,
    },
    FieldSpec {
        name: "sample_rate_hz",
        number: 2,
        ty: Type::Double,
        label: Label::Optional,
    },
    FieldSpec {
        name: "unit",
        number: 3,
        ty: Type::String,
        label: Label::Optional,
    },
    FieldSpec {
        name: "samples",
        number: 4,
        ty: Type::Float,
        label: Label::Repeated,
    },
];

/// `lowerCamelCase` JSON name of a `snake_case` field, as `protoc` fills `json_name`.
fn json_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut upper = false;
    for c in name.chars() {
        if c == '_' {
            upper = true;
        } else if upper {
            out.push(c.to_ascii_uppercase());
            upper = false;
        } else {
            out.push(c);
        }
    }
    out
}

/// The descriptor of `gearcm.proto`: one file, package `gearcm`, syntax `proto3`, one message
/// `VibrationBlock`. Its serialized form ([`schema_data`]) is the MCAP schema data.
pub fn file_descriptor_set() -> FileDescriptorSet {
    let field = FIELDS
        .iter()
        .map(|spec| FieldDescriptorProto {
            name: Some(spec.name.to_string()),
            number: Some(spec.number),
            label: Some(spec.label as i32),
            r#type: Some(spec.ty as i32),
            json_name: Some(json_name(spec.name)),
            ..Default::default()
        })
        .collect();
    FileDescriptorSet {
        file: vec![FileDescriptorProto {
            name: Some(PROTO_FILE_NAME.to_string()),
            package: Some(PROTO_PACKAGE.to_string()),
            message_type: vec![DescriptorProto {
                name: Some(PROTO_MESSAGE.to_string()),
                field,
                ..Default::default()
            }],
            syntax: Some("proto3".to_string()),
            ..Default::default()
        }],
    }
}

/// The serialized [`file_descriptor_set`], written as the MCAP schema data.
pub fn schema_data() -> Vec<u8> {
    file_descriptor_set().encode_to_vec()
}

/// Whether `data` (a serialized `FileDescriptorSet`) declares `gearcm.VibrationBlock` with the
/// four fields this crate decodes, each with the same number, type and label. Extra fields are
/// allowed (protobuf decoders skip unknown fields); a missing or retyped field is not.
pub fn is_compatible_schema(data: &[u8]) -> bool {
    let Ok(set) = FileDescriptorSet::decode(data) else {
        return false;
    };
    let Some(message) = set
        .file
        .iter()
        .filter(|file| file.package() == PROTO_PACKAGE)
        .flat_map(|file| file.message_type.iter())
        .find(|message| message.name() == PROTO_MESSAGE)
    else {
        return false;
    };
    FIELDS.iter().all(|spec| {
        message.field.iter().any(|field| {
            field.name() == spec.name
                && field.number() == spec.number
                && field.r#type() == spec.ty
                && field.label() == spec.label
        })
    })
}
