//! Integration tests of gearcm, built as one test binary (one module per stage).

mod features;
