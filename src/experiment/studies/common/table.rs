//! Markdown tables for the reports: a header, a separator and rows, each `| a | b |`.

use super::text::sig;
use std::fmt::{self, Display};

/// A Markdown table built row by row: `Table::new(["g (µm)", "c"])` then
/// `.row(["625", "1.137"])` displays as `| g (µm) | c |`, `|---|---|`, `| 625 | 1.137 |`,
/// each line ending in a newline.
#[derive(Debug, Clone, Default)]
pub struct Table {
    text: String,
}

impl Table {
    /// A table with these column headers.
    pub fn new<S: AsRef<str>>(header: impl IntoIterator<Item = S>) -> Table {
        let mut t = Table::default();
        let n = t.push_row(header);
        t.text.push('|');
        t.text.push_str(&"---|".repeat(n));
        t.text.push('\n');
        t
    }

    /// Appends a row.
    pub fn row<S: AsRef<str>>(&mut self, cells: impl IntoIterator<Item = S>) -> &mut Self {
        self.push_row(cells);
        self
    }

    /// Appends a row comparing `value` with `reference`: the name, the value to
    /// `digits` significant digits and the relative difference in % (`+1.23 %`).
    pub fn compared(&mut self, name: &str, value: f64, digits: usize, reference: f64) -> &mut Self {
        self.row([
            name.to_string(),
            sig(value, digits),
            format!("{:+.2} %", 100.0 * (value - reference) / reference),
        ])
    }

    fn push_row<S: AsRef<str>>(&mut self, cells: impl IntoIterator<Item = S>) -> usize {
        let mut n = 0;
        for c in cells {
            self.text.push_str("| ");
            self.text.push_str(c.as_ref());
            self.text.push(' ');
            n += 1;
        }
        self.text.push_str("|\n");
        n
    }
}

impl Display for Table {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}
