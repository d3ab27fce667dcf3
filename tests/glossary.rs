#![cfg(not(target_arch = "wasm32"))]
//! The page's glossary: every entry short, in plain words, and the short form of an entry
//! of `docs/model.md`'s glossary.

use mileage_studio::glossary::{term, GLOSSARY};

#[test]
fn every_entry_is_short_plain_and_in_the_model_glossary() {
    let model = include_str!("../docs/model.md");
    let glossary = &model[model
        .find("\n## Glossary")
        .expect("docs/model.md has a glossary")..];
    for t in GLOSSARY {
        assert!(
            glossary.contains(&format!("\n### {}\n", t.model_heading)),
            "{}: no `### {}` in docs/model.md's glossary",
            t.id,
            t.model_heading
        );
        let words = t.text.split_whitespace().count();
        assert!((8..=45).contains(&words), "{}: {words} words", t.id);
        assert!(!t.text.contains('`') && !t.text.contains('§'), "{}", t.id);
        assert!(t
            .id
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'));
        assert_eq!(term(t.id), Some(t));
    }
    for id in [
        "km-per-m3",
        "feasible",
        "dp-bound",
        "power-cycles",
        "adaptive-sections",
    ] {
        assert!(term(id).is_some(), "{id}");
    }
}
