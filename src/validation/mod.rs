//! Validation: how far gearcm's model and monitoring can be trusted, chapter by chapter.
//!
//! Each chapter compares gearcm with an independent source (a standard, the published tables of
//! the paper the model comes from, measured data) or measures the monitoring on logs the
//! baseline never saw. Its tables are the verbatim output of the `gearcm` command written above
//! them, run from the checkout: the integration tests of `validation_docs` (and, for the
//! detection study, `compare_cli::detection_study_meets_the_acceptance_rates`) rerun every
//! command and fail when a committed table differs from what the code prints. After a change
//! that moves a result on purpose, rewrite the tables with
//!
//! ```text
//! GEARCM_BLESS_DOCS=1 GEARCM_GFD_DIR=/path/to/gfd cargo test --test integration -- validation_docs:: detection_study
//! ```
//!
//! and say in the commit message what moved and why. Chapters without such blocks (`helical`,
//! `scale_out`, `serve`) name the tests that assert their figures and the scripts that measured them.
//!
//! "Seed 000" is the paper the model starts from: an analytical study of profile-shifted
//! ("cylindrical") spur gears with a potential-energy mesh stiffness (Hertz, bending, shear,
//! axial compression, fillet foundation), a 6-DOF lumped dynamic model with friction, and the
//! RMS, SRA, PPV and kurtosis of the dynamic transmission error; its Table 1 is the gear pair of
//! `datasets/gears/spur-22-133.toml`, Tables 2–4 its results.

#[doc = include_str!("iso.md")]
pub mod iso {}

#[doc = include_str!("shift.md")]
pub mod shift {}

#[doc = include_str!("dynamics.md")]
pub mod dynamics {}

#[doc = include_str!("detection.md")]
pub mod detection {}

#[doc = include_str!("gfd.md")]
pub mod gfd {}

#[doc = include_str!("gfd_load.md")]
pub mod gfd_load {}

#[doc = include_str!("manufacturing.md")]
pub mod manufacturing {}

#[doc = include_str!("helical.md")]
pub mod helical {}

#[doc = include_str!("herringbone.md")]
pub mod herringbone {}

#[doc = include_str!("scale_out.md")]
pub mod scale_out {}

#[doc = include_str!("serve.md")]
pub mod serve {}

#[doc = include_str!("fuzz.md")]
pub mod fuzz {}

#[doc = include_str!("star_modes.md")]
pub mod star_modes {}
