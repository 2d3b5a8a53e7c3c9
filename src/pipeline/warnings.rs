//! What the geometry says about a pair (outside a fitted range, undercut, ...), gathered over
//! the runs of a command so that each is said once however many runs repeat it.

use serde::Serialize;

use crate::geometry::Warning;

/// One warning: its stable code and its text, which names the pair.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Said {
    /// Machine-readable code (`undercut`, `sainsot_range`, ...).
    pub code: String,
    /// The text, beginning with the pair's name.
    pub message: String,
}

/// The warnings of a command, each once, in the order first met.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Warnings(Vec<Said>);

impl Warnings {
    /// Adds the geometry warnings of a run of the pair `pair_name` (those already said are
    /// skipped).
    pub fn add(&mut self, pair_name: &str, warnings: &[Warning]) {
        for w in warnings {
            let said = Said {
                code: w.code.to_string(),
                message: format!("{pair_name}: {}", w.message),
            };
            if !self.0.contains(&said) {
                self.0.push(said);
            }
        }
    }

    /// Adds every warning of `other`.
    pub fn extend(&mut self, other: &Warnings) {
        for said in &other.0 {
            if !self.0.contains(said) {
                self.0.push(said.clone());
            }
        }
    }

    /// The warnings, in the order first met.
    pub fn iter(&self) -> impl Iterator<Item = &Said> {
        self.0.iter()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}
