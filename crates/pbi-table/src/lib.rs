//! # pbi-table
//!
//! The one reader of pbi's numeric tables (measured records, heel-strike files, mode shapes,
//! walking lines): a header row naming the columns, then rows of finite numbers. Built on the
//! `csv` crate (quoting, trimming), with what real files bring: a UTF-8 byte-order mark, `;`
//! or tab separators (as a spreadsheet in a locale with decimal commas writes them: the
//! separator is the one of `,`, `;`, tab that the header line holds most), quoted headers,
//! `#` comment lines, blank lines, CRLF endings. Every error names the line (1-based, as an
//! editor counts) and, for a value, the column by number and name.
//!
//! ```
//! let t = pbi_table::parse("\u{feff}\"time_s\";\"accel_m_s2\"\r\n0;0.5\r\n0.01;-1e-3\r\n").unwrap();
//! assert_eq!(t.header, ["time_s", "accel_m_s2"]);
//! assert_eq!(t.rows[1].line, 3);
//! assert_eq!(t.rows[1].values, [0.01, -1e-3]);
//! let e = pbi_table::parse("time_s,accel_m_s2\n0,1\n0.01,abc\n").unwrap_err();
//! assert_eq!(e.to_string(), "line 3, column 2 (`accel_m_s2`): `abc` is not a finite number");
//! ```

use std::fmt;

/// A table: the header's column names and the rows, each with its line.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The column names, trimmed, without quotes.
    pub header: Vec<String>,
    /// The rows, in file order.
    pub rows: Vec<Row>,
    /// Per column, the most decimals a value was written with (17 for exponent form): the
    /// resolution of rounded time stamps.
    pub decimals: Vec<usize>,
}

/// One row of numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Its line in the file (1-based).
    pub line: usize,
    /// One finite value per column.
    pub values: Vec<f64>,
}

impl Table {
    /// The index of the column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// What is wrong, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct TableError {
    /// The line (1-based), where one applies.
    pub line: Option<usize>,
    /// The column (1-based) and its name, where one applies.
    pub column: Option<(usize, String)>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}")?;
            if let Some((c, name)) = &self.column {
                write!(f, ", column {c} (`{name}`)")?;
            }
            write!(f, ": ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for TableError {}

/// The longest value or name an error quotes (a file of one huge line must not be echoed).
const QUOTED: usize = 60;

fn quoted(text: &str) -> String {
    if text.chars().count() > QUOTED {
        format!("{}…", text.chars().take(QUOTED).collect::<String>())
    } else {
        text.to_string()
    }
}

/// Parses `text` (see the crate's documentation): every column.
pub fn parse(text: &str) -> Result<Table, TableError> {
    read(text, None)
}

/// Parses the columns `names` of `text`, in that order, and only them: the other columns may
/// hold anything, empty cells included (a time history whose walker columns are empty while
/// the walker is off the deck). A missing column is an error on line 1.
pub fn parse_columns(text: &str, names: &[&str]) -> Result<Table, TableError> {
    read(text, Some(names))
}

fn read(text: &str, names: Option<&[&str]>) -> Result<Table, TableError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let header_line = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .ok_or_else(|| TableError {
            line: None,
            column: None,
            message: "the file is empty: expected a header row naming the columns".into(),
        })?;
    let delimiter = [b',', b';', b'\t']
        .into_iter()
        .max_by_key(|d| (header_line.bytes().filter(|b| b == d).count(), *d == b','))
        .expect("three candidates");
    // The csv crate's own line count leaves comment lines out; an editor's does not.
    // The csv crate's own line count leaves comment lines out, and a record's position is
    // where the reader started looking for it (before the blank and comment lines it skipped):
    // the line is counted here, from the record's first byte.
    // Records come in file order: the newlines are counted from the previous record on, not
    // from the start of the file (which made reading quadratic in the rows).
    let bytes = text.as_bytes();
    let counted = std::cell::Cell::new((0usize, 1usize));
    let line_of = |byte: u64| {
        let mut at = (byte as usize).min(bytes.len());
        loop {
            match bytes.get(at) {
                Some(b'\n' | b'\r' | b' ' | b'\t') => at += 1,
                Some(b'#') if at == 0 || bytes[at - 1] == b'\n' => {
                    at = bytes[at..]
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(bytes.len(), |i| at + i + 1);
                }
                _ => break,
            }
        }
        let (from, mut line) = counted.get();
        if at < from {
            line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        } else {
            line += bytes[from..at].iter().filter(|&&b| b == b'\n').count();
        }
        counted.set((at, line));
        line
    };
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| TableError {
            line: e.position().map(|p| line_of(p.byte())),
            column: None,
            message: format!("the header cannot be read: {e}"),
        })?
        .iter()
        .map(|h| quoted(h.trim()))
        .collect();
    // The columns read, by index into the file's header.
    let picked: Vec<usize> = match names {
        None => (0..header.len()).collect(),
        Some(names) => names
            .iter()
            .map(|n| {
                header
                    .iter()
                    .position(|h| h == n)
                    .ok_or_else(|| TableError {
                        line: Some(line_of(0)),
                        column: None,
                        message: format!(
                            "the header `{}` lacks `{n}` (expected the columns {})",
                            quoted(&header.join(",")),
                            names
                                .iter()
                                .map(|n| format!("`{n}`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    })
            })
            .collect::<Result<_, _>>()?,
    };
    let mut rows = Vec::new();
    let mut decimals = vec![0; picked.len()];
    for record in reader.records() {
        let record = record.map_err(|e| TableError {
            line: e.position().map(|p| line_of(p.byte())),
            column: None,
            message: e.to_string(),
        })?;
        let line = record.position().map_or(0, |p| line_of(p.byte()));
        if record.iter().all(str::is_empty) {
            continue;
        }
        if record.len() != header.len() {
            return Err(TableError {
                line: Some(line),
                column: None,
                message: format!(
                    "{} values, but the header names {} columns",
                    record.len(),
                    header.len()
                ),
            });
        }
        let values = picked
            .iter()
            .map(|&c| {
                let v = &record[c];
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| TableError {
                        line: Some(line),
                        column: Some((c + 1, header[c].clone())),
                        message: format!("`{}` is not a finite number", quoted(v)),
                    })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        for (d, &c) in decimals.iter_mut().zip(&picked) {
            *d = (*d).max(written_decimals(&record[c]));
        }
        rows.push(Row { line, values });
    }
    Ok(Table {
        header: picked.iter().map(|&c| header[c].clone()).collect(),
        rows,
        decimals,
    })
}

/// The decimals a number is written with (17, full precision, for exponent form).
fn written_decimals(text: &str) -> usize {
    if text.contains(['e', 'E']) {
        return 17;
    }
    text.split_once('.').map_or(0, |(_, f)| f.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn spreadsheet_forms_read_alike() {
        let plain = parse("time_s,accel_m_s2\n0,1.5\n0.5,-2\n").unwrap();
        for text in [
            "\u{feff}time_s,accel_m_s2\n0,1.5\n0.5,-2\n",
            "time_s;accel_m_s2\r\n0;1.5\r\n0.5;-2\r\n",
            "\"time_s\"\t\"accel_m_s2\"\n0\t1.5\n0.5\t-2\n",
            "# a comment\ntime_s , accel_m_s2\n\n0, 1.5\n# between\n0.5 ,-2\n\n",
        ] {
            let t = parse(text).unwrap();
            assert_eq!(t.header, plain.header, "{text:?}");
            let values: Vec<_> = t.rows.iter().map(|r| r.values.clone()).collect();
            assert_eq!(values, [vec![0.0, 1.5], vec![0.5, -2.0]], "{text:?}");
        }
        let t = parse("# c\ntime_s,a\n\n0,1\n").unwrap();
        assert_eq!(t.rows[0].line, 4);
        let t = parse("t,a\n0.25,1\n0.5,1e-3\n1,2.125\n").unwrap();
        assert_eq!(t.decimals, [2, 17]);
    }

    #[test]
    fn selected_columns_ignore_the_others() {
        let text = "time_s,force_n,accel_m_s2\n0,,1\n0.5,3,2\n";
        assert!(parse(text).is_err(), "an empty cell is not a number");
        let t = parse_columns(text, &["time_s", "accel_m_s2"]).unwrap();
        assert_eq!(t.header, ["time_s", "accel_m_s2"]);
        assert_eq!(t.rows[1].values, [0.5, 2.0]);
        let e = parse_columns(text, &["time_s", "velocity_m_s"]).unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("lacks `velocity_m_s`"), "{}", e.message);
    }

    #[test]
    fn errors_name_the_line_and_the_column() {
        let e = parse("a,b\n1,2\n3\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("1 values, but the header names 2"));
        for bad in ["nan", "inf", "-inf", "1,5", "x"] {
            let e = parse(&format!("a;b\n1;{bad}\n")).unwrap_err();
            assert_eq!(e.line, Some(2), "{bad}");
            assert_eq!(e.column, Some((2, "b".into())), "{bad}");
        }
        assert!(parse("").unwrap_err().message.contains("empty"));
        assert!(
            parse("\u{feff}# only\n\n")
                .unwrap_err()
                .message
                .contains("empty")
        );
        let long = "x".repeat(100_000);
        let e = parse(&format!("a\n{long}\n")).unwrap_err();
        assert!(e.to_string().len() < 200, "{}", e.to_string().len());
    }

    proptest! {
        /// Any table of finite numbers written with any separator, BOM or line ending reads
        /// back exactly.
        #[test]
        fn written_tables_read_back(
            rows in prop::collection::vec(prop::collection::vec(-1e300f64..1e300, 3), 1..20),
            sep in prop::sample::select(vec![",", ";", "\t"]),
            bom in any::<bool>(),
            crlf in any::<bool>(),
        ) {
            let end = if crlf { "\r\n" } else { "\n" };
            let mut text = String::from(if bom { "\u{feff}" } else { "" });
            text += &["x", "y", "z"].join(sep);
            text += end;
            for r in &rows {
                text += &r.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(sep);
                text += end;
            }
            let t = parse(&text).unwrap();
            prop_assert_eq!(t.header, vec!["x", "y", "z"]);
            let got: Vec<Vec<f64>> = t.rows.into_iter().map(|r| r.values).collect();
            prop_assert_eq!(got, rows);
        }

        /// No text makes the reader panic; an error always names a line when it has one.
        #[test]
        fn any_text_is_read_or_refused(text in "\\PC{0,200}") {
            let _ = parse(&text);
        }
    }
}
