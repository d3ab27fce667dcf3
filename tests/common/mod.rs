//! Helpers shared by the integration tests.
#![allow(dead_code)]

use mileage_studio::design::Design;
use mileage_studio::track::{Track, TrackOptions};
use std::path::PathBuf;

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
