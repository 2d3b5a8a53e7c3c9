//! A sweep's fault options and a gear file's faults are read by the same code
//! (`io::fault::FaultConfig::to_fault`): both refuse the same bad specs, naming the key.

use std::path::{Path, PathBuf};

use gearcm::io::config::parse_gear_file;
use gearcm::io::source::Source;
use gearcm::io::sweep::parse_sweep;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A bad fault body (TOML keys after `kind`, `member`, `tooth`) and the key the error must name.
const BAD: &[(&str, &str)] = &[
    // A dimension of another kind: the sweep copy used to drop it in silence.
    (
        "kind = \"root_crack\"\ndepth_mm = 1.0\nwidth_mm = 5.0",
        "width_mm",
    ),
    (
        "kind = \"broken_tooth\"\nlost_height_mm = 2.0\ndepth_mm = 1.0",
        "depth_mm",
    ),
    (
        "kind = \"missing_tooth\"\nlost_height_mm = 2.0",
        "lost_height_mm",
    ),
    (
        "kind = \"spall\"\nwidth_mm = 10.0\nlength_mm = 2.0\nangle_deg = 30.0",
        "angle_deg",
    ),
    // A dimension the kind needs.
    ("kind = \"spall\"\nwidth_mm = 10.0", "length_mm"),
    ("kind = \"root_crack\"", "depth_mm"),
    // An unknown kind.
    ("kind = \"pitting\"", "kind"),
];

fn gear_file(fault: &str) -> String {
    let base = std::fs::read_to_string(root().join("datasets/gears/spur-22-133.toml")).unwrap();
    format!("{base}\n[[fault]]\n{fault}\nmember = \"pinion\"\ntooth = 0\n")
}

fn sweep_file(fault: &str) -> String {
    format!(
        "name = \"faults\"\nbase = \"../scenarios/seed000-healthy.toml\"\nseed = 1\n\
         [[grid.fault]]\n{fault}\nmember = \"pinion\"\ntooth = 0\n"
    )
}

/// Where a sweep file of the bundled layout would be (its base resolves from there).
fn sweep_path() -> PathBuf {
    root().join("datasets/sweeps/faults-test.toml")
}

#[test]
fn gear_files_and_sweeps_refuse_the_same_bad_fault_specs() {
    for (fault, key) in BAD {
        let gear = parse_gear_file(&gear_file(fault), Path::new("pair.toml"))
            .expect_err(&format!("gear file accepted {fault:?}"))
            .to_string();
        assert!(
            gear.contains(&format!("fault[0].{key}")),
            "{fault:?}: {gear}"
        );
        let sweep = parse_sweep(Source::Files, &sweep_file(fault), &sweep_path())
            .expect_err(&format!("sweep accepted {fault:?}"))
            .to_string();
        assert!(
            sweep.contains(&format!("grid.fault[0].{key}")) && sweep.contains("faults-test.toml"),
            "{fault:?}: {sweep}"
        );
    }
}

#[test]
fn gear_files_and_sweeps_accept_the_same_good_fault_specs() {
    // centre_radius_mm, which a sweep could not give before.
    for fault in [
        "kind = \"spall\"\nwidth_mm = 10.0\nlength_mm = 2.0\ncentre_radius_mm = 56.0",
        "kind = \"root_crack\"\ndepth_mm = 1.0\nangle_deg = 40.0",
        "kind = \"missing_tooth\"",
    ] {
        let spec = parse_gear_file(&gear_file(fault), Path::new("pair.toml")).unwrap();
        let plan = parse_sweep(Source::Files, &sweep_file(fault), &sweep_path()).unwrap();
        let run = plan.request(0).unwrap();
        assert_eq!(run.spec.faults, spec.faults, "{fault:?}");
        assert_eq!(run.label, fault.split('"').nth(1).unwrap());
    }
}

#[test]
fn a_random_fault_kind_needs_its_severity_range() {
    let text = "name = \"r\"\nbase = \"../scenarios/seed000-healthy.toml\"\nseed = 1\n\
                [random]\ndraws = 2\nfault_kind = [\"none\", \"spall\"]\nspall_width_mm = [5.0, 10.0]\n";
    let e = parse_sweep(Source::Files, text, &sweep_path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("random.spall_length_mm"), "{e}");
    let text = text.replace("\"spall\"]", "\"pitting\"]");
    let e = parse_sweep(Source::Files, &text, &sweep_path())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("random.fault_kind[1]") && e.contains("pitting"),
        "{e}"
    );
}
