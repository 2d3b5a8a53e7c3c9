//! Byte identity of the pipeline's outputs with the commit before the redesign of issue 11.
//!
//! [`outputs_are_byte_identical_to_f5af3a8`] runs, in a fresh work directory holding a copy of
//! `datasets/` (and of the GFD files, see below), every bundled scenario (`simulate`), every
//! bundled sweep (`generate`: logs and `labels.parquet`), `features` over those logs,
//! `baseline` from healthy feature tables and from the model (`--model`), `compare` (flag
//! tables and analysis logs), `report`, `demo`, the stiffness commands of the README, the
//! `study iso` and `study shift` tables, and the GFD commands of the chapter
//! `gearcm::validation::gfd`. It then compares the sha256 of every file written with
//! [`REFERENCE`].
//!
//! All paths given to the binary are relative to the work directory, so the `file` columns,
//! the baselines' `sources` and the report's file names do not depend on where the test runs.
//! Every command is the one a user would type, with the bundled files as they are: none is
//! shortened (the whole run takes about 30 s in the debug test profile on two cores; the steps
//! of a stage run in parallel).
//!
//! The two differences issue 11 allows do not appear here: the sweep-fault fix changes only
//! sweeps with keys foreign to their fault kind or with `centre_radius_mm` (no bundled sweep
//! has either), and the warning count is in stdout's `--json`, which is not hashed. The
//! `study iso` and `study shift` tables are the commands' stdout without `--json`. `study
//! dynamics` is left out: issue 11 has it build its runs with `simulate`'s builder, whose mesh
//! table has another size than the study's own chain had, so its table moves on purpose (the
//! chapter `gearcm::validation::dynamics` holds its current output).
//!
//! GFD: `GEARCM_GFD_DIR` names a folder with the eight `*.csv.gz` files of the NREL/OpenEI
//! "Gearbox Fault Diagnosis Data" set (healthy `h30hz{0,30,60,90}`, broken tooth
//! `b30hz{0,30,60,90}`; also on Kaggle as brjapon/gearbox-fault-diagnosis). `.ci/run` sets it.
//! Unset outside CI, the GFD outputs are skipped with a message; in CI an unset variable or a
//! folder without the files is a failure.
//!
//! To regenerate [`REFERENCE`] with another binary (the hashes below come from the release
//! binary of f5af3a8):
//!
//! ```text
//! GEARCM_IDENTITY_BIN=/path/to/gearcm-f5af3a8 GEARCM_IDENTITY_PRINT=1 GEARCM_GFD_DIR=/path/to/gfd \
//!     cargo test --test integration identity:: -- --nocapture
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

use crate::support::{GFD_FILES, gfd_dir};

/// The folders the steps write files into.
const OUTPUT_DIRS: [&str; 8] = [
    "scenarios",
    "stiffness",
    "baselines",
    "study",
    "gfd",
    "features",
    "flags",
    "report",
];

/// One command: its arguments, and the file (relative to the work directory) that keeps its
/// stdout, for commands whose result is what they print.
struct Step {
    args: Vec<String>,
    stdout_to: Option<&'static str>,
}

fn step(args: &[&str]) -> Step {
    Step {
        args: args.iter().map(|a| a.to_string()).collect(),
        stdout_to: None,
    }
}

fn printed(args: &[&str], to: &'static str) -> Step {
    Step {
        stdout_to: Some(to),
        ..step(args)
    }
}

/// The files of `dir` (relative to the work directory `work`) whose names end in `suffix`,
/// sorted, as paths relative to `work`.
fn files_in(work: &Path, dir: &str, suffix: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(work.join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(suffix))
        .map(|n| format!("{dir}/{n}"))
        .collect();
    names.sort();
    names
}

/// The bundled files of `datasets/<kind>/` without their extension, sorted.
fn bundled(kind: &str) -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("datasets")
        .join(kind);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The stages of the run: the steps of a stage are independent of each other and read only
/// what earlier stages wrote. A closure, because later stages list files earlier ones wrote.
type Stage = Box<dyn Fn(&Path) -> Vec<Step>>;

fn stages(gfd: bool) -> Vec<Stage> {
    let scenarios = bundled("scenarios");
    let sweeps = bundled("sweeps");
    let gear = "datasets/gears/spur-22-133.toml";

    let (s1, w1) = (scenarios.clone(), sweeps.clone());
    let first: Stage = Box::new(move |_| {
        let mut v = Vec::new();
        for s in &s1 {
            v.push(step(&[
                "simulate",
                "--scenario",
                &format!("datasets/scenarios/{s}.toml"),
                "--out",
                &format!("scenarios/{s}.mcap"),
            ]));
        }
        for s in &w1 {
            v.push(step(&[
                "generate",
                "--sweep",
                &format!("datasets/sweeps/{s}.toml"),
                "--out",
                &format!("sweeps/{s}"),
            ]));
        }
        // README `gearcm stiffness` examples, with an output file each.
        v.push(step(&[
            "stiffness",
            "--gear",
            gear,
            "--pinion-shift",
            "0.3",
            "--out",
            "stiffness/shift-0.3.csv",
        ]));
        v.push(step(&[
            "stiffness",
            "--gear",
            "datasets/gears/spur-22-133-cracked.toml",
            "--revolution",
            "--out",
            "stiffness/cracked-revolution.parquet",
        ]));
        v.push(step(&[
            "stiffness",
            "--gear",
            "datasets/gears/spur-22-133-relief.toml",
            "--torque-nm",
            "200",
            "--out",
            "stiffness/relief-200nm.csv",
        ]));
        v.push(step(&[
            "baseline",
            "--model",
            "--scenario",
            "datasets/scenarios/seed000-healthy.toml",
            "--out",
            "baselines/model.json",
        ]));
        v.push(step(&["demo", "--datasets", "datasets", "--out", "demo"]));
        v.push(printed(&["study", "iso"], "study/iso.md"));
        v.push(printed(
            &["study", "shift", "--gear", gear],
            "study/shift.md",
        ));
        if gfd {
            for f in GFD_FILES {
                v.push(step(&[
                    "features",
                    &format!("gfd-data/{f}.csv.gz"),
                    "--sample-rate-hz",
                    "12800",
                    "--out",
                    &format!("gfd/{f}.csv"),
                ]));
            }
        }
        v
    });

    let (s2, w2) = (scenarios, sweeps);
    let second: Stage = Box::new(move |work| {
        let mut v = Vec::new();
        let mut features = |logs: Vec<String>, extra: &[&str], out: &str| {
            let mut args = vec!["features".to_string()];
            args.extend(logs);
            args.extend(extra.iter().map(|a| a.to_string()));
            args.extend(["--out".to_string(), out.to_string()]);
            v.push(Step {
                args,
                stdout_to: None,
            });
        };
        features(
            s2.iter().map(|s| format!("scenarios/{s}.mcap")).collect(),
            &[],
            "features/scenarios.parquet",
        );
        // `small` has 0.5 s logs: no full window of the default 1 s; its table is the next one.
        for s in w2.iter().filter(|s| *s != "small") {
            features(
                files_in(work, &format!("sweeps/{s}"), ".mcap"),
                &[],
                &format!("features/{s}.parquet"),
            );
        }
        // README: `gearcm features logs/*.mcap --gear ... --window-s 0.5 --out f.parquet`.
        features(
            files_in(work, "sweeps/small", ".mcap"),
            &["--gear", gear, "--window-s", "0.5"],
            "features/small-gear-0.5s.csv",
        );
        if gfd {
            // The GFD chapter (gearcm::validation::gfd): splits A and B.
            v.push(step(&[
                "baseline",
                "gfd/h30hz0.csv",
                "gfd/h30hz30.csv",
                "--out",
                "gfd/bA.json",
            ]));
            v.push(step(&[
                "baseline",
                "gfd/h30hz0.csv",
                "gfd/h30hz60.csv",
                "--out",
                "gfd/bB.json",
            ]));
        }
        v
    });

    let third: Stage = Box::new(move |_| {
        let mut v = vec![
            step(&[
                "baseline",
                "features/demo-fleet.parquet",
                "--gear",
                gear,
                "--out",
                "baselines/fleet.json",
            ]),
            step(&[
                "baseline",
                "features/demo-fleet.parquet",
                "--gear",
                gear,
                "--load-bin-nm",
                "100",
                "--out",
                "baselines/fleet-load-bins.json",
            ]),
        ];
        if gfd {
            let broken = GFD_FILES[4..].iter().map(|f| format!("gfd/{f}.csv"));
            for (split, healthy) in [("A", ["h30hz60", "h30hz90"]), ("B", ["h30hz30", "h30hz90"])] {
                let mut args = vec!["compare".to_string()];
                args.extend(healthy.iter().map(|f| format!("gfd/{f}.csv")));
                args.extend(broken.clone());
                args.extend(
                    [
                        "--baseline",
                        &format!("gfd/b{split}.json"),
                        "--out",
                        &format!("gfd/f{split}.csv"),
                    ]
                    .map(String::from),
                );
                v.push(Step {
                    args,
                    stdout_to: None,
                });
            }
        }
        v
    });

    let fourth: Stage = Box::new(move |work| {
        let mut checked = files_in(work, "sweeps/demo-faults", ".mcap");
        checked.extend(files_in(work, "sweeps/demo-mods", ".mcap"));
        let with = |head: &[&str], inputs: &[String], tail: &[&str]| Step {
            args: head
                .iter()
                .map(|a| a.to_string())
                .chain(inputs.iter().cloned())
                .chain(tail.iter().map(|a| a.to_string()))
                .collect(),
            stdout_to: None,
        };
        let scenario_logs: Vec<String> = files_in(work, "scenarios", ".mcap");
        vec![
            with(
                &["compare"],
                &checked,
                &[
                    "--baseline",
                    "baselines/fleet.json",
                    "--out",
                    "flags/demo-checked.parquet",
                    "--mcap-dir",
                    "flags/analysis",
                ],
            ),
            with(
                &["compare"],
                &[
                    "features/seed000-faults.parquet".to_string(),
                    "features/crack-spall-spread.parquet".to_string(),
                ],
                &[
                    "--baseline",
                    "baselines/fleet-load-bins.json",
                    "--out",
                    "flags/tables-load-bins.csv",
                ],
            ),
            with(
                &["compare"],
                &scenario_logs,
                &[
                    "--baseline",
                    "baselines/model.json",
                    "--out",
                    "flags/scenarios-model.parquet",
                ],
            ),
            with(
                &["report"],
                &checked,
                &[
                    "--baseline",
                    "baselines/fleet.json",
                    "--out",
                    "report/report.html",
                    "--mcap-dir",
                    "report/analysis",
                ],
            ),
        ]
    });

    vec![first, second, third, fourth]
}

/// The binary under test: `GEARCM_IDENTITY_BIN` (to record [`REFERENCE`] with another build),
/// else this build's.
fn binary() -> PathBuf {
    std::env::var_os("GEARCM_IDENTITY_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_gearcm")))
}

/// Runs `steps` on a few threads; returns one message per failed step.
fn run_stage(bin: &Path, work: &Path, steps: Vec<Step>) -> Vec<String> {
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let queue = std::sync::Mutex::new(steps.into_iter());
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let Some(s) = queue.lock().unwrap().next() else {
                        break;
                    };
                    let out = Command::new(bin)
                        .current_dir(work)
                        .args(&s.args)
                        .output()
                        .unwrap_or_else(|e| panic!("cannot run {}: {e}", bin.display()));
                    if !out.status.success() {
                        failures.lock().unwrap().push(format!(
                            "`gearcm {}` exited with {}: {}",
                            s.args.join(" "),
                            out.status,
                            String::from_utf8_lossy(&out.stderr).trim()
                        ));
                    } else if let Some(to) = s.stdout_to {
                        let path = work.join(to);
                        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                        std::fs::write(path, &out.stdout).unwrap();
                    }
                }
            });
        }
    });
    failures.into_inner().unwrap()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// Every file under `dir`, as `/`-separated paths relative to `root`, with its sha256.
fn hash_tree(root: &Path, dir: &Path, out: &mut BTreeMap<String, String>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            hash_tree(root, &path, out);
        } else {
            let rel = path.strip_prefix(root).unwrap();
            let name = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy())
                .collect::<Vec<_>>()
                .join("/");
            let digest = Sha256::digest(std::fs::read(&path).unwrap());
            let hex = digest.iter().map(|b| format!("{b:02x}")).collect();
            out.insert(name, hex);
        }
    }
}

#[test]
fn outputs_are_byte_identical_to_f5af3a8() {
    let gfd = gfd_dir("identity");
    let work = std::env::temp_dir().join(format!("gearcm-identity-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets"),
        &work.join("datasets"),
    );
    if let Some(dir) = &gfd {
        std::fs::create_dir_all(work.join("gfd-data")).unwrap();
        for f in GFD_FILES {
            let name = format!("{f}.csv.gz");
            std::fs::copy(dir.join(&name), work.join("gfd-data").join(&name)).unwrap();
        }
    }

    // The folders of the outputs (`generate` and `demo` create theirs).
    for dir in OUTPUT_DIRS {
        std::fs::create_dir_all(work.join(dir)).unwrap();
    }
    let bin = binary();
    let mut failures = Vec::new();
    for stage in stages(gfd.is_some()) {
        failures.extend(run_stage(&bin, &work, stage(&work)));
    }

    let mut actual = BTreeMap::new();
    for e in std::fs::read_dir(&work).unwrap() {
        let path = e.unwrap().path();
        let name = path.file_name().unwrap();
        if path.is_dir() && name != "datasets" && name != "gfd-data" {
            hash_tree(&work, &path, &mut actual);
        }
    }

    if std::env::var_os("GEARCM_IDENTITY_PRINT").is_some() {
        println!("#[rustfmt::skip]");
        println!("const REFERENCE: &[(&str, &str)] = &[");
        for (name, hash) in &actual {
            println!("    (\"{name}\", \"{hash}\"),");
        }
        println!("];");
        assert!(failures.is_empty(), "{}", failures.join("\n"));
        return;
    }

    let expected: BTreeMap<&str, &str> = REFERENCE
        .iter()
        .copied()
        .filter(|(name, _)| gfd.is_some() || !name.starts_with("gfd/"))
        .collect();
    let mut differ = Vec::new();
    for (name, hash) in &expected {
        match actual.get(*name) {
            None => differ.push(format!("missing: {name}")),
            Some(h) if h != hash => differ.push(format!("differs: {name}")),
            Some(_) => {}
        }
    }
    for name in actual.keys() {
        if !expected.contains_key(name.as_str()) {
            differ.push(format!("not in REFERENCE: {name}"));
        }
    }
    if failures.is_empty() && differ.is_empty() {
        let _ = std::fs::remove_dir_all(&work);
    }
    assert!(
        failures.is_empty() && differ.is_empty(),
        "{} of {} outputs differ from f5af3a8 (work directory kept: {}):\n{}{}{}",
        differ.len(),
        expected.len(),
        work.display(),
        differ.join("\n"),
        if failures.is_empty() {
            ""
        } else {
            "\nfailed commands:\n"
        },
        failures.join("\n")
    );
}

/// sha256 of every output, written by the release binary of f5af3a8 (the commit before
/// issue 11's redesign), except the feature tables (`features/*`, `gfd/*.csv`,
/// `demo/fleet-features.parquet`), whose layout version 3 adds the operating-point columns
/// `load`, `load_unit`, `speed_rpm` and `asset_id`, and the GFD flag tables (`gfd/fA.csv`,
/// `gfd/fB.csv`), whose `finding` column follows the diagnosis without tooth counts
/// (`broadband_deviation` / `once_per_revolution` where f5af3a8 said `modification_deviation` /
/// `unclassified_deviation`, a mesh verdict those features cannot support); these are hashed
/// from this checkout, with
/// `GEARCM_IDENTITY_BIN=gearcm-f5af3a8 GEARCM_IDENTITY_PRINT=1 GEARCM_GFD_DIR=<GFD folder>
/// cargo test --test integration identity:: -- --nocapture`.
#[rustfmt::skip]
const REFERENCE: &[(&str, &str)] = &[
    ("baselines/fleet-load-bins.json", "2de9687b2c4954b14f8f9e415b263900c9e108dbb039a79018aff84733dc59a7"),
    ("baselines/fleet.json", "83d43e6c553fbde71a8688982119e3f589800757fbf91f2d2ca2350c8318b009"),
    ("baselines/model.json", "feb1a95764fc9736a37280adbd42ca2cc29a228460b747d75a3e226d88ecbb91"),
    ("demo/analysis/000-log-0000-analysis.mcap", "2b108c0f33d514149fff86a49301d3919e919ffe588a9bac207d8d3c0addf6ef"),
    ("demo/analysis/001-log-0001-analysis.mcap", "6191cb81211fa5d2ef959c00dc0b671b42b98dd282550296afdfd91d64d02e89"),
    ("demo/analysis/002-log-0002-analysis.mcap", "0bff37dd1c0fcea5201acd411b85aaf30259f0861a7a003b47d94330b1123390"),
    ("demo/analysis/003-log-0003-analysis.mcap", "16de740874d21bbc05d9564beaf7d6e006cc157d3381d1bfe9834b4312610ca5"),
    ("demo/analysis/004-log-0004-analysis.mcap", "7b1e129081a92385587668a25b3835495c6405cad8914c84af4ef255b3167a3e"),
    ("demo/analysis/005-log-0000-analysis.mcap", "22aa84b38fa1d513f31ea88df4e7156b518aeadd4291ce0495c24b9edd02cc69"),
    ("demo/analysis/006-log-0001-analysis.mcap", "f20ee23066fd53b223425c101e4e2ed6df5397d2b3507e6eab5a62662d7fa803"),
    ("demo/analysis/007-log-0002-analysis.mcap", "116373472998dfe43c0acb5ceae7eddb3fec49c6443c446334d911a073937514"),
    ("demo/analysis/008-log-0003-analysis.mcap", "151225678840eeb1af86578baee207cfb8ab84742997155caf0257e1a9b6f2e0"),
    ("demo/baseline.json", "a6a37b01dcbae171e7bc74bcf633109b17fb78f119ebf984e307f78e7b4bb11d"),
    ("demo/check-faults/labels.parquet", "989927f1e3956edca0057487f7679071882ead5a164f5abcd9f70c28ae528f6b"),
    ("demo/check-faults/log-0000.mcap", "9c4130ffe1c3fd9e30480bdcfdc6372f98616638be19fc83d263cc757c0285d4"),
    ("demo/check-faults/log-0001.mcap", "48d53841516ca761fda97a2e2decc1106a37ba19902a802b9a120b87a04ec606"),
    ("demo/check-faults/log-0002.mcap", "b099cfe7045f677a75849e729fbc9a6bca10e2aac7f161d617e1f7140bb915cd"),
    ("demo/check-faults/log-0003.mcap", "3502f5a7f24205285220eb65407c863d8d079bc7aecf2abafdf662bbc6ff6955"),
    ("demo/check-faults/log-0004.mcap", "8d381235109bdb05b5668f4993b72ca521656b444494c38fab46b4f1631c264a"),
    ("demo/check-mods/labels.parquet", "4ca0cf7ba6e87b78a27374f63f64bdfe8bca9992869ba46869dccf0f8c43056d"),
    ("demo/check-mods/log-0000.mcap", "30177d2edcb790bdffaca140e61adae2abc463c78bf976a024888f95c26b11a4"),
    ("demo/check-mods/log-0001.mcap", "54168b6893a4718f795c48693d3633010b238b1572e8ade621f17a907e108e9c"),
    ("demo/check-mods/log-0002.mcap", "b2bb19751218afed3b623fa27de78f161550fdc2c6eeeec075768ea9da424bda"),
    ("demo/check-mods/log-0003.mcap", "b6d77266debb5727b0718f2f197533991712e74adc033de62872c9b845ad8ccf"),
    ("demo/flags.parquet", "4dbe91ab9e61b1cb0de55ead2069944d27bda4cf5b898349a6254ec21fd521e2"),
    ("demo/fleet-features.parquet", "0b430c1f2b199656d6be5932890de5c89a270ea6448bb863e0d6f7ebee591e61"),
    ("demo/fleet/labels.parquet", "1d90511aeb09eb72a3bd5f7c445783df79e8be53bd6d0e23eca82e8b68316425"),
    ("demo/fleet/log-0000.mcap", "9eda1640b0258b8f4b2e6ab8543e9fbb3e1cf018d13095297fb84866d8858c91"),
    ("demo/fleet/log-0001.mcap", "2641e1f850b038c47136368c55a8ef13ccc2b437599f25a9d8b3d8a6a5a2f007"),
    ("demo/fleet/log-0002.mcap", "25be903f071c27a976364c4388e9d751d0d4df78469b5cfd534d3b25d6e6c63c"),
    ("demo/fleet/log-0003.mcap", "e4781b9d4254e80fc76dc21d5411799312da799de44228ee02eb1a15af014864"),
    ("demo/fleet/log-0004.mcap", "ee430968ad1eb38940746b1c904341dbab29f4e0c0a9ce610d6497fc7f5a8a82"),
    ("demo/fleet/log-0005.mcap", "ccf56f768e08098b96cf688ef43bc8508a1f5eb02060fbcf9c3c9517cf2889a7"),
    ("demo/fleet/log-0006.mcap", "048c87b8eb5b6a728edf20c4312a7a8d63224afec573ea5e9b992f41903e3a7f"),
    ("demo/fleet/log-0007.mcap", "7be8d7d2e3da66e7b50f58e1564468aa2e47214bb54e6a9ac217264fd50c3179"),
    ("demo/fleet/log-0008.mcap", "ffcd21e52860db4a6a5b083a0de6a6ac7fde71ce7094f618d986e3783d45e5f7"),
    ("demo/fleet/log-0009.mcap", "e5489440b51ce6d166fc0b5bb31c2d95009b51fd6035d696d35673f704fcd362"),
    ("demo/fleet/log-0010.mcap", "caf27bd6b2bb9df82a1dc542ebd0d4e04cb648b1f8b14ca7c2802ec82e5c8b38"),
    ("demo/fleet/log-0011.mcap", "5aac707286143103340e26698b4b65070c8866ca1f4778453f1840a94f2b70cf"),
    ("demo/report.html", "5df80dfb6f2a449736aea74596069c60d3d358256e6c40be3f2d9840fd997dab"),
    ("features/crack-spall-spread.parquet", "1bbbd363002a6a0e0d25fe6b97e73bbaf64927488ff66015e060977aa3efbb58"),
    ("features/demo-faults.parquet", "399540b1655d3c4d6deb8d95318c08657ec9d72947e67f752309fdef2f53f3f4"),
    ("features/demo-fleet.parquet", "03e848a0502b60e559dd92adb884a486108824d63efcd3c5b437050410f716b7"),
    ("features/demo-mods.parquet", "502fb66823f0ec8d9c470a3c82eb9f2584573b172bca29a119cb752f51ae5242"),
    ("features/scenarios.parquet", "50b2438f10990ad502c10f7f85e9008ccefb82aa4698c55ec35123a0418bb919"),
    ("features/seed000-faults.parquet", "0a220a405a82592a51b673a153cba8c6445f0d972073d11ed7cf9b1b34495acf"),
    ("features/seed000-random.parquet", "5ae288419fdd35205a3444da15fefb2aaeaed25bf03c66a2cffc073c6a599ca8"),
    ("features/seed000-shift.parquet", "5eb5f20b3c9b2ea25f5d514c9b5fae4f0327313588ab7764fada7b4595a9fa78"),
    ("features/small-gear-0.5s.csv", "87bbcd31d0f9daec6fd106bced00d9d9c19843306646ba423404fb38cc1fac0b"),
    ("flags/analysis/000-log-0000-analysis.mcap", "39929a8fd853a083eee7f606d7a4deca4f878107c444098569fe7a471826a424"),
    ("flags/analysis/001-log-0001-analysis.mcap", "e0d18fe226ecc8323edbec311336bab50fc929b32bbc50bbadeca2e7deaa811b"),
    ("flags/analysis/002-log-0002-analysis.mcap", "bd3cac036d17aeee14c6dd431c8e321f94a5eb0dcd0391d930ea0cd25884de46"),
    ("flags/analysis/003-log-0003-analysis.mcap", "8c5afab8e1f143a10e7fbf88cff3e6e8075a98bf00e78897b166d6f0034caf90"),
    ("flags/analysis/004-log-0004-analysis.mcap", "0e32126b13d439e2f4e186fbb0470536f3a50a554db0af7f75e85cb8943ac68b"),
    ("flags/analysis/005-log-0000-analysis.mcap", "79b3ce7b87f7d484405c93a101b744734cb8d03ed9688677eaa2b7c5d024fdd2"),
    ("flags/analysis/006-log-0001-analysis.mcap", "68f7f6416789270416b20f989fd6e9acccaaf0408d925c3c9017472f2115c63c"),
    ("flags/analysis/007-log-0002-analysis.mcap", "2b144fdc65141f0d64df730a0530554d0e2059639cd819b2791e853953252430"),
    ("flags/analysis/008-log-0003-analysis.mcap", "30747f69e42b99fb6504a7644b262b750fff87d5d335a40000a175f6e1f79463"),
    ("flags/demo-checked.parquet", "25686b4c4bd284b9c5a433fa208abcd48f5f38c5a8b3aaec6b8ab6c4ce8c38f3"),
    ("flags/scenarios-model.parquet", "30c28a0d9b3c6b22368cf3d570d98c49eb0fd98b0a326ae49e4f123d44f96f16"),
    ("flags/tables-load-bins.csv", "4c1da603efd2a982974ac1d60425ae6914341ac8c174c5e32b767f5c7465ae78"),
    ("gfd/b30hz0.csv", "9be153a860153eff8efbeb9b0257e00e90de7d723105599409a713858bb8b6d6"),
    ("gfd/b30hz30.csv", "43a5bac464e8a72a93eaa808295955b87c955c2e095cceb251f7bc226d9802b1"),
    ("gfd/b30hz60.csv", "e312483373f95019ac3671c2cca5eedf09f68f2c5671a5e057ed63a71d1db9a1"),
    ("gfd/b30hz90.csv", "8dc892beb6960bccc93ed924b56ea41fb2c224e6ec1ee58c217ec7847a300dc1"),
    ("gfd/bA.json", "18dbc335946e35644396e96932c7a7c270377f1506af90a6d5dc51e1e6dc0fdc"),
    ("gfd/bB.json", "85ffe11e2d1004fdf416d82c1098ee82d6ae9cc9682314bed8268bbc45316ae0"),
    ("gfd/fA.csv", "990d94e53ebdc1cebce39c2c84367da6cd9487b4b1acd6350fe3e24143510529"),
    ("gfd/fB.csv", "3e93de9184207aa8dfb876fe51ab4cd3254a492e34ab22608e276ba51b69c619"),
    ("gfd/h30hz0.csv", "16aec7afc98d4c25ede6432bd41dd949c331c9e1b0c1802bf0e81b0d84cd2807"),
    ("gfd/h30hz30.csv", "07ced082aa82686daec3e77061a32de76db09e56edb021edcd88e53ea2e9f242"),
    ("gfd/h30hz60.csv", "fb1f571c7f8522dae427818c8d986639fa609af479e751d54c32c32535afcdb8"),
    ("gfd/h30hz90.csv", "cd2cec52e96fb1c4f51cc76b6ed1d43125e75adc2b317b2e30aa0f7adb3bd0c1"),
    ("report/analysis/000-log-0000-analysis.mcap", "39929a8fd853a083eee7f606d7a4deca4f878107c444098569fe7a471826a424"),
    ("report/analysis/001-log-0001-analysis.mcap", "e0d18fe226ecc8323edbec311336bab50fc929b32bbc50bbadeca2e7deaa811b"),
    ("report/analysis/002-log-0002-analysis.mcap", "bd3cac036d17aeee14c6dd431c8e321f94a5eb0dcd0391d930ea0cd25884de46"),
    ("report/analysis/003-log-0003-analysis.mcap", "8c5afab8e1f143a10e7fbf88cff3e6e8075a98bf00e78897b166d6f0034caf90"),
    ("report/analysis/004-log-0004-analysis.mcap", "0e32126b13d439e2f4e186fbb0470536f3a50a554db0af7f75e85cb8943ac68b"),
    ("report/analysis/005-log-0000-analysis.mcap", "79b3ce7b87f7d484405c93a101b744734cb8d03ed9688677eaa2b7c5d024fdd2"),
    ("report/analysis/006-log-0001-analysis.mcap", "68f7f6416789270416b20f989fd6e9acccaaf0408d925c3c9017472f2115c63c"),
    ("report/analysis/007-log-0002-analysis.mcap", "2b144fdc65141f0d64df730a0530554d0e2059639cd819b2791e853953252430"),
    ("report/analysis/008-log-0003-analysis.mcap", "30747f69e42b99fb6504a7644b262b750fff87d5d335a40000a175f6e1f79463"),
    ("report/report.html", "53ea06cde2475a403da5f49e20c8fef1dfdae485cb5251bc5061bed54c7f7b84"),
    ("scenarios/seed000-broken.mcap", "9582ba635e89b9b211a1b110356d4cf6b756278bf0e1e4080415b504b78ee579"),
    ("scenarios/seed000-crack-2mm.mcap", "a2c24faf3cb36c11e4adaf17ff62592e22875821ac6254959be34d5acbf786e1"),
    ("scenarios/seed000-healthy-1480rpm.mcap", "1725dbdfd2454d08fd06c11324ec4f30bd7d0c82804860f3d655b726a5a3ec15"),
    ("scenarios/seed000-healthy-1523rpm.mcap", "30037f207e80d9bc1ad61da8e9040d77a9829658fcfa3547f99d0ecdfa35b4e9"),
    ("scenarios/seed000-healthy.mcap", "e53612795a7c02b253ddb0f5998c6363db559ad6969e5d5b43a3c30e33ba1734"),
    ("scenarios/seed000-spall.mcap", "2441d749d5386f23eed3f6d59a7e82c24571812eb433799feea11bae88ad47fc"),
    ("stiffness/cracked-revolution.parquet", "c81d14f0aec973759808c5684a473ec092cbf0e76c0ceb7d60bdb52b362d678c"),
    ("stiffness/relief-200nm.csv", "afbbacf4e15fb9994b1fa240fd9c3efb5074147306583e29ec8fd73dd7b1e009"),
    ("stiffness/shift-0.3.csv", "b15fc83303d46e72d3cb7a45aaffff6a42a4d9b89b97b5f04299cbc2cb7b56d0"),
    ("study/iso.md", "15a6aff64d2fa20e55ab6c8b3093134b6a701502f3ace8f1dabe4ae939c1d0b8"),
    ("study/shift.md", "5a90ca001cb0d12701ae177ac6e4db164dc2dde23697eda6155ce14ddbb03c13"),
    ("sweeps/crack-spall-spread/labels.parquet", "544d6e28c1afc2474c5fe6407dd608b32a5701fc31873c0c2fd517ab078e9dd6"),
    ("sweeps/crack-spall-spread/log-0000.mcap", "5b9815141fc40f51232c7ed74ca4f95e94f7400ebad1f25624d4732a067998e3"),
    ("sweeps/crack-spall-spread/log-0001.mcap", "1dd415f2608f6e719df04125990beb545f9f21c2d745226d8d6070499bc4831f"),
    ("sweeps/crack-spall-spread/log-0002.mcap", "8b8830d8dda16ff5e8cc1e1758fd567053a9b91091c6dffb89d0b3ba0d0ab7a1"),
    ("sweeps/crack-spall-spread/log-0003.mcap", "5f0227806e705dc088b8af6de77bb7b7c8c164c6004b6c8d6cb8b6e4e83702fa"),
    ("sweeps/crack-spall-spread/log-0004.mcap", "e13de9a08eb467f49b67b09f111d45f5f7fd1a6fd140d9a5f3b899ed228ce7d9"),
    ("sweeps/crack-spall-spread/log-0005.mcap", "4d6c1a669ed50caa400738bd6f67b45d072c55154e54d9b23cbec8192104696a"),
    ("sweeps/crack-spall-spread/log-0006.mcap", "898d60f655cda81851f988131ce3231a5ea6162103f910851463a404cbab8bd0"),
    ("sweeps/demo-faults/labels.parquet", "989927f1e3956edca0057487f7679071882ead5a164f5abcd9f70c28ae528f6b"),
    ("sweeps/demo-faults/log-0000.mcap", "9c4130ffe1c3fd9e30480bdcfdc6372f98616638be19fc83d263cc757c0285d4"),
    ("sweeps/demo-faults/log-0001.mcap", "48d53841516ca761fda97a2e2decc1106a37ba19902a802b9a120b87a04ec606"),
    ("sweeps/demo-faults/log-0002.mcap", "b099cfe7045f677a75849e729fbc9a6bca10e2aac7f161d617e1f7140bb915cd"),
    ("sweeps/demo-faults/log-0003.mcap", "3502f5a7f24205285220eb65407c863d8d079bc7aecf2abafdf662bbc6ff6955"),
    ("sweeps/demo-faults/log-0004.mcap", "8d381235109bdb05b5668f4993b72ca521656b444494c38fab46b4f1631c264a"),
    ("sweeps/demo-fleet/labels.parquet", "1d90511aeb09eb72a3bd5f7c445783df79e8be53bd6d0e23eca82e8b68316425"),
    ("sweeps/demo-fleet/log-0000.mcap", "9eda1640b0258b8f4b2e6ab8543e9fbb3e1cf018d13095297fb84866d8858c91"),
    ("sweeps/demo-fleet/log-0001.mcap", "2641e1f850b038c47136368c55a8ef13ccc2b437599f25a9d8b3d8a6a5a2f007"),
    ("sweeps/demo-fleet/log-0002.mcap", "25be903f071c27a976364c4388e9d751d0d4df78469b5cfd534d3b25d6e6c63c"),
    ("sweeps/demo-fleet/log-0003.mcap", "e4781b9d4254e80fc76dc21d5411799312da799de44228ee02eb1a15af014864"),
    ("sweeps/demo-fleet/log-0004.mcap", "ee430968ad1eb38940746b1c904341dbab29f4e0c0a9ce610d6497fc7f5a8a82"),
    ("sweeps/demo-fleet/log-0005.mcap", "ccf56f768e08098b96cf688ef43bc8508a1f5eb02060fbcf9c3c9517cf2889a7"),
    ("sweeps/demo-fleet/log-0006.mcap", "048c87b8eb5b6a728edf20c4312a7a8d63224afec573ea5e9b992f41903e3a7f"),
    ("sweeps/demo-fleet/log-0007.mcap", "7be8d7d2e3da66e7b50f58e1564468aa2e47214bb54e6a9ac217264fd50c3179"),
    ("sweeps/demo-fleet/log-0008.mcap", "ffcd21e52860db4a6a5b083a0de6a6ac7fde71ce7094f618d986e3783d45e5f7"),
    ("sweeps/demo-fleet/log-0009.mcap", "e5489440b51ce6d166fc0b5bb31c2d95009b51fd6035d696d35673f704fcd362"),
    ("sweeps/demo-fleet/log-0010.mcap", "caf27bd6b2bb9df82a1dc542ebd0d4e04cb648b1f8b14ca7c2802ec82e5c8b38"),
    ("sweeps/demo-fleet/log-0011.mcap", "5aac707286143103340e26698b4b65070c8866ca1f4778453f1840a94f2b70cf"),
    ("sweeps/demo-mods/labels.parquet", "4ca0cf7ba6e87b78a27374f63f64bdfe8bca9992869ba46869dccf0f8c43056d"),
    ("sweeps/demo-mods/log-0000.mcap", "30177d2edcb790bdffaca140e61adae2abc463c78bf976a024888f95c26b11a4"),
    ("sweeps/demo-mods/log-0001.mcap", "54168b6893a4718f795c48693d3633010b238b1572e8ade621f17a907e108e9c"),
    ("sweeps/demo-mods/log-0002.mcap", "b2bb19751218afed3b623fa27de78f161550fdc2c6eeeec075768ea9da424bda"),
    ("sweeps/demo-mods/log-0003.mcap", "b6d77266debb5727b0718f2f197533991712e74adc033de62872c9b845ad8ccf"),
    ("sweeps/seed000-faults/labels.parquet", "843db071383f9535ecdcd877ca5fcd7cafc711d5ff885289f7719cf51d14c715"),
    ("sweeps/seed000-faults/log-0000.mcap", "c49b807232fdf3d70ae3f062f00f8bbf33b1a676e13b538a46a79876bf16a943"),
    ("sweeps/seed000-faults/log-0001.mcap", "6b8f9700859eb5b0c7251fb7608996da971b5f71498b1dcae0d9daf88be13e99"),
    ("sweeps/seed000-faults/log-0002.mcap", "865d1075b930896e8711863c924ad7445575e410c5224804772c0f89121c4126"),
    ("sweeps/seed000-faults/log-0003.mcap", "058716cce2956f854d8480592bf26aebcf3e5d0821dfa843cf7ccf81dce2138a"),
    ("sweeps/seed000-faults/log-0004.mcap", "b061bb4c75408c200c270fdc19130aa9e1a355257cf563afc735fbd10393acbf"),
    ("sweeps/seed000-faults/log-0005.mcap", "de32a5233d01837546aac9651faee0043af126bb82df5f1d3c33c13147951229"),
    ("sweeps/seed000-faults/log-0006.mcap", "945fc5055a04da5f5dd6df879a0fd13cf87705b241cbe8738e96304da6f9c3f2"),
    ("sweeps/seed000-faults/log-0007.mcap", "1bc98fd09088f750e0f818985385a39d4751e61ed13e8e5251b3f367fe797b1b"),
    ("sweeps/seed000-faults/log-0008.mcap", "61d1bf921d8785d2cd2fd94aed865a8b761fddf6f566b68ed846bd98c216cbb5"),
    ("sweeps/seed000-faults/log-0009.mcap", "c15513729eddc6ce5e0eb82d11145f165cca1aebfecda81f5417a03a400cd5d7"),
    ("sweeps/seed000-faults/log-0010.mcap", "d578512e46f3e40b7edf84af7d10cf83a1f907c42e747023115d4689939ed09b"),
    ("sweeps/seed000-faults/log-0011.mcap", "4164a1bb04bf7c17deb1208470fa3e25f0428630ffeb7c78ea825d380c3f5c25"),
    ("sweeps/seed000-faults/log-0012.mcap", "c611d244041add01060dce9109f005ef7972b5021909892894a9ba1821a20499"),
    ("sweeps/seed000-faults/log-0013.mcap", "04e38a34ddb03fc6f6a1892c3e3023f6e6b9aa78316466f6864cee752537cba5"),
    ("sweeps/seed000-faults/log-0014.mcap", "156e473cebdc854f96c55a2d4745fa22c2151051577b279c6d3cf80d45fb0cf0"),
    ("sweeps/seed000-faults/log-0015.mcap", "f5fe7117f170b04d49d1ccf7e38c2959b999b5bdf1c8c892e05d7a2fc75c60c5"),
    ("sweeps/seed000-faults/log-0016.mcap", "4563ea3786cb6d490f53f96bad6cbd9d6802f1ee7992b0843975af5337af5a8d"),
    ("sweeps/seed000-faults/log-0017.mcap", "b88c4101fe88bdfe184890674e9fcd798089463c3364218d2857fa148654ab4d"),
    ("sweeps/seed000-faults/log-0018.mcap", "671105d849d47802ad38fa75150b5656355ee48a11f3c84618d7f1b7725f0ac6"),
    ("sweeps/seed000-faults/log-0019.mcap", "4522c5f6a63762fa6e03495ac33741966dc1cdcdae0ed0161f8fd494f116a82a"),
    ("sweeps/seed000-faults/log-0020.mcap", "18b9fb1f2b18dc6df3637de74f0959a1ce34abb36f7f702923833b2432c19852"),
    ("sweeps/seed000-random/labels.parquet", "c3077f286847f35bf6664dbb8a4fb1779e88d7a7591908485c73c0f1d19aea9a"),
    ("sweeps/seed000-random/log-0000.mcap", "4829fdad41abae1ef3a74b5c70ae5a988117688cfb331ea722a8186a812ed26e"),
    ("sweeps/seed000-random/log-0001.mcap", "6fc1912d21609dad6c8f2ce1195c41acc99fdb30bb2a4e997f5b3ba58fce0102"),
    ("sweeps/seed000-random/log-0002.mcap", "c675521e79a9e52d9135f1bee5ef777889f204c28e4d43724312728054bb5e27"),
    ("sweeps/seed000-random/log-0003.mcap", "d9dd68a5f025720117830a7ae5d18cabfca05cb4b8ae08d5a113ebbd84ff6195"),
    ("sweeps/seed000-random/log-0004.mcap", "5ab5fb8543225334b5fa422a1ef5c59eaf28f90474c137325ada73a122d405b0"),
    ("sweeps/seed000-random/log-0005.mcap", "a2f0e30ef5fb43f098fde7001d71c5d6e1316f57195a323947d8db643dd9baea"),
    ("sweeps/seed000-random/log-0006.mcap", "dddeab63a2ab854c353bf30f6f5e82b38df9bcfcbe7a3b4d3aa0161435229de3"),
    ("sweeps/seed000-random/log-0007.mcap", "9811e96a4b2450d76390e193c2a1a00576476890e313f7123efbf71412037413"),
    ("sweeps/seed000-random/log-0008.mcap", "650960f9a17b5dd54107013a650207d53ee9859cb874f9133d943b5c761f79e4"),
    ("sweeps/seed000-random/log-0009.mcap", "b55ff2c80f36bd30c71568cc5fe0b19944585955b119f820916551d029c22af8"),
    ("sweeps/seed000-random/log-0010.mcap", "2e05d983b417f6207181039a3e0f85e98ab530cab2f36bfe2afd7ee663e9972f"),
    ("sweeps/seed000-random/log-0011.mcap", "0dbe315cbfb9e50b604444f86f659c54584dd951b14760bc33223b26a3283511"),
    ("sweeps/seed000-random/log-0012.mcap", "785dc9a33020d42ad46128770e05dec6607f43a56c3787e40192bdd41da02163"),
    ("sweeps/seed000-random/log-0013.mcap", "cca66f46a45dd746730c6c041bb046f01c528132aed1d5cbfde527f84f3bc9de"),
    ("sweeps/seed000-random/log-0014.mcap", "b774471fe27079b9033b239aa09dc5545f65619bab0a62077be293b7b7ebef0f"),
    ("sweeps/seed000-random/log-0015.mcap", "f8a8b12d362cc6b8554e1f07f0602c1b08359bf6ac4692dbad3c0a9c60a1ae82"),
    ("sweeps/seed000-random/log-0016.mcap", "ce1fd8536296a2efbcf93a9f50879bb9f86c6fb188911f1473e2cd44da82a27a"),
    ("sweeps/seed000-random/log-0017.mcap", "63c39a1e455424f6c0aa03e3ad4c29a19897d5627a65d2656c4762119ed2a067"),
    ("sweeps/seed000-random/log-0018.mcap", "28c42b316f293e2dae73f5ac106cfbd748fb8d93917e81230e20bb5f430ec6e9"),
    ("sweeps/seed000-random/log-0019.mcap", "6e664b9cde4c8b5a7b4a5b237790167741377878efe3826cac7b4b595bcbe987"),
    ("sweeps/seed000-random/log-0020.mcap", "35d86f2f0ce09c434f9905c11dd80c9370a979b46fd164e6eee00caa2ba8a5c9"),
    ("sweeps/seed000-random/log-0021.mcap", "eb912dadf57a045309338e7ba1ad92813e79c14437be18eaa06dc94de2895133"),
    ("sweeps/seed000-random/log-0022.mcap", "ab8e7c4dc9e5fb946b43cb65cfcedaeaa9bbb2562aa8052a808f89b2af3a49d4"),
    ("sweeps/seed000-random/log-0023.mcap", "bfb005e66b1efd63ad497eb0944536253b368f7640c00db5a9e26a87a46aad5d"),
    ("sweeps/seed000-shift/labels.parquet", "a2b1b35d9f38e75a408a5528ffbb7a73fc83e229fcb9b5f4f5557dd5b654c498"),
    ("sweeps/seed000-shift/log-0000.mcap", "a323f6b73ae6d65f489e8d10fe1eb94fbd89f9b8943c34b8f9375a0aadcfe62f"),
    ("sweeps/seed000-shift/log-0001.mcap", "fc7ee9e3958fc9ad71655a46b75f52cfb386d1f02fb0aa4a259e5790bbe8d1c8"),
    ("sweeps/seed000-shift/log-0002.mcap", "2a3f953e0a1b6823a5e077329dd64e44f4817099cf28b95b7d5beaae58e88a1b"),
    ("sweeps/seed000-shift/log-0003.mcap", "46e86fa567efea386df596c2433a72bc223299a87e2d49779c1dc278bf05af14"),
    ("sweeps/seed000-shift/log-0004.mcap", "d35bf23e512a3fe82fdf666d2e1409eb87b0e4c968c5d0cffba2be474250ef2f"),
    ("sweeps/seed000-shift/log-0005.mcap", "288d38054bec822d44502fdb6e55aa56c78ffac70493b3415d3781e58aab9992"),
    ("sweeps/small/labels.parquet", "44ee8e51bd7225b89571ce34421dac470e447b1452945900dd8224c24bae0391"),
    ("sweeps/small/log-0000.mcap", "84fde4fc2f1a8705acdaa3e54a3f02f0ed9a094f3fac90eaafbfcc4a3660f614"),
    ("sweeps/small/log-0001.mcap", "c371fe65c186aede29b86f2585f99be66fca7c12ba555f62bddce4321a61a8da"),
    ("sweeps/small/log-0002.mcap", "7272058d36a711d653d4512798004b3fe28808c15ef62dc005d335f33b8459a7"),
    ("sweeps/small/log-0003.mcap", "9ea5517996f8fad5047fbeb69db7ff45932827d499e4ba2276106e235d7c60cc"),
];
