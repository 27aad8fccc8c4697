//! The CFD boundary-condition export read back: every file parsed by a small reader of
//! the formats (OpenFOAM lists with `//` comments, the boundaryField entries, the CSVs)
//! and compared with the series it came from — exactly, since every number is written
//! in shortest round-trip form — plus the geometry of the sample points, the atomic
//! replacement of an earlier export, and the errors that write nothing.

use microjet::output::cfd::{CfdError, CfdOptions, CfdSeries, export_times, write_cfd_export};
use std::f64::consts::PI;
use std::path::Path;

const R: f64 = 0.5e-3;

/// One cycle of a Poiseuille-shaped outlet flow u = 2Ū(t)(1 − r²/R²), Ū = 12 sin ωt,
/// starting at t₀ = 3.1 ms so that the export's time shift is exercised.
fn series_data() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let f = 1364.0;
    let times: Vec<f64> = (0..=48).map(|i| 3.1e-3 + i as f64 / (48.0 * f)).collect();
    let mean: Vec<f64> = times
        .iter()
        .map(|t| 12.0 * (2.0 * PI * f * t).sin())
        .collect();
    let radii: Vec<f64> = (0..=10).map(|j| j as f64 * R / 10.0).collect();
    let profiles = mean
        .iter()
        .map(|u| {
            radii
                .iter()
                .map(|r| 2.0 * u * (1.0 - (r / R).powi(2)))
                .collect()
        })
        .collect();
    (times, mean, radii, profiles)
}

/// Tokens of an OpenFOAM-style text: `//` comments dropped, parentheses and `;` split off.
fn tokens(text: &str) -> Vec<String> {
    let mut out = vec![];
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let spaced = code
            .replace('(', " ( ")
            .replace(')', " ) ")
            .replace(';', " ; ");
        out.extend(spaced.split_whitespace().map(str::to_owned));
    }
    out
}

fn number(token: &str) -> f64 {
    token
        .parse()
        .unwrap_or_else(|_| panic!("`{token}` is not a number"))
}

/// A `( (x y z) … )` list starting at `tokens[*at]` (the opening parenthesis).
fn vectors(tokens: &[String], at: &mut usize) -> Vec<[f64; 3]> {
    assert_eq!(tokens[*at], "(");
    *at += 1;
    let mut out = vec![];
    while tokens[*at] != ")" {
        assert_eq!(tokens[*at], "(");
        let v = [
            number(&tokens[*at + 1]),
            number(&tokens[*at + 2]),
            number(&tokens[*at + 3]),
        ];
        assert_eq!(tokens[*at + 4], ")");
        out.push(v);
        *at += 5;
    }
    *at += 1;
    out
}

/// A counted list `N ( (x y z) … )` filling the whole file.
fn counted_vectors(text: &str) -> Vec<[f64; 3]> {
    let t = tokens(text);
    let n: usize = t[0].parse().expect("a count");
    let mut at = 1;
    let v = vectors(&t, &mut at);
    assert_eq!(at, t.len(), "trailing tokens");
    assert_eq!(v.len(), n, "count");
    v
}

/// `( (t (x y z)) … )` rows from `tokens[*at]` on.
fn table(tokens: &[String], at: &mut usize) -> Vec<(f64, [f64; 3])> {
    assert_eq!(tokens[*at], "(");
    *at += 1;
    let mut rows = vec![];
    while tokens[*at] != ")" {
        let row = &tokens[*at..*at + 8];
        assert_eq!(
            [&row[0], &row[2], &row[6], &row[7]],
            ["(", "(", ")", ")"],
            "{row:?}"
        );
        rows.push((
            number(&row[1]),
            [number(&row[3]), number(&row[4]), number(&row[5])],
        ));
        *at += 8;
    }
    *at += 1;
    rows
}

/// Rows of a CSV after its `#` comments and header.
fn csv_rows(text: &str, header: &str) -> Vec<Vec<f64>> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some(header));
    lines.map(|l| l.split(',').map(number).collect()).collect()
}

fn read(dir: &Path, rel: &str) -> String {
    std::fs::read_to_string(dir.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn every_export_file_reads_back_to_the_series() {
    let (times, mean, radii, profiles) = series_data();
    let series = CfdSeries {
        times: &times,
        mean_velocity: &mean,
        radii: &radii,
        profiles: &profiles,
    };
    let options = CfdOptions::default();
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("cfd");
    let files = write_cfd_export(&series, &options, &dir).unwrap();
    assert_eq!(files.len(), 6 + times.len());
    let shifted = export_times(&times);
    for (s, t) in shifted.iter().zip(&times) {
        let exact = t - times[0];
        assert!((s - exact).abs() <= 1e-11 * exact.abs(), "{s} vs {exact}");
    }

    // Ū(t): CSV, table file, boundaryField entry.
    let rows = csv_rows(
        &read(&dir, "jet_mean_velocity.csv"),
        "t_s,mean_velocity_m_per_s",
    );
    let csv: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    let expected: Vec<(f64, f64)> = shifted.iter().copied().zip(mean.iter().copied()).collect();
    assert_eq!(csv, expected);
    let file = tokens(&read(&dir, "openfoam/jetMeanVelocity"));
    assert_eq!(number(&file[0]) as usize, times.len());
    let table_file = table(&file, &mut 1);
    let entry = tokens(&read(&dir, "openfoam/U.orifice.uniformFixedValue"));
    let start = entry.iter().position(|t| t == "uniformValue").unwrap();
    assert_eq!(
        &entry[..start + 2],
        [
            "orifice",
            "{",
            "type",
            "uniformFixedValue",
            ";",
            "uniformValue",
            "table"
        ]
    );
    let inline = table(&entry, &mut (start + 2));
    for rows in [table_file, inline] {
        let got: Vec<(f64, f64)> = rows
            .iter()
            .map(|(t, v)| {
                assert_eq!((v[0], v[1]), (0.0, 0.0), "jet along +z");
                (*t, v[2])
            })
            .collect();
        assert_eq!(got, expected);
    }
    let mapped = tokens(&read(
        &dir,
        "openfoam/U.orifice.timeVaryingMappedFixedValue",
    ));
    assert_eq!(
        mapped[..5],
        ["orifice", "{", "type", "timeVaryingMappedFixedValue", ";"]
    );

    // u(r, t): CSV.
    let rows = csv_rows(&read(&dir, "jet_profile.csv"), "t_s,r_m,u_m_per_s");
    assert_eq!(rows.len(), times.len() * radii.len());
    for (k, row) in rows.iter().enumerate() {
        let (i, j) = (k / radii.len(), k % radii.len());
        assert_eq!(row, &vec![shifted[i], radii[j], profiles[i][j]]);
    }
    check_boundary_data(&dir, &shifted, &radii, &profiles, options.ring_points);
}

/// The points: on z = 0, one axis point then rings of `ring` points at the profile's
/// radii, the first three not collinear; each time directory: the profile around its ring.
fn check_boundary_data(
    dir: &Path,
    times: &[f64],
    radii: &[f64],
    profiles: &[Vec<f64>],
    ring: usize,
) {
    let data = dir.join("openfoam/constant/boundaryData/orifice");
    let points = counted_vectors(&std::fs::read_to_string(data.join("points")).unwrap());
    assert_eq!(points.len(), 1 + (radii.len() - 1) * ring);
    let owner = |k: usize| if k == 0 { 0 } else { 1 + (k - 1) / ring };
    for (k, p) in points.iter().enumerate() {
        assert_eq!(p[2], 0.0, "outlet plane z = 0");
        let r = p[0].hypot(p[1]);
        assert!(
            (r - radii[owner(k)]).abs() <= 1e-15 * R,
            "point {k} at r = {r}"
        );
    }
    let (a, b, c) = (points[0], points[1], points[2]);
    let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    assert!(cross.abs() > 1e-3 * R * R, "first three points collinear");

    let mut dirs: Vec<(f64, String)> = std::fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_dir())
        .map(|e| {
            let name = e.file_name().into_string().unwrap();
            (number(&name), name)
        })
        .collect();
    dirs.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(dirs.iter().map(|d| d.0).collect::<Vec<_>>(), times);
    for (i, (_, name)) in dirs.iter().enumerate() {
        let values = counted_vectors(&std::fs::read_to_string(data.join(name).join("U")).unwrap());
        assert_eq!(values.len(), points.len());
        for (k, v) in values.iter().enumerate() {
            assert_eq!(
                *v,
                [0.0, 0.0, profiles[i][owner(k)]],
                "time {name}, point {k}"
            );
        }
    }
}

#[test]
fn a_new_export_replaces_the_old_one_whole() {
    let (times, mean, radii, profiles) = series_data();
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("cfd");
    let full = CfdSeries {
        times: &times,
        mean_velocity: &mean,
        radii: &radii,
        profiles: &profiles,
    };
    write_cfd_export(&full, &CfdOptions::default(), &dir).unwrap();
    let short = CfdSeries {
        times: &times[..5],
        mean_velocity: &mean[..5],
        radii: &radii,
        profiles: &profiles[..5],
    };
    let options = CfdOptions {
        patch: "jet_exit".into(),
        ring_points: 8,
    };
    write_cfd_export(&short, &options, &dir).unwrap();
    let foam = dir.join("openfoam/constant/boundaryData");
    let patches: Vec<String> = std::fs::read_dir(&foam)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(patches, ["jet_exit"]);
    assert_eq!(
        std::fs::read_dir(foam.join("jet_exit")).unwrap().count(),
        5 + 1
    );
    let points = counted_vectors(&std::fs::read_to_string(foam.join("jet_exit/points")).unwrap());
    assert_eq!(points.len(), 1 + 10 * 8);
    // No temporary left beside the export.
    let names: Vec<String> = std::fs::read_dir(root.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["cfd"]);
}

#[test]
fn bad_series_are_errors_and_write_nothing() {
    let (times, mean, radii, profiles) = series_data();
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("cfd");
    let ok = CfdSeries {
        times: &times,
        mean_velocity: &mean,
        radii: &radii,
        profiles: &profiles,
    };
    let mut back = times.clone();
    back[7] = back[6];
    let mut nan = mean.clone();
    nan[3] = f64::NAN;
    let unordered = vec![0.0, 2e-4, 1e-4];
    let short_profiles: Vec<Vec<f64>> = profiles.iter().map(|p| p[..3].to_vec()).collect();
    let cases: Vec<(CfdSeries, CfdOptions, &str)> = vec![
        (
            CfdSeries {
                times: &[],
                mean_velocity: &[],
                radii: &radii,
                profiles: &[],
            },
            CfdOptions::default(),
            "empty series",
        ),
        (
            CfdSeries {
                mean_velocity: &mean[1..],
                ..ok
            },
            CfdOptions::default(),
            "mean velocity has 48 entries, expected 49",
        ),
        (
            CfdSeries {
                profiles: &profiles[1..],
                ..ok
            },
            CfdOptions::default(),
            "profile list has 48",
        ),
        (
            CfdSeries { times: &back, ..ok },
            CfdOptions::default(),
            "at sample 7 is not after",
        ),
        (
            CfdSeries {
                mean_velocity: &nan,
                ..ok
            },
            CfdOptions::default(),
            "mean velocity 3 is not finite",
        ),
        (
            CfdSeries {
                radii: &unordered,
                profiles: &short_profiles,
                ..ok
            },
            CfdOptions::default(),
            "radii must",
        ),
        (
            ok,
            CfdOptions {
                ring_points: 2,
                ..CfdOptions::default()
            },
            "ring_points = 2",
        ),
        (
            ok,
            CfdOptions {
                patch: "my patch".into(),
                ..CfdOptions::default()
            },
            "not an OpenFOAM word",
        ),
    ];
    for (series, options, needle) in cases {
        let e = write_cfd_export(&series, &options, &dir).unwrap_err();
        assert!(!matches!(e, CfdError::Output(_)), "{e}");
        assert!(e.to_string().contains(needle), "`{e}` lacks `{needle}`");
        assert_eq!(
            std::fs::read_dir(root.path()).unwrap().count(),
            0,
            "{needle}: wrote"
        );
    }
}
