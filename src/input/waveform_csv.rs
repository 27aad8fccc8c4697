//! A drive waveform read from a CSV file of samples (t, V).
//!
//! # Format
//!
//! ```text
//! # Drive for the Crook device (lines starting with # are comments)
//! t_s,voltage_v
//! 0,0
//! 1.0e-5,1.25
//! 2.0e-5,2.47
//! ```
//!
//! * Comma-separated, UTF-8 (a byte-order mark is ignored); blank lines and lines
//!   starting with `#` are skipped; spaces around cells are ignored.
//! * An optional header names the columns, in any order, other columns ignored:
//!   time `t_s`/`time_s`/`t`/`time` (seconds), `t_ms`/`time_ms` (milliseconds) or
//!   `t_us`/`time_us` (microseconds); voltage `voltage_v`/`v_v`/`voltage`/`v` (volts).
//!   Without a header the first two columns are t (s) and V (V).
//! * At least two data rows; every cell a finite number; times strictly increasing.
//! * The drive between samples is the linear interpolation, before the first sample
//!   the first voltage and after the last the last (see
//!   [`crate::model::drive::WaveformTable`]).
//!
//! Every error names the file and, where one is to blame, the line: an empty file, a
//! header without a time or voltage column, a row with a missing cell, a text or
//! non-finite cell, a time that does not increase, fewer than two rows.

use super::InputError;
use crate::model::drive::WaveformTable;
use std::path::Path;

/// Header names of the time column and its units per second (dividing by an exact
/// power of ten keeps `10` µs at exactly the `f64` nearest 1e-5 s).
const TIME_COLUMNS: &[(&str, f64)] = &[
    ("t_s", 1.0),
    ("time_s", 1.0),
    ("t", 1.0),
    ("time", 1.0),
    ("t_ms", 1e3),
    ("time_ms", 1e3),
    ("t_us", 1e6),
    ("time_us", 1e6),
];

/// Header names of the voltage column (volts).
const VOLTAGE_COLUMNS: &[&str] = &["voltage_v", "v_v", "voltage", "v"];

/// Reads the waveform table of the CSV file at `path`.
pub fn read_waveform_csv(path: &Path) -> Result<WaveformTable, InputError> {
    let text = std::fs::read_to_string(path).map_err(|source| InputError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_waveform_csv(&text, path)
}

/// Where the two columns are and the time unit.
struct Columns {
    time: usize,
    units_per_second: f64,
    voltage: usize,
    time_name: String,
    voltage_name: String,
}

impl Columns {
    fn headerless() -> Self {
        Columns {
            time: 0,
            units_per_second: 1.0,
            voltage: 1,
            time_name: "t (column 1)".into(),
            voltage_name: "V (column 2)".into(),
        }
    }

    /// The columns a header row names, or a message saying which is missing.
    fn from_header(cells: &[&str]) -> Result<Self, String> {
        let lower: Vec<String> = cells.iter().map(|c| c.to_lowercase()).collect();
        let time = TIME_COLUMNS
            .iter()
            .find_map(|(name, scale)| lower.iter().position(|c| c == name).map(|i| (i, *scale)));
        let voltage = VOLTAGE_COLUMNS
            .iter()
            .find_map(|name| lower.iter().position(|c| c == name));
        let names = |list: Vec<&str>| list.join("`, `");
        match (time, voltage) {
            (Some((time, units_per_second)), Some(voltage)) => Ok(Columns {
                time,
                units_per_second,
                voltage,
                time_name: cells[time].to_owned(),
                voltage_name: cells[voltage].to_owned(),
            }),
            (None, _) => Err(format!(
                "missing time column: the header must name one of `{}`",
                names(TIME_COLUMNS.iter().map(|(n, _)| *n).collect())
            )),
            (_, None) => Err(format!(
                "missing voltage column: the header must name one of `{}`",
                names(VOLTAGE_COLUMNS.to_vec())
            )),
        }
    }
}

/// Parses CSV text (see the module docs); `path` is used in messages only.
pub fn parse_waveform_csv(text: &str, path: &Path) -> Result<WaveformTable, InputError> {
    let at = |line: usize, message: String| InputError::Line {
        path: path.to_path_buf(),
        line,
        message,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut columns: Option<Columns> = None;
    let (mut times, mut volts, mut lines) = (vec![], vec![], vec![]);
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        if columns.is_none() {
            // A header is a first row without a single number in it.
            if cells.iter().all(|c| c.parse::<f64>().is_err()) {
                columns = Some(Columns::from_header(&cells).map_err(|m| at(line, m))?);
                continue;
            }
            columns = Some(Columns::headerless());
        }
        let cols = columns.as_ref().expect("set above");
        let (t, v) = parse_row(&cells, cols).map_err(|m| at(line, m))?;
        if let Some(&previous) = times.last()
            && t <= previous
        {
            return Err(at(
                line,
                format!(
                    "time {t} s is not after {previous} s on line {}: times must increase strictly",
                    lines.last().copied().unwrap_or(0)
                ),
            ));
        }
        times.push(t);
        volts.push(v);
        lines.push(line);
    }
    let whole = |message: String| InputError::File {
        path: path.to_path_buf(),
        message,
    };
    match times.len() {
        0 if columns.is_none() => Err(whole("the file is empty: expected rows of t, V".into())),
        0 => Err(whole(
            "no data rows after the header: expected rows of t, V".into(),
        )),
        1 => Err(whole(format!(
            "only one data row (line {}): at least 2 samples are needed to interpolate",
            lines[0]
        ))),
        _ => WaveformTable::new(times, volts).map_err(|e| whole(e.to_string())),
    }
}

/// The (t in s, V) of one data row, or what is wrong with it.
fn parse_row(cells: &[&str], cols: &Columns) -> Result<(f64, f64), String> {
    let cell = |index: usize, name: &str| -> Result<f64, String> {
        let text = cells.get(index).copied().ok_or_else(|| {
            format!(
                "missing column `{name}`: the row has {} cell(s), the value is expected in column {}",
                cells.len(),
                index + 1
            )
        })?;
        if text.is_empty() {
            return Err(format!(
                "empty cell in column `{name}` (column {})",
                index + 1
            ));
        }
        let value: f64 = text
            .parse()
            .map_err(|_| format!("`{text}` in column `{name}` is not a number"))?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(format!(
                "`{text}` in column `{name}` is not a finite number"
            ))
        }
    };
    let t = cell(cols.time, &cols.time_name)? / cols.units_per_second;
    let v = cell(cols.voltage, &cols.voltage_name)?;
    Ok((t, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<WaveformTable, InputError> {
        parse_waveform_csv(text, Path::new("drive.csv"))
    }

    #[test]
    fn reads_a_header_in_any_order_with_units() {
        let t = parse("# comment\n\nvoltage_v, t_us, note\n1.5, 0, a\n2.5, 10, b\n").unwrap();
        assert_eq!(t.times(), &[0.0, 10e-6]);
        assert_eq!(t.volts(), &[1.5, 2.5]);
        let t = parse("\u{feff}0,1\n1e-3,2\n").unwrap();
        assert_eq!(t.times(), &[0.0, 1e-3]);
    }
}
