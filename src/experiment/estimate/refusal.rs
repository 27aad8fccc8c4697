//! Why an [`Estimate`] is refused: its counts against the [`Limits`] a file runs under,
//! in a message that names the cost, its drivers and how to proceed (and, where the
//! study stops early, that the counts are upper bounds), with the number, byte and
//! duration formats of those messages.

use super::{Estimate, MAX_RECORDING_BYTES, MAX_SECONDS, MAX_STEPS};
use crate::experiment::spec::ExperimentFile;

impl Estimate {
    /// Why the estimate is over `limits`, or None when it is within them.
    pub fn refusal(&self, limits: &Limits) -> Option<String> {
        // NaN is over every limit.
        let over = |value: f64, limit: f64| {
            !matches!(
                value.partial_cmp(&limit),
                Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
            )
        };
        let about = if self.upper_bound.is_some() {
            "at most ≈"
        } else {
            "≈"
        };
        let mut reasons = vec![];
        if over(self.steps, limits.steps) {
            reasons.push(format!(
                "needs {about} {} time steps ({}), above the limit of {}",
                number(self.steps),
                self.parts.join(", "),
                number(limits.steps)
            ));
        }
        if over(self.bytes, limits.bytes) {
            reasons.push(format!(
                "keeps ≈ {} of recordings ({}), above the limit of {}",
                bytes(self.bytes),
                self.records.join(", "),
                bytes(limits.bytes)
            ));
        }
        if over(self.seconds, limits.seconds) {
            // The parts are named once: with the steps when those are over too.
            let what = if !reasons.is_empty() {
                String::new()
            } else if self.parts.is_empty() {
                " (no time stepping)".to_string()
            } else {
                format!(" ({})", self.parts.join(", "))
            };
            reasons.push(format!(
                "would compute for {about} {}{what}, above the limit of {}",
                duration(self.seconds),
                duration(limits.seconds)
            ));
        }
        if reasons.is_empty() {
            return None;
        }
        let drivers = if self.drivers.is_empty() {
            "the study's sizes".to_string()
        } else {
            self.drivers.join(", ")
        };
        let only_memory = !over(self.steps, limits.steps) && !over(self.seconds, limits.seconds);
        let proceed = if only_memory {
            "reduce them (no override lifts the memory limit: past it the process could \
             only abort)"
                .to_string()
        } else {
            format!(
                "reduce them, or accept the cost with `allow_long_run = true` (or \
                 `max_steps = {}`) at the top of the file, before its first table, or run \
                 `reproduce --allow-long`",
                ((self.steps * 1.01).ceil() as u64).max(1)
            )
        };
        let bound = match &self.upper_bound {
            Some(why) => format!(" (an upper bound: {why})"),
            None => String::new(),
        };
        Some(format!(
            "the study {}{bound}. The cost is driven by {drivers}: {proceed}",
            reasons.join("; "),
        ))
    }
}

/// The limits a run is held to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most time steps.
    pub steps: f64,
    /// Most bytes of recordings.
    pub bytes: f64,
    /// Longest projected computing time, s.
    pub seconds: f64,
}

impl Limits {
    /// The limits of a file that says nothing about them.
    pub const DEFAULT: Limits = Limits {
        steps: MAX_STEPS,
        bytes: MAX_RECORDING_BYTES,
        seconds: MAX_SECONDS,
    };

    /// The limits `file` runs under: the file's `allow_long_run` or `allow_long` (the
    /// command line's `--allow-long`) lift the step and time limits; its `max_steps`
    /// replaces the step limit and lifts the time limit. The memory limit holds under
    /// every override: past it the process could only abort.
    pub fn for_file(file: &ExperimentFile, allow_long: bool) -> Limits {
        if allow_long || file.allow_long_run {
            return Limits {
                steps: f64::INFINITY,
                seconds: f64::INFINITY,
                ..Limits::DEFAULT
            };
        }
        match file.max_steps {
            Some(n) => Limits {
                steps: n as f64,
                seconds: f64::INFINITY,
                ..Limits::DEFAULT
            },
            None => Limits::DEFAULT,
        }
    }
}

/// A count or size in messages: integers below 10⁵ as they are, else 2 significant
/// digits in exponent form (`1.2e12`).
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == x.round() && x.abs() < 1e5 {
        return format!("{x}");
    }
    if (1e-3..1e5).contains(&x.abs()) {
        return crate::format::sig(x, 3);
    }
    let s = format!("{x:.1e}");
    s.replace(".0e", "e")
}

/// Bytes in binary units.
fn bytes(b: f64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = b;
    let mut unit = 0;
    while v >= 1024.0 && unit < UNITS.len() - 1 {
        v /= 1024.0;
        unit += 1;
    }
    if !v.is_finite() {
        return format!("{b} B");
    }
    format!("{} {}", number((v * 10.0).round() / 10.0), UNITS[unit])
}

/// Seconds, with hours or days when long.
fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{} s", number((s * 10.0).round() / 10.0))
    } else if s < 2.0 * 3600.0 {
        format!("{} min", number((s / 60.0).round()))
    } else if s < 3.0 * 86400.0 {
        format!("{} h", number((s / 3600.0).round()))
    } else {
        format!("{} days", number((s / 86400.0).round()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well_in_messages() {
        assert_eq!(number(61.0), "61");
        assert_eq!(number(1.2e12), "1.2e12");
        assert_eq!(number(2.5), "2.50");
        assert_eq!(bytes(3.0 * 1024.0 * 1024.0 * 1024.0), "3 GiB");
        assert_eq!(duration(7200.0 * 3.0), "6 h");
    }

    #[test]
    fn limits_refuse_what_is_over_and_name_the_drivers() {
        let mut e = Estimate::default();
        e.runs("sweep points", 10.0, 2e8, 1e-6);
        e.driver("resonance.sweep_hz.points");
        let why = e.refusal(&Limits::DEFAULT).expect("over");
        assert!(
            why.contains("needs ≈ 2e9 time steps (10 sweep points × 2e8 steps)"),
            "{why}"
        );
        assert!(why.contains("driven by resonance.sweep_hz.points"), "{why}");
        assert!(why.contains("max_steps = 2020000000"), "{why}");
        let lifted = Limits {
            steps: 3e9,
            seconds: f64::INFINITY,
            ..Limits::DEFAULT
        };
        assert!(e.refusal(&lifted).is_none());
        let nan = Estimate {
            steps: f64::NAN,
            ..Estimate::default()
        };
        assert!(
            nan.refusal(&Limits::DEFAULT).is_some(),
            "NaN counts as over"
        );
    }

    #[test]
    fn a_refusal_of_an_early_stopping_study_says_its_counts_are_bounds() {
        let mut e = Estimate::default();
        e.runs("coupled periodic runs", 10.0, 2e8, 1e-6);
        assert!(
            !e.refusal(&Limits::DEFAULT)
                .expect("over")
                .contains("at most")
        );
        e.bounded_above("periodic runs counted at max_cycles; most settle sooner");
        let why = e.refusal(&Limits::DEFAULT).expect("over");
        assert!(why.contains("needs at most ≈ 2e9 time steps"), "{why}");
        assert!(why.contains("would compute for at most ≈"), "{why}");
        assert!(
            why.contains(
                "(an upper bound: periodic runs counted at max_cycles; most settle sooner)"
            ),
            "{why}"
        );
    }
}
