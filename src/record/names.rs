//! Reading meaning out of a figure's labels: the unit of an axis, whether it is a
//! time axis, and ASCII names for rerun entity paths.
//!
//! Studies describe their figures for people ("orifice radius R_o (mm)"), not for
//! machines, so every sink that needs to know "is this a time axis, in what unit" reads
//! the convention the figures already follow: the unit is the last parenthesised group
//! of the label. Nothing here is specific to one study.

/// Splits `"orifice radius R_o (mm)"` into `("orifice radius R_o", Some("mm"))`.
/// A label without a trailing `(...)` has no unit.
pub fn split_unit(label: &str) -> (&str, Option<&str>) {
    let trimmed = label.trim_end();
    if let Some(body) = trimmed.strip_suffix(')')
        && let Some(open) = body.rfind('(')
    {
        let unit = body[open + 1..].trim();
        let name = body[..open].trim_end();
        if !unit.is_empty() && !name.is_empty() {
            return (name, Some(unit));
        }
    }
    (trimmed, None)
}

/// Seconds in one `unit`, when `unit` is a unit of time.
pub fn seconds_per(unit: &str) -> Option<f64> {
    match unit {
        "s" => Some(1.0),
        "ms" => Some(1e-3),
        "µs" | "μs" | "us" => Some(1e-6),
        "ns" => Some(1e-9),
        _ => None,
    }
}

/// Seconds per x unit when the axis labelled `label` is a time axis.
pub fn time_axis_scale(label: &str) -> Option<f64> {
    split_unit(label).1.and_then(seconds_per)
}

/// SI prefixes by power of ten, for renaming a unit after scaling its values.
const PREFIXES: [(i32, &str); 11] = [
    (-18, "a"),
    (-15, "f"),
    (-12, "p"),
    (-9, "n"),
    (-6, "µ"),
    (-3, "m"),
    (0, ""),
    (3, "k"),
    (6, "M"),
    (9, "G"),
    (12, "T"),
];

/// Base units that take SI prefixes.
const BASES: [&str; 7] = ["m", "s", "Hz", "Pa", "V", "g", "N"];

/// Splits a unit such as `"mm"` into its prefix exponent and base (`(-3, "m")`).
fn parse_prefixed(unit: &str) -> Option<(i32, &'static str)> {
    let unit = unit.replace('μ', "µ");
    for base in BASES {
        if let Some(prefix) = unit.strip_suffix(base) {
            let prefix = if prefix == "u" { "µ" } else { prefix };
            if let Some(&(exp, _)) = PREFIXES.iter().find(|(_, p)| *p == prefix) {
                return Some((exp, base));
            }
        }
    }
    None
}

/// The unit whose numbers are `10^k` times larger than in `unit` (`"mm"`, 3 → `"µm"`),
/// when there is an SI prefix for it.
pub fn rescaled_unit(unit: &str, k: i32) -> Option<String> {
    let (exp, base) = parse_prefixed(unit)?;
    let target = exp - k;
    PREFIXES
        .iter()
        .find(|(e, _)| *e == target)
        .map(|(_, p)| format!("{p}{base}"))
}

/// An entity-path part from free text: ASCII letters and digits, `.` and `-`, and
/// `_` for everything else (collapsed, trimmed). Greek letters used by the figures
/// are spelt out so the path still reads (`Δt` → `dt`, `ρ` → `rho`).
pub fn slug(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let push = |s: &str, out: &mut String| {
        for c in s.chars() {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                out.push(c);
            } else if !out.ends_with('_') && !out.is_empty() {
                out.push('_');
            }
        }
    };
    for c in text.chars() {
        let mapped: &str = match c {
            'µ' | 'μ' => "u",
            'Ū' => "U",
            'ū' => "u",
            'Δ' => "d",
            'ρ' => "rho",
            'ν' => "nu",
            'ω' => "omega",
            'λ' => "lambda",
            'τ' => "tau",
            'ζ' => "zeta",
            'π' => "pi",
            '±' => "pm",
            '²' => "2",
            '³' => "3",
            _ => {
                let mut buf = [0u8; 4];
                let s = c.encode_utf8(&mut buf);
                push(s, &mut out);
                continue;
            }
        };
        push(mapped, &mut out);
    }
    while out.ends_with('_') || out.ends_with('.') || out.ends_with('-') {
        out.pop();
    }
    if out.is_empty() {
        out.push('_');
    }
    out
}

/// How the values of a swept parameter become integers of a rerun sequence timeline:
/// `round(x · 10^exponent)`, with the timeline named so that its numbers read in a
/// unit (the unit re-prefixed when possible, `"mm"` → `"µm"`, else `×10^k`).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTimeline {
    /// Timeline name, e.g. `"orifice radius R_o (µm)"`.
    pub name: String,
    /// The power of ten applied before rounding.
    pub exponent: i32,
}

impl SweepTimeline {
    /// The timeline of an axis labelled `label` whose values are `xs`: the smallest
    /// power of ten, in steps of 3 (one SI prefix), at which the values are integers,
    /// or neighbouring distinct values lie at least 10 units apart (rounding moves no
    /// point by more than 5 % of the spacing), or every value is at least 1000 units
    /// (rounding moves no point by more than 0.05 % of itself: the resolution a log
    /// axis needs). Values within 1e-6 of each other (relative) count as one: the same
    /// sweep point computed along two paths must not force a finer unit.
    pub fn for_axis(label: &str, xs: &[f64]) -> SweepTimeline {
        let mut sorted: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup_by(|a, b| (*a - *b).abs() <= 1e-6 * a.abs().max(b.abs()));
        let min_gap = sorted
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let largest = sorted
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .max(f64::MIN_POSITIVE);
        let mut exponent = 0;
        for k in (0..=12).step_by(3) {
            exponent = k;
            let scale = 10f64.powi(k);
            let integral = sorted
                .iter()
                .all(|x| ((x * scale) - (x * scale).round()).abs() <= 1e-9 * (x * scale).abs());
            let smallest = sorted.iter().fold(f64::INFINITY, |m, x| m.min(x.abs()));
            let resolved = !min_gap.is_finite()
                || min_gap * scale >= 10.0
                || (smallest > 0.0 && smallest * scale >= 1e3);
            // Stop before the integers overflow what a timeline holds comfortably.
            if integral || resolved || largest * scale * 1e3 > i64::MAX as f64 {
                break;
            }
        }
        let (quantity, unit) = split_unit(label);
        let name = match (unit, exponent) {
            (_, 0) => label.trim().to_string(),
            (Some(u), k) => match rescaled_unit(u, k) {
                Some(v) => format!("{quantity} ({v})"),
                None => format!("{quantity} ({u} ×10^{k})"),
            },
            (None, k) => format!("{quantity} (×10^{k})"),
        };
        SweepTimeline { name, exponent }
    }

    /// The timeline integer of a parameter value.
    pub fn tick(&self, x: f64) -> i64 {
        (x * 10f64.powi(self.exponent)).round() as i64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_are_read_from_the_last_parentheses() {
        assert_eq!(
            split_unit("orifice radius R_o (mm)"),
            ("orifice radius R_o", Some("mm"))
        );
        assert_eq!(
            split_unit("response amplitude / its peak (–)"),
            ("response amplitude / its peak", Some("–"))
        );
        assert_eq!(split_unit("R_o / R_opt"), ("R_o / R_opt", None));
        assert_eq!(time_axis_scale("time t (µs)"), Some(1e-6));
        assert_eq!(time_axis_scale("drive frequency f (Hz)"), None);
    }

    #[test]
    fn slugs_are_ascii_path_parts() {
        assert_eq!(slug("a) R_o = 3.8 µm"), "a_R_o_3.8_um");
        assert_eq!(slug("Ū jet velocity"), "U_jet_velocity");
        assert_eq!(slug("volume velocity |dV/dt|"), "volume_velocity_dV_dt");
        assert_eq!(slug("!!"), "_");
    }

    #[test]
    fn sweep_values_become_integers_in_a_finer_unit() {
        let t = SweepTimeline::for_axis("drive frequency f (Hz)", &[600.0, 630.0, 660.0]);
        assert_eq!(t.exponent, 0);
        assert_eq!(t.name, "drive frequency f (Hz)");
        let t = SweepTimeline::for_axis("orifice radius R_o (mm)", &[0.3, 0.35, 0.4]);
        assert_eq!(t.exponent, 3);
        assert_eq!(t.name, "orifice radius R_o (µm)");
        assert_eq!(t.tick(0.35), 350);
        let t = SweepTimeline::for_axis("R_o / R_opt", &[0.5, 0.75, 1.0]);
        assert_eq!(t.name, "R_o / R_opt (×10^3)");
        assert_eq!(t.tick(0.75), 750);
    }

    #[test]
    fn log_spaced_sweeps_and_near_duplicates_keep_a_readable_unit() {
        // 42 log-spaced scales from 1 to 625 µm plus the same end points computed twice.
        let mut g: Vec<f64> = (0..42).map(|i| 625f64.powf(i as f64 / 41.0)).collect();
        g.push(625.0 * (1.0 + 1e-12));
        g.push(1.0 - 1e-13);
        let t = SweepTimeline::for_axis("scale g (µm)", &g);
        assert_eq!(t.name, "scale g (nm)");
        assert_eq!(t.tick(15.625), 15_625);
        let t = SweepTimeline::for_axis("radius (µm)", &[1e-7, 2e-7]);
        assert_eq!(t.name, "radius (fm)");
    }
}
