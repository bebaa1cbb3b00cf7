//! `rotorsim trim`.

use rotorsim::dynamics::{Environment, TrimPoint, TrimRequest, trim_sequence};
use rotorsim::units::{MPS_PER_FPM, MPS_PER_KT, W_PER_KW};

use super::{Format, ModelArgs};

/// Arguments of `rotorsim trim`.
#[derive(Debug, clap::Args)]
pub struct TrimArgs {
    /// Comma-separated true airspeeds in knots (0 to 150).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,20,40,60,80,100,120,140"
    )]
    pub speeds: Vec<f64>,
    /// Climb rate in feet per minute (negative: descent).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub climb_fpm: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// One output row.
#[derive(Debug, serde::Serialize)]
struct Row {
    airspeed_kt: f64,
    collective_pct: f64,
    lon_cyclic_pct: f64,
    lat_cyclic_pct: f64,
    pedal_pct: f64,
    theta0_75_deg: f64,
    theta1s_deg: f64,
    theta1c_deg: f64,
    theta_tr_deg: f64,
    pitch_deg: f64,
    roll_deg: f64,
    main_rotor_power_kw: f64,
    tail_rotor_power_kw: f64,
    iterations: u32,
    converged: bool,
}

const COLUMNS: [&str; 15] = [
    "airspeed_kt",
    "collective_pct",
    "lon_cyclic_pct",
    "lat_cyclic_pct",
    "pedal_pct",
    "theta0_75_deg",
    "theta1s_deg",
    "theta1c_deg",
    "theta_tr_deg",
    "pitch_deg",
    "roll_deg",
    "main_rotor_power_kw",
    "tail_rotor_power_kw",
    "iterations",
    "converged",
];

fn row(kt: f64, twist: f64, t: &TrimPoint) -> Row {
    let (roll, pitch, _) = t.state.euler();
    let b = t.state.blade_pitch;
    Row {
        airspeed_kt: kt,
        collective_pct: t.inputs.collective_pct,
        lon_cyclic_pct: t.inputs.lon_cyclic_pct,
        lat_cyclic_pct: t.inputs.lat_cyclic_pct,
        pedal_pct: t.inputs.pedal_pct,
        theta0_75_deg: (b.theta0 + 0.75 * twist).to_degrees(),
        theta1s_deg: b.theta1s.to_degrees(),
        theta1c_deg: b.theta1c.to_degrees(),
        theta_tr_deg: b.theta0t.to_degrees(),
        pitch_deg: pitch.to_degrees(),
        roll_deg: roll.to_degrees(),
        main_rotor_power_kw: t.evaluation.main_rotor.power / W_PER_KW,
        tail_rotor_power_kw: t.evaluation.tail_rotor.power / W_PER_KW,
        iterations: t.iterations,
        converged: true,
    }
}

/// Runs the subcommand; a trim that does not converge is an error with its report.
pub fn run(a: &TrimArgs) -> anyhow::Result<()> {
    let heli = a.model.helicopter()?;
    anyhow::ensure!(
        a.climb_fpm.is_finite() && a.climb_fpm.abs() <= 4000.0,
        "--climb-fpm must be within ±4000 ft/min"
    );
    let env = Environment::default();
    let twist = heli.params().main_rotor.twist;
    let mut requests = Vec::new();
    for &kt in &a.speeds {
        anyhow::ensure!(
            kt.is_finite() && (0.0..=150.0).contains(&kt),
            "--speeds: {kt} kt is outside 0..150 kt"
        );
        let mut req = TrimRequest::level(kt * MPS_PER_KT);
        req.climb_rate = a.climb_fpm * MPS_PER_FPM;
        req.airspeed = req.airspeed.max(req.climb_rate.abs());
        requests.push(req);
    }
    let trims = trim_sequence(&heli, &requests, &env)?;
    let rows: Vec<Row> = a
        .speeds
        .iter()
        .zip(&trims)
        .map(|(&kt, t)| row(kt, twist, t))
        .collect();
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&rows)?),
        Format::Csv => {
            println!("{}", COLUMNS.join(","));
            for r in &rows {
                println!("{}", values(r).join(","));
            }
        }
        Format::Table => {
            let widths: Vec<usize> = COLUMNS.iter().map(|c| c.len().max(8) + 1).collect();
            let line = |cells: &[String]| {
                cells
                    .iter()
                    .zip(&widths)
                    .map(|(c, w)| format!("{c:>w$}"))
                    .collect::<String>()
            };
            println!("{}", line(&COLUMNS.map(str::to_string)));
            for r in &rows {
                println!("{}", line(&values(r)));
            }
        }
    }
    Ok(())
}

fn values(r: &Row) -> Vec<String> {
    let f = |x: f64| format!("{x:.3}");
    vec![
        f(r.airspeed_kt),
        f(r.collective_pct),
        f(r.lon_cyclic_pct),
        f(r.lat_cyclic_pct),
        f(r.pedal_pct),
        f(r.theta0_75_deg),
        f(r.theta1s_deg),
        f(r.theta1c_deg),
        f(r.theta_tr_deg),
        f(r.pitch_deg),
        f(r.roll_deg),
        format!("{:.1}", r.main_rotor_power_kw),
        format!("{:.1}", r.tail_rotor_power_kw),
        r.iterations.to_string(),
        r.converged.to_string(),
    ]
}
