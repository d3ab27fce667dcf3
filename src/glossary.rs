//! A short glossary of the words the studio's page uses, in plain words, each the short
//! form of an entry of `docs/model.md`'s glossary (its heading given, so a test keeps the
//! two together). The page shows it in a section of its own, reached from the `?` marks
//! next to the terms.

use serde::Serialize;

/// One glossary entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Term {
    /// The anchor the page links to (`km-per-m3`).
    pub id: &'static str,
    /// The term as the page writes it.
    pub term: &'static str,
    /// What it means, in a sentence or two.
    pub text: &'static str,
    /// The heading of the entry in `docs/model.md`'s glossary it shortens.
    pub model_heading: &'static str,
}

/// The glossary, in the order the page lists it.
pub const GLOSSARY: &[Term] = &[
    Term {
        id: "km-per-m3",
        term: "km/m³",
        text: "The competition's score: kilometres driven per cubic metre of hydrogen (at the reference temperature and pressure). Higher is better.",
        model_heading: "km per cubic metre",
    },
    Term {
        id: "feasible",
        term: "feasible",
        text: "A lap that breaks no rule: inside the lap-time and speed limits, within grip and the motor's limits, no stall, every stop made. Only a feasible lap has a score.",
        model_heading: "feasible",
    },
    Term {
        id: "dp-bound",
        term: "DP bound",
        text: "An estimate of the least energy any way of driving this car here could use, found by dynamic programming on a grid. A strategy between grid points can do slightly better (0.4 % seen); the gap says roughly what is left.",
        model_heading: "DP bound",
    },
    Term {
        id: "proven-floor",
        term: "proven floor",
        text: "The least energy any valid lap could use, proven from the lap's own equations at the best efficiency of every part. It always holds but is loose; the DP estimate is the figure to judge a strategy by.",
        model_heading: "proven floor",
    },
    Term {
        id: "power-cycles",
        term: "power cycles",
        text: "How many times the fuel cell is started in a lap (off to on, the first start counted). Fewer cycles mean less wear.",
        model_heading: "power cycle",
    },
    Term {
        id: "adaptive-sections",
        term: "Adaptive Sections",
        text: "The strategy: a few motoring sections, each with a start, a length and a motor current, and the car coasting in between. You drag them on the map; the optimiser searches them.",
        model_heading: "Adaptive Sections",
    },
    Term {
        id: "fuel-cell-active",
        term: "fuel cell active",
        text: "The configuration with no energy store: the fuel cell feeds the motor through a DC-DC converter, following its demand.",
        model_heading: "fuel cell active",
    },
    Term {
        id: "parallel-hybrid",
        term: "parallel hybrid",
        text: "The configuration with a supercapacitor beside the fuel cell: the store takes up the difference between what the fuel cell gives and what the motor takes.",
        model_heading: "parallel active hybrid",
    },
    Term {
        id: "supercapacitor",
        term: "supercapacitor energy",
        text: "The energy in the hybrid's store, counted from its charge at the start of the lap: above zero it holds more than at the start, below zero less.",
        model_heading: "supercapacitor",
    },
    Term {
        id: "source",
        term: "source",
        text: "Where a design value comes from (a datasheet, the source paper's table, an estimate, or edited here). Hover the tag to read it.",
        model_heading: "provenance",
    },
    Term {
        id: "ga",
        term: "GA",
        text: "The genetic algorithm that searches the strategy: it breeds generations of strategies, keeps the better ones and mixes them, until the best stops improving. Only strategies that finish within the rules count.",
        model_heading: "GA",
    },
    Term {
        id: "lap-time-margin",
        term: "lap-time margin",
        text: "Seconds below the lap-time limit that the optimiser, the bound and the studies aim at, so a real driver has time in hand. The lap itself is still judged at the limit.",
        model_heading: "lap-time margin",
    },
    Term {
        id: "c-rr",
        term: "C_rr",
        text: "The rolling-resistance coefficient: the tyres' rolling drag as a share of the car's weight (0.002 is 2 N for every 1000 N). Fit it to your own coast-downs under Logged lap.",
        model_heading: "rolling-resistance coefficient",
    },
    Term {
        id: "cda",
        term: "C_D·A",
        text: "The drag area: the drag coefficient times the frontal area, in m². Air drag is half the air density times C_D·A times the speed squared; lower is better.",
        model_heading: "drag area",
    },
    Term {
        id: "coast-down",
        term: "coast-down",
        text: "A stretch where the car rolls with the motor off and slows by itself. How it slows at high and at low speed tells the rolling resistance from the air drag.",
        model_heading: "coast-down",
    },
    Term {
        id: "seed",
        term: "seed",
        text: "The source paper this studio's model starts from; a source marked seed Table 4.1 is a value from its Table 4.1. For the optimiser, its random seed: the same seed gives the same result.",
        model_heading: "seed",
    },
];

/// The entry with anchor `id`.
pub fn term(id: &str) -> Option<&'static Term> {
    GLOSSARY.iter().find(|t| t.id == id)
}
