//! The per-node trace of a lap: one row per node, one column per quantity, each column
//! named with its unit. Columns are addressed by the typed [`TraceColumn`] inside the
//! crate; the names (`speed_kmh`, `motor_power_w`…) are what files and the page see.

/// One column of the trace. The discriminant is the column's position.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TraceColumn {
    /// Distance along the lap, m.
    PositionM = 0,
    /// Time since the start, s.
    TimeS,
    /// Speed, km/h.
    SpeedKmh,
    /// Acceleration over the step that starts here, m/s².
    AccelMps2,
    /// Grade, % (positive uphill).
    GradePct,
    /// Signed curvature, 1/m (positive: left turn).
    CurvaturePerM,
    /// Elevation, m.
    ElevationM,
    /// Aerodynamic drag, N.
    AeroN,
    /// The day's wind along the direction of travel, m/s (positive from behind, negative a
    /// head wind; 0 in calm air).
    WindAlongMps,
    /// Rolling resistance, N.
    RollingN,
    /// Grade force, N (positive uphill).
    GradeN,
    /// Cornering tyre drag, N.
    CorneringN,
    /// One-driven-wheel compensation drag, N.
    CompensationN,
    /// Mechanical braking force, N.
    BrakeN,
    /// Tractive force at the wheel (negative when regenerating), N.
    TractiveN,
    /// Traction available on a dry road, N.
    TractionAvailableDryN,
    /// Traction available on a wet road, N.
    TractionAvailableWetN,
    /// Motor DC current, A.
    MotorCurrentA,
    /// Motor terminal voltage, V.
    MotorVoltageV,
    /// Motor shaft torque, N·m.
    MotorTorqueNm,
    /// Motor speed, rpm.
    MotorSpeedRpm,
    /// Motor efficiency (mechanical out / electrical in), 0–1.
    MotorEfficiency,
    /// Motor DC input power, W.
    MotorPowerW,
    /// Fuel-cell power, W.
    FuelCellPowerW,
    /// Supercapacitor energy relative to the start of the lap, J.
    SupercapEnergyJ,
    /// Hydrogen used since the start, g.
    HydrogenCumulativeG,
    /// Battery pack current, A (positive discharging); battery designs only.
    BatteryCurrentA,
    /// Battery terminal voltage, V; battery designs only.
    TerminalVoltageV,
    /// Battery state of charge, 0–1; battery designs only.
    Soc,
}

impl TraceColumn {
    /// Number of columns.
    pub const COUNT: usize = 29;

    /// Every column, in order.
    pub const ALL: [TraceColumn; TraceColumn::COUNT] = [
        TraceColumn::PositionM,
        TraceColumn::TimeS,
        TraceColumn::SpeedKmh,
        TraceColumn::AccelMps2,
        TraceColumn::GradePct,
        TraceColumn::CurvaturePerM,
        TraceColumn::ElevationM,
        TraceColumn::AeroN,
        TraceColumn::WindAlongMps,
        TraceColumn::RollingN,
        TraceColumn::GradeN,
        TraceColumn::CorneringN,
        TraceColumn::CompensationN,
        TraceColumn::BrakeN,
        TraceColumn::TractiveN,
        TraceColumn::TractionAvailableDryN,
        TraceColumn::TractionAvailableWetN,
        TraceColumn::MotorCurrentA,
        TraceColumn::MotorVoltageV,
        TraceColumn::MotorTorqueNm,
        TraceColumn::MotorSpeedRpm,
        TraceColumn::MotorEfficiency,
        TraceColumn::MotorPowerW,
        TraceColumn::FuelCellPowerW,
        TraceColumn::SupercapEnergyJ,
        TraceColumn::HydrogenCumulativeG,
        TraceColumn::BatteryCurrentA,
        TraceColumn::TerminalVoltageV,
        TraceColumn::Soc,
    ];

    /// The column's name, with its unit, as files and the page see it.
    pub const fn name(self) -> &'static str {
        match self {
            TraceColumn::PositionM => "position_m",
            TraceColumn::TimeS => "time_s",
            TraceColumn::SpeedKmh => "speed_kmh",
            TraceColumn::AccelMps2 => "accel_mps2",
            TraceColumn::GradePct => "grade_pct",
            TraceColumn::CurvaturePerM => "curvature_per_m",
            TraceColumn::ElevationM => "elevation_m",
            TraceColumn::AeroN => "aero_n",
            TraceColumn::WindAlongMps => "wind_along_m_s",
            TraceColumn::RollingN => "rolling_n",
            TraceColumn::GradeN => "grade_n",
            TraceColumn::CorneringN => "cornering_n",
            TraceColumn::CompensationN => "compensation_n",
            TraceColumn::BrakeN => "brake_n",
            TraceColumn::TractiveN => "tractive_n",
            TraceColumn::TractionAvailableDryN => "traction_available_dry_n",
            TraceColumn::TractionAvailableWetN => "traction_available_wet_n",
            TraceColumn::MotorCurrentA => "motor_current_a",
            TraceColumn::MotorVoltageV => "motor_voltage_v",
            TraceColumn::MotorTorqueNm => "motor_torque_nm",
            TraceColumn::MotorSpeedRpm => "motor_speed_rpm",
            TraceColumn::MotorEfficiency => "motor_efficiency",
            TraceColumn::MotorPowerW => "motor_power_w",
            TraceColumn::FuelCellPowerW => "fuel_cell_power_w",
            TraceColumn::SupercapEnergyJ => "supercap_energy_j",
            TraceColumn::HydrogenCumulativeG => "hydrogen_cumulative_g",
            TraceColumn::BatteryCurrentA => "battery_current_a",
            TraceColumn::TerminalVoltageV => "terminal_voltage_v",
            TraceColumn::Soc => "soc",
        }
    }

    /// The column with this name.
    pub fn from_name(name: &str) -> Option<TraceColumn> {
        TraceColumn::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// Trace column names, in order.
pub const TRACE_COLUMNS: &[&str] = &{
    let mut names = [""; TraceColumn::COUNT];
    let mut k = 0;
    while k < TraceColumn::COUNT {
        names[k] = TraceColumn::ALL[k].name();
        k += 1;
    }
    names
};

/// Per-node trace: one row per node, columns named with units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Column names (with units), in [`TraceColumn`] order.
    pub names: Vec<&'static str>,
    /// Columns, each `steps + 1` long (or shorter if the car stalled).
    pub columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An all-zero trace of `rows` rows.
    pub(super) fn zeros(rows: usize) -> Trace {
        Trace {
            names: TRACE_COLUMNS.to_vec(),
            columns: vec![vec![0.0; rows]; TraceColumn::COUNT],
        }
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        TraceColumn::from_name(name)
            .filter(|c| (*c as usize) < self.columns.len())
            .map(|c| self.get(c))
    }

    /// A column.
    pub fn get(&self, column: TraceColumn) -> &[f64] {
        self.columns.get(column as usize).map_or(&[], Vec::as_slice)
    }

    /// The columns of a battery design (the pack's current, terminal voltage and state of
    /// charge), the last three: a trace of another design leaves them out.
    pub(super) const BATTERY_COLUMNS: usize = 3;

    /// Leave out the battery columns (a design without a battery).
    pub(super) fn drop_battery_columns(&mut self) {
        let keep = TraceColumn::COUNT - Self::BATTERY_COLUMNS;
        self.names.truncate(keep);
        self.columns.truncate(keep);
    }

    /// A column, to write.
    pub(super) fn get_mut(&mut self, column: TraceColumn) -> &mut [f64] {
        &mut self.columns[column as usize]
    }

    /// Set one value.
    #[inline]
    pub(super) fn set(&mut self, column: TraceColumn, row: usize, value: f64) {
        self.columns[column as usize][row] = value;
    }

    /// As CSV with a header row.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut s = self.names.join(",");
        s.push('\n');
        let rows = self.columns.first().map_or(0, Vec::len);
        for r in 0..rows {
            for (c, col) in self.columns.iter().enumerate() {
                if c > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{:.6}", col[r]);
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_sits_at_its_discriminant_and_round_trips_by_name() {
        for (k, c) in TraceColumn::ALL.into_iter().enumerate() {
            assert_eq!(c as usize, k);
            assert_eq!(TraceColumn::from_name(c.name()), Some(c));
            assert_eq!(TRACE_COLUMNS[k], c.name());
        }
        assert_eq!(TraceColumn::from_name("nope"), None);
    }
}
