//! A track in an Excel workbook (`.xlsx`), read from its bytes by `calamine` (pure Rust, so
//! the page reads it too). OpenLAP's OpenTRACK workbook (a `Shape` sheet, with `Info` and
//! `Elevation` beside it) goes to [`super::openlap`]; any other workbook's first sheet
//! with content is read as the text a spreadsheet would save of it (one line per sheet
//! row, so errors name the sheet's rows), in any of the text formats. Cells are read one
//! by one with limits on their number and position, so a workbook that claims a huge
//! sheet cannot exhaust memory.

use super::openlap::{self, base_name, Info, Source};
use super::text::Table;
use super::RawTrack;
use crate::error::TrackError;
use calamine::{DataRef, Reader, Xlsx};
use std::io::Cursor;

/// Most cells read from one workbook (a 10,000-row track of 10 columns is 100,000).
pub const MAX_CELLS: usize = 500_000;

/// Most columns a sheet may use (a track table has a handful).
const MAX_COLUMNS: u32 = 200;

/// Most rows a sheet may use.
const MAX_ROWS: u32 = 1_000_000;

/// One cell's value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Cell {
    /// Nothing.
    Empty,
    /// A number (a date or time as Excel's serial number).
    Number(f64),
    /// Text (a boolean or an error as its text).
    Text(String),
}

impl Cell {
    /// The cell as a spreadsheet would write it in a CSV (numbers in full precision).
    fn text(&self) -> String {
        match self {
            Cell::Empty => String::new(),
            Cell::Number(v) => format!("{v}"),
            Cell::Text(t) => t.trim().to_string(),
        }
    }
}

/// A sheet: its name and its rows (index 0 is the sheet's row 1), each up to its last
/// cell with a value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sheet {
    pub name: String,
    pub rows: Vec<Vec<Cell>>,
}

impl Sheet {
    /// Whether any cell has a value.
    fn has_content(&self) -> bool {
        self.rows
            .iter()
            .any(|r| r.iter().any(|c| *c != Cell::Empty))
    }

    /// The sheet as a [`Table`]: the header is its first row with a value, each later row
    /// with a value a data row (numbered as the sheet numbers its rows).
    fn table(&self) -> Option<Table> {
        let mut rows = self
            .rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.iter().any(|c| *c != Cell::Empty))
            .map(|(i, r)| (i + 1, r.iter().map(Cell::text).collect::<Vec<String>>()));
        let (header_line, mut header) = rows.next()?;
        while header.last().is_some_and(String::is_empty) {
            header.pop();
        }
        let width = header.len();
        let rows = rows
            .map(|(i, mut r)| {
                r.resize(width.max(r.len()), String::new());
                r.truncate(width);
                (i, r)
            })
            .collect();
        Some(Table {
            header,
            header_line,
            rows,
            separator: "sheet",
            decimal_comma: false,
        })
    }

    /// The sheet as CSV text, one line per sheet row (so line numbers are row numbers).
    fn csv(&self) -> String {
        let mut s = String::new();
        for r in &self.rows {
            let cells: Vec<String> = r
                .iter()
                .map(|c| {
                    let t = c.text();
                    if t.contains([',', '"', '\n', '\r']) {
                        format!("\"{}\"", t.replace(['\n', '\r'], " ").replace('"', "\"\""))
                    } else {
                        t
                    }
                })
                .collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }
}

fn error(e: impl std::fmt::Display) -> TrackError {
    TrackError::Workbook(format!(
        "the file cannot be read as an Excel workbook (.xlsx): {e}"
    ))
}

/// The sheets of a workbook, in its order.
pub(crate) fn sheets(bytes: &[u8]) -> Result<Vec<Sheet>, TrackError> {
    let mut wb: Xlsx<_> = Xlsx::new(Cursor::new(bytes)).map_err(error)?;
    let mut out = Vec::new();
    let mut cells = 0usize;
    for name in wb.sheet_names() {
        let mut reader = wb.worksheet_cells_reader(&name).map_err(error)?;
        let mut rows: Vec<Vec<Cell>> = Vec::new();
        while let Some(cell) = reader.next_cell().map_err(error)? {
            let (r, c) = cell.get_position();
            let value = match cell.get_value() {
                DataRef::Empty => continue,
                DataRef::Int(i) => Cell::Number(*i as f64),
                DataRef::Float(f) => Cell::Number(*f),
                DataRef::String(s) => Cell::Text(s.clone()),
                DataRef::SharedString(s) => Cell::Text((*s).to_string()),
                DataRef::Bool(b) => Cell::Text(if *b { "TRUE" } else { "FALSE" }.into()),
                DataRef::DateTime(d) => Cell::Number(d.as_f64()),
                DataRef::DateTimeIso(s) | DataRef::DurationIso(s) => Cell::Text(s.clone()),
                DataRef::Error(e) => Cell::Text(format!("#{e:?}")),
            };
            if r >= MAX_ROWS || c >= MAX_COLUMNS {
                return Err(TrackError::Workbook(format!(
                    "sheet `{name}` has a value in row {}, column {}: a track sheet uses at most {MAX_ROWS} rows and {MAX_COLUMNS} columns",
                    r as u64 + 1,
                    c as u64 + 1
                )));
            }
            cells += 1;
            if cells > MAX_CELLS {
                return Err(TrackError::Workbook(format!(
                    "more than {MAX_CELLS} cells with values: too big for a track workbook"
                )));
            }
            let (r, c) = (r as usize, c as usize);
            if rows.len() <= r {
                if r - rows.len() > MAX_CELLS {
                    return Err(TrackError::Workbook(format!(
                        "sheet `{name}`: row {} is far below the rows before it",
                        r + 1
                    )));
                }
                rows.resize(r + 1, Vec::new());
            }
            let row = &mut rows[r];
            if row.len() <= c {
                row.resize(c + 1, Cell::Empty);
            }
            row[c] = value;
        }
        out.push(Sheet { name, rows });
    }
    Ok(out)
}

/// A sheet by name, case and spacing aside.
fn sheet<'a>(sheets: &'a [Sheet], name: &str) -> Option<&'a Sheet> {
    sheets
        .iter()
        .find(|s| base_name(&s.name) == base_name(name))
}

/// What OpenLAP's `Info` sheet says: names in column A, values in column B.
fn info(sheets: &[Sheet]) -> Info {
    let mut info = Info::default();
    let Some(s) = sheet(sheets, "Info") else {
        return info;
    };
    for r in &s.rows {
        let (Some(k), Some(v)) = (r.first(), r.get(1)) else {
            continue;
        };
        let (k, v) = (base_name(&k.text()), v.text());
        let lv = v.to_ascii_lowercase();
        match k.as_str() {
            "name" if !v.is_empty() => info.name = Some(v),
            "configuration" => info.closed = lv != "open",
            "direction" => info.backward = lv == "backward",
            "mirror" => info.mirror = lv == "on",
            _ => {}
        }
    }
    info
}

/// Read a workbook: OpenLAP's OpenTRACK workbook when it has a `Shape` sheet, else the
/// first sheet with content as text in any of the text formats.
pub fn read(name: &str, bytes: &[u8]) -> Result<RawTrack, TrackError> {
    let sheets = sheets(bytes)?;
    let names: Vec<&str> = sheets.iter().map(|s| s.name.as_str()).collect();
    if let Some(shape) = sheet(&sheets, "Shape") {
        return openlap_workbook(name, &sheets, shape);
    }
    let Some(first) = sheets.iter().find(|s| s.has_content()) else {
        return Err(TrackError::Workbook(format!(
            "no sheet has any value (sheets: {})",
            names.join(", ")
        )));
    };
    let mut raw = super::recognise::raw_from_text(name, &first.csv()).map_err(|e| {
        TrackError::Workbook(format!(
            "sheet `{}` (rows are the sheet's rows): {e}",
            first.name
        ))
    })?;
    raw.notes.insert(
        0,
        format!(
            "read from sheet `{}` of the workbook (sheets: {})",
            first.name,
            names.join(", ")
        ),
    );
    Ok(raw)
}

/// OpenLAP's workbook: `Shape`, with `Info` and `Elevation` when there.
fn openlap_workbook(name: &str, sheets: &[Sheet], shape: &Sheet) -> Result<RawTrack, TrackError> {
    let src = Source {
        sheet: Some(&shape.name),
    };
    let table = shape
        .table()
        .ok_or_else(|| TrackError::Workbook(format!("sheet `{}` is empty", shape.name)))?;
    let rows = openlap::shape_rows(&table, &src)?;
    let info = info(sheets);
    let mut notes = vec![format!(
        "OpenLAP's track workbook{}: sheet `{}` read for the segments",
        info.name
            .as_ref()
            .map_or(String::new(), |n| format!(" `{n}`")),
        shape.name
    )];
    let mut elevation = Vec::new();
    match sheet(sheets, "Elevation").and_then(Sheet::table) {
        None => notes.push("no `Elevation` sheet: the track is flat (0 m)".into()),
        Some(t) => {
            for (row, cells) in &t.rows {
                let get = |i: usize| -> Result<f64, TrackError> {
                    let c = cells.get(i).map_or("", String::as_str);
                    let col = t.header.get(i).map_or("", String::as_str);
                    super::text::number(c, *row, col, false)
                        .map_err(|e| TrackError::Workbook(format!("sheet `Elevation`, {e}")))
                };
                if cells.iter().take(2).all(String::is_empty) {
                    continue;
                }
                elevation.push((*row, get(0)?, get(1)?));
            }
            notes.push(format!(
                "sheet `Elevation`: {} points (m), joined linearly",
                elevation.len()
            ));
        }
    }
    let ignored: Vec<&str> = ["Banking", "Grip Factors", "Sectors"]
        .into_iter()
        .filter(|n| sheet(sheets, n).is_some())
        .collect();
    if !ignored.is_empty() {
        notes.push(format!(
            "{} {} not used: the studio's model has no banking, grip factor or sectors",
            if ignored.len() == 1 {
                "sheet"
            } else {
                "sheets"
            },
            ignored
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut raw = openlap::build(name, &rows, &elevation, &info, &src, notes)?;
    if !elevation.is_empty() {
        raw.columns.push(super::TrackColumn {
            column: "Elevation: Point, Elevation".into(),
            used_for: "elevation points".into(),
            unit: "m".into(),
        });
    }
    Ok(raw)
}
