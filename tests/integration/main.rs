//! Integration tests of gearcm, built as one test binary (one module per stage).

mod baseline_flags;
mod cli;
mod compare;
mod compare_cli;
mod dashboards;
mod dynamics;
mod dynamics_study;
mod features;
mod features_cli;
mod features_crack;
mod geometry;
mod identity;
mod mcap_io;
mod report;
mod report_browser;
mod signal;
mod simulate;
mod stiffness;
mod support;
mod tolerance;
