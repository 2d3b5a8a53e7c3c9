//! The validation chapters (`src/validation/*.md`, rustdoc `gearcm::validation`) hold the
//! verbatim output of gearcm commands, each between `<!-- gearcm ARGS -->` and `<!-- end -->`.
//! These tests rerun the commands and fail when a committed block differs from what the code
//! prints; with `GEARCM_BLESS_DOCS=1` they rewrite the blocks instead. Output of a command with
//! `--json` is kept pretty-printed in a `json` fence and compared as JSON values.
//!
//! The detection study's block is checked by `compare_cli::detection_study_meets_the_acceptance_rates`,
//! which runs that (slow) study anyway.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const END: &str = "<!-- end -->";

fn bless() -> bool {
    std::env::var_os("GEARCM_BLESS_DOCS").is_some()
}

/// The block body a command's stdout gives: a blank line, the output (with a blank line
/// before a table that follows text), a blank line; JSON pretty-printed in a fence.
fn body(command: &str, stdout: &str) -> String {
    if command.split_whitespace().any(|a| a == "--json") {
        let v: serde_json::Value = serde_json::from_str(stdout)
            .unwrap_or_else(|e| panic!("`gearcm {command}` printed no JSON ({e}): {stdout}"));
        format!(
            "\n```json\n{}\n```\n\n",
            serde_json::to_string_pretty(&v).unwrap()
        )
    } else {
        // A table right under a line of text gets a blank line, so that Markdown renders it.
        let mut text = String::new();
        let mut previous = "";
        for line in stdout.trim_end().lines() {
            if line.starts_with('|') && !previous.is_empty() && !previous.starts_with('|') {
                text.push('\n');
            }
            text.push_str(line);
            text.push('\n');
            previous = line;
        }
        format!("\n{text}\n")
    }
}

/// The JSON of a fenced block body.
fn fenced_json(body: &str) -> Option<serde_json::Value> {
    let inner = body.trim().strip_prefix("```json")?.strip_suffix("```")?;
    serde_json::from_str(inner).ok()
}

/// Checks (or, with `GEARCM_BLESS_DOCS`, rewrites) the block of `command` in chapter
/// `src/validation/<chapter>.md` against the command's `stdout`.
pub fn check_block(chapter: &str, command: &str, stdout: &str) {
    let path = root().join("src/validation").join(format!("{chapter}.md"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let marker = format!("<!-- gearcm {command} -->\n");
    let start = text
        .find(&marker)
        .unwrap_or_else(|| panic!("{}: no block `{}`", path.display(), marker.trim()))
        + marker.len();
    let end = start
        + text[start..]
            .find(END)
            .unwrap_or_else(|| panic!("{}: block `{command}` has no {END}", path.display()));
    let committed = &text[start..end];
    let fresh = body(command, stdout);
    let same = match (fenced_json(committed), fenced_json(&fresh)) {
        (Some(a), Some(b)) => a == b,
        _ => committed == fresh,
    };
    if same {
        return;
    }
    if bless() {
        let updated = format!("{}{fresh}{}", &text[..start], &text[end..]);
        std::fs::write(&path, updated).unwrap();
        eprintln!("blessed {}: `gearcm {command}`", path.display());
        return;
    }
    let first = committed
        .lines()
        .zip(fresh.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(committed.lines().count().min(fresh.lines().count()));
    panic!(
        "{}: the block of `gearcm {command}` is not what the command prints (first difference \
         at line {} of the block):\ncommitted: {:?}\nprinted:   {:?}\nIf the change is meant, \
         rewrite the chapters with GEARCM_BLESS_DOCS=1 (see gearcm::validation).",
        path.display(),
        first + 1,
        committed.lines().nth(first).unwrap_or(""),
        fresh.lines().nth(first).unwrap_or("")
    );
}

/// Runs `gearcm ARGS` (split on spaces) in `dir` and returns its stdout.
fn run_in(dir: &Path, command: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gearcm"))
        .current_dir(dir)
        .args(command.split_whitespace())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "`gearcm {command}`: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Reruns the command of the block, from the checkout.
fn check_study(chapter: &str, command: &str) {
    check_block(chapter, command, &run_in(&root(), command));
}

#[test]
fn iso_chapter_is_the_output_of_study_iso() {
    check_study("iso", "study iso");
}

#[test]
fn shift_chapter_is_the_output_of_study_shift() {
    check_study(
        "shift",
        "study shift --gear datasets/gears/spur-22-133.toml",
    );
}

#[test]
fn star_modes_chapter_is_the_output_of_modes_and_phasing() {
    check_study(
        "star_modes",
        "modes --system datasets/systems/lin-parker-1999.toml",
    );
    check_study(
        "star_modes",
        "phasing --system datasets/systems/seed001-star.toml",
    );
}

#[test]
fn herringbone_chapter_is_the_output_of_study_herringbone() {
    check_study(
        "herringbone",
        "study herringbone --positions 200 --slices 200",
    );
}

#[test]
fn dynamics_chapter_is_the_output_of_study_dynamics() {
    check_study("dynamics", "study dynamics");
}

#[test]
fn gfd_chapter_is_the_output_of_its_commands() {
    let Some(gfd) = crate::support::gfd_dir("validation_docs::gfd_chapter") else {
        return;
    };
    // The chapter's commands, in a work directory with the files under `gfd-data/`, so the
    // `file` values the JSON shows are those of the chapter.
    let work = std::env::temp_dir().join(format!("gearcm-docs-gfd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(work.join("gfd-data")).unwrap();
    std::fs::create_dir_all(work.join("gfd")).unwrap();
    for f in crate::support::GFD_FILES {
        let name = format!("{f}.csv.gz");
        std::fs::copy(gfd.join(&name), work.join("gfd-data").join(&name)).unwrap();
        run_in(
            &work,
            &format!("features gfd-data/{name} --sample-rate-hz 12800 --out gfd/{f}.csv"),
        );
    }
    run_in(
        &work,
        "baseline gfd/h30hz0.csv gfd/h30hz30.csv --out gfd/bA.json",
    );
    run_in(
        &work,
        "baseline gfd/h30hz0.csv gfd/h30hz60.csv --out gfd/bB.json",
    );
    let broken = "gfd/b30hz0.csv gfd/b30hz30.csv gfd/b30hz60.csv gfd/b30hz90.csv";
    for (split, healthy) in [
        ("A", "gfd/h30hz60.csv gfd/h30hz90.csv"),
        ("B", "gfd/h30hz30.csv gfd/h30hz90.csv"),
    ] {
        let command = format!(
            "compare {healthy} {broken} --baseline gfd/b{split}.json --out gfd/f{split}.csv --json"
        );
        check_block("gfd", &command, &run_in(&work, &command));
    }
    let _ = std::fs::remove_dir_all(&work);
}
