//! Integration tests of gearcm, built as one test binary (one module per stage).

mod baseline_flags;
mod cli;
mod cli_layout;
mod compare;
mod compare_cli;
mod dashboards;
mod dynamics;
mod dynamics_study;
mod feature_row;
mod features;
mod features_cli;
mod features_crack;
mod geometry;
mod identity;
mod in_memory;
mod mcap_io;
mod report;
mod report_browser;
mod signal;
mod simulate;
mod stiffness;
mod support;
mod sweep_faults;
mod tolerance;
mod validation_docs;
mod warnings_once;
