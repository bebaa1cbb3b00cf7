//! Trims as a table: one row per airspeed in the units people read, for `rotorsim trim`,
//! the validation report and scripts.

use crate::io::units::W_PER_KW;
use crate::model::TrimPoint;

/// One trim as a table row, in the units people read (kt, %, deg, kW): the controls, blade
/// pitch, attitude, power, the main rotor's flapping and the stabilator.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrimRow {
    /// True airspeed (kt).
    pub airspeed_kt: f64,
    /// Collective (% of travel).
    pub collective_pct: f64,
    /// Longitudinal cyclic (% of travel).
    pub lon_cyclic_pct: f64,
    /// Lateral cyclic (% of travel).
    pub lat_cyclic_pct: f64,
    /// Pedals (% of travel).
    pub pedal_pct: f64,
    /// Main-rotor collective pitch at 75 % radius (deg).
    pub theta0_75_deg: f64,
    /// Longitudinal cyclic pitch θ1s (deg).
    pub theta1s_deg: f64,
    /// Lateral cyclic pitch θ1c (deg).
    pub theta1c_deg: f64,
    /// Tail-rotor collective pitch (deg).
    pub theta_tr_deg: f64,
    /// Pitch attitude (deg).
    pub pitch_deg: f64,
    /// Roll attitude (deg).
    pub roll_deg: f64,
    /// Main-rotor power (kW).
    pub main_rotor_power_kw: f64,
    /// Tail-rotor power (kW).
    pub tail_rotor_power_kw: f64,
    /// Main-rotor coning β0 (deg).
    pub beta0_deg: f64,
    /// Main-rotor longitudinal flapping β1c (deg, hub axes, + disc tilted forward).
    pub beta1c_deg: f64,
    /// Main-rotor lateral flapping β1s (deg, hub axes, + disc tilted to port).
    pub beta1s_deg: f64,
    /// Stabilator incidence (deg, + trailing edge down): scheduled, or the file's fixed one.
    pub stabilator_deg: f64,
    /// Newton iterations.
    pub iterations: u32,
    /// Whether it converged.
    pub converged: bool,
}

/// The columns of [`TrimRow::cells`], in order.
pub const COLUMNS: [&str; 19] = [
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
    "beta0_deg",
    "beta1c_deg",
    "beta1s_deg",
    "stabilator_deg",
    "iterations",
    "converged",
];

impl TrimRow {
    /// The row of trim `t` at `kt` knots (`twist`: the blade twist, rad, for θ0.75).
    pub fn new(kt: f64, twist: f64, t: &TrimPoint) -> Self {
        let (roll, pitch, _) = t.state.euler();
        let b = t.state.blade_pitch;
        TrimRow {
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
            beta0_deg: t.evaluation.main_rotor.beta0.to_degrees(),
            beta1c_deg: t.evaluation.main_rotor.beta1c.to_degrees(),
            beta1s_deg: t.evaluation.main_rotor.beta1s.to_degrees(),
            stabilator_deg: t.evaluation.empennage.stabilator_incidence.to_degrees(),
            iterations: t.iterations,
            converged: true,
        }
    }
}

impl TrimRow {
    /// The cells as text (3 decimals; power to 0.1 kW).
    pub fn cells(&self) -> Vec<String> {
        let r = self;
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
            f(r.beta0_deg),
            f(r.beta1c_deg),
            f(r.beta1s_deg),
            f(r.stabilator_deg),
            r.iterations.to_string(),
            r.converged.to_string(),
        ]
    }
}

/// Writes the trim figure (`trims.png` or `.svg`) of `rows` into `dir` (created), with the
/// bundled references (TM-85890 Table 4; Ballin Fig. B1 flight test and GENHEL); the
/// model's conditions and mass (kg) name it in the title. Returns the path.
pub fn write_plot(
    rows: &[TrimRow],
    dir: &std::path::Path,
    format: crate::viz::figure::FigureFormat,
    (conditions, mass_kg): (&crate::io::config::Conditions, f64),
) -> anyhow::Result<std::path::PathBuf> {
    let condition = format!("{mass_kg:.0} kg, {}", conditions.label());
    use crate::analysis::validation::{BALLIN_B1_CSV, TM85890_TABLE4_CSV, parse_data};
    let mut refs = parse_data(TM85890_TABLE4_CSV, "tm85890_table4.csv")?;
    refs.extend(parse_data(BALLIN_B1_CSV, "ballin_b1.csv")?);
    crate::io::files::create_output_dir(dir)?;
    let fig = crate::viz::figures::trim::trim_curves(rows, &refs, &condition);
    Ok(fig.save(dir, "trims", format)?)
}
