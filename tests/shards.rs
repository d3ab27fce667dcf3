//! A study split into shards (`mileage study NAME --shard K/N --out FILE`) and merged
//! (`mileage study merge PARTS…`): the merged table is the unsharded run's, bit for bit,
//! in whatever order the parts are given; a missing shard, a shard given twice, parts of
//! different runs (another design, another seed) and a file cut short are refused in
//! words. A tiny GA (tests/cli.rs's), so it takes seconds.
#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// tests/cli.rs's tiny GA, from two seeds per point over three section counts.
const STUDY: [&str; 12] = [
    "study",
    "sections",
    "--seeds",
    "2",
    "--range",
    "3,5",
    "--generations",
    "3",
    "--population",
    "12",
    "--threads",
    "1",
];

fn mileage(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mileage"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mileage-shards-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("a temporary folder");
    d
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// Run the study (with `extra` arguments) as shard `k` of `n`, its file at `out`.
fn shard(k: usize, n: usize, out: &Path, extra: &[&str]) -> Output {
    let spec = format!("{k}/{n}");
    let mut args = STUDY.to_vec();
    args.extend_from_slice(extra);
    args.extend(["--shard", &spec, "--out", s(out)]);
    let o = mileage(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// What a refused merge of `parts` says: it fails, in words with no code notation.
fn refused(parts: &[&Path]) -> String {
    let mut args = vec!["study", "merge"];
    args.extend(parts.iter().map(|p| s(p)));
    let o = mileage(&args);
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success(), "merged: {e}");
    for mark in ["`", "Error {", "Some(", "None", "::"] {
        assert!(!e.contains(mark), "code notation {mark:?} in: {e}");
    }
    e
}

/// The table lines of the command's output: everything after its one-line summary
/// (which holds the time taken).
fn table_lines(o: &Output) -> String {
    let out = String::from_utf8_lossy(&o.stdout);
    out.lines().skip(1).collect::<Vec<_>>().join("\n")
}

#[test]
fn three_shards_merged_in_any_order_are_the_unsharded_run_bit_for_bit() {
    let d = dir("whole");
    let whole_csv = d.join("whole.csv");
    let mut args = STUDY.to_vec();
    args.extend(["--csv", s(&whole_csv)]);
    let whole = mileage(&args);
    assert!(
        whole.status.success(),
        "{}",
        String::from_utf8_lossy(&whole.stderr)
    );

    let parts: Vec<PathBuf> = (0..3).map(|k| d.join(format!("part-{k}.json"))).collect();
    for (k, p) in parts.iter().enumerate() {
        let o = shard(k, 3, p, &[]);
        let said = String::from_utf8_lossy(&o.stdout);
        assert!(
            said.contains(&format!("shard {k} of 3: 1 of 3 points × 2 seeds")),
            "{said}"
        );
    }
    let merged_csv = d.join("merged.csv");
    let merged = mileage(&[
        "study",
        "merge",
        s(&parts[2]),
        s(&parts[0]),
        s(&parts[1]),
        "--csv",
        s(&merged_csv),
    ]);
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let (a, b) = (
        std::fs::read_to_string(&whole_csv).unwrap(),
        std::fs::read_to_string(&merged_csv).unwrap(),
    );
    assert_eq!(a, b, "the merged table differs from the unsharded run's");
    assert_eq!(a.lines().count(), 4, "{a}");
    // The printed table and its findings too.
    assert_eq!(table_lines(&whole), table_lines(&merged));
    assert!(String::from_utf8_lossy(&merged.stdout).contains("merged from 3 shard files"));
    // And its JSON.
    let mut args = STUDY.to_vec();
    args.push("--json");
    let whole_json = mileage(&args);
    let merged_json = mileage(&[
        "study",
        "merge",
        s(&parts[1]),
        s(&parts[2]),
        s(&parts[0]),
        "--json",
    ]);
    assert!(merged_json.status.success());
    assert_eq!(whole_json.stdout, merged_json.stdout);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_missing_or_doubled_shard_and_parts_of_other_runs_are_refused_in_words() {
    let d = dir("refused");
    let p0 = d.join("p0.json");
    let p1 = d.join("p1.json");
    shard(0, 2, &p0, &[]);
    shard(1, 2, &p1, &[]);

    let e = refused(&[&p0]);
    assert!(e.contains("shard 1 of 2 is missing, point 1"), "{e}");
    let e = refused(&[&p1]);
    assert!(e.contains("shard 0 of 2 is missing, points 0 and 2"), "{e}");

    let e = refused(&[&p0, &p1, &p0]);
    assert!(e.contains("is given twice"), "{e}");
    let copy = d.join("copy.json");
    std::fs::copy(&p0, &copy).unwrap();
    let e = refused(&[&p0, &copy, &p1]);
    assert!(
        e.contains("p0.json and copy.json are both shard 0 of 2"),
        "{e}"
    );

    let seed7 = d.join("seed7.json");
    shard(1, 2, &seed7, &["--seed", "7"]);
    let e = refused(&[&p0, &seed7]);
    assert!(
        e.contains("seed7.json is not a shard of the same run as p0.json"),
        "{e}"
    );
    assert!(
        e.contains("seed is 7 in seed7.json and 1 in p0.json"),
        "{e}"
    );

    let other = d.join("other.json");
    shard(
        1,
        2,
        &other,
        &["--design", "assets/designs/hydrogen_prototype.json"],
    );
    let e = refused(&[&p0, &other]);
    assert!(e.contains("its design differs from p0.json's"), "{e}");

    let three = d.join("three.json");
    shard(1, 3, &three, &[]);
    let e = refused(&[&p0, &three]);
    assert!(e.contains("split into the same number of shards"), "{e}");

    let text = std::fs::read_to_string(&p1).unwrap();
    let cut = d.join("cut.json");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let e = refused(&[&p0, &cut]);
    assert!(
        e.contains("cut.json is not a study shard: it is not JSON"),
        "{e}"
    );

    let o = mileage(&["study", "sections", "--shard", "2/2", "--out", s(&cut)]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("There is no shard 2 of 2"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
