//! `mileage motor list` and `mileage motor map`: the catalogue, and a motor's efficiency
//! map over (speed, torque) as the core computes it (text, CSV or JSON).

use crate::io::print_json;
use mileage_studio::motor::{self, EfficiencyMap, Motor};

#[derive(clap::Subcommand)]
pub enum Command {
    /// The efficiency map of a catalogue motor over (speed, torque).
    Map {
        /// Catalogue id (see `mileage motor list`).
        motor: String,
        /// Print CSV (rows: speed; columns: torque).
        #[arg(long)]
        csv: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Bus voltage, V (default: the motor's rated voltage).
        #[arg(long)]
        bus_voltage: Option<f64>,
    },
    /// List the motor catalogue.
    List,
}

/// Run a motor command.
pub fn run(c: Command) -> Result<(), String> {
    match c {
        Command::List => {
            for m in motor::catalogue() {
                println!("{:<26} {}", m.id, m.name);
            }
            Ok(())
        }
        Command::Map {
            motor: id,
            csv,
            json,
            bus_voltage,
        } => {
            let spec = motor::find(&id).map_err(|e| e.to_string())?;
            let m = Motor::new(spec).map_err(|e| e.to_string())?;
            let u = bus_voltage.unwrap_or(m.spec.rated_voltage_v);
            if !(u.is_finite() && u > 0.0) {
                return Err(format!(
                    "--bus-voltage {u}: must be a positive number of volts"
                ));
            }
            let map = m.efficiency_map(u, 41, 41);
            if json {
                print_json(&map)
            } else if csv {
                print!("{}", map.to_csv());
                Ok(())
            } else {
                println!(
                    "{} at {u} V: model no-load {:.0} rpm, rated-torque speed {:.0} rpm",
                    m.spec.name,
                    m.model_no_load_rpm(),
                    m.model_rated_rpm()
                );
                print!("{}", map_text(&map));
                Ok(())
            }
        }
    }
}

/// Text rendering of a map (rows of speed, columns of torque, efficiency in %): every
/// fourth speed and every fifth torque of the core's grid.
fn map_text(map: &EfficiencyMap) -> String {
    use std::fmt::Write;
    let mut s = String::from("  rpm \\ N·m");
    let cols: Vec<usize> = (0..map.torques_nm.len()).step_by(5).collect();
    for &j in &cols {
        let _ = write!(s, "{:>6.2}", map.torques_nm[j]);
    }
    s.push('\n');
    for i in (0..map.speeds_rpm.len()).step_by(4) {
        let _ = write!(s, "  {:>9.0}", map.speeds_rpm[i]);
        for &j in &cols {
            match map.efficiency[i][j] {
                Some(e) => {
                    let _ = write!(s, "{:>6.1}", e * 100.0);
                }
                None => s.push_str("     ·"),
            }
        }
        s.push('\n');
    }
    s
}
