//! Arguments several commands share: the design and track (`Common`), what a log file
//! does not say (`LogArgs`), the GA's (`GaArgs`) and a drivable plan's (`DrivableArgs`), turned into the core's settings.

use mileage_studio::log::{ReadOptions, SpeedUnit};
use mileage_studio::optimize::drivable::Drivability;
use mileage_studio::optimize::GaSettings;
use std::path::PathBuf;

/// What a log file does not say: the unit of a speed column whose header names none, and
/// the wheel for a log that counts wheel ticks.
#[derive(clap::Args)]
pub struct LogArgs {
    /// The unit of a speed column whose header names none: km/h, m/s or mph (a unit in the
    /// header wins; without either such a log is refused).
    #[arg(long, value_name = "UNIT")]
    pub speed_unit: Option<String>,
    /// The wheel's rolling circumference, m: with it, a wheel-tick column places a log that
    /// has no position (distance = ticks × circumference / ticks per turn).
    #[arg(long, value_name = "M")]
    pub wheel_circumference_m: Option<f64>,
    /// Wheel ticks per turn of the wheel (magnets on it).
    #[arg(long, value_name = "N", default_value_t = 1.0)]
    pub ticks_per_rev: f64,
}

impl LogArgs {
    /// The core's read options, checked.
    pub fn read_options(&self) -> Result<ReadOptions, String> {
        let speed_unit = match &self.speed_unit {
            Some(u) => SpeedUnit::parse(u).map_err(|e| e.to_string())?,
            None => None,
        };
        let o = ReadOptions {
            speed_unit,
            wheel_circumference_m: self.wheel_circumference_m,
            ticks_per_revolution: self.ticks_per_rev,
        };
        o.validate().map_err(|e| e.to_string())?;
        Ok(o)
    }
}

/// Which design, on which track.
#[derive(clap::Args)]
pub struct Common {
    /// Design file (JSON, schema 2; schema 1 is migrated). Without it: the shipped seed design.
    #[arg(long)]
    pub design: Option<PathBuf>,
    /// Track file or built-in track name; overrides the design's track.
    #[arg(long)]
    pub track: Option<String>,
}

/// The GA settings a user may change from the command line.
#[derive(clap::Args)]
pub struct GaArgs {
    /// Active sections, including the braking one.
    #[arg(long)]
    pub sections: Option<usize>,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Generations.
    #[arg(long)]
    pub generations: Option<usize>,
    /// Population.
    #[arg(long)]
    pub population: Option<usize>,
    /// One constant current per section (the seed's form) instead of a linear ramp.
    #[arg(long)]
    pub constant_current: bool,
    /// Stop once the best has not improved for this many generations, then polish
    /// (0: run every generation) [default: 8].
    #[arg(long)]
    pub stall_generations: Option<usize>,
}

impl GaArgs {
    /// The core's settings: the defaults, with what was given on the command line.
    pub fn settings(&self) -> GaSettings {
        let d = GaSettings::default();
        GaSettings {
            sections: self.sections.unwrap_or(d.sections),
            seed: self.seed,
            generations: self.generations.unwrap_or(d.generations),
            population: self.population.unwrap_or(d.population),
            ramps: !self.constant_current,
            stall_generations: self.stall_generations.unwrap_or(d.stall_generations),
            ..d
        }
    }
}

/// What a driver can follow, for a command's `--drivable` (which it declares itself).
#[derive(clap::Args)]
pub struct DrivableArgs {
    /// With `--drivable`: at most this many different currents.
    #[arg(long, default_value_t = Drivability::default().levels, requires = "drivable")]
    pub drivable_levels: usize,
    /// With `--drivable`: a switch point moves to a landmark within this many metres.
    #[arg(long, default_value_t = Drivability::default().snap_m, requires = "drivable")]
    pub drivable_snap_m: f64,
    /// With `--drivable`: no motoring section shorter than this, m.
    #[arg(long, default_value_t = Drivability::default().min_section_m, requires = "drivable")]
    pub drivable_min_section_m: f64,
}

impl DrivableArgs {
    /// The core's drivability option.
    pub fn drivability(&self) -> Drivability {
        Drivability {
            levels: self.drivable_levels,
            snap_m: self.drivable_snap_m,
            min_section_m: self.drivable_min_section_m,
        }
    }
}
