//! Input and output at the edges of the pipeline: MCAP logs and atomic file output.
//!
//! Everything here converts between files and the plain Rust types (slices, structs) that the
//! numeric modules use; no numeric module imports `mcap` or a file format.

pub mod atomic;
pub mod mcap;
