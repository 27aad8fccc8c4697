//! Bounded work: whatever sizes a file combines, what the loader accepts (without
//! `allow_long_run`, `max_steps` or `--allow-long`) is within the limits
//! (`experiment::estimate::Limits::DEFAULT`: 10⁹ time steps, 1 GiB of recordings,
//! 10 minutes projected), and the override accepts what the limits refuse.
//!
//! The property runs on every shipped experiment with its numbers replaced at random,
//! log-uniformly over 21 decades (integers over 0..10⁷), so that the values each pass
//! their own range check while their product does not. The same property is the fuzz
//! target's (`fuzz/fuzz_targets/experiment_file.rs`) on arbitrary bytes.

use microjet::experiment::estimate::{Limits, MAX_RECORDING_BYTES, MAX_SECONDS, MAX_STEPS};
use microjet::experiment::{LoadOptions, estimate_work, parse, parse_with};
use proptest::prelude::*;
use std::path::Path;

const SHIPPED: [&str; 12] = [
    include_str!("../../experiments/demands.toml"),
    include_str!("../../experiments/design_flight.toml"),
    include_str!("../../experiments/design_helmholtz.toml"),
    include_str!("../../experiments/design_pareto.toml"),
    include_str!("../../experiments/fig2_resonance.toml"),
    include_str!("../../experiments/fig3_orifice_radius.toml"),
    include_str!("../../experiments/fig4_cavity_height.toml"),
    include_str!("../../experiments/fig5_step_response.toml"),
    include_str!("../../experiments/fig6_helmholtz_threshold.toml"),
    include_str!("../../experiments/fig7_fig8_optimum_scaling.toml"),
    include_str!("../../experiments/frequency_response.toml"),
    include_str!("../../experiments/pzt_sizing.toml"),
];

/// Byte spans of the numbers of `text`'s values (after `=`, in arrays and inline
/// tables; comments left alone), and whether each is an integer.
fn value_numbers(text: &str) -> Vec<(usize, usize, bool)> {
    let mut out = vec![];
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        let Some(eq) = code.find('=') else {
            offset += line.len();
            continue;
        };
        let bytes = code.as_bytes();
        let mut i = eq + 1;
        while i < bytes.len() {
            let starts = bytes[i].is_ascii_digit()
                && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
            if starts {
                let s = i;
                while i < bytes.len()
                    && (bytes[i].is_ascii_digit() || b".eE+-_".contains(&bytes[i]))
                {
                    i += 1;
                }
                let token = &code[s..i];
                let integer = !token.contains(['.', 'e', 'E']);
                out.push((offset + s, offset + i, integer));
            } else {
                i += 1;
            }
        }
        offset += line.len();
    }
    out
}

/// `text` with the numbers at the chosen spans replaced: integers by `n`, floats by
/// 10^`decade`.
fn replace(text: &str, changes: &[(usize, f64, u32)]) -> String {
    let spans = value_numbers(text);
    let mut chosen: Vec<(usize, usize, String)> = changes
        .iter()
        .map(|&(pick, decade, n)| {
            let (s, e, integer) = spans[pick % spans.len()];
            let value = if integer {
                n.to_string()
            } else {
                format!("{:e}", 10f64.powf(decade))
            };
            (s, e, value)
        })
        .collect();
    chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
    chosen.dedup_by_key(|c| c.0);
    let mut out = text.to_string();
    for (s, e, value) in chosen {
        out.replace_range(s..e, &value);
    }
    out
}

fn integer() -> impl Strategy<Value = u32> {
    (0.0f64..7.0).prop_map(|d| 10f64.powf(d) as u32)
}

/// A shipped file and the changes to its numbers.
fn mutated() -> impl Strategy<Value = (usize, Vec<(usize, f64, u32)>)> {
    (
        0..SHIPPED.len(),
        prop::collection::vec((any::<usize>(), -9.0f64..12.0, integer()), 1..5),
    )
}

/// What the loader made of a mutated file.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Verdict {
    /// Accepted, without an override: within the limits.
    Accepted,
    /// Accepted with an override (not the property's case).
    Overridden,
    /// Refused for its cost (the message offers the override).
    OverLimits,
    /// Refused for another reason.
    Rejected,
}

/// Loads the mutated file; an accepted one must be within the limits.
fn verdict(file: usize, changes: &[(usize, f64, u32)]) -> Result<Verdict, String> {
    let text = replace(SHIPPED[file], changes);
    let experiment = match parse(&text, Path::new("prop.toml")) {
        Ok(e) => e,
        Err(e) if e.to_string().contains("allow_long_run = true") => {
            return Ok(Verdict::OverLimits);
        }
        Err(_) => return Ok(Verdict::Rejected),
    };
    if experiment.file.allow_long_run || experiment.file.max_steps.is_some() {
        return Ok(Verdict::Overridden);
    }
    let (estimate, refusal) = estimate_work(&experiment).map_err(|e| e.to_string())?;
    if let Some(why) = refusal {
        return Err(format!("accepted, then refused: {why}\n{text}"));
    }
    if !(estimate.steps <= MAX_STEPS
        && estimate.bytes <= MAX_RECORDING_BYTES
        && estimate.seconds <= MAX_SECONDS)
    {
        return Err(format!("accepted over the limits: {estimate:?}\n{text}"));
    }
    Ok(Verdict::Accepted)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn no_accepted_file_is_over_the_limits((file, changes) in mutated()) {
        verdict(file, &changes).map_err(TestCaseError::fail)?;
    }
}

/// The property is not vacuous: on a fixed sample of the same mutations, many files are
/// accepted and many are refused for their cost alone.
#[test]
fn the_mutations_reach_both_sides_of_the_limits() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut counts = [0usize; 4];
    for _ in 0..300 {
        let (file, changes) = mutated().new_tree(&mut runner).expect("a case").current();
        let v = verdict(file, &changes).expect("the property holds");
        counts[v as usize] += 1;
    }
    eprintln!("accepted, overridden, over the limits, rejected: {counts:?}");
    assert!(counts[Verdict::Accepted as usize] >= 60, "{counts:?}");
    assert!(counts[Verdict::OverLimits as usize] >= 15, "{counts:?}");
}

#[test]
fn the_number_scanner_finds_the_sizes() {
    let fig2 = SHIPPED[4];
    let found: Vec<&str> = value_numbers(fig2)
        .iter()
        .map(|&(s, e, _)| &fig2[s..e])
        .collect();
    for size in ["80", "2.5", "600.0", "61", "6"] {
        assert!(found.contains(&size), "{size} not in {found:?}");
    }
    let doubled = replace(
        fig2,
        &[(found.iter().position(|n| *n == "61").unwrap(), 0.0, 122)],
    );
    assert!(doubled.contains("points = 122"), "{doubled}");
}

/// The files: each value in its range, the product refused; accepted as soon
/// as the file (or the command line) accepts the cost.
#[test]
fn the_override_accepts_what_the_limits_refuse() {
    let fig2 = SHIPPED[4]
        .replace("points = 61", "points = 10000")
        .replace("periods = 6", "periods = 1000")
        .replace("dt_us = 2.5", "dt_us = 0.01");
    let path = Path::new("long.toml");
    let refused = parse(&fig2, path).expect_err("over the limits").to_string();
    assert!(refused.contains("allow_long_run = true"), "{refused}");
    let accepted = |text: &str, options| parse_with(text, path, options).map(|e| e.file.id);
    let allowed = fig2.replacen("kind = ", "allow_long_run = true\nkind = ", 1);
    assert_eq!(
        accepted(&allowed, LoadOptions::default()).ok().as_deref(),
        Some("fig2")
    );
    let cli = LoadOptions { allow_long: true };
    assert_eq!(accepted(&fig2, cli).ok().as_deref(), Some("fig2"));
    // An explicit step limit lifts the time limit and holds the steps.
    let (estimate, _) =
        estimate_work(&parse_with(&fig2, path, cli).expect("accepted")).expect("estimated");
    assert!(estimate.steps > MAX_STEPS, "{estimate:?}");
    let enough = format!("max_steps = {}\n", (estimate.steps * 1.01) as u64);
    let limited = fig2.replacen("kind = ", &format!("{enough}kind = "), 1);
    assert!(accepted(&limited, LoadOptions::default()).is_ok());
    let too_few = fig2.replacen("kind = ", "max_steps = 1000\nkind = ", 1);
    assert!(accepted(&too_few, LoadOptions::default()).is_err());
    assert_eq!(Limits::DEFAULT.steps, MAX_STEPS);
}

/// The confirmed design's runs are counted before it runs, at most: the sequential GP
/// and the local search of `design_flight` ran 60 + 242-neighbour runs (29 simulated),
/// so the estimate must be at least the 1 + 60 + 29 runs it measured, and its projection
/// still under the limits.
#[test]
fn the_confirmed_design_is_counted_before_it_runs() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/design_flight.toml");
    let text = std::fs::read_to_string(&path).expect("design_flight.toml");
    let (estimate, refusal) =
        estimate_work(&parse(&text, &path).expect("accepted")).expect("estimated");
    assert!(refusal.is_none(), "{refusal:?}");
    assert!(estimate.simulations >= 90.0, "{estimate:?}");
    assert!(
        estimate.parts.iter().any(|p| p.contains("sequential-GP")),
        "{:?}",
        estimate.parts
    );
}
