//! Integration tests of gearcm, built as one test binary (one module per stage).

mod cli;
mod geometry;
mod mcap_io;
mod stiffness;
mod tolerance;
