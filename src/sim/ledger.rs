//! The energy ledger of one lap (docs/model.md#energy-ledger): every joule from the
//! hydrogen to the road, each item from its own physics, and the residual the items leave
//! unexplained (the discretisation), which tests hold below a stated fraction.

use crate::powertrain::Flows;
use serde::{Deserialize, Serialize};

/// The energy ledger of one lap, J. From hydrogen down to the road, each item from its
/// own physics; `residual` is what the items leave unexplained (discretisation).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Hydrogen chemical energy (LHV); 0 for a battery design.
    pub hydrogen: f64,
    /// A battery design's energy through the joulemeter between the pack and the rest of
    /// the car, `∫ U·I dt`: what the competition scores.
    pub joulemeter: f64,
    /// The battery pack's own I²R loss: inside the pack, before the joulemeter, so not
    /// scored (for information).
    pub battery_loss: f64,
    /// The motor controller's (and a battery DC-DC's) loss.
    pub controller_loss: f64,
    /// Fuel-cell loss.
    pub fuel_cell_loss: f64,
    /// DC-DC converter losses.
    pub dcdc_loss: f64,
    /// Supercapacitor charge loss.
    pub supercap_loss: f64,
    /// Supercapacitor charge gained over the lap (end − start).
    pub supercap_stored: f64,
    /// Regenerated energy with nowhere to go (fuel cell active).
    pub regen_dumped: f64,
    /// Motor electrical input (net of regeneration).
    pub motor_input: f64,
    /// Motor loss: copper + damping + commutation.
    pub motor_loss: f64,
    /// Copper loss R I².
    pub motor_copper_loss: f64,
    /// Viscous damping loss B ω².
    pub motor_damping_loss: f64,
    /// Commutation-overlap loss (3/π) p ω L I².
    pub motor_commutation_loss: f64,
    /// Transmission loss.
    pub transmission_loss: f64,
    /// Aerodynamic drag.
    pub aero: f64,
    /// Rolling resistance.
    pub rolling: f64,
    /// Cornering tyre drag.
    pub cornering: f64,
    /// One-driven-wheel compensation drag (4.13).
    pub compensation: f64,
    /// Net work against gravity (≈ 0 on a closed lap).
    pub grade: f64,
    /// Mechanical braking.
    pub mechanical_braking: f64,
    /// Energy taken from the car's motion by regenerative braking (for information: it
    /// passes through the transmission and motor into the electrical side, so it is not
    /// a separate term of the sum).
    pub regen_at_wheel: f64,
    /// Kinetic energy of the motor and gearbox rotors left spinning when the freehub
    /// disengages (net over the lap).
    pub rotor_freewheel: f64,
    /// Change of the car's kinetic energy (translation + wheels), end − start.
    pub kinetic_change: f64,
    /// The scored energy (hydrogen, or the joulemeter's) minus the sum of all items.
    pub residual: f64,
    /// |residual| as a percentage of motor input.
    pub residual_pct_of_motor_input: f64,
}

impl EnergyLedger {
    /// Complete the ledger once the powertrain has turned the lap's motor energy into
    /// hydrogen: take the electrical items from `flows`, add up the motor loss, and
    /// compute the residual (hydrogen minus every item).
    pub(super) fn close(&mut self, flows: &Flows) {
        self.hydrogen = flows.hydrogen_j;
        self.joulemeter = flows.joulemeter_j;
        self.battery_loss = flows.battery_loss_j;
        self.controller_loss = flows.controller_loss_j;
        self.fuel_cell_loss = flows.fuel_cell_loss_j;
        self.dcdc_loss = flows.dcdc_loss_j;
        self.supercap_loss = flows.supercap_loss_j;
        self.supercap_stored = flows.supercap_stored_j;
        self.regen_dumped = flows.regen_dumped_j;
        self.motor_loss =
            self.motor_copper_loss + self.motor_damping_loss + self.motor_commutation_loss;
        // Regenerated wheel energy is taken from the car's motion and handed to the motor,
        // so it cancels out of the sum (it is reported for information).
        let explained = self.controller_loss
            + self.fuel_cell_loss
            + self.dcdc_loss
            + self.supercap_loss
            + self.supercap_stored
            + self.regen_dumped
            + self.motor_loss
            + self.transmission_loss
            + self.aero
            + self.rolling
            + self.cornering
            + self.compensation
            + self.grade
            + self.mechanical_braking
            + self.rotor_freewheel
            + self.kinetic_change;
        // The ledger starts where the energy is scored: the hydrogen, or a battery car's
        // joulemeter (its pack's own loss is before it).
        let source = if flows.battery {
            self.joulemeter
        } else {
            self.hydrogen
        };
        self.residual = source - explained;
        self.residual_pct_of_motor_input = if self.motor_input.abs() > 0.0 {
            100.0 * self.residual.abs() / self.motor_input.abs()
        } else {
            0.0
        };
    }
}
