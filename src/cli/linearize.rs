//! `rotorsim linearize`.

use rotorsim::analysis::{INPUT_NAMES, STATE_NAMES, linearize};
use rotorsim::dynamics::{Environment, TrimRequest, trim};
use rotorsim::units::MPS_PER_KT;

use super::{Format, ModelArgs};

/// Arguments of `rotorsim linearize`.
#[derive(Debug, clap::Args)]
pub struct LinearizeArgs {
    /// True airspeed of the level trim (kt).
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Output format (table or json).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &LinearizeArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    let heli = a.model.helicopter()?;
    let env = Environment::default();
    let t = trim(&heli, &TrimRequest::level(a.speed * MPS_PER_KT), &env)?;
    let lin = linearize(&heli, &t, &env);
    let rows = |m: &dyn Fn(usize, usize) -> f64, r: usize, c: usize| -> Vec<Vec<f64>> {
        (0..r).map(|i| (0..c).map(|j| m(i, j)).collect()).collect()
    };
    let a_rows = rows(&|i, j| lin.a[(i, j)], STATE_NAMES.len(), STATE_NAMES.len());
    let b_rows = rows(&|i, j| lin.b[(i, j)], STATE_NAMES.len(), INPUT_NAMES.len());
    match a.format {
        Format::Json => {
            let modes: Vec<_> = lin
                .modes
                .iter()
                .map(|m| {
                    serde_json::json!({
                        "name": m.name, "real_per_s": m.eigenvalue.re, "imag_rad_s": m.eigenvalue.im,
                        "natural_frequency_rad_s": m.natural_frequency(), "damping_ratio": m.damping_ratio(),
                    })
                })
                .collect();
            let doc = serde_json::json!({
                "airspeed_kt": a.speed, "states": STATE_NAMES, "inputs": INPUT_NAMES,
                "a": a_rows, "b": b_rows, "eigenvalues": modes,
            });
            println!("{}", serde_json::to_string_pretty(&doc)?);
        }
        Format::Table | Format::Csv => {
            println!(
                "Linear model about level trim at {} kt (states: {})",
                a.speed,
                STATE_NAMES.join(", ")
            );
            println!("\nA =");
            for (name, r) in STATE_NAMES.iter().zip(&a_rows) {
                println!(
                    "{name:>12} {}",
                    r.iter().map(|v| format!("{v:>10.4}")).collect::<String>()
                );
            }
            println!(
                "\nB (per % of travel; inputs: {}) =",
                INPUT_NAMES.join(", ")
            );
            for (name, r) in STATE_NAMES.iter().zip(&b_rows) {
                println!(
                    "{name:>12} {}",
                    r.iter().map(|v| format!("{v:>12.5}")).collect::<String>()
                );
            }
            println!(
                "\n{:>12} {:>12} {:>10} {:>8}  mode",
                "real (1/s)", "imag (rad/s)", "wn (rad/s)", "zeta"
            );
            for m in &lin.modes {
                println!(
                    "{:>12.4} {:>12.4} {:>10.4} {:>8.3}  {}",
                    m.eigenvalue.re,
                    m.eigenvalue.im,
                    m.natural_frequency(),
                    m.damping_ratio(),
                    m.name
                );
            }
        }
    }
    Ok(())
}
