//! The catalogues shipped in `assets/` (motors, fuel cells), one lookup for all: a
//! catalogue's entries from its embedded JSON ([`parse`]), and an entry by id ([`find`]),
//! or the entry type's own error listing the ids there are ([`CatalogueEntry::unknown`]).

use crate::error::DesignError;
use serde::de::DeserializeOwned;

/// An entry of a shipped catalogue.
pub trait CatalogueEntry {
    /// The id a design names the entry by.
    fn id(&self) -> &str;

    /// The error for an id the catalogue does not have, given the ids it has
    /// (comma-separated, in catalogue order).
    fn unknown(id: &str, known: String) -> DesignError;
}

/// A catalogue's entries from its embedded JSON text. `file` names it in the panic an
/// invalid file would cause (the shipped files are checked by tests).
pub fn parse<T: DeserializeOwned>(json: &str, file: &str) -> Vec<T> {
    serde_json::from_str(json)
        .unwrap_or_else(|e| panic!("{file} is valid (checked by tests): {e:?}"))
}

/// The entry of `entries` with id `id`, or [`CatalogueEntry::unknown`] listing the ids
/// there are.
pub fn find<'a, T: CatalogueEntry>(entries: &'a [T], id: &str) -> Result<&'a T, DesignError> {
    entries.iter().find(|e| e.id() == id).ok_or_else(|| {
        T::unknown(
            id,
            entries
                .iter()
                .map(CatalogueEntry::id)
                .collect::<Vec<_>>()
                .join(", "),
        )
    })
}

#[cfg(test)]
mod tests {
    use crate::{fuel_cell, motor};

    #[test]
    fn finds_by_id_and_names_every_id_when_not_found() {
        let motors = motor::catalogue();
        assert_eq!(motor::find(&motors[1].id).unwrap(), motors[1]);
        let ids: Vec<&str> = motors.iter().map(|m| m.id.as_str()).collect();
        assert_eq!(
            motor::find("warp-drive").unwrap_err().to_string(),
            format!(
                "no motor “warp-drive” in the catalogue; it has: {}",
                ids.join(", ")
            )
        );
        let cells = fuel_cell::catalogue();
        assert_eq!(fuel_cell::find(&cells[0].id).unwrap(), cells[0]);
        let ids: Vec<&str> = cells.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(
            fuel_cell::find("").unwrap_err().to_string(),
            format!(
                "no fuel cell “” in the catalogue; it has: {}",
                ids.join(", ")
            )
        );
    }
}
