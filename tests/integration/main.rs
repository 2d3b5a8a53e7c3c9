//! Integration tests of gearcm, built as one test binary (one module per stage).

mod cli;
mod geometry;
mod stiffness;
mod tolerance;
