//! The edges of gearcm: configuration files, tables and logs. Only this module (and `cli`)
//! touch file formats; the numeric modules see plain SI types.

pub mod atomic;
pub mod baseline_file;
pub mod bundled;
pub mod cleanup;
pub mod config;
pub mod csv_log;
pub mod fault;
pub mod feature_table;
pub mod lake;
pub mod lake_inputs;
pub mod lake_read;
pub mod manifest;
pub mod manufacturing;
pub mod mcap;
pub mod regular;
pub mod scenario;
pub mod source;
pub mod sweep;
pub mod system;
pub mod table;
