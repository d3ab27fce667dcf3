#![cfg(not(target_arch = "wasm32"))]
//! Track files as teams have them, in layouts other tools write: the hand-made files of
//! `tests/data/tracks/` (made by `make_tracks.py` there: one 765.66 m lap, a 300 m by
//! 100 m rectangle with R 20 m corners and a 3 m hill) in a header-named table with units,
//! the same without units, OpenLAP's segment table, GPX without elevation, GPX 1.0 with
//! `<speed>` and `<course>`, a route, and OpenLAP's `.xlsx` workbook; and the clear errors
//! of their bad inputs.

use mileage_studio::error::TrackError;
use mileage_studio::track::{Direction, Track, TrackOptions, TrackSource, TrackSummary};
use std::path::PathBuf;

/// The lap's length, m: 2·(260 + 60) + 2π·20.
const LAP_M: f64 = 765.664;

fn data(file: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/tracks")
        .join(file);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn data_bytes(file: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/tracks")
        .join(file);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn import(name: &str, text: &str) -> Result<Track, TrackError> {
    Track::from_text(name, text, &TrackOptions::default())
}

/// The lap's figures every reading must give: length, closed, counter-clockwise, four
/// corners of about R 20 m.
fn assert_the_lap(s: &TrackSummary, length_tol_m: f64) {
    assert!(
        (s.length_m - LAP_M).abs() < length_tol_m,
        "length {}",
        s.length_m
    );
    assert!(s.closure_gap_m < 1.0, "closure {}", s.closure_gap_m);
    assert_eq!(s.direction, Direction::CounterClockwise);
    assert!(
        (s.heading_change_deg - 360.0).abs() < 3.0,
        "heading {}",
        s.heading_change_deg
    );
    assert_eq!(s.corners.len(), 4, "{:#?}", s.corners);
    for c in &s.corners {
        assert!((15.0..=25.0).contains(&c.min_radius_m), "{c:?}");
    }
}

fn used_for<'a>(s: &'a TrackSummary, column: &str) -> (&'a str, &'a str) {
    let c = s
        .columns
        .iter()
        .find(|c| c.column == column)
        .unwrap_or_else(|| panic!("no column `{column}` in {:#?}", s.columns));
    (c.used_for.as_str(), c.unit.as_str())
}

#[test]
fn a_tab_separated_table_with_units_in_the_header_imports() {
    let t = import("lap_tab_km", &data("lap_tab_km.tsv")).expect("imports");
    let s = t.summary();
    assert_the_lap(&s, 0.5);
    assert!(
        (s.elevation_min_m - 12.0).abs() < 0.05 && (s.elevation_max_m - 15.0).abs() < 0.1,
        "{s:?}"
    );
    assert_eq!(used_for(&s, "Id"), ("not used", ""));
    assert_eq!(used_for(&s, "latitude"), ("latitude", "deg"));
    assert_eq!(used_for(&s, "longitude"), ("longitude", "deg"));
    assert_eq!(used_for(&s, "altitude (m)"), ("elevation", "m"));
    assert_eq!(
        used_for(&s, "distance (km)"),
        ("distance along the lap", "km")
    );
    assert!(
        s.notes.iter().any(|n| n.contains("tab-separated")),
        "{:?}",
        s.notes
    );
    let [lon, lat] = t.origin_lon_lat.expect("placed on the map");
    assert!((lat - 25.49).abs() < 1e-6 && (lon - 51.45).abs() < 1e-6);
}

#[test]
fn without_units_the_distance_is_read_as_km_from_the_path_and_said() {
    let with = import("lap_tab_km", &data("lap_tab_km.tsv"))
        .unwrap()
        .summary();
    let text = data("lap_no_units.csv");
    assert!(
        text.starts_with('\u{feff}') && text.contains("\r\n"),
        "BOM and CRLF kept"
    );
    let s = import("lap_no_units", &text).expect("imports").summary();
    assert_the_lap(&s, 0.5);
    assert!((s.length_m - with.length_m).abs() < 1e-6);
    let (what, unit) = used_for(&s, "distance");
    assert_eq!(what, "distance along the lap");
    assert!(unit.starts_with("km (assumed"), "{unit}");
    let (_, unit) = used_for(&s, "altitude");
    assert!(unit.starts_with("m (assumed"), "{unit}");
    let note = s
        .notes
        .iter()
        .find(|n| n.starts_with("`distance`"))
        .expect("a note on the distance");
    assert!(
        note.contains("km") && note.contains("0.765664") && note.contains("765.7 m"),
        "{note}"
    );
}

#[test]
fn a_unit_the_positions_cannot_decide_is_refused_naming_the_column_and_the_units() {
    // Distance scaled by 3: no unit makes 2.297 agree with a 766 m path.
    let text: String = data("lap_no_units.csv")
        .lines()
        .enumerate()
        .map(|(i, l)| {
            let mut c: Vec<String> = l.split(',').map(String::from).collect();
            if i > 0 {
                c[4] = format!("{:.6}", 3.0 * c[4].trim().parse::<f64>().unwrap());
            }
            c.join(",") + "\n"
        })
        .collect();
    let e = import("bad", &text).unwrap_err();
    assert!(
        matches!(&e, TrackError::Column { column, .. } if column == "distance"),
        "{e:?}"
    );
    let m = e.to_string();
    assert!(
        m.contains("in km 2297 m") && m.contains("in m 2 m") && m.contains("`distance (km)`"),
        "{m}"
    );
    // A distance in a unit the header gives that disagrees with the path is refused too.
    let e = import("bad", &text.replacen("distance", "distance (km)", 1)).unwrap_err();
    assert!(
        e.to_string()
            .contains("2297.0 m but the positions give a path of 765"),
        "{e}"
    );
}

#[test]
fn a_bad_cell_names_its_line_and_column() {
    let mut lines: Vec<String> = data("lap_tab_km.tsv").lines().map(String::from).collect();
    lines[300] = lines[300].replacen("\t25.49", "\t25,49x", 1);
    let e = import("bad", &lines.join("\n")).unwrap_err();
    match &e {
        TrackError::BadNumber { row, column, text } => {
            assert_eq!(
                (*row, column.as_str(), text.as_str()),
                (301, "latitude", "25,49x024807"),
                "{e}"
            );
        }
        other => panic!("{other:?}"),
    }
    let mut lines: Vec<String> = data("lap_tab_km.tsv").lines().map(String::from).collect();
    lines[10] = "11\t25.49\t51.45".into();
    let e = import("bad", &lines.join("\n")).unwrap_err();
    assert!(
        e.to_string().contains("row 11") && e.to_string().contains("3 values but the header has 5"),
        "{e}"
    );
    let e = import("bad", "Id,latitude,altitude\n1,25.49,3\n").unwrap_err();
    assert!(
        e.to_string().contains("latitude column but no longitude"),
        "{e}"
    );
    let e = import("bad", "foo,bar\n1,2\n").unwrap_err();
    assert!(matches!(e, TrackError::UnknownFormat { .. }), "{e:?}");
}

#[test]
fn openlap_s_segment_table_imports_with_its_own_column_names() {
    let t = import("lap_openlap_shape", &data("lap_openlap_shape.csv")).expect("imports");
    let s = t.summary();
    assert_the_lap(&s, 0.01);
    assert_eq!(s.elevation_min_m, s.elevation_max_m);
    assert!(s.notes.iter().any(|n| n.contains("flat")), "{:?}", s.notes);
}

#[test]
fn a_gpx_with_no_elevation_is_a_flat_track_and_says_so() {
    let s = import("lap_no_ele", &data("lap_no_ele.gpx"))
        .expect("imports")
        .summary();
    // Points every 5 m: chords cut the corners by a little.
    assert_the_lap(&s, 1.0);
    assert_eq!((s.elevation_min_m, s.elevation_max_m), (0.0, 0.0));
    assert!(
        s.notes
            .iter()
            .any(|n| n.contains("no `<ele>`") && n.contains("flat")),
        "{:?}",
        s.notes
    );
    assert_eq!(used_for(&s, "<ele>").0, "absent: flat");
}

#[test]
fn a_gpx_1_0_with_speed_course_and_repeated_whole_second_times_imports() {
    let text = data("lap_gpx10_speed.gpx");
    assert!(text.contains("<speed>") && text.contains("<course>"));
    let s = import("lap_gpx10_speed", &text).expect("imports").summary();
    assert_the_lap(&s, 1.0);
    assert!((s.elevation_max_m - 15.0).abs() < 0.2, "{s:?}");
}

#[test]
fn a_gpx_route_imports_like_a_track() {
    let s = import("lap_route", &data("lap_route.gpx"))
        .expect("imports")
        .summary();
    assert_the_lap(&s, 1.0);
    assert_eq!(used_for(&s, "<rtept> lat, lon").0, "position");
}

#[test]
fn gpx_bad_points_name_their_line() {
    let text = data("lap_no_ele.gpx");
    let bad = text.replacen(
        r#"lat="25.49000000" lon="51.45004981""#,
        r#"lat="25.49x" lon="51.45""#,
        1,
    );
    assert_ne!(bad, text);
    let e = import("bad", &bad).unwrap_err();
    assert!(
        matches!(&e, TrackError::BadNumber { row: 5, column, .. } if column == "lat"),
        "{e:?}"
    );
    let e = import("bad", &text.replacen(r#" lon="51.45000000""#, "", 1)).unwrap_err();
    assert!(
        e.to_string().contains("line 4") && e.to_string().contains("no `lon`"),
        "{e}"
    );
}

#[test]
fn openlap_s_xlsx_workbook_is_read_directly_and_kept_whole_in_its_source() {
    let bytes = data_bytes("lap_openlap.xlsx");
    let t = Track::from_bytes("lap_openlap", &bytes, &TrackOptions::default()).expect("imports");
    let s = t.summary();
    assert_the_lap(&s, 0.01);
    // The `Elevation` sheet's hill (12 → 15 → 12 m over the back straight), smoothed.
    assert!(
        (s.elevation_min_m - 12.0).abs() < 0.05 && (s.elevation_max_m - 15.0).abs() < 0.3,
        "{s:?}"
    );
    assert!(
        s.notes
            .iter()
            .any(|n| n.contains("Hand-made test lap") && n.contains("`Shape`")),
        "{:?}",
        s.notes
    );
    assert!(
        s.notes
            .iter()
            .any(|n| n.contains("`Banking`") && n.contains("not used")),
        "{:?}",
        s.notes
    );
    // Kept as a data URL of the bytes (saved by the page, carried by a link): the same track.
    let src = TrackSource::from_bytes("lap_openlap", &bytes);
    assert!(
        src.text.starts_with("data:application/vnd.openxmlformats"),
        "{}",
        &src.text[..40]
    );
    assert_eq!(src.load().expect("loads"), t);
}

#[test]
fn a_broken_workbook_and_a_bad_shape_row_are_named() {
    let mut bytes = data_bytes("lap_openlap.xlsx");
    bytes.truncate(bytes.len() / 2);
    let e = Track::from_bytes("bad", &bytes, &TrackOptions::default()).unwrap_err();
    assert!(matches!(e, TrackError::Workbook(_)), "{e:?}");
    assert!(
        e.to_string()
            .contains("cannot be read as an Excel workbook"),
        "{e}"
    );
    // Text files come through the same door.
    let t = Track::from_bytes(
        "lap",
        data("lap_tab_km.tsv").as_bytes(),
        &TrackOptions::default(),
    )
    .unwrap();
    assert_the_lap(&t.summary(), 0.5);
}
