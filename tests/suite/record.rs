//! The rerun recording: recorded into memory and read back chunk by chunk, it holds
//! every figure series under the study's entity paths on the right timeline (seconds
//! for a time axis, the swept parameter for a sweep), the reference marks, the headline
//! table, and a representative run's time histories and w(r), u(r) profiles. A saved
//! `.rrd` file starts with rerun's file header.
#![cfg(feature = "rerun")]

use crate::support;

use microjet::experiment::{self, NoProgress};
use microjet::record::{Recorder, TraceSettings, trace};
use rerun::log::{Chunk, LogMsg};
use std::collections::BTreeMap;
use std::path::Path;

/// What one entity received.
#[derive(Debug, Default)]
struct Logged {
    rows: usize,
    static_rows: usize,
    timelines: Vec<String>,
    /// Values of the `time` timeline, ns.
    time_ns: Vec<i64>,
}

fn read_back(messages: Vec<LogMsg>) -> BTreeMap<String, Logged> {
    let mut out: BTreeMap<String, Logged> = BTreeMap::new();
    for msg in messages {
        let LogMsg::ArrowMsg(store, arrow) = msg else {
            continue;
        };
        if store.kind() != rerun::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).expect("chunk decodes");
        let path = chunk.entity_path().to_string();
        let e = out
            .entry(path.trim_start_matches('/').to_string())
            .or_default();
        if chunk.is_static() {
            e.static_rows += chunk.num_rows();
        } else {
            e.rows += chunk.num_rows();
        }
        for (name, col) in chunk.timelines() {
            let n = name.to_string();
            if !e.timelines.contains(&n) {
                e.timelines.push(n.clone());
            }
            if n == "time" {
                e.time_ns.extend(col.times_raw().iter().copied());
            }
        }
    }
    out
}

fn settings() -> TraceSettings {
    TraceSettings {
        max_samples: 300,
        max_frames: 25,
        max_steps: 40_000,
        ..TraceSettings::default()
    }
}

#[test]
fn studies_are_recorded_under_their_entity_paths() {
    let dir = tempfile::tempdir().expect("tmp");
    let fig2_path = dir.path().join("fig2.toml");
    std::fs::write(&fig2_path, support::fig2_text(20, 7)).expect("write");
    let fig2 = experiment::load(&fig2_path).expect("fig2");
    let fig2_out = experiment::run(&fig2, &NoProgress).expect("fig2 runs");
    let hand = experiment::parse(support::HAND_TOML, Path::new("hand.toml")).expect("hand");
    let hand_out = support::hand_output();

    let fig2_trace = trace::record(&fig2, &settings()).expect("fig2 trace");
    let hand_trace = trace::record(&hand, &settings()).expect("hand trace");
    assert!(
        hand_trace.orifice_radii.len() > 2,
        "the coupled run has an orifice"
    );
    assert!(
        fig2_trace.orifice_radii.is_empty(),
        "Fig. 2's plate is in vacuum"
    );

    let (mut rec, storage) = Recorder::memory().expect("memory sink");
    let c2 = rec
        .record_study(&fig2, &fig2_out, Some(&fig2_trace))
        .expect("record fig2");
    let ch = rec
        .record_study(&hand, &hand_out, Some(&hand_trace))
        .expect("record hand");
    rec.finish().expect("finish");
    let logged = read_back(storage.take());
    let paths: Vec<&String> = logged.keys().collect();
    let get = |p: &str| {
        logged
            .get(p)
            .unwrap_or_else(|| panic!("no entity {p}; have {paths:#?}"))
    };

    // Text: about, headline table, report, representative-run notes (static).
    for study in ["fig2", "hand"] {
        for leaf in ["about", "headline_numbers", "report", "simulation/notes"] {
            assert!(
                get(&format!("{study}/{leaf}")).static_rows >= 1,
                "{study}/{leaf}"
            );
        }
    }

    // Fig. 2: a frequency sweep, on a timeline named after the swept parameter.
    let panel = "fig2/response_amplitude_its_peak";
    let velocity = get(&format!("{panel}/volume_velocity_dV_dt_time-domain_sweep"));
    assert_eq!(velocity.rows, 7, "one row per sweep point");
    assert_eq!(
        velocity.timelines,
        vec!["drive frequency f (Hz)".to_string()]
    );
    assert_eq!(velocity.static_rows, 1, "the series' name and colour");
    assert_eq!(
        get(&format!("{panel}/centre_deflection_w_0_time-domain_sweep")).rows,
        7
    );
    // Reference marks: the measured resonance as a dotted vertical line, the peaks as points.
    let measured = logged
        .keys()
        .find(|k| k.starts_with(&format!("{panel}/ref_experiment_Crook")))
        .expect("the measured resonance is marked");
    assert_eq!(logged[measured].rows, 15);

    // The hand-made study: a time panel on `time` in seconds, a log sweep in mm → µm.
    let a = get("hand/a_R_o_3.8_um/U_numerical");
    assert_eq!(a.rows, 41);
    assert_eq!(a.timelines, vec!["time".to_string()]);
    assert_eq!(a.time_ns.iter().max(), Some(&40_000), "40 µs in ns");
    assert_eq!(get("hand/a_R_o_3.8_um/ref_zero_velocity").rows, 2);
    let b = get("hand/b_peak_vs_radius/peak_numerical");
    assert_eq!(b.rows, 5);
    assert_eq!(b.timelines, vec!["orifice radius R_o (µm)".to_string()]);
    assert_eq!(
        get("hand/b_peak_vs_radius/ref_experiment_0.5_pm_0.05_mm").rows,
        30
    );

    // The representative runs: time histories and evolving profiles on `time`.
    for (study, t, coupled) in [("fig2", &fig2_trace, false), ("hand", &hand_trace, true)] {
        let n = t.samples.len();
        assert!(n > 50, "{study}: a history of {n} samples");
        for signal in ["centre_deflection", "mean_deflection", "drive_voltage"] {
            let s = get(&format!("{study}/simulation/{signal}"));
            assert_eq!(s.rows, n, "{study}/{signal}");
            assert_eq!(s.timelines, vec!["time".to_string()]);
        }
        for signal in ["jet_velocity", "cavity_pressure"] {
            let p = format!("{study}/simulation/{signal}");
            assert_eq!(logged.contains_key(&p), coupled, "{p}");
        }
        let w = get(&format!("{study}/simulation/diaphragm_profile"));
        assert_eq!(w.rows, t.frames.len());
        assert!(w.rows >= 20, "{study}: {} profile frames", w.rows);
        let u = format!("{study}/simulation/orifice_profile");
        assert_eq!(logged.contains_key(&u), coupled, "{u}");
    }
    assert_eq!(c2.profiles, fig2_trace.frames.len());
    assert_eq!(ch.series, 2 + 3 + 5, "hand: 2 series, 3 marks, 5 signals");
}

#[test]
fn a_saved_recording_is_an_rrd_file() {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("hand.rrd");
    let hand = experiment::parse(support::HAND_TOML, Path::new("hand.toml")).expect("hand");
    let mut rec = Recorder::save(&path).expect("file sink");
    rec.record_study(&hand, &support::hand_output(), None)
        .expect("record");
    rec.finish().expect("finish");
    let bytes = std::fs::read(&path).expect("rrd written");
    assert!(bytes.len() > 1000, "{} bytes", bytes.len());
    assert_eq!(&bytes[..4], b"RRF2", "rerun's file header");
}

#[test]
fn without_a_viewer_the_message_says_how_to_install_one() {
    use microjet::record::stream::{find_viewer, sdk_version, viewer_not_found};
    let dir = tempfile::tempdir().expect("tmp");
    let list = std::env::join_paths([dir.path()]).expect("path list");
    assert_eq!(
        find_viewer(Some(&list)),
        None,
        "an empty folder has no viewer"
    );
    let fake = dir.path().join("rerun");
    std::fs::write(&fake, "#!/bin/sh\n").expect("write");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).expect("chmod");
    }
    assert_eq!(find_viewer(Some(&list)), Some(fake));
    let text = viewer_not_found().to_string();
    assert!(
        text.contains(&format!("pip install rerun-sdk=={}", sdk_version())),
        "{text}"
    );
    assert!(text.contains("--save-rrd"), "{text}");
}

#[test]
fn bar_series_are_recorded_as_static_bar_charts() {
    // A tolerance study's histograms, yields and Sobol indices are bars.
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("plate.toml");
    let indices = "[tolerance.indices]\nbase_samples = 64\n";
    std::fs::write(&path, crate::tolerance::plate_file("sobol", 64, 1, indices)).expect("write");
    let exp = experiment::load(&path).expect("plate");
    let out = experiment::run(&exp, &NoProgress).expect("runs");
    let bar_series = (out.figures.iter())
        .flat_map(|f| &f.panels)
        .flat_map(|p| &p.series)
        .filter(|s| s.style == microjet::figure::SeriesStyle::Bars)
        .count();
    assert!(bar_series >= 5, "histograms, yields, indices: {bar_series}");
    let (mut rec, storage) = Recorder::memory().expect("memory sink");
    let counts = rec.record_study(&exp, &out, None).expect("record");
    rec.finish().expect("finish");
    let logged = read_back(storage.take());
    let text = ["about", "headline_numbers", "report", "simulation/notes"];
    let charts: Vec<&String> = (logged.iter())
        .filter(|(k, e)| {
            k.starts_with("plate_yield/")
                && e.rows == 0
                && e.static_rows == 1
                && !text.iter().any(|t| k.ends_with(t))
        })
        .map(|(k, _)| k)
        .collect();
    assert_eq!(charts.len(), bar_series, "{charts:#?}");
    assert!(counts.series >= bar_series);
}

/// A `simulate` study is recorded with its time series, its outlet profiles at eight
/// phases and its energy budget (bars of the last period, the terms period by period).
#[test]
fn a_simulate_study_records_its_series_profiles_and_energy_budget() {
    let path = support::experiment_path("simulate_crook.toml");
    let text = std::fs::read_to_string(&path).expect("file");
    let short = text.replace("until_periodic = true", "cycles = 4");
    assert_ne!(short, text, "the file runs until periodic");
    let exp = experiment::parse(&short, &path).expect("parses");
    let out = experiment::run(&exp, &NoProgress).expect("runs");
    let (mut rec, storage) = Recorder::memory().expect("memory sink");
    rec.record_study(&exp, &out, None).expect("record");
    rec.finish().expect("finish");
    let logged = read_back(storage.take());
    let under = |prefix: &str| -> Vec<(&String, &Logged)> {
        logged
            .iter()
            .filter(|(k, _)| k.starts_with(prefix))
            .collect()
    };
    let series = under("simulate_crook/simulate_crook/jet_velocity/");
    assert_eq!(series.len(), 2, "Ū and Ū₁: {:#?}", logged.keys());
    for (k, l) in &series {
        assert_eq!(l.rows, 801, "{k}: the initial state and 4 × 200 steps");
        assert_eq!(l.timelines, vec!["time".to_string()]);
    }
    let profiles = under("simulate_crook/simulate_crook_profile/");
    assert_eq!(profiles.len(), 8, "eight phases: {profiles:#?}");
    assert!(profiles.iter().all(|(_, l)| l.rows == 20), "{profiles:#?}");
    let bars = under("simulate_crook/simulate_crook_energy/energy_budget_last_period/");
    assert_eq!(bars.len(), 1, "{bars:#?}");
    assert!(bars[0].1.static_rows >= 1, "a static bar chart");
    let periods = under("simulate_crook/simulate_crook_energy/energy_per_period/");
    assert_eq!(periods.len(), 6, "{periods:#?}");
    for (k, l) in &periods {
        assert_eq!(l.rows, 4, "{k}: one row per period");
    }
}
