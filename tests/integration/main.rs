//! Integration tests of gearcm, built as one test binary (one module per stage).

mod cli;
mod dynamics;
mod geometry;
mod mcap_io;
mod signal;
mod simulate;
mod stiffness;
mod tolerance;
