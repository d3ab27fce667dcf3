#![cfg(not(target_arch = "wasm32"))]
//! The optimiser: feasibility, determinism, the stepped API, and the DP bound (checked
//! against brute-force enumeration on a tiny track, and against the GA); a generation
//! shared out in pieces (threads, workers) gives the same result bit for bit.

mod common;

use common::{design, silesia};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::powertrain::Configuration;
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::Simulator;

fn quick() -> GaSettings {
    GaSettings {
        population: 40,
        generations: 40,
        polish_evaluations: 300,
        ..Default::default()
    }
}

#[test]
fn ga_best_is_feasible_and_inside_the_time_limit() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut o = Optimizer::new(&d, &t, quick()).unwrap();
    let p = o.step(1000);
    assert!(p.finished && p.generation == 40);
    let b = o.best().expect("a feasible strategy");
    assert!(b.result.feasible, "{:?}", b.result.violations);
    assert!(b.result.lap_time_s <= 322.5);
    assert_eq!(b.strategy.sections.len(), 4);
    // It improves on the hand-made strategy it was seeded with.
    let mut sim = Simulator::new(&d, &t).unwrap();
    let hand = sim.simulate(&d.strategy, false);
    assert!(b.result.energy_j.hydrogen <= hand.energy_j.hydrogen);
    assert_eq!(p.best_feasible_hydrogen_j, Some(b.result.energy_j.hydrogen));
}

#[test]
fn same_seed_same_result_bit_for_bit() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let run = |seed| {
        let mut o = Optimizer::new(&d, &t, GaSettings { seed, ..quick() }).unwrap();
        o.step(1000);
        let b = o.best().unwrap();
        (b.result.energy_j.hydrogen.to_bits(), b.strategy)
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7).0, run(8).0);
}

#[test]
fn stepping_in_pieces_equals_one_run() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut a = Optimizer::new(&d, &t, quick()).unwrap();
    a.step(40);
    let mut b = Optimizer::new(&d, &t, quick()).unwrap();
    let mut last = b.step(3);
    assert_eq!(last.generation, 3);
    while !last.finished {
        last = b.step(7);
    }
    assert_eq!(
        a.best().unwrap().result.energy_j.hydrogen.to_bits(),
        b.best().unwrap().result.energy_j.hydrogen.to_bits()
    );
    // Stopping between steps keeps the best so far.
    let mut c = Optimizer::new(&d, &t, quick()).unwrap();
    let early = c.step(5);
    assert!(!early.finished);
    assert!(c.best().is_some() == early.best_strategy.is_some());
}

#[test]
fn searches_gear_ratio_and_motor() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let s = GaSettings {
        gear_ratio: Some(mileage_studio::optimize::GearGene {
            min: 3.0,
            max: 16.0,
            step: 0.05,
        }),
        motors: mileage_studio::motor::catalogue()
            .into_iter()
            .map(|m| m.id)
            .collect(),
        ..quick()
    };
    let mut o = Optimizer::new(&d, &t, s).unwrap();
    let p = o.step(1000);
    let b = o.best().unwrap();
    assert!((3.0..=16.0).contains(&b.gear_ratio));
    assert!(mileage_studio::motor::find(&b.motor).is_ok());
    assert_eq!(p.best_gear_ratio, Some(b.gear_ratio));
}

#[test]
fn bad_settings_are_refused() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let e = Optimizer::new(
        &d,
        &t,
        GaSettings {
            sections: 1,
            ..quick()
        },
    )
    .unwrap_err();
    // In words: the setting, the value and what is valid (no code notation).
    assert!(
        e.to_string()
            .contains("Sections 1 is out of range: it must be at least 2 and at most 20"),
        "{e}"
    );
    let e = Optimizer::new(
        &d,
        &t,
        GaSettings {
            motors: vec!["nope".into()],
            ..quick()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("nope"));
}

/// The simulator's one-step physics, through its public surface: simulate a one-section
/// strategy is too coarse here, so recompute as the DP does.
#[test]
fn default_ga_is_within_two_percent_of_the_bound_on_the_default_design() {
    // The quality target, with the default settings (ramping sections).
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut o = Optimizer::new(&d, &t, GaSettings::default()).unwrap();
    o.step(usize::MAX);
    let ga = o.best().unwrap().result;
    assert!(ga.feasible && ga.lap_time_s <= 322.5);
    let mut sim = Simulator::new(&d, &t).unwrap();
    let b = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
    let g = bound::gap(ga.energy_j.hydrogen, b.hydrogen_j, b.approximate);
    assert!(g.gap_pct < 2.0, "{}", g.text);
    // With the seed's constant currents the same budget stays further away.
    let constant = GaSettings {
        ramps: false,
        ..Default::default()
    };
    let mut o = Optimizer::new(&d, &t, constant).unwrap();
    o.step(usize::MAX);
    let flat = o.best().unwrap().result.energy_j.hydrogen;
    assert!(flat > ga.energy_j.hydrogen);
}

/// Seeded from the bound, as `mileage optimize` runs it, the search ends within the issue's
/// 1 % of the exact bound with five sections on the default lap (it stopped at 1.01 % before
/// the priced polish walked a paying move at doubling strides).
#[test]
fn seeded_search_with_five_sections_is_within_one_percent_of_the_bound() {
    within_one_percent_with_five_sections(design(), &Track::builtin(DEFAULT_TRACK).unwrap());
}

/// The same on Silesia at 193 s, where the bound's policy pulses and glides (about forty
/// engagements) and its projection onto five sections stopped 2.6 % short: the seed from
/// the DP limited to four runs of motoring ends within 1 %.
#[test]
fn seeded_search_with_five_sections_on_silesia_is_within_one_percent_of_the_bound() {
    let mut d = design();
    d.event.lap_time_limit_s = 193.0;
    within_one_percent_with_five_sections(d, &silesia());
}

/// And with four sections (three motoring) on Silesia, where the GA's brake had to start
/// 5 m before the line (1.08 %) until braking was limited by the tyres' grip instead.
#[test]
fn seeded_search_with_four_sections_on_silesia_is_within_one_percent_of_the_bound() {
    let mut d = design();
    d.event.lap_time_limit_s = 193.0;
    within_one_percent(d, &silesia(), 4);
}

/// The rest of the cases (default lap and Silesia, both configurations, four and
/// five sections) end within 1 % too, seed 1 (`examples/ga_quality` gives the median of
/// five seeds).
#[test]
fn seeded_search_is_within_one_percent_of_the_bound_in_every_case() {
    for (silesia_lap, cfg, sections) in [
        (false, Configuration::ParallelHybrid, 4),
        (false, Configuration::FuelCellActive, 4),
        (false, Configuration::FuelCellActive, 5),
        (true, Configuration::ParallelHybrid, 5),
        (true, Configuration::FuelCellActive, 4),
        (true, Configuration::FuelCellActive, 5),
    ] {
        let mut d = design();
        d.powertrain.configuration = cfg;
        let t = if silesia_lap {
            d.event.lap_time_limit_s = 193.0;
            silesia()
        } else {
            Track::builtin(DEFAULT_TRACK).unwrap()
        };
        within_one_percent(d, &t, sections);
    }
}

fn within_one_percent_with_five_sections(d: mileage_studio::Design, t: &Track) {
    within_one_percent(d, t, 5);
}

fn within_one_percent(d: mileage_studio::Design, t: &Track, sections: usize) {
    let t = t.clone();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let b = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
    assert!(!b.approximate);
    let s = GaSettings {
        sections,
        ..Default::default()
    };
    let mut o = Optimizer::new(&d, &t, s).unwrap();
    o.seed_from_bound(&b);
    o.step(usize::MAX);
    let ga = o.best().unwrap().result;
    assert!(ga.feasible && ga.lap_time_s <= d.event.lap_time_limit_s);
    let g = bound::gap(ga.energy_j.hydrogen, b.hydrogen_j, b.approximate);
    assert!(
        g.gap_pct < 1.0,
        "{:?}, {} m lap, {sections} sections: {}",
        d.powertrain.configuration,
        t.length_m.round(),
        g.text
    );
}

#[test]
fn bound_is_below_the_ga_within_its_discretisation_error() {
    let mut d = design();
    d.powertrain.configuration = Configuration::FuelCellActive;
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let s = BoundSettings {
        speed_step_mps: 0.2,
        current_step_a: 10.0,
        ..Default::default()
    };
    let b = bound::solve_with_refinement(&mut sim, &s).unwrap();
    assert!(
        b.coarse.result.feasible && b.fine.result.feasible,
        "{:?}",
        b.fine.result.violations
    );
    assert!(b.fine.dp_lap_time_s <= 322.5 + 1e-9);
    let mut o = Optimizer::new(&d, &t, quick()).unwrap();
    o.step(1000);
    let ga = o.best().unwrap().result.energy_j.hydrogen;
    let tol = b.discretisation_error_pct / 100.0 * b.fine.hydrogen_j;
    assert!(
        b.fine.hydrogen_j <= ga + tol,
        "bound {} J vs GA {ga} J (± {tol} J)",
        b.fine.hydrogen_j
    );
    assert!(!b.fine.approximate);
}

/// Every gene has exactly one place in the layout, for every combination of ramps and
/// powertrain genes.
#[test]
fn genome_layout_places_every_gene_once() {
    use mileage_studio::optimize::Layout;
    for (sections, ramps, gear, motors) in [
        (2, false, false, 0),
        (4, true, false, 0),
        (4, true, true, 3),
        (6, false, true, 0),
        (5, true, false, 2),
    ] {
        let l = Layout::new(sections, ramps, gear, motors);
        let m = l.motoring_sections();
        assert_eq!(m, sections - 1);
        assert_eq!(l.start(0), None, "section 1 starts at the standing start");
        let mut idx: Vec<usize> = (0..m).filter_map(|j| l.start(j)).collect();
        idx.push(l.brake_start());
        for j in 0..m {
            idx.push(l.length(j));
            idx.push(l.current(j));
            idx.extend(l.current_end(j));
        }
        assert_eq!(idx.len(), l.strategy_len());
        assert_eq!(l.gear_ratio().is_some(), gear);
        assert_eq!(l.motor_index().is_some(), motors > 0);
        idx.extend(l.gear_ratio());
        idx.extend(l.motor_index());
        idx.sort_unstable();
        assert_eq!(idx, (0..l.len()).collect::<Vec<_>>());
    }
}

/// The design's own strategy goes into genes and comes back out unchanged, and repair
/// leaves it alone (it is already whole metres, in order and inside the lap).
#[test]
fn genome_round_trips_the_design_strategy() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    for ramps in [true, false] {
        let o = Optimizer::new(&d, &t, GaSettings { ramps, ..quick() }).unwrap();
        let g = o.genome();
        let mut genes = g.encode_strategy(&d.strategy).expect("4 sections");
        assert_eq!(genes.len(), g.layout().strategy_len());
        genes.resize(g.len(), 0.0);
        assert_eq!(g.decode(&genes).strategy, d.strategy);
        let mut repaired = genes.clone();
        g.repair(&mut repaired);
        assert_eq!(repaired, genes);
        // Another number of sections does not fit.
        let five = Optimizer::new(
            &d,
            &t,
            GaSettings {
                sections: 5,
                ..quick()
            },
        )
        .unwrap();
        assert!(five.genome().encode_strategy(&d.strategy).is_none());
    }
}

/// Repair puts any genes, however wild, into a valid layout: sections in order without
/// overlap, inside the lap, the brake after the last section.
#[test]
fn repair_makes_any_genes_a_valid_strategy() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let o = Optimizer::new(&d, &t, quick()).unwrap();
    let g = o.genome();
    let lap = t.length_m;
    let wild: Vec<Vec<f64>> = vec![
        vec![f64::NAN; g.len()],
        vec![1e9; g.len()],
        vec![-1e9; g.len()],
        (0..g.len()).map(|k| (k as f64 * 977.0) % 3000.0).collect(),
    ];
    for mut genes in wild {
        g.repair(&mut genes);
        let s = g.decode(&genes).strategy;
        let mut end = 0.0;
        for sec in &s.sections {
            match *sec {
                mileage_studio::Section::Motor {
                    start_m, length_m, ..
                } => {
                    assert!(start_m >= end, "{s:?}");
                    end = start_m + length_m;
                }
                mileage_studio::Section::Brake { start_m } => {
                    assert!(start_m >= end && start_m <= lap, "{s:?}");
                }
            }
        }
    }
}

/// `Best::apply_to` writes the strategy, and the gear ratio and motor only when they were
/// searched; the applied design re-simulates to the best's lap.
#[test]
fn best_applies_to_a_design() {
    use mileage_studio::design::Component;
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let short = GaSettings {
        generations: 8,
        polish_evaluations: 0,
        ..quick()
    };
    let mut o = Optimizer::new(&d, &t, short).unwrap();
    o.step(8);
    let b = o.best().expect("a feasible strategy");
    let mut applied = d.clone();
    b.apply_to(&mut applied);
    assert_eq!(applied.strategy, b.strategy);
    assert_eq!(applied.transmission, d.transmission);
    assert_eq!(applied.motor, d.motor);
    let r = Simulator::new(&applied, &t)
        .unwrap()
        .simulate(&applied.strategy, false);
    assert_eq!(
        r.energy_j.hydrogen.to_bits(),
        b.result.energy_j.hydrogen.to_bits()
    );

    let searched = GaSettings {
        gear_ratio: Some(mileage_studio::optimize::GearGene {
            min: 3.0,
            max: 16.0,
            step: 0.05,
        }),
        motors: mileage_studio::motor::catalogue()
            .into_iter()
            .map(|m| m.id)
            .collect(),
        ..quick()
    };
    let mut o = Optimizer::new(&d, &t, searched).unwrap();
    o.step(40);
    let b = o.best().expect("a feasible strategy");
    let mut applied = d.clone();
    b.apply_to(&mut applied);
    assert_eq!(applied.motor, Component::Catalogue(b.motor.clone()));
    let (ratio, _) = applied.transmission.ratio_and_efficiency().unwrap();
    assert_eq!(ratio, b.gear_ratio);
    // The result's simulator is the one the bound for it runs on: it gives the same lap.
    let r = b.simulator(&d, &t).unwrap().simulate(&b.strategy, false);
    assert_eq!(
        r.energy_j.hydrogen.to_bits(),
        b.result.energy_j.hydrogen.to_bits()
    );
}

/// Evaluates a batch in uneven pieces on separate evaluator copies, last piece first,
/// as a pool of workers finishing in any order would.
struct Shuffled {
    copies: Vec<mileage_studio::optimize::Evaluator>,
}

impl mileage_studio::optimize::Evaluate for Shuffled {
    fn evaluate(&mut self, batch: &[Vec<f64>]) -> Vec<mileage_studio::optimize::Outcome> {
        let cut = [batch.len() / 3, batch.len() * 3 / 4];
        let pieces = [&batch[..cut[0]], &batch[cut[0]..cut[1]], &batch[cut[1]..]];
        let mut out: Vec<Vec<_>> = vec![Vec::new(); 3];
        for k in (0..3).rev() {
            out[k] = self.copies[k].evaluate(pieces[k]);
        }
        out.concat()
    }
}

#[test]
fn a_generation_shared_out_in_pieces_gives_the_same_result_bit_for_bit() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut alone = Optimizer::new(&d, &t, quick()).unwrap();
    let p1 = alone.step(1000);
    let mut shared = Optimizer::new(&d, &t, quick()).unwrap();
    let e = shared.evaluator().clone();
    let mut pool = Shuffled {
        copies: vec![e.clone(), e.clone(), e],
    };
    let p2 = shared.step_with(1000, &mut pool);
    assert_eq!(p1, p2);
    assert_eq!(alone.best(), shared.best());
}

#[test]
fn ask_and_tell_by_hand_equals_step_and_a_wrong_count_is_refused() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut stepped = Optimizer::new(&d, &t, quick()).unwrap();
    let p1 = stepped.step(1000);
    let mut o = Optimizer::new(&d, &t, quick()).unwrap();
    let mut e = o.evaluator().clone();
    let mut asked = 0;
    while let Some(batch) = o.ask() {
        // Flat, as the page's workers receive it: genes one individual after another.
        let flat: Vec<f64> = batch.concat();
        let n = batch.len();
        let mut out = Vec::new();
        e.evaluate_flat(&flat, &mut out);
        let outcomes: Vec<_> = out
            .chunks_exact(3)
            .map(|c| mileage_studio::optimize::Outcome::from_array([c[0], c[1], c[2]]))
            .collect();
        assert_eq!(outcomes.len(), n);
        // One outcome short is refused and the same batch is asked for again.
        assert!(o.tell(&outcomes[..n - 1]).is_err());
        assert_eq!(o.ask().map(|b| b.len()), Some(n));
        o.tell(&outcomes).unwrap();
        asked += 1;
    }
    assert_eq!(asked, 40);
    assert!(
        o.tell(&[]).is_err(),
        "nothing is waiting after the last generation"
    );
    assert_eq!(o.progress(), p1);
    assert_eq!(o.best(), stepped.best());
}

/// Seeded from the DP bound, the search stops breeding once the best has not improved
/// for `stall_generations` generations, says so, and polishes as after its last planned
/// generation; with 0 it runs every planned generation, and so does an unseeded search.
/// Stopping early is deterministic (a second run stops at the same generation with the
/// same best).
#[test]
fn a_converged_search_stops_early_and_says_so() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let coarse = BoundSettings {
        speed_step_mps: 0.2,
        current_step_a: 10.0,
        ..Default::default()
    };
    let b = bound::solve(&mut sim, &coarse).unwrap();
    let run = |stall: usize, seeded: bool| {
        let s = GaSettings {
            population: 40,
            generations: 400,
            polish_evaluations: 300,
            stall_generations: stall,
            ..Default::default()
        };
        let mut o = Optimizer::new(&d, &t, s).unwrap();
        if seeded {
            assert!(o.seed_from_bound(&b) > 0);
        }
        let p = o.step(usize::MAX);
        let best = o.best().unwrap();
        (p, o.converged_at(), best.result.energy_j.hydrogen.to_bits())
    };
    let (p, at, h) = run(10, true);
    let g = at.expect("converged before 400 generations");
    assert!(g < 400 && p.generation == g && p.finished, "{g} {p:?}");
    assert_eq!(p.converged_at, Some(g));
    let text = mileage_studio::studio::progress_text(&p);
    assert!(
        text.starts_with(&format!("converged at generation {g} of 400")),
        "{text}"
    );
    assert_eq!(
        run(10, true),
        (p.clone(), at, h),
        "stopping early is deterministic"
    );
    for (stall, seeded) in [(0, true), (10, false)] {
        let (full, at_full, _) = run(stall, seeded);
        assert_eq!(
            (full.generation, at_full, full.converged_at),
            (400, None, None)
        );
        assert!(full.evaluations > p.evaluations);
        assert!(mileage_studio::studio::progress_text(&full).starts_with("generation 400 of 400"));
    }
}
