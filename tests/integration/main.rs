//! Integration tests of gearcm, built as one test binary (one module per stage).

mod cli;
mod dynamics;
mod features;
mod features_cli;
mod geometry;
mod mcap_io;
mod signal;
mod stiffness;
mod tolerance;
