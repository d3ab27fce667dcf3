//! Delimited text as a spreadsheet would open it, for the header-named readers: a byte-order
//! mark, CR/LF line ends, blank and comment lines (`#`, `//`), quoted cells and a missing
//! final newline taken in stride; the separator (comma, tab or semicolon) found from the
//! header; decimal commas read where the separator is not a comma. [`Table`] is what the
//! readers take, whether it came from text or from a workbook's sheet.

use crate::error::TrackError;

/// A header and its data rows, each with the line (or sheet row) it came from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Table {
    /// The header's cells, unquoted and trimmed.
    pub header: Vec<String>,
    /// The header's line (1-based).
    pub header_line: usize,
    /// Data rows: (1-based line, cells unquoted and trimmed).
    pub rows: Vec<(usize, Vec<String>)>,
    /// How the cells were separated, in words (`comma`, `tab`, `semicolon`, `sheet`).
    pub separator: &'static str,
    /// Whether numbers are written with a decimal comma (`3,5`): only where the separator
    /// is not a comma.
    pub decimal_comma: bool,
}

/// The separators recognised, with their names.
const SEPARATORS: [(char, &str); 3] = [('\t', "tab"), (';', "semicolon"), (',', "comma")];

/// The text without a byte-order mark.
pub(crate) fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Whether a line (trimmed) is a comment: it starts with `#` or `//`.
pub(crate) fn is_comment(line: &str) -> bool {
    line.starts_with('#') || line.starts_with("//")
}

/// The lines that hold data or a header: (1-based line, text without its line end),
/// skipping blank and comment lines.
pub(crate) fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    strip_bom(text)
        .split('\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !is_comment(t)
        })
}

/// The first line that is neither blank nor a comment (trimmed), or "".
pub(crate) fn first_content_line(text: &str) -> &str {
    content_lines(text).next().map_or("", |(_, l)| l.trim())
}

/// Split a line at `sep` outside double quotes; each cell trimmed and unquoted (`""`
/// inside quotes is one `"`).
pub(crate) fn split_line(line: &str, sep: char) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if quoted {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    cell.push('"');
                    chars.next();
                } else {
                    quoted = false;
                }
            } else {
                cell.push(c);
            }
        } else if c == '"' && cell.trim().is_empty() {
            cell.clear();
            quoted = true;
        } else if c == sep {
            cells.push(cell.trim().to_string());
            cell.clear();
        } else {
            cell.push(c);
        }
    }
    cells.push(cell.trim().to_string());
    cells
}

/// How many cells a line has with separator `sep`.
fn cell_count(line: &str, sep: char) -> usize {
    split_line(line, sep).len()
}

/// The separator of a header and the lines after it: the one that splits the header into
/// the most cells, preferring one the next data lines split into as many.
fn separator_of(header: &str, data: &[&str]) -> Option<(char, &'static str)> {
    let mut best: Option<(usize, bool, char, &'static str)> = None;
    for (sep, name) in SEPARATORS {
        let n = cell_count(header, sep);
        if n < 2 {
            continue;
        }
        let consistent = data.iter().all(|l| cell_count(l, sep) == n);
        let better = match best {
            None => true,
            Some((bn, bc, ..)) => (consistent, n) > (bc, bn),
        };
        if better {
            best = Some((n, consistent, sep, name));
        }
    }
    best.map(|(_, _, sep, name)| (sep, name))
}

/// Read delimited text into a [`Table`]: the header is the first line that is neither
/// blank nor a comment. Every data row needs one cell per header column (empty cells at
/// the end of a row beyond the header, as spreadsheets write them, are dropped).
pub(crate) fn read_table(text: &str) -> Result<Table, TrackError> {
    let mut lines = content_lines(text);
    let Some((header_line, header_text)) = lines.next() else {
        return Err(TrackError::Empty { min_rows: 4 });
    };
    let rest: Vec<(usize, &str)> = lines.collect();
    let sample: Vec<&str> = rest.iter().take(5).map(|(_, l)| *l).collect();
    let Some((sep, separator)) = separator_of(header_text, &sample) else {
        return Err(TrackError::BadRow {
            row: header_line,
            message: format!(
                "the header `{}` has one column: columns must be separated by commas, tabs or semicolons",
                header_text.chars().take(80).collect::<String>()
            ),
        });
    };
    let mut header = split_line(header_text, sep);
    while header.last().is_some_and(String::is_empty) && header.len() > 1 {
        header.pop();
    }
    let mut rows = Vec::with_capacity(rest.len());
    for (line, l) in rest {
        let mut cells = split_line(l, sep);
        while cells.len() > header.len() && cells.last().is_some_and(String::is_empty) {
            cells.pop();
        }
        if cells.len() != header.len() {
            return Err(TrackError::BadRow {
                row: line,
                message: format!(
                    "{} values but the header has {} columns (a truncated or ragged row: every row needs one value per header column, separated by {separator}s)",
                    cells.len(),
                    header.len()
                ),
            });
        }
        rows.push((line, cells));
    }
    if rows.is_empty() {
        return Err(TrackError::Empty { min_rows: 4 });
    }
    let decimal_comma = sep != ','
        && rows
            .iter()
            .take(50)
            .any(|(_, r)| r.iter().any(|c| is_decimal_comma(c)));
    Ok(Table {
        header,
        header_line,
        rows,
        separator,
        decimal_comma,
    })
}

/// Whether a cell is a number written with a decimal comma (`-3,25`).
fn is_decimal_comma(cell: &str) -> bool {
    let t = cell.strip_prefix(['-', '+']).unwrap_or(cell);
    let mut parts = t.split(',');
    let (Some(a), Some(b), None) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    !a.is_empty()
        && !b.is_empty()
        && a.bytes().all(|c| c.is_ascii_digit())
        && b.bytes().all(|c| c.is_ascii_digit())
}

/// A number cell of a table (a decimal comma read as a point when the table has them),
/// with a typed error naming the row and column: empty, not a number, or not finite.
pub(crate) fn number(
    cell: &str,
    row: usize,
    column: &str,
    decimal_comma: bool,
) -> Result<f64, TrackError> {
    let t = cell.trim();
    if t.is_empty() {
        return Err(TrackError::EmptyCell {
            row,
            column: column.into(),
        });
    }
    let owned;
    let t = if decimal_comma && is_decimal_comma(t) {
        owned = t.replace(',', ".");
        owned.as_str()
    } else {
        t
    };
    let v: f64 = t.parse().map_err(|_| TrackError::BadNumber {
        row,
        column: column.into(),
        text: cell.trim().chars().take(40).collect(),
    })?;
    if !v.is_finite() {
        return Err(TrackError::NonFinite {
            row,
            column: column.into(),
            value: v,
        });
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separators_quotes_comments_and_a_missing_final_newline() {
        let t = read_table("\u{feff}# a comment\r\n// another\r\n\"Id\"\t\"lat\"\tlon\r\n1\t50.5\t18.1\r\n2\t50.6\t18.2").unwrap();
        assert_eq!(t.header, ["Id", "lat", "lon"]);
        assert_eq!(t.header_line, 3);
        assert_eq!(t.separator, "tab");
        assert_eq!(t.rows.len(), 2);
        assert_eq!(
            t.rows[1],
            (5, vec!["2".into(), "50.6".into(), "18.2".into()])
        );
        let s = read_table("a;b\n1,5;2,25\n3;4\n").unwrap();
        assert_eq!(s.separator, "semicolon");
        assert!(s.decimal_comma);
        assert_eq!(number("1,5", 2, "a", true).unwrap(), 1.5);
        let q = split_line("\"x, y\",\"say \"\"hi\"\"\", 3 ", ',');
        assert_eq!(q, ["x, y", "say \"hi\"", "3"]);
    }

    #[test]
    fn ragged_rows_and_empty_cells_name_the_line() {
        let e = read_table("a,b,c\n1,2,3\n1,2\n").unwrap_err();
        assert!(matches!(e, TrackError::BadRow { row: 3, .. }), "{e}");
        // Trailing empty cells a spreadsheet adds are dropped.
        assert_eq!(read_table("a,b\n1,2,,\n").unwrap().rows[0].1.len(), 2);
        let e = number(" ", 7, "lat", false).unwrap_err();
        assert!(matches!(e, TrackError::EmptyCell { row: 7, .. }), "{e}");
    }
}
