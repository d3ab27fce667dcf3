//! The transmission between motor and wheel: overall ratio N_t (motor turns per wheel
//! turn), efficiency η_t (product of the stages), and the inertia seen from the motor.
//! A ratio may be given as a number or as sprocket/gear teeth; the seed's drive is an 8:1
//! planetary then a chain with 16 teeth driving 15 (15:16), overall 15:2 = 7.5.

use crate::error::DesignError;
use serde::{Deserialize, Serialize};

/// One reduction stage: give `ratio`, or both tooth counts (ratio = driven / driving).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// What it is (`planetary gearbox`, `chain`…), for the user.
    #[serde(default)]
    pub name: String,
    /// Reduction ratio (input turns per output turn), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    /// Teeth on the driving (motor-side) sprocket or gear.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driving_teeth: Option<u32>,
    /// Teeth on the driven (wheel-side) sprocket or gear.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driven_teeth: Option<u32>,
    /// Efficiency of the stage, (0, 1].
    pub efficiency: f64,
}

/// The whole transmission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransmissionSpec {
    /// Stages from motor to wheel.
    pub stages: Vec<Stage>,
    /// Rotational inertia of the transmission seen from the motor side J_t, kg·m².
    pub inertia_kgm2: f64,
}

impl Stage {
    /// The stage ratio, or which field is wrong.
    pub fn ratio(&self, field: &str) -> Result<f64, DesignError> {
        match (self.ratio, self.driving_teeth, self.driven_teeth) {
            (Some(r), None, None) => {
                if r.is_finite() && r > 0.0 && r <= 100.0 {
                    Ok(r)
                } else {
                    Err(DesignError::OutOfRange {
                        field: format!("{field}.ratio"),
                        value: r,
                        valid: "(0, 100]".into(),
                    })
                }
            }
            (None, Some(a), Some(b)) => {
                if a == 0 || b == 0 || a > 500 || b > 500 {
                    Err(DesignError::Invalid {
                        field: field.into(),
                        message: format!("teeth {a}→{b}: tooth counts must be from 1 to 500"),
                    })
                } else {
                    Ok(b as f64 / a as f64)
                }
            }
            _ => Err(DesignError::Invalid {
                field: field.into(),
                message: "give either `ratio`, or both `driving_teeth` and `driven_teeth`".into(),
            }),
        }
    }
}

impl TransmissionSpec {
    /// A single stage with the given ratio and efficiency.
    pub fn single(ratio: f64, efficiency: f64, inertia_kgm2: f64) -> Self {
        Self {
            stages: vec![Stage {
                name: "single reduction".into(),
                ratio: Some(ratio),
                driving_teeth: None,
                driven_teeth: None,
                efficiency,
            }],
            inertia_kgm2,
        }
    }

    /// Overall ratio N_t and efficiency η_t, validated.
    pub fn ratio_and_efficiency(&self) -> Result<(f64, f64), DesignError> {
        if self.stages.is_empty() {
            return Err(DesignError::Invalid {
                field: "transmission.stages".into(),
                message: "at least one stage is needed (a direct drive is one stage of ratio 1)"
                    .into(),
            });
        }
        let mut n = 1.0;
        let mut eta = 1.0;
        for (i, s) in self.stages.iter().enumerate() {
            let field = format!("transmission.stages[{i}]");
            n *= s.ratio(&field)?;
            if !(s.efficiency.is_finite() && s.efficiency > 0.0 && s.efficiency <= 1.0) {
                return Err(DesignError::OutOfRange {
                    field: format!("{field}.efficiency"),
                    value: s.efficiency,
                    valid: "(0, 1]".into(),
                });
            }
            eta *= s.efficiency;
        }
        if !(0.2..=200.0).contains(&n) {
            return Err(DesignError::OutOfRange {
                field: "transmission (overall ratio)".into(),
                value: n,
                valid: "[0.2, 200]".into(),
            });
        }
        Ok((n, eta))
    }
}

/// The tooth counts considered when a ratio is turned into teeth ([`TransmissionSpec::with_ratio`]):
/// roller-chain sprockets and spur gears from 9 teeth (fewer runs roughly and wears fast)
/// to 60 (larger ones stop fitting inside an Eco-marathon car's wheel arch).
pub const TEETH_RANGE: (u32, u32) = (9, 60);

/// A transmission changed to an overall ratio, and what was changed, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Reratio {
    /// The transmission with the new ratio.
    pub spec: TransmissionSpec,
    /// Its overall ratio (what whole teeth give, near the one asked for).
    pub ratio: f64,
    /// What changed, in words (`the roller chain's 16 → 24 teeth …`).
    pub text: String,
}

impl TransmissionSpec {
    /// This transmission with its overall ratio as near `target` as it can have: the last
    /// stage given by teeth gets the whole tooth counts in [`TEETH_RANGE`] that come
    /// nearest (the same driving sprocket when that is as near, then the fewest teeth),
    /// the other stages kept; a transmission with no toothed stage gets its last stage's
    /// ratio set exactly. Efficiencies and inertia stay. The error says what is wrong.
    pub fn with_ratio(&self, target: f64) -> Result<Reratio, DesignError> {
        let (now, _) = self.ratio_and_efficiency()?;
        if !(target.is_finite() && (0.2..=200.0).contains(&target)) {
            return Err(DesignError::OutOfRange {
                field: "transmission (overall ratio)".into(),
                value: target,
                valid: "[0.2, 200]".into(),
            });
        }
        let toothed = self
            .stages
            .iter()
            .rposition(|s| s.driving_teeth.is_some() && s.driven_teeth.is_some());
        let k = toothed.unwrap_or(self.stages.len() - 1);
        let stage = &self.stages[k];
        let own = stage.ratio(&format!("transmission.stages[{k}]"))?;
        let others = now / own;
        let name = if stage.name.is_empty() {
            format!("stage {}", k + 1)
        } else {
            stage.name.clone()
        };
        let rest: Vec<String> = self
            .stages
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .filter_map(|(i, s)| {
                let r = s.ratio(&format!("transmission.stages[{i}]")).ok()?;
                Some(format!(
                    "{}:1 {}",
                    (r * 1000.0).round() / 1000.0,
                    if s.name.is_empty() { "stage" } else { &s.name }
                ))
            })
            .collect();
        let after = if rest.is_empty() {
            String::new()
        } else {
            format!(" with the {}", rest.join(" and the "))
        };
        let mut spec = self.clone();
        let (ratio, text) = match toothed {
            Some(_) => {
                let keep = stage.driving_teeth.unwrap_or(0);
                let (lo, hi) = TEETH_RANGE;
                // (error, not the same driving sprocket, teeth in all, driving, driven)
                let key = |a: u32, b: u32| {
                    let err = (others * b as f64 / a as f64 - target).abs();
                    (err, a != keep, a + b, a, b)
                };
                let mut best = key(lo, lo);
                for a in lo..=hi {
                    for b in lo..=hi {
                        let c = key(a, b);
                        let tie = (c.0 - best.0).abs() <= 1e-12;
                        if (!tie && c.0 < best.0) || (tie && (c.1, c.2) < (best.1, best.2)) {
                            best = c;
                        }
                    }
                }
                let (_, _, _, a, b) = best;
                let s = &mut spec.stages[k];
                s.ratio = None;
                s.driving_teeth = Some(a);
                s.driven_teeth = Some(b);
                let ratio = others * b as f64 / a as f64;
                (
                    ratio,
                    format!(
                        "the {name}'s {a} → {b} teeth (driving → driven){after}: {}:1 overall{} (whole teeth from {lo} to {hi} considered)",
                        (ratio * 100.0).round() / 100.0,
                        if (ratio - target).abs() < 1e-9 {
                            String::new()
                        } else {
                            format!(", the nearest to {target}:1")
                        }
                    ),
                )
            }
            None => {
                let q = target / others;
                spec.stages[k].ratio = Some(q);
                (
                    target,
                    format!(
                        "the {name}'s ratio {}:1{after}: {target}:1 overall (the transmission has no stage given by teeth)",
                        (q * 1000.0).round() / 1000.0
                    ),
                )
            }
        };
        spec.ratio_and_efficiency()?;
        Ok(Reratio { spec, ratio, text })
    }
}
