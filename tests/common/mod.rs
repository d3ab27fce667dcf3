//! Helpers shared by the integration tests.
#![allow(dead_code)]

use mileage_studio::design::Design;
use mileage_studio::optimize::GaSettings;
use mileage_studio::track::{Track, TrackOptions};
use std::path::PathBuf;

/// A shipped design and its built-in track.
pub fn shipped(id: &str) -> (Design, Track) {
    let d = mileage_studio::designs::builtin_design(id).unwrap();
    let t = Track::builtin(&d.track).unwrap();
    (d, t)
}

/// A small search: enough to plan an attempt, small enough for CI.
pub fn small_ga() -> GaSettings {
    GaSettings {
        population: 24,
        generations: 12,
        polish_evaluations: 200,
        ..GaSettings::default()
    }
}

/// A file of the repository's `tracks/` folder, read as a user's import would.
pub fn repo_track(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tracks")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("reading {}: {e}", p.display()))
}

/// The organisers' Silesia Ring file as a track.
pub fn silesia() -> Track {
    Track::from_text(
        "silesia_ring_2025",
        &repo_track("silesia_ring_2025.csv"),
        &TrackOptions::default(),
    )
    .expect("Silesia imports")
}

/// A file of `tests/data/`.
pub fn test_data(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("reading {}: {e}", p.display()))
}

/// The default design.
pub fn design() -> Design {
    Design::default_design()
}

/// A native-CSV track: `length_m` long, flat unless `elevation(x)` says otherwise, no
/// curvature, sampled every metre. No coordinates, so no plan closure check applies.
pub fn native_track(
    length_m: usize,
    elevation: impl Fn(f64) -> f64,
    kappa: impl Fn(f64) -> f64,
) -> Track {
    let mut s = String::from("distance_m,elevation_m,curvature_per_m\n");
    for i in 0..=length_m {
        let x = i as f64;
        s.push_str(&format!("{x},{},{}\n", elevation(x), kappa(x)));
    }
    Track::from_text("test", &s, &TrackOptions::default()).expect("test track")
}

/// A flat oval generated in the test: two straights and two semicircles of radius
/// `radius_m`, `length_m` in all, turning left.
pub fn flat_oval(length_m: usize, radius_m: f64) -> Track {
    let arc = std::f64::consts::PI * radius_m;
    let straight = (length_m as f64 - 2.0 * arc) / 2.0;
    native_track(
        length_m,
        |_| 0.0,
        move |x| {
            let in_first = x >= straight && x < straight + arc;
            let in_second = x >= 2.0 * straight + arc && x < 2.0 * straight + 2.0 * arc;
            if in_first || in_second {
                1.0 / radius_m
            } else {
                0.0
            }
        },
    )
}

/// A hilly loop generated in the test: `length_m` long, one climb and descent of
/// `height_m` (a cosine bump over the middle half of the lap), gentle curves.
pub fn hilly_loop(length_m: usize, height_m: f64) -> Track {
    let l = length_m as f64;
    native_track(
        length_m,
        move |x| {
            let u = (x - 0.25 * l) / (0.5 * l);
            if (0.0..=1.0).contains(&u) {
                0.5 * height_m * (1.0 - (2.0 * std::f64::consts::PI * u).cos())
            } else {
                0.0
            }
        },
        move |x| 0.02 * (2.0 * std::f64::consts::PI * 3.0 * x / l).sin(),
    )
}
