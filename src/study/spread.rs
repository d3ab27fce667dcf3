//! The search's spread in the findings. Each point is searched from several random seeds
//! and the table keeps, beside a figure, its least and most over the seeds (`…_min`,
//! `…_max`); a finding that compares two points says whether their difference exceeds
//! that spread, or that it is [`WITHIN_SPREAD`]. Written once here for every study, with
//! the test of two curves that lie on top of each other ([`coincide`]).

use super::Rows;

/// The words of a finding whose difference is no larger than the seeds' spread.
pub const WITHIN_SPREAD: &str = "within the search's spread";

/// Two curves within this much of each other (%) at every x they share are named as
/// identical: the chart cannot tell them apart.
pub const COINCIDE_PCT: f64 = 0.1;

/// The column of the least of `column` over a point's seeds.
pub(crate) fn min_column(column: &str) -> String {
    format!("{column}_min")
}

/// The column of the most of `column` over a point's seeds.
pub(crate) fn max_column(column: &str) -> String {
    format!("{column}_max")
}

/// A figure to four significant figures (313.1 km/m³, 0.6402 g), fine enough to
/// show a spread of a few tenths of a per cent.
pub(crate) fn fig(v: f64) -> String {
    fig_as(v, v)
}

/// `v` with as many decimals as [`fig`] gives `like` (a difference of two figures, in
/// their precision).
pub(crate) fn fig_as(v: f64, like: f64) -> String {
    let a = like.abs();
    let decimals = if a >= 1000.0 {
        0
    } else if a >= 100.0 {
        1
    } else if a >= 10.0 {
        2
    } else if a >= 1.0 {
        3
    } else {
        4
    };
    format!("{v:.decimals$}")
}

/// How the difference of two points' figures compares with the search's spread.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Versus {
    /// Not known: one seed per point, or a table without the seeds' ranges.
    Unknown,
    /// The difference is larger than the spread over either point's seeds (given).
    Apart(f64),
    /// The difference is no larger than the wider of the two points' spreads (given):
    /// other seeds could put them the other way round.
    Within(f64),
}

impl Rows<'_> {
    /// The least and most of row `r`'s `column` over its seeds, when the table has them.
    pub fn range(&self, r: usize, column: &str) -> Option<(f64, f64)> {
        let lo = self.at(r, self.col(&min_column(column)))?;
        let hi = self.at(r, self.col(&max_column(column)))?;
        Some((lo, hi))
    }

    /// Whether the table says how far its seeds spread in `column`: it has their ranges
    /// and was searched from more than one seed.
    pub fn spread_known(&self, column: &str) -> bool {
        self.seeds != 1 && self.col(&min_column(column)).is_some()
    }

    /// Row `r`'s spread in `column` over its seeds (most − least), when known.
    pub fn spread(&self, r: usize, column: &str) -> Option<f64> {
        if !self.spread_known(column) {
            return None;
        }
        self.range(r, column).map(|(lo, hi)| hi - lo)
    }

    /// How rows `a` and `b` differ in `column` against the wider of their seeds' spreads.
    pub fn versus(&self, a: usize, b: usize, column: &str) -> Versus {
        let c = self.col(column);
        let (Some(x), Some(y)) = (self.at(a, c), self.at(b, c)) else {
            return Versus::Unknown;
        };
        let (Some(sa), Some(sb)) = (self.spread(a, column), self.spread(b, column)) else {
            return Versus::Unknown;
        };
        let s = sa.max(sb);
        if (x - y).abs() <= s + 1e-12 * x.abs().max(y.abs()) {
            Versus::Within(s)
        } else {
            Versus::Apart(s)
        }
    }

    /// ` (seeds 312.8–313.1)` for row `r`'s `column` when its seeds' spread is known and
    /// they differ; empty otherwise.
    pub fn seeds_note(&self, r: usize, column: &str) -> String {
        match (self.spread(r, column), self.range(r, column)) {
            (Some(s), Some((lo, hi))) if s > 0.0 => format!(" (seeds {}–{})", fig(lo), fig(hi)),
            _ => String::new(),
        }
    }

    /// How the next point `b` stands against the better point `a` in `column` (unit
    /// `unit`), as the end of a sentence naming `a`: `, but 11:1's 312.2 is within the
    /// search's spread` or `; 11:1's 312.2 is 0.9 km/m³ lower, more than the search's
    /// spread (0.3)`; empty when the spread is not known.
    pub fn against(&self, a: usize, b: usize, column: &str, unit: &str, b_name: &str) -> String {
        let c = self.col(column);
        let (Some(x), Some(y)) = (self.at(a, c), self.at(b, c)) else {
            return String::new();
        };
        match self.versus(a, b, column) {
            Versus::Unknown => String::new(),
            Versus::Within(_) => {
                format!(", but {} {} is {WITHIN_SPREAD}", possessive(b_name), fig(y))
            }
            Versus::Apart(s) => format!(
                "; {} {} is {} {unit} {}, more than the search's spread ({})",
                possessive(b_name),
                fig(y),
                fig_as((x - y).abs(), x),
                if y < x { "lower" } else { "higher" },
                if fig_as(s, x).trim_start_matches(['0', '.']).is_empty() {
                    "the seeds of both agree".to_string()
                } else {
                    fig_as(s, x)
                }
            ),
        }
    }

    /// After a difference stated in words: ` (more than the search's spread)` or `, within
    /// the search's spread`, by [`Rows::versus`]; empty when the spread is not known.
    pub fn spread_clause(&self, a: usize, b: usize, column: &str) -> String {
        match self.versus(a, b, column) {
            Versus::Unknown => String::new(),
            Versus::Within(_) => format!(", {WITHIN_SPREAD}"),
            Versus::Apart(_) => " (more than the search's spread)".to_string(),
        }
    }
}

/// A name's possessive (`11:1's`, `5 sections'`).
fn possessive(name: &str) -> String {
    if name.ends_with('s') {
        format!("{name}'")
    } else {
        format!("{name}'s")
    }
}

/// Whether two curves (x, y) lie on top of each other: at how many of the x they share
/// they differ by at most [`COINCIDE_PCT`] of the larger value, and how many they share —
/// when that is at least two and three quarters of them (one point where a search ended
/// elsewhere does not part two curves the eye cannot tell apart).
pub fn coincide(a: &[(f64, f64)], b: &[(f64, f64)]) -> Option<(usize, usize)> {
    let (mut shared, mut close) = (0, 0);
    for &(x, y) in a {
        if let Some(&(_, z)) = b.iter().find(|p| (p.0 - x).abs() < 1e-9) {
            shared += 1;
            if (y - z).abs() <= COINCIDE_PCT / 100.0 * y.abs().max(z.abs()) {
                close += 1;
            }
        }
    }
    (close >= 2 && 4 * close >= 3 * shared).then_some((close, shared))
}

/// In words, how a curve coincides with `other` ([`coincide`]): `identical within 0.1 %
/// to …` or `within 0.1 % of … at 13 of 14 points`.
pub fn coincide_words(close: usize, shared: usize, other: &str) -> String {
    if close == shared {
        format!("identical within {COINCIDE_PCT} % to {other}")
    } else {
        format!("within {COINCIDE_PCT} % of {other} at {close} of {shared} points")
    }
}
