//! gear pair -> seed 001's herringbone stiffness study: Tables 4.2-4.9 (run-out groove, profile
//! relief amount, length and order, lead amount, length and order, input torque) recomputed
//! with the sliced mesh ([`SlicedMesh`]) beside the seed's printed values.
//!
//! Every row is a variant of the unmodified seed pair (`seed001-sun-planet-unmodified.toml`)
//! at 510 N m on the sun (Table 4.1) unless the row sets the torque:
//!
//! * Tables 4.2-4.5 and 4.9 start from the study's baseline, the row Tables 4.3-4.5 share at
//!   e'_a 0.970: profile relief 12.5 um over 1.0 mm (roll length), order 2, no lead. The seed
//!   does not say which flanks carry the amount; gearcm puts it as Table 3.2 does (and
//!   `seed001-sun-planet-table43.toml`): tip and root relief of that amount on both gears, so
//!   each end of the path opens a member's tip relief plus its mate's root relief.
//! * Tables 4.6-4.8 vary the lead modification of an otherwise unmodified pair (their first row
//!   is the unmodified 10.392e8 N/m, and e'_a stays 1.203): 8 um over 12 mm, order 2 at both
//!   ends of each helix, on the sun only, so that the amount is the lead gap at a helix end
//!   (issue 12 point 4 reads the tables with B' = B - 2l[1 - (delta/C)^(1/n)], C the gap).
//! * Table 4.2 varies the groove width of the baseline; Table 4.9 its torque.
//!
//! Measured per row over one mesh period: the loaded transverse contact ratio e'_a, the loaded
//! overlap ratio e'_b (the larger of the two helices'), the mean normal mesh stiffness and its
//! fluctuation, read as peak-to-peak (max - min; the seed does not define it). Where a table
//! prints the total contact ratio instead of one of the two, the other is `total - given`.

use serde::Serialize;

use crate::geometry::{
    GeometryError, LeadCrowning, LeadEnds, PairGeometry, PairSpec, Relief, Warning,
};
use crate::stiffness::{Quadrature, SlicedMesh, StiffnessError};

/// Sun torque of every row that does not set one (N m, seed Table 4.1).
pub const STUDY_TORQUE_NM: f64 = 510.0;

/// What the study computes with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HerringboneOptions {
    /// Slices per helix.
    pub slices_per_helix: usize,
    /// Positions over the mesh period.
    pub positions: usize,
    /// Sun torque of the rows that do not set one (N m; [`STUDY_TORQUE_NM`] for the seed's
    /// tables).
    pub torque_nm: f64,
}

/// One parameter a row sets on the baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Setting {
    /// Table 4.2: groove width (mm) of the profile baseline.
    Groove(f64),
    /// Tables 4.3-4.5: profile relief amount (um), length (mm), order on both gears' tips and
    /// roots; amount 0 is the unmodified pair.
    Profile(f64, f64, f64),
    /// Tables 4.6-4.8: lead amount (um), length (mm), order at both ends of each helix of the
    /// sun; amount 0 is the unmodified pair.
    Lead(f64, f64, f64),
    /// Table 4.9: sun torque (N m) on the profile baseline.
    Torque(f64),
}

const BASE_RELIEF: (f64, f64, f64) = (12.5, 1.0, 2.0);

/// The seed's values of one row: e'_a, e'_b, mean (1e8 N/m), fluctuation (1e8 N/m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeedValues {
    /// Loaded transverse contact ratio.
    pub loaded_transverse_contact_ratio: f64,
    /// Loaded overlap ratio.
    pub loaded_overlap_ratio: f64,
    /// Mean mesh stiffness (N/m).
    pub mean_n_per_m: f64,
    /// Fluctuation (N/m).
    pub fluctuation_n_per_m: f64,
}

struct SeedRow {
    table: &'static str,
    parameter: &'static str,
    value: f64,
    setting: Setting,
    /// e'_a, e'_b, mean and fluctuation (1e8 N/m) as printed or derived from the total.
    seed: [f64; 4],
}

/// Total contact ratio minus the printed one.
const fn other(total: f64, given: f64) -> f64 {
    total - given
}

#[allow(clippy::too_many_arguments)]
const fn profile(
    table: &'static str,
    parameter: &'static str,
    value: f64,
    setting: (f64, f64, f64),
    e_a: f64,
    total: f64,
    mean: f64,
    fluct: f64,
) -> SeedRow {
    SeedRow {
        table,
        parameter,
        value,
        setting: Setting::Profile(setting.0, setting.1, setting.2),
        seed: [e_a, other(total, e_a), mean, fluct],
    }
}

#[allow(clippy::too_many_arguments)]
const fn lead(
    table: &'static str,
    parameter: &'static str,
    value: f64,
    setting: (f64, f64, f64),
    e_b: f64,
    total: f64,
    mean: f64,
    fluct: f64,
) -> SeedRow {
    SeedRow {
        table,
        parameter,
        value,
        setting: Setting::Lead(setting.0, setting.1, setting.2),
        seed: [other(total, e_b), e_b, mean, fluct],
    }
}

const fn groove(width_mm: f64, e_a: f64, e_b: f64, mean: f64, fluct: f64) -> SeedRow {
    SeedRow {
        table: "4.2",
        parameter: "groove_width_mm",
        value: width_mm,
        setting: Setting::Groove(width_mm),
        seed: [e_a, e_b, mean, fluct],
    }
}

const fn torque(nm: f64, e_a: f64, total: f64, mean: f64, fluct: f64) -> SeedRow {
    SeedRow {
        table: "4.9",
        parameter: "torque_nm",
        value: nm,
        setting: Setting::Torque(nm),
        seed: [e_a, other(total, e_a), mean, fluct],
    }
}

/// Seed 001 Tables 4.2-4.9 as printed (stiffness in 1e8 N/m).
const SEED_ROWS: &[SeedRow] = &[
    groove(0.0, 0.970, 2.693, 8.248, 0.332),
    groove(10.0, 0.970, 2.693, 8.349, 0.333),
    groove(20.0, 0.970, 2.693, 8.482, 0.330),
    groove(30.0, 0.970, 2.693, 8.624, 0.328),
    groove(40.0, 0.970, 2.693, 8.793, 0.327),
    profile(
        "4.3",
        "relief_um",
        0.0,
        (0.0, 1.0, 2.0),
        1.203,
        3.896,
        10.392,
        0.543,
    ),
    profile(
        "4.3",
        "relief_um",
        8.0,
        (8.0, 1.0, 2.0),
        1.126,
        3.819,
        9.420,
        0.256,
    ),
    profile(
        "4.3",
        "relief_um",
        10.0,
        (10.0, 1.0, 2.0),
        1.048,
        3.741,
        8.673,
        0.238,
    ),
    profile(
        "4.3",
        "relief_um",
        12.5,
        (12.5, 1.0, 2.0),
        0.970,
        3.663,
        8.134,
        0.342,
    ),
    profile(
        "4.3",
        "relief_um",
        14.0,
        (14.0, 1.0, 2.0),
        0.893,
        3.586,
        7.842,
        0.398,
    ),
    profile(
        "4.4",
        "relief_length_mm",
        0.6,
        (12.5, 0.6, 2.0),
        1.048,
        3.741,
        9.373,
        0.204,
    ),
    profile(
        "4.4",
        "relief_length_mm",
        0.8,
        (12.5, 0.8, 2.0),
        0.981,
        3.674,
        8.588,
        0.215,
    ),
    profile(
        "4.4",
        "relief_length_mm",
        1.0,
        (12.5, 1.0, 2.0),
        0.970,
        3.663,
        8.134,
        0.342,
    ),
    profile(
        "4.4",
        "relief_length_mm",
        1.2,
        (12.5, 1.2, 2.0),
        0.893,
        3.586,
        7.675,
        0.478,
    ),
    profile(
        "4.5",
        "relief_order",
        1.0,
        (12.5, 1.0, 1.0),
        0.738,
        3.431,
        6.561,
        0.874,
    ),
    profile(
        "4.5",
        "relief_order",
        2.0,
        (12.5, 1.0, 2.0),
        0.970,
        3.663,
        8.140,
        0.349,
    ),
    profile(
        "4.5",
        "relief_order",
        3.0,
        (12.5, 1.0, 3.0),
        1.028,
        3.721,
        8.805,
        0.178,
    ),
    profile(
        "4.5",
        "relief_order",
        4.0,
        (12.5, 1.0, 4.0),
        1.048,
        3.741,
        9.165,
        0.234,
    ),
    profile(
        "4.5",
        "relief_order",
        6.0,
        (12.5, 1.0, 6.0),
        1.126,
        3.819,
        9.546,
        0.319,
    ),
    lead(
        "4.6",
        "lead_um",
        0.0,
        (0.0, 12.0, 2.0),
        2.693,
        3.896,
        10.392,
        0.543,
    ),
    lead(
        "4.6",
        "lead_um",
        6.0,
        (6.0, 12.0, 2.0),
        2.693,
        3.896,
        10.389,
        0.543,
    ),
    lead(
        "4.6",
        "lead_um",
        7.0,
        (7.0, 12.0, 2.0),
        2.505,
        3.708,
        9.749,
        0.643,
    ),
    lead(
        "4.6",
        "lead_um",
        8.0,
        (8.0, 12.0, 2.0),
        2.343,
        3.546,
        8.978,
        0.504,
    ),
    lead(
        "4.6",
        "lead_um",
        10.0,
        (10.0, 12.0, 2.0),
        2.074,
        3.277,
        8.169,
        0.126,
    ),
    lead(
        "4.6",
        "lead_um",
        12.0,
        (12.0, 12.0, 2.0),
        1.912,
        3.115,
        7.559,
        0.360,
    ),
    lead(
        "4.7",
        "lead_length_mm",
        3.0,
        (8.0, 3.0, 2.0),
        2.612,
        3.816,
        10.116,
        0.621,
    ),
    lead(
        "4.7",
        "lead_length_mm",
        6.0,
        (8.0, 6.0, 2.0),
        2.505,
        3.708,
        9.755,
        0.665,
    ),
    lead(
        "4.7",
        "lead_length_mm",
        9.0,
        (8.0, 9.0, 2.0),
        2.397,
        3.600,
        9.356,
        0.579,
    ),
    lead(
        "4.7",
        "lead_length_mm",
        12.0,
        (8.0, 12.0, 2.0),
        2.343,
        3.546,
        8.978,
        0.504,
    ),
    lead(
        "4.8",
        "lead_order",
        1.0,
        (8.0, 12.0, 1.0),
        2.020,
        3.223,
        7.999,
        0.150,
    ),
    lead(
        "4.8",
        "lead_order",
        2.0,
        (8.0, 12.0, 2.0),
        2.343,
        3.546,
        8.978,
        0.504,
    ),
    lead(
        "4.8",
        "lead_order",
        3.0,
        (8.0, 12.0, 3.0),
        2.451,
        3.654,
        9.513,
        0.524,
    ),
    lead(
        "4.8",
        "lead_order",
        4.0,
        (8.0, 12.0, 4.0),
        2.505,
        3.708,
        9.694,
        0.489,
    ),
    lead(
        "4.8",
        "lead_order",
        6.0,
        (8.0, 12.0, 6.0),
        2.558,
        3.762,
        9.873,
        0.493,
    ),
    torque(200.0, 0.893, 3.586, 7.595, 0.467),
    torque(300.0, 0.990, 3.683, 8.495, 0.221),
    torque(400.0, 1.048, 3.741, 9.331, 0.240),
    torque(500.0, 1.126, 3.819, 10.039, 0.452),
    torque(600.0, 1.203, 3.896, 10.384, 0.564),
    torque(700.0, 1.203, 3.896, 10.385, 0.561),
];

/// What gearcm measured for one row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Measured {
    /// Loaded transverse contact ratio e'_a.
    pub loaded_transverse_contact_ratio: f64,
    /// Loaded overlap ratio e'_b (the larger helix's).
    pub loaded_overlap_ratio: f64,
    /// Mean normal mesh stiffness (N/m).
    pub mean_n_per_m: f64,
    /// Peak-to-peak of the normal mesh stiffness over the mesh period (N/m).
    pub fluctuation_n_per_m: f64,
    /// Largest loaded approach (m, normal).
    pub max_loaded_te_m: f64,
}

/// gearcm against the seed in one row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Difference {
    /// gearcm's e'_a minus the seed's.
    pub loaded_transverse_contact_ratio: f64,
    /// gearcm's e'_b minus the seed's.
    pub loaded_overlap_ratio: f64,
    /// Mean: gearcm over the seed minus 1, in per cent.
    pub mean_pct: f64,
    /// Fluctuation: gearcm over the seed minus 1, in per cent.
    pub fluctuation_pct: f64,
}

impl Difference {
    fn of(seed: &SeedValues, ours: &Measured) -> Difference {
        let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
        Difference {
            loaded_transverse_contact_ratio: ours.loaded_transverse_contact_ratio
                - seed.loaded_transverse_contact_ratio,
            loaded_overlap_ratio: ours.loaded_overlap_ratio - seed.loaded_overlap_ratio,
            mean_pct: pct(ours.mean_n_per_m, seed.mean_n_per_m),
            fluctuation_pct: pct(ours.fluctuation_n_per_m, seed.fluctuation_n_per_m),
        }
    }
}

/// One row of the study: the seed's values and gearcm's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HerringboneRow {
    /// Seed table ("4.2" .. "4.9").
    pub table: &'static str,
    /// The parameter the table varies (`groove_width_mm`, `relief_um`, ...).
    pub parameter: &'static str,
    /// Its value in this row.
    pub value: f64,
    /// Sun torque (N m).
    pub torque_nm: f64,
    /// The seed's values.
    pub seed: SeedValues,
    /// gearcm's values.
    pub gearcm: Measured,
    /// gearcm minus the seed: the contact ratios as differences, mean and fluctuation in per
    /// cent of the seed's.
    pub difference: Difference,
    /// Why the two differ, as far as gearcm can tell (one reason per table).
    pub reason: &'static str,
}

/// Why the study cannot run.
#[derive(Debug, thiserror::Error)]
pub enum HerringboneError {
    /// The base file is not a herringbone pair.
    #[error("the herringbone study needs a herringbone pair (pair.herringbone = true): {0}")]
    NotHerringbone(String),
    /// A variant's geometry is refused.
    #[error("Table {table}, {parameter} = {value}: {source}")]
    Geometry {
        /// Seed table.
        table: &'static str,
        /// Parameter.
        parameter: &'static str,
        /// Value.
        value: f64,
        /// Why.
        #[source]
        source: GeometryError,
    },
    /// The torque is not a positive finite number.
    #[error("--torque-nm is {0}: expected a positive sun torque in N m")]
    Torque(f64),
    /// The stiffness cannot be computed.
    #[error(transparent)]
    Stiffness(#[from] StiffnessError),
}

/// Why gearcm and the seed differ, per table.
pub fn reason(table: &str) -> &'static str {
    match table {
        "4.2" => {
            "gearcm has no gear-body term with the groove (axial_terms off): the groove changes no contact and no stiffness; the seed's +6.6 % over 0-40 mm comes from its body foundation k_af, whose printed I_af is dimensionally inconsistent"
        }
        "4.3" | "4.4" | "4.5" | "4.9" => {
            "mean: gearcm's transverse slices are 1.24 x ISO 6336-1 unmodified (seed: 1.01 x ISO normal) and the relief's share of each end is the seed's unstated layout (here tip + mate's root relief of the amount on both gears); e'_a: the seed's values step by 0.0775 (a path grid near 0.38 mm), gearcm's follow the loaded approach"
        }
        "4.6" | "4.7" | "4.8" => {
            "gearcm's approach delta is the loaded one (column delta): at 510 N m it exceeds the lead amounts, so the lead closes and e'_b stays near 2.693 (a longer or larger lead also raises the delta it needs); below that e'_b follows B' = B - 2l[1 - (delta/C)^(1/n)]; the seed's tables fit one fixed delta of 6.0 um, which its own mean (10.392e8 N/m under about 17 kN: 16 um) does not give"
        }
        _ => "",
    }
}

/// The unmodified pair with a row's setting (and the torque it runs at; `torque_nm` unless the
/// row sets one).
fn variant(base: &PairSpec, setting: Setting, torque_nm: f64) -> (PairSpec, f64) {
    let mut spec = base.clone();
    let relief = |amount_um: f64, length_mm: f64, order: f64| Relief {
        amount_m: amount_um * 1e-6,
        length_m: length_mm * 1e-3,
        order,
    };
    let set_profile = |spec: &mut PairSpec, (a, l, n): (f64, f64, f64)| {
        if a > 0.0 {
            for g in [&mut spec.pinion, &mut spec.gear] {
                g.tip_relief = Some(relief(a, l, n));
                g.root_relief = Some(relief(a, l, n));
            }
        }
    };
    let mut torque_nm = torque_nm;
    match setting {
        Setting::Groove(width_mm) => {
            set_profile(&mut spec, BASE_RELIEF);
            if let Some(h) = spec.helix.as_mut().and_then(|h| h.herringbone.as_mut()) {
                h.groove_width_m = width_mm * 1e-3;
            }
        }
        Setting::Profile(a, l, n) => set_profile(&mut spec, (a, l, n)),
        Setting::Lead(a, l, n) => {
            if a > 0.0 {
                spec.pinion.lead = Some(LeadCrowning {
                    amount_m: a * 1e-6,
                    length_m: Some(l * 1e-3),
                    order: n,
                    circular_arc: false,
                    ends: LeadEnds::Both,
                });
            }
        }
        Setting::Torque(t) => {
            set_profile(&mut spec, BASE_RELIEF);
            torque_nm = t;
        }
    }
    (spec, torque_nm)
}

/// Runs the study on `base` (a herringbone pair; its own modifications are dropped), calling
/// `progress` after each row. Returns the rows and the warnings of the base geometry.
pub fn herringbone_study(
    base: &PairSpec,
    options: HerringboneOptions,
    progress: &dyn Fn(),
) -> Result<(Vec<HerringboneRow>, Vec<Warning>), HerringboneError> {
    if !(options.torque_nm > 0.0 && options.torque_nm.is_finite()) {
        return Err(HerringboneError::Torque(options.torque_nm));
    }
    if !base.helix.is_some_and(|h| h.herringbone.is_some()) {
        return Err(HerringboneError::NotHerringbone(base.name.clone()));
    }
    let mut plain = base.clone();
    for g in [&mut plain.pinion, &mut plain.gear] {
        g.tip_relief = None;
        g.root_relief = None;
        g.lead = None;
    }
    let warnings = PairGeometry::new(plain.clone())
        .map_err(|source| HerringboneError::Geometry {
            table: "-",
            parameter: "base",
            value: 0.0,
            source,
        })?
        .1;
    let mut rows = Vec::with_capacity(SEED_ROWS.len());
    for row in SEED_ROWS {
        let (spec, torque_nm) = variant(&plain, row.setting, options.torque_nm);
        let (pair, _) = PairGeometry::new(spec).map_err(|source| HerringboneError::Geometry {
            table: row.table,
            parameter: row.parameter,
            value: row.value,
            source,
        })?;
        let mesh =
            SlicedMesh::for_pair(pair, Some(options.slices_per_helix), Quadrature::default())?;
        let curve = mesh.mesh_cycle(options.positions, mesh.load_from_torque(torque_nm))?;
        let s = curve.summary();
        let seed = SeedValues {
            loaded_transverse_contact_ratio: row.seed[0],
            loaded_overlap_ratio: row.seed[1],
            mean_n_per_m: row.seed[2] * 1e8,
            fluctuation_n_per_m: row.seed[3] * 1e8,
        };
        let gearcm = Measured {
            loaded_transverse_contact_ratio: s.loaded_transverse_contact_ratio,
            loaded_overlap_ratio: s.loaded_overlap_ratios.iter().copied().fold(0.0, f64::max),
            mean_n_per_m: s.mean_n_per_m,
            fluctuation_n_per_m: s.max_n_per_m - s.min_n_per_m,
            max_loaded_te_m: s.max_loaded_te_m,
        };
        rows.push(HerringboneRow {
            table: row.table,
            parameter: row.parameter,
            value: row.value,
            torque_nm,
            difference: Difference::of(&seed, &gearcm),
            seed,
            gearcm,
            reason: reason(row.table),
        });
        progress();
    }
    Ok((rows, warnings))
}

/// Number of rows the study computes (for progress bars).
pub fn row_count() -> usize {
    SEED_ROWS.len()
}
