//! Tooth-fault specs as gear files (`[[fault]]`) and sweeps (`[[grid.fault]]`) write them, and
//! their one conversion to the SI [`Fault`] of the geometry.
//!
//! ```toml
//! [[fault]]
//! kind = "root_crack"   # root_crack | spall | broken_tooth | missing_tooth
//! member = "pinion"     # pinion | gear
//! tooth = 0
//! depth_mm = 1.0        # root_crack: crack depth at the root
//! angle_deg = 45.0      # root_crack: crack direction from the tooth centreline (default 45)
//! # width_mm, length_mm, centre_radius_mm   spall (centre default: the operating pitch radius)
//! # lost_height_mm                          broken_tooth
//! ```
//!
//! A key that does not belong to the kind is refused, so that a misspelt or misplaced
//! dimension never falls back to a default in silence.

use serde::{Deserialize, Serialize};

use crate::geometry::{Fault, FaultKind, Member};
use crate::units::{m_from_mm, rad_from_deg};

/// Root crack direction from the tooth centreline when `angle_deg` is absent (deg).
pub const DEFAULT_CRACK_ANGLE_DEG: f64 = 45.0;

/// The fault kinds a spec may name.
pub const FAULT_KINDS: [&str; 4] = ["root_crack", "spall", "broken_tooth", "missing_tooth"];

/// What is wrong with a fault spec: the key (with its table prefix, e.g. `fault[0].depth_mm`),
/// the value as written and what would be right.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} = {value}: {expected}")]
pub struct FaultSpecError {
    /// The key, with its table prefix.
    pub key: String,
    /// The offending value as written (`missing` for an absent key, `set` for a key given
    /// that the kind does not have).
    pub value: String,
    /// What would be right.
    pub expected: String,
}

/// One fault spec as written: a gear file's `[[fault]]` or a sweep's `[[grid.fault]]`.
///
/// `member` and `tooth` are required in a gear file; a sweep fills them in (pinion, tooth 0).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FaultConfig {
    /// `root_crack`, `spall`, `broken_tooth` or `missing_tooth` (a sweep also has `none`).
    pub kind: String,
    /// `pinion` or `gear`.
    pub member: Option<Member>,
    /// Tooth index.
    pub tooth: Option<u32>,
    /// Root crack depth (mm).
    pub depth_mm: Option<f64>,
    /// Root crack direction from the tooth centreline (deg, default 45).
    pub angle_deg: Option<f64>,
    /// Spall width across the face (mm).
    pub width_mm: Option<f64>,
    /// Spall length along the profile (mm).
    pub length_mm: Option<f64>,
    /// Spall centre radius (mm, default: the operating pitch radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_radius_mm: Option<f64>,
    /// Broken tooth: height lost from the tip (mm).
    pub lost_height_mm: Option<f64>,
}

impl FaultConfig {
    /// A spec of `kind` on `member`'s tooth `tooth` with no dimension set.
    pub fn new(kind: &str, member: Member, tooth: u32) -> Self {
        Self {
            kind: kind.to_string(),
            member: Some(member),
            tooth: Some(tooth),
            depth_mm: None,
            angle_deg: None,
            width_mm: None,
            length_mm: None,
            centre_radius_mm: None,
            lost_height_mm: None,
        }
    }

    /// The keys a fault of `kind` may set; an error naming `key` when the kind is unknown.
    pub fn keys_of(kind: &str, key: &str) -> Result<&'static [&'static str], FaultSpecError> {
        Ok(match kind {
            "root_crack" => &["depth_mm", "angle_deg"],
            "spall" => &["width_mm", "length_mm", "centre_radius_mm"],
            "broken_tooth" => &["lost_height_mm"],
            "missing_tooth" => &[],
            other => {
                return Err(FaultSpecError {
                    key: key.to_string(),
                    value: format!("\"{other}\""),
                    expected: format!("expected one of {}", FAULT_KINDS.join(", ")),
                });
            }
        })
    }

    /// Converts to SI; `prefix` names the table in messages (`fault[0]`, `grid.fault[1]`).
    ///
    /// ```
    /// use gearcm::io::fault::FaultConfig;
    /// use gearcm::geometry::Member;
    /// let mut crack = FaultConfig::new("root_crack", Member::Pinion, 0);
    /// crack.depth_mm = Some(1.0);
    /// assert!(crack.to_fault("fault[0]").is_ok());
    /// crack.width_mm = Some(5.0); // a crack has no width
    /// let e = crack.to_fault("fault[0]").unwrap_err();
    /// assert_eq!(e.key, "fault[0].width_mm");
    /// ```
    pub fn to_fault(&self, prefix: &str) -> Result<Fault, FaultSpecError> {
        let key = |k: &str| format!("{prefix}.{k}");
        let allowed = Self::keys_of(&self.kind, &key("kind"))?;
        for (name, set) in [
            ("depth_mm", self.depth_mm.is_some()),
            ("angle_deg", self.angle_deg.is_some()),
            ("width_mm", self.width_mm.is_some()),
            ("length_mm", self.length_mm.is_some()),
            ("centre_radius_mm", self.centre_radius_mm.is_some()),
            ("lost_height_mm", self.lost_height_mm.is_some()),
        ] {
            if set && !allowed.contains(&name) {
                return Err(FaultSpecError {
                    key: key(name),
                    value: "set".into(),
                    expected: format!(
                        "a {} fault has no {name}; its keys are {allowed:?}",
                        self.kind
                    ),
                });
            }
        }
        let missing = |k: &str, what: &str| FaultSpecError {
            key: key(k),
            value: "missing".into(),
            expected: format!("{what} needs {k}"),
        };
        let need = |k: &str, v: Option<f64>| v.ok_or_else(|| missing(k, &self.kind));
        let member = self
            .member
            .ok_or_else(|| missing("member", "a fault (pinion or gear)"))?;
        let tooth = self.tooth.ok_or_else(|| missing("tooth", "a fault"))?;
        let kind = match self.kind.as_str() {
            "root_crack" => FaultKind::RootCrack {
                depth_m: m_from_mm(need("depth_mm", self.depth_mm)?),
                angle_rad: rad_from_deg(self.angle_deg.unwrap_or(DEFAULT_CRACK_ANGLE_DEG)),
            },
            "spall" => FaultKind::Spall {
                width_m: m_from_mm(need("width_mm", self.width_mm)?),
                length_m: m_from_mm(need("length_mm", self.length_mm)?),
                centre_radius_m: self.centre_radius_mm.map(m_from_mm),
            },
            "broken_tooth" => FaultKind::BrokenTooth {
                lost_height_m: m_from_mm(need("lost_height_mm", self.lost_height_mm)?),
            },
            _ => FaultKind::MissingTooth,
        };
        Ok(Fault {
            kind,
            member,
            tooth,
        })
    }
}
