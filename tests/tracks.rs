#![cfg(not(target_arch = "wasm32"))]
//! Track import figures and round trips: the organisers' Silesia Ring file (read from
//! `tracks/` as a user's import), GPX, the segment table and the native CSV.

mod common;

use common::{repo_track, silesia};
use mileage_studio::track::{gpx, native, segments, Direction, Track, TrackOptions, DEFAULT_TRACK};

#[test]
fn silesia_imports_as_a_closed_clockwise_lap_of_1319_6_m() {
    let t = silesia();
    let s = t.summary();
    assert!((s.length_m - 1319.6).abs() <= 1.0, "length {}", s.length_m);
    assert!(s.closure_gap_m < 0.5, "closure {}", s.closure_gap_m);
    assert_eq!(s.direction, Direction::Clockwise);
    assert!(
        (s.heading_change_deg + 360.0).abs() < 2.0,
        "heading {}",
        s.heading_change_deg
    );
    // README: elevation 203.17–206.43 m; grade over 10 m within about ±1.7 %.
    assert!(
        (s.elevation_min_m - 203.17).abs() < 0.2 && (s.elevation_max_m - 206.43).abs() < 0.2,
        "{s:?}"
    );
    assert!(s.grade_min_pct > -1.7 && s.grade_max_pct < 1.7);
}

#[test]
fn silesia_tightest_corner_and_the_six_others() {
    let s = silesia().summary();
    let tight = s
        .corners
        .iter()
        .min_by(|a, b| a.min_radius_m.total_cmp(&b.min_radius_m))
        .unwrap();
    assert!(
        (17.0..=23.0).contains(&tight.min_radius_m),
        "tightest radius {}",
        tight.min_radius_m
    );
    assert!(
        (150.0..=230.0).contains(&tight.apex_m),
        "tightest at {}",
        tight.apex_m
    );
    // README: six other corners with minimum radii between about 20 m and 43 m.
    assert_eq!(s.corners.len(), 7, "{:#?}", s.corners);
    for c in s.corners.iter().filter(|c| c.apex_m != tight.apex_m) {
        assert!((19.0..=46.0).contains(&c.min_radius_m), "{c:?}");
    }
}

#[test]
fn gpx_round_trip_keeps_the_lap() {
    let a = silesia();
    let text = gpx::write(&a).unwrap();
    assert!(text.contains("<trkpt"));
    let b = Track::from_text("rt", &text, &TrackOptions::default()).unwrap();
    assert_eq!(b.format, "gpx");
    assert!(
        (a.length_m - b.length_m).abs() < 1.0,
        "{} vs {}",
        a.length_m,
        b.length_m
    );
    assert_eq!(a.corners.len(), b.corners.len());
    for (ca, cb) in a.corners.iter().zip(&b.corners) {
        assert!(
            (ca.min_radius_m - cb.min_radius_m).abs() < 1.0 && (ca.apex_m - cb.apex_m).abs() < 3.0,
            "{ca:?} vs {cb:?}"
        );
    }
    let za = a.summary();
    let zb = b.summary();
    assert!((za.elevation_max_m - zb.elevation_max_m).abs() < 0.05);
}

#[test]
fn segment_table_round_trip_is_exact_for_authored_laps() {
    let a = Track::builtin(DEFAULT_TRACK).unwrap();
    let text = segments::write(&a, 1e-6);
    let b = Track::from_text("rt", &text, &TrackOptions::default()).unwrap();
    assert!((a.length_m - b.length_m).abs() < 0.01);
    assert!((a.heading_change_rad() - b.heading_change_rad()).abs() < 1e-6);
    assert_eq!(a.corners.len(), b.corners.len());
    let (sa, sb) = (a.summary(), b.summary());
    assert!((sa.elevation_max_m - sb.elevation_max_m).abs() < 0.05);
    assert!((sa.grade_max_pct - sb.grade_max_pct).abs() < 0.1);
}

#[test]
fn measured_lap_as_segment_table_keeps_length_and_turn() {
    let a = silesia();
    let text = segments::write(&a, 1.0 / 1000.0);
    // Curvature measured from GPS-class coordinates does not integrate back to a perfectly
    // closed plan; the summary reports how far off it is.
    let opts = TrackOptions {
        closure_tolerance_m: 50.0,
        ..TrackOptions::default()
    };
    let b = Track::from_text("rt", &text, &opts).unwrap();
    assert!(
        b.closure_gap_m < 20.0,
        "integrated plan closes to {} m",
        b.closure_gap_m
    );
    assert!((a.length_m - b.length_m).abs() < 0.01);
    assert!((b.heading_change_rad().to_degrees() + 360.0).abs() < 3.0);
}

#[test]
fn native_csv_round_trip() {
    let a = silesia();
    let b = Track::from_text("rt", &native::write(&a), &TrackOptions::default()).unwrap();
    assert_eq!(b.format, "native");
    assert!((a.length_m - b.length_m).abs() < 1e-3);
    let k_err = a
        .curvature_per_m
        .iter()
        .zip(&b.curvature_per_m)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(k_err < 1e-3, "curvature differs by {k_err}");
}

#[test]
fn default_track_is_a_closed_2_2_km_urban_lap_with_a_bridge() {
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let s = t.summary();
    assert!((2150.0..=2250.0).contains(&s.length_m), "{}", s.length_m);
    assert!(s.closure_gap_m < 0.5);
    assert!(
        (s.heading_change_deg.abs() - 360.0).abs() < 0.01,
        "{}",
        s.heading_change_deg
    );
    // The bridge: a climb and descent of a few percent, several metres high.
    assert!(
        (3.0..=5.0).contains(&s.grade_max_pct) && (-5.0..=-3.0).contains(&s.grade_min_pct),
        "{s:?}"
    );
    assert!(s.elevation_max_m - s.elevation_min_m > 5.0);
    // Tight and open corners.
    let radii: Vec<f64> = s.corners.iter().map(|c| c.min_radius_m).collect();
    assert!(
        radii.iter().any(|&r| r <= 25.0) && radii.iter().any(|&r| r >= 45.0),
        "{radii:?}"
    );
    let text = mileage_studio::track::BUILTIN_TRACKS[0].1;
    assert!(text.to_lowercase().contains("synthetic") && text.contains("NOT survey data"));
}

#[test]
fn smoothing_windows_are_in_metres_not_samples() {
    // The same lap resampled at 0.5 m and at 2 m gives nearly the same grade profile.
    let text = repo_track("silesia_ring_2025.csv");
    let fine = Track::from_text(
        "a",
        &text,
        &TrackOptions {
            step_m: 0.5,
            ..Default::default()
        },
    )
    .unwrap();
    let coarse = Track::from_text(
        "b",
        &text,
        &TrackOptions {
            step_m: 2.0,
            ..Default::default()
        },
    )
    .unwrap();
    let (sf, sc) = (fine.summary(), coarse.summary());
    assert!(
        (sf.grade_max_pct - sc.grade_max_pct).abs() < 0.15,
        "{} vs {}",
        sf.grade_max_pct,
        sc.grade_max_pct
    );
    assert_eq!(sf.corners.len(), sc.corners.len());
}

#[test]
fn the_silesia_builtin_is_the_shipped_organisers_file() {
    let builtin = Track::builtin("silesia-ring-2025").expect("built in");
    let file = silesia();
    assert_eq!(builtin.length_m, file.length_m);
    assert_eq!(builtin.elevation_m, file.elevation_m);
    assert_eq!(builtin.curvature_per_m, file.curvature_per_m);
    assert!(
        (builtin.length_m - 1319.6).abs() < 0.1,
        "{}",
        builtin.length_m
    );
}
