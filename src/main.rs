//! The `gearcm` binary: a thin shell over [`gearcm::cli`].

fn main() {
    std::process::exit(gearcm::cli::main());
}
