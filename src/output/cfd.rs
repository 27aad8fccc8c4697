//! CFD boundary conditions from a simulated cycle: the jet as an inlet for OpenFOAM,
//! and the same numbers as plain CSV.
//!
//! # CFD boundary-condition export
//!
//! A run's jet, over the cycle(s) given, becomes the inflow boundary condition of a
//! CFD model of the external flow: the orifice outlet is a patch (face) of the CFD
//! mesh, and microjet gives either the mean velocity Ū(t) on it (a plug profile) or
//! the full profile u(r, t). Everything is SI: metres, seconds, metres per second.
//!
//! **Orientation.** The jet issues along **+z**; the outlet plane is **z = 0**, the
//! orifice axis is the z axis and the orifice occupies r = √(x² + y²) ≤ R. Velocities
//! are written as vectors (0 0 u): outflow (ejection) is u > 0, ingestion u < 0.
//! Move or rotate the patch in the CFD case to match (OpenFOAM's
//! `timeVaryingMappedFixedValue` takes an `offset`; the points can be transformed with
//! any tool that reads a vector list). **Time** starts at 0 at the first sample:
//! t − t₀, rounded to 12 significant digits so that the subtraction's round-off
//! (2.499999999999898e-6 for 2.5 µs after 1 ms) does not reach the directory names.
//!
//! Layout of the export directory:
//!
//! ```text
//! jet_mean_velocity.csv          t_s, mean_velocity_m_per_s
//! jet_profile.csv                t_s, r_m, u_m_per_s (long format, one row per radius)
//! openfoam/
//!   jetMeanVelocity              Ū(t) table: ( (t (0 0 Ū)) … )
//!   U.<patch>.uniformFixedValue            boundaryField entry for 0/U, Ū(t) inline
//!   U.<patch>.timeVaryingMappedFixedValue  boundaryField entry for 0/U, u(r, t)
//!   constant/boundaryData/<patch>/points   the sample points on the outlet face
//!   constant/boundaryData/<patch>/<t>/U    u at those points at time t (one directory
//!                                          per sample time)
//! ```
//!
//! * **Ū(t), `uniformFixedValue`.** Paste `U.<patch>.uniformFixedValue` into the
//!   `boundaryField` of `0/U` (rename the patch): `type uniformFixedValue;
//!   uniformValue table ( (t (0 0 Ū)) … );`, OpenFOAM's inline `Function1` table,
//!   interpolated linearly in time. Outside the table OpenFOAM clamps to the end value
//!   (with a warning, by default); the entry's comment shows the dictionary form with
//!   `outOfBounds repeat;` that repeats the cycle, and the form that reads the
//!   separate table file `jetMeanVelocity` (`file "…"; format foam;`).
//! * **u(r, t), `timeVaryingMappedFixedValue`.** Copy `openfoam/constant/boundaryData`
//!   into the case's `constant/` and paste `U.<patch>.timeVaryingMappedFixedValue`
//!   (`type timeVaryingMappedFixedValue; setAverage off; offset (0 0 0);`). `points` is
//!   a list of (x y z) on z = 0: the axis point first (when the profile starts at
//!   r = 0), then for each radius rⱼ > 0 of the profile a ring of `ring_points` points
//!   at angles 2πk/`ring_points` (k = 0, 1, …), the wall ring (u = 0) last. The first
//!   three points are not collinear, so OpenFOAM's planar interpolation (which builds
//!   its plane from the points and triangulates them in 2-D) accepts them; face centres
//!   between the polygon of the wall ring and the true circle are given the value on
//!   the polygon's nearest edge, i.e. ≈ 0. Each `<t>/U` lists the value (0 0 u(rⱼ, t))
//!   at every point in the same order; the directory name is t in shortest form
//!   (`0`, `0.000125`, `2.5e-6`). OpenFOAM interpolates linearly between times and
//!   holds the last one after the end.
//! * Files are plain ASCII lists, `N ( … )`, with `//` comments and no `FoamFile`
//!   header: the form OpenFOAM-dev's own tutorial
//!   (`tutorials/incompressibleFluid/pitzDailySteadyExperimentalInlet/constant/boundaryData`)
//!   uses and its reader (`timeVaryingMappedFvPatchField.C`, `IFstream(file)() >> values`)
//!   expects (checked against OpenFOAM-dev at commit 27f0de9012, 2026-08-21).
//! * **CSV.** `jet_mean_velocity.csv` and `jet_profile.csv` hold the same numbers for
//!   other codes (Fluent profiles, STAR-CCM+ tables, pandas): `#` comment lines, then a
//!   header. Every number in every file is the shortest decimal that parses back to the
//!   same `f64`, so nothing is lost in the export.
//!
//! The export replaces its directory atomically ([`write_tree_atomic`]); bad input
//! (empty series, lengths that disagree, times that do not increase, non-finite
//! values, radii that do not start at r ≥ 0 and increase) is an error before anything
//! is written.

use super::csv::format_f64;
use super::{OutputError, write_tree_atomic};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The time series to export.
#[derive(Debug, Clone, Copy)]
pub struct CfdSeries<'a> {
    /// Sample times, s, strictly increasing.
    pub times: &'a [f64],
    /// Jet mean velocity Ū at those times, m/s.
    pub mean_velocity: &'a [f64],
    /// Profile radii from the axis to the wall, m (strictly increasing, first ≥ 0).
    pub radii: &'a [f64],
    /// Outlet velocity u(rⱼ, tᵢ): one vector of `radii.len()` values per time, m/s.
    pub profiles: &'a [Vec<f64>],
}

/// How to lay the export out.
#[derive(Debug, Clone, PartialEq)]
pub struct CfdOptions {
    /// Name of the outlet patch in the CFD case (an OpenFOAM word: no spaces, `/`,
    /// quotes, braces or semicolons).
    pub patch: String,
    /// Points per ring of the `timeVaryingMappedFixedValue` sample points, ≥ 3.
    pub ring_points: usize,
}

impl Default for CfdOptions {
    /// Patch `orifice`; 36 points per ring: the wall polygon then covers 99.5 % of the
    /// orifice area ((n/2π)·sin(2π/n)).
    fn default() -> Self {
        CfdOptions {
            patch: "orifice".into(),
            ring_points: 36,
        }
    }
}

/// What is wrong with the series or the options.
#[derive(Debug, Error)]
pub enum CfdError {
    /// No samples.
    #[error("CFD export of an empty series")]
    Empty,
    /// A series whose length differs from the times'.
    #[error("CFD export: {what} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Which series.
        what: String,
        /// Its length.
        found: usize,
        /// The expected length.
        expected: usize,
    },
    /// A time that does not increase.
    #[error("CFD export: time {time} s at sample {index} is not after {previous} s")]
    NonMonotonic {
        /// Sample index.
        index: usize,
        /// Its time.
        time: f64,
        /// The previous time.
        previous: f64,
    },
    /// A NaN or infinite value.
    #[error("CFD export: {what} is not finite")]
    NonFinite {
        /// Which value.
        what: String,
    },
    /// Radii or options out of range.
    #[error("CFD export: {0}")]
    Invalid(String),
    /// Writing failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Writes the export of `series` into the directory `dir` (created or replaced; its
/// parent must exist) and returns the files written, relative to `dir`.
pub fn write_cfd_export(
    series: &CfdSeries,
    options: &CfdOptions,
    dir: &Path,
) -> Result<Vec<PathBuf>, CfdError> {
    let files = cfd_files(series, options)?;
    write_tree_atomic(dir, &files)?;
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

/// The export's files (relative path, content), after checking the input.
pub fn cfd_files(
    series: &CfdSeries,
    options: &CfdOptions,
) -> Result<Vec<(PathBuf, Vec<u8>)>, CfdError> {
    check(series, options)?;
    let times = export_times(series.times);
    if let Some(i) = (1..times.len()).find(|&i| times[i] <= times[i - 1]) {
        return Err(CfdError::Invalid(format!(
            "samples {} and {i} are too close: 12 significant digits of t − t₀ do not tell them apart",
            i - 1
        )));
    }
    let patch = options.patch.as_str();
    let foam = PathBuf::from("openfoam");
    let data = foam.join("constant").join("boundaryData").join(patch);
    let mut files = vec![
        (
            PathBuf::from("jet_mean_velocity.csv"),
            mean_csv(&times, series.mean_velocity),
        ),
        (
            PathBuf::from("jet_profile.csv"),
            profile_csv(&times, series),
        ),
        (
            foam.join("jetMeanVelocity"),
            table_file(&times, series.mean_velocity),
        ),
        (
            foam.join(format!("U.{patch}.uniformFixedValue")),
            uniform_entry(patch, &times, series.mean_velocity),
        ),
        (
            foam.join(format!("U.{patch}.timeVaryingMappedFixedValue")),
            mapped_entry(patch),
        ),
        (
            data.join("points"),
            points_file(series.radii, options.ring_points),
        ),
    ];
    for (t, profile) in times.iter().zip(series.profiles) {
        files.push((
            data.join(format_f64(*t)).join("U"),
            values_file(*t, profile, series.radii, options.ring_points),
        ));
    }
    Ok(files
        .into_iter()
        .map(|(p, s)| (p, s.into_bytes()))
        .collect())
}

/// The times as exported: t − t₀ rounded to 12 significant digits.
pub fn export_times(times: &[f64]) -> Vec<f64> {
    let t0 = times.first().copied().unwrap_or(0.0);
    times
        .iter()
        .map(|t| format!("{:.11e}", t - t0).parse().unwrap_or(t - t0))
        .collect()
}

fn check(series: &CfdSeries, options: &CfdOptions) -> Result<(), CfdError> {
    let n = series.times.len();
    if n == 0 {
        return Err(CfdError::Empty);
    }
    let mismatch = |what: &str, found: usize, expected: usize| CfdError::LengthMismatch {
        what: what.into(),
        found,
        expected,
    };
    if series.mean_velocity.len() != n {
        return Err(mismatch("the mean velocity", series.mean_velocity.len(), n));
    }
    if series.profiles.len() != n {
        return Err(mismatch("the profile list", series.profiles.len(), n));
    }
    let finite = |v: f64, what: String| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(CfdError::NonFinite { what })
        }
    };
    for i in 0..n {
        let t = series.times[i];
        finite(t, format!("time {i}"))?;
        finite(series.mean_velocity[i], format!("mean velocity {i}"))?;
        if i > 0 && t <= series.times[i - 1] {
            return Err(CfdError::NonMonotonic {
                index: i,
                time: t,
                previous: series.times[i - 1],
            });
        }
        let profile = &series.profiles[i];
        if profile.len() != series.radii.len() {
            return Err(mismatch(
                &format!("profile {i}"),
                profile.len(),
                series.radii.len(),
            ));
        }
        for (j, u) in profile.iter().enumerate() {
            finite(*u, format!("profile {i} at radius {j}"))?;
        }
    }
    check_geometry(series.radii, options)
}

fn check_geometry(radii: &[f64], options: &CfdOptions) -> Result<(), CfdError> {
    let radial_ok = radii.len() >= 2
        && radii[0].is_finite()
        && radii[0] >= 0.0
        && radii.windows(2).all(|w| w[1].is_finite() && w[1] > w[0]);
    if !radial_ok {
        return Err(CfdError::Invalid(
            "profile radii must be at least 2, finite, start at r >= 0 and increase".into(),
        ));
    }
    if options.ring_points < 3 {
        return Err(CfdError::Invalid(format!(
            "ring_points = {}: must be >= 3 (points spanning the outlet plane)",
            options.ring_points
        )));
    }
    let word_ok = !options.patch.is_empty()
        && options
            .patch
            .chars()
            .all(|c| c.is_ascii_graphic() && !"/\\\"'{}();$#".contains(c));
    if !word_ok {
        return Err(CfdError::Invalid(format!(
            "patch name \"{}\" is not an OpenFOAM word (letters, digits, `_`, `.`, `-`)",
            options.patch
        )));
    }
    Ok(())
}

/// The sample points' rings: (radius index, angle) in file order.
fn rings(radii: &[f64], ring_points: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
    radii.iter().enumerate().flat_map(move |(j, &r)| {
        let count = if r == 0.0 { 1 } else { ring_points };
        (0..count).map(move |k| (j, 2.0 * PI * k as f64 / ring_points as f64))
    })
}

fn point_count(radii: &[f64], ring_points: usize) -> usize {
    radii
        .iter()
        .map(|&r| if r == 0.0 { 1 } else { ring_points })
        .sum()
}

const ORIENTATION: &str = "jet along +z, outlet plane z = 0, orifice axis = z axis; SI units";

fn points_file(radii: &[f64], ring_points: usize) -> String {
    let mut out = format!(
        "// microjet CFD export: sample points on the orifice outlet ({ORIENTATION}).\n\
         // Axis point (r = 0) first, then {ring_points} points per ring at angles 2πk/{ring_points}.\n"
    );
    let _ = writeln!(out, "{}\n(", point_count(radii, ring_points));
    for (j, angle) in rings(radii, ring_points) {
        let r = radii[j];
        // cos(π/2) is 6e-17, not 0: snap the round-off so that the axes read as zeros.
        let snap = |v: f64| if v.abs() < 1e-14 * r { 0.0 } else { v };
        let (x, y) = (snap(r * angle.cos()), snap(r * angle.sin()));
        let _ = writeln!(out, "({} {} 0)", format_f64(x), format_f64(y));
    }
    out.push_str(")\n");
    out
}

fn values_file(t: f64, profile: &[f64], radii: &[f64], ring_points: usize) -> String {
    let mut out = format!(
        "// microjet CFD export: outlet velocity (0 0 u) at the points of ../points, t = {} s.\n",
        format_f64(t)
    );
    let _ = writeln!(out, "{}\n(", point_count(radii, ring_points));
    // One formatted value per radius, repeated around its ring.
    for (j, &r) in radii.iter().enumerate() {
        let line = format!("(0 0 {})\n", format_f64(profile[j]));
        let count = if r == 0.0 { 1 } else { ring_points };
        for _ in 0..count {
            out.push_str(&line);
        }
    }
    out.push_str(")\n");
    out
}

/// `(t (0 0 Ū))` rows, one per line, indented.
fn table_rows(out: &mut String, times: &[f64], mean: &[f64], indent: &str) {
    for (t, u) in times.iter().zip(mean) {
        let _ = writeln!(out, "{indent}({} (0 0 {}))", format_f64(*t), format_f64(*u));
    }
}

fn table_file(times: &[f64], mean: &[f64]) -> String {
    let mut out = format!(
        "// microjet CFD export: jet mean velocity, ( (t (0 0 Ū)) … ), s and m/s ({ORIENTATION}).\n\
         // OpenFOAM Function1 table file (format foam).\n{}\n(\n",
        times.len()
    );
    table_rows(&mut out, times, mean, "");
    out.push_str(")\n");
    out
}

fn uniform_entry(patch: &str, times: &[f64], mean: &[f64]) -> String {
    let mut out = format!(
        "// microjet CFD export: boundaryField entry of 0/U for the orifice outlet patch,\n\
         // jet mean velocity Ū(t) as a uniform (plug) inflow ({ORIENTATION}).\n\
         // Linear in time; OpenFOAM clamps outside the table. To repeat the cycle\n\
         // (OpenFOAM-dev), replace the uniformValue entry by\n\
         //     uniformValue {{ type table; outOfBounds repeat; values ( …the rows below… ); }}\n\
         // or read the separate table file:\n\
         //     uniformValue {{ type table; file \"$FOAM_CASE/jetMeanVelocity\"; format foam; }}\n\
         {patch}\n{{\n    type            uniformFixedValue;\n    uniformValue    table\n    (\n"
    );
    table_rows(&mut out, times, mean, "        ");
    out.push_str("    );\n}\n");
    out
}

fn mapped_entry(patch: &str) -> String {
    format!(
        "// microjet CFD export: boundaryField entry of 0/U for the orifice outlet patch,\n\
         // outlet profile u(r, t) mapped from constant/boundaryData/{patch}/ ({ORIENTATION}).\n\
         // Copy openfoam/constant/boundaryData into the case's constant/ directory.\n\
         {patch}\n{{\n    type            timeVaryingMappedFixedValue;\n    setAverage      off;\n    offset          (0 0 0);\n}}\n"
    )
}

fn mean_csv(times: &[f64], mean: &[f64]) -> String {
    let mut out = format!(
        "# microjet CFD export: jet mean velocity Ū(t) at the orifice outlet ({ORIENTATION})\n\
         t_s,mean_velocity_m_per_s\n"
    );
    for (t, u) in times.iter().zip(mean) {
        let _ = writeln!(out, "{},{}", format_f64(*t), format_f64(*u));
    }
    out
}

fn profile_csv(times: &[f64], series: &CfdSeries) -> String {
    let mut out = format!(
        "# microjet CFD export: axial outlet velocity u(r, t) at radius r from the orifice \
         axis ({ORIENTATION})\nt_s,r_m,u_m_per_s\n"
    );
    let radii: Vec<String> = series.radii.iter().map(|r| format_f64(*r)).collect();
    for (t, profile) in times.iter().zip(series.profiles) {
        let t = format_f64(*t);
        for (r, u) in radii.iter().zip(profile) {
            let _ = writeln!(out, "{t},{r},{}", format_f64(*u));
        }
    }
    out
}
