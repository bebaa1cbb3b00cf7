//! Helicopter parameters: the TOML file format and the SI parameter set the models use.
//!
//! The file keeps the units and stations of its sources (inches, degrees); [`HelicopterParams`]
//! holds SI units and radians, with every location already converted to body axes about the CG
//! (x forward, y right, z down, m).

use nalgebra::Vector3;
use serde::Deserialize;

/// Metres per inch.
const M_PER_IN: f64 = 0.0254;

/// A parameter set that failed to parse or validate.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// The text is not valid TOML for this schema (unknown key, wrong type, missing key).
    #[error("{source_name}: {message}")]
    Parse {
        /// File name or other label of the text.
        source_name: String,
        /// The parser's message, which names the key and the line.
        message: String,
    },
    /// A value parsed but is not physically meaningful.
    #[error("{source_name}: key `{key}`: {reason}")]
    Invalid {
        /// File name or other label of the text.
        source_name: String,
        /// Dotted key, e.g. `main_rotor.radius_m`.
        key: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
}

macro_rules! file_section {
    ($(#[$m:meta])* $name:ident { $($(#[$fm:meta])* $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name { $($(#[$fm])* pub $field: $ty),* }
    };
}

file_section!(
    /// `[mass]`: mass and inertia about the CG in body axes.
    MassFile { mass_kg: f64, ixx_kg_m2: f64, iyy_kg_m2: f64, izz_kg_m2: f64, ixz_kg_m2: f64 }
);
file_section!(
    /// `[cg]`: centre of gravity station.
    CgFile { station_in: f64, waterline_in: f64 }
);
file_section!(
    /// `[main_rotor]`.
    MainRotorFile {
        station_in: f64, waterline_in: f64, radius_m: f64, omega_rad_s: f64, blades: u32,
        chord_m: f64, lift_slope_per_rad: f64, twist_deg: f64, lock_number: f64,
        flap_frequency_ratio_sq: f64, flap_inertia_kg_m2: f64, profile_drag_delta0: f64,
        profile_drag_delta2: f64, shaft_tilt_deg: f64, inflow_rate_factor: f64,
        inflow_skew_gradient: bool, inflow_damping: f64, ground_effect: bool,
        #[serde(default)] compressibility_mach: Vec<f64>,
        #[serde(default)] compressibility_drag: Vec<f64>,
        #[serde(default)] dynamic_twist_speed_kt: Vec<f64>,
        #[serde(default)] dynamic_twist_gain_deg_per_lbf: Vec<f64>,
        #[serde(default)] dynamic_twist_root_fraction: Option<f64>,
    }
);
file_section!(
    /// `[tail_rotor]`.
    TailRotorFile {
        station_in: f64, waterline_in: f64, butt_line_in: f64, radius_m: f64, omega_rad_s: f64,
        solidity: f64, lift_slope_per_rad: f64, twist_deg: f64, delta3_deg: f64, cant_deg: f64,
        lock_number: f64, profile_drag_delta0: f64, downwash_factor: f64,
        fin_blockage_factor: f64, blockage_fade_speed_kt: f64,
    }
);
file_section!(
    /// `[fuselage]`.
    FuselageFile {
        station_in: f64, waterline_in: f64, plan_area_m2: f64, side_area_m2: f64, length_m: f64,
        downwash_factor: f64, cx_alpha_deg: Vec<f64>, cx: Vec<f64>, cz_alpha_deg: Vec<f64>,
        cz: Vec<f64>, cm_alpha_deg: Vec<f64>, cm: Vec<f64>, cn_beta_deg: Vec<f64>, cn: Vec<f64>,
        #[serde(default)] hub_drag_area_m2: f64,
        #[serde(default)] downwash_correction_beta_deg: Vec<f64>,
        #[serde(default)] downwash_correction_side_ft2: Vec<f64>,
        #[serde(default)] downwash_correction_roll_ft3: Vec<f64>,
        #[serde(default)] downwash_correction_pitch_ft3: Vec<f64>,
    }
);
file_section!(
    /// `[tailplane]`.
    TailplaneFile {
        station_in: f64, waterline_in: f64, area_m2: f64, lift_slope_per_rad: f64, cl_max: f64,
        incidence_deg: f64, schedule: bool, incidence_min_deg: f64, incidence_max_deg: f64,
        downwash_factor: f64, dynamic_pressure_ratio: f64,
        #[serde(default)] downwash_chi_deg: Vec<f64>, #[serde(default)] downwash_factors: Vec<f64>,
    }
);
file_section!(
    /// `[fin]`.
    FinFile {
        station_in: f64, waterline_in: f64, area_m2: f64, lift_slope_per_rad: f64, cl_max: f64,
        zero_lift_sideslip_deg: f64, dynamic_pressure_ratio: f64,
    }
);
file_section!(
    /// `[controls]`: TM-85890 gearings, travel, mixing and actuators.
    ControlsFile {
        collective_travel_in: f64, cyclic_half_travel_in: f64, pedal_half_travel_in: f64,
        collective_root_pitch_deg: f64, collective_gearing_deg_per_in: f64,
        longitudinal_gearing_deg_per_in: f64, longitudinal_collective_coupling: f64,
        longitudinal_pedal_coupling: f64, lateral_gearing_deg_per_in: f64,
        lateral_collective_coupling: f64, tail_rotor_pitch_centre_deg: f64,
        tail_rotor_gearing_deg_per_in: f64, tail_rotor_collective_coupling: f64,
        mixing_angle_rad: f64, actuator_time_constant_s: f64, pitch_bias_actuator: bool,
    }
);
file_section!(
    /// `[gear]`: landing-gear geometry (stations of the wheel contact points), struts, tyres,
    /// friction and the hard-landing limit.
    GearFile {
        main_wheel_station_in: f64, main_wheel_butt_line_in: f64, tail_wheel_station_in: f64,
        ground_line_waterline_in: f64, main_tyre_radius_m: f64, tail_tyre_radius_m: f64,
        main_stiffness_n_per_m: f64, tail_stiffness_n_per_m: f64,
        main_damping_n_s_per_m: f64, tail_damping_n_s_per_m: f64,
        main_stroke_m: f64, tail_stroke_m: f64, bottoming_stiffness_factor: f64,
        friction_static: f64, friction_dynamic: f64, rolling_resistance: f64,
        tangential_stiffness_n_per_m: f64, tangential_damping_n_s_per_m: f64,
        tail_wheel_locked: bool, hard_landing_sink_rate_m_s: f64,
    }
);
file_section!(
    /// `[scas]`: proportional stability augmentation.
    ScasFile { enabled: bool, k_theta: f64, k_q: f64, k_phi: f64, k_p: f64 }
);
/// `[sas]`: the UH-60A stability augmentation ([`crate::model::sas`]): whether it is on,
/// which channels, where the lateral accelerometer is, and the constants of
/// [`crate::model::sas::SAS_KEYS`] (all of them, each a number).
#[derive(Debug, Clone, Deserialize)]
pub struct SasFile {
    /// Engaged.
    pub enabled: bool,
    /// The digital channels (SAS 2).
    pub digital: bool,
    /// The analog channels (SAS 1).
    pub analog: bool,
    /// Lateral accelerometer station (in).
    pub accelerometer_station_in: f64,
    /// Lateral accelerometer waterline (in).
    pub accelerometer_waterline_in: f64,
    /// The block constants, by key.
    #[serde(flatten)]
    pub constants: std::collections::BTreeMap<String, toml::Value>,
}
file_section!(
    /// `[dynamics]`: which rotor, servo and rotor-speed models run. `model` picks a preset;
    /// each of `flap`, `inflow`, `servo`, `rotor_speed` overrides its part of the preset.
    DynamicsFile {
        model: ModelPreset,
        #[serde(default)] flap: Option<FlapModel>,
        #[serde(default)] inflow: Option<InflowModel>,
        #[serde(default)] servo: Option<ServoModel>,
        #[serde(default)] rotor_speed: Option<RotorSpeedModel>,
    }
);
file_section!(
    /// `[drive_train]`: rotor-speed degree of freedom, engines and their governor.
    DriveTrainFile {
        rotor_inertia_kg_m2: f64, engine_inertia_kg_m2: f64, gearbox_damping_n_m_s: f64,
        accessory_power_kw: f64, engines: u32, engine_power_max_kw: f64, engine_lag_s: f64,
        failed_engine_decay_s: f64, governor_kp_w_per_rad_s: f64, governor_ki_w_per_rad: f64,
        governor_kd_w_per_rad_s2: f64, torque_100pct_n_m: f64, minimum_rotor_speed_ratio: f64,
        primary_servo_s2: f64, primary_servo_s: f64,
    }
);

file_section!(
    /// `[pilot_station]`: where the pilot's head is (motion cues are computed there).
    PilotStationFile { station_in: f64, butt_line_in: f64, waterline_in: f64 }
);
file_section!(
    /// `[envelope]`: where the model is valid; a session stops when a state leaves it.
    EnvelopeFile {
        max_angular_rate_deg_s: f64, rotor_speed_min_pct: f64, rotor_speed_max_pct: f64,
        max_inflow_m_s: f64, max_thrust_coefficient_over_solidity: f64,
        max_main_rotor_power_kw: f64, max_airspeed_kt: f64,
    }
);

/// The model's validity envelope (SI): a session stops within a step of leaving it
/// ([`crate::model::Helicopter::envelope_exit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeParams {
    /// Largest body angular rate magnitude (rad/s).
    pub max_angular_rate: f64,
    /// Rotor speed range, as fractions of the reference speed.
    pub rotor_speed_ratio: [f64; 2],
    /// Largest magnitude of the uniform inflow λ0 ΩR (m/s).
    pub max_inflow: f64,
    /// Largest magnitude of the main rotor's CT/σ.
    pub max_ct_over_sigma: f64,
    /// Largest magnitude of the main-rotor shaft power (W).
    pub max_main_rotor_power: f64,
    /// Largest airspeed (m/s).
    pub max_airspeed: f64,
}

/// A named set of model choices (`[dynamics] model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelPreset {
    /// The seed thesis's model: quasi-steady flapping, Newton–Raphson uniform inflow with rate
    /// and skew gradients, 25 ms first-order actuators, constant rotor speed.
    Thesis,
    /// The model validated against UH-60A flight test: multiblade flap dynamics, Pitt–Peters
    /// inflow, GenHel's second-order primary servos, governed rotor speed with two engines.
    Flight,
}

impl ModelPreset {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelPreset::Thesis => "thesis",
            ModelPreset::Flight => "flight",
        }
    }
}

impl std::str::FromStr for ModelPreset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "thesis" => Ok(ModelPreset::Thesis),
            "flight" => Ok(ModelPreset::Flight),
            _ => Err(format!("unknown model '{s}': use 'thesis' or 'flight'")),
        }
    }
}

/// Blade flapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlapModel {
    /// The closed-form harmonic balance (no flap states; the thesis).
    QuasiSteady,
    /// Second-order multiblade coning and cyclic flap states (Padfield ch. 3).
    Multiblade,
}

/// Main-rotor inflow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InflowModel {
    /// Momentum-theory uniform inflow solved each evaluation, λ1 from rates and wake skew.
    Newton,
    /// Pitt–Peters three-state dynamic inflow (λ0, λ1s, λ1c).
    PittPeters,
}

/// Main-rotor blade-pitch actuators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServoModel {
    /// First order with `controls.actuator_time_constant_s` (thesis eq. 2-99).
    FirstOrder,
    /// GenHel's primary servo 1/(a2 s² + a1 s + 1) on θ0, θ1s, θ1c (`drive_train.primary_servo_*`).
    Genhel,
}

/// Rotor speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorSpeedModel {
    /// Ω fixed at `main_rotor.omega_rad_s`.
    Constant,
    /// Ω a state: drive-train inertia, engines, power-turbine governor.
    Governed,
}

/// The model choices in force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DynamicsParams {
    /// The preset named in the file.
    pub preset: ModelPreset,
    /// Flapping.
    pub flap: FlapModel,
    /// Inflow.
    pub inflow: InflowModel,
    /// Main-rotor actuators.
    pub servo: ServoModel,
    /// Rotor speed.
    pub rotor_speed: RotorSpeedModel,
}

impl DynamicsParams {
    /// Every part as the preset has it.
    pub fn preset(preset: ModelPreset) -> Self {
        match preset {
            ModelPreset::Thesis => Self {
                preset,
                flap: FlapModel::QuasiSteady,
                inflow: InflowModel::Newton,
                servo: ServoModel::FirstOrder,
                rotor_speed: RotorSpeedModel::Constant,
            },
            ModelPreset::Flight => Self {
                preset,
                flap: FlapModel::Multiblade,
                inflow: InflowModel::PittPeters,
                servo: ServoModel::Genhel,
                rotor_speed: RotorSpeedModel::Governed,
            },
        }
    }

    /// Whether every part is the thesis's (no rotor, servo-rate or engine states).
    pub fn is_thesis(&self) -> bool {
        self.flap == FlapModel::QuasiSteady
            && self.inflow == InflowModel::Newton
            && self.servo == ServoModel::FirstOrder
            && self.rotor_speed == RotorSpeedModel::Constant
    }
}

/// Drive train, engines and governor (SI).
#[derive(Debug, Clone)]
pub struct DriveTrainParams {
    /// Rotor, hub, gearbox and tail-drive inertia at rotor speed (kg m²).
    pub rotor_inertia: f64,
    /// Inertia each engaged engine adds at rotor speed (kg m²).
    pub engine_inertia: f64,
    /// Gearbox damping (N m s).
    pub gearbox_damping: f64,
    /// Accessory power at the reference rotor speed (W).
    pub accessory_power: f64,
    /// Number of engines.
    pub engines: usize,
    /// Sea-level maximum power per engine (W); scaled with ρ/ρ0 in flight.
    pub engine_power_max: f64,
    /// Engine first-order lag (s).
    pub engine_lag: f64,
    /// Decay time of a failed engine's power (s).
    pub failed_engine_decay: f64,
    /// Governor proportional gain per engine (W per rad/s of droop).
    pub governor_kp: f64,
    /// Governor integral gain per engine (W per rad of integrated droop).
    pub governor_ki: f64,
    /// Governor derivative gain per engine (W per rad/s² of rotor acceleration).
    pub governor_kd: f64,
    /// Engine torque at 100 % on the torque gauge, at rotor speed (N m).
    pub torque_100pct: f64,
    /// Rotor speed ratio Ω/Ωref below which the rotor is held from slowing further.
    pub minimum_rotor_speed_ratio: f64,
    /// Primary servo a2 (s²) in 1/(a2 s² + a1 s + 1).
    pub servo_a2: f64,
    /// Primary servo a1 (s).
    pub servo_a1: f64,
}

/// The whole parameter file, as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[expect(
    missing_docs,
    reason = "one field per TOML section, documented on the section types"
)]
pub struct ParamsFile {
    pub mass: MassFile,
    pub cg: CgFile,
    pub main_rotor: MainRotorFile,
    pub tail_rotor: TailRotorFile,
    pub fuselage: FuselageFile,
    pub tailplane: TailplaneFile,
    pub fin: FinFile,
    pub controls: ControlsFile,
    pub scas: ScasFile,
    #[serde(default)]
    pub sas: Option<SasFile>,
    pub gear: GearFile,
    pub dynamics: DynamicsFile,
    pub drive_train: DriveTrainFile,
    pub envelope: EnvelopeFile,
    pub pilot_station: PilotStationFile,
}

/// A 1-D table for linear interpolation, breakpoints in radians (or the unit its keys name).
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    /// Strictly increasing breakpoints (rad, or the unit its keys name: Mach number for the
    /// compressibility drag).
    pub x: Vec<f64>,
    /// Values at the breakpoints.
    pub y: Vec<f64>,
}

impl Table1 {
    /// Linear interpolation, holding the end values outside the range.
    pub fn eval(&self, x: f64) -> f64 {
        let (xs, ys) = (self.x.as_slice(), self.y.as_slice());
        let n = xs.len();
        if x <= xs[0] {
            return ys[0];
        }
        if x >= xs[n - 1] {
            return ys[n - 1];
        }
        // The first breakpoint > x (1 <= i <= n-1 here, as xs[n-1] > x): a forward scan, which
        // beats a binary search on the model's tables of at most a dozen points. A NaN fails
        // every comparison, stops at i = 1 and comes out as NaN through `t`.
        // Past the middle breakpoint the answer is past it too: one comparison halves the
        // scan in the upper half (the fuselage's angles sit near +90° in hover).
        let mid = n / 2;
        let mut i = if x >= xs[mid] { mid + 1 } else { 1 };
        while xs[i] <= x {
            i += 1;
        }
        let (x0, x1) = (xs[i - 1], xs[i]);
        let t = (x - x0) / (x1 - x0);
        ys[i - 1] + t * (ys[i] - ys[i - 1])
    }
}

/// Mass properties.
#[derive(Debug, Clone)]
pub struct MassParams {
    /// Mass m (kg).
    pub mass: f64,
    /// Ixx (kg m²).
    pub ixx: f64,
    /// Iyy (kg m²).
    pub iyy: f64,
    /// Izz (kg m²).
    pub izz: f64,
    /// Ixz (kg m²), Padfield sign: the inertia tensor holds −Ixz off the diagonal.
    pub ixz: f64,
}

/// Main-rotor parameters (SI).
#[derive(Debug, Clone)]
pub struct MainRotorParams {
    /// Hub position relative to the CG, body axes (m).
    pub hub_body: Vector3<f64>,
    /// Radius R (m).
    pub radius: f64,
    /// Rotor speed Ω (rad/s).
    pub omega: f64,
    /// Number of blades Nb.
    pub blades: f64,
    /// Solidity s = Nb c / (π R).
    pub solidity: f64,
    /// Lift-curve slope a0 (1/rad).
    pub lift_slope: f64,
    /// Linear twist θtw (rad), root to tip.
    pub twist: f64,
    /// Lock number γ at sea-level ISA density (scaled with ρ/ρ0 in flight).
    pub lock_number: f64,
    /// Flap frequency ratio squared λβ².
    pub flap_frequency_ratio_sq: f64,
    /// Hub stiffness per blade Kβ = (λβ² − 1) Iβ Ω² (N m/rad).
    pub hub_stiffness: f64,
    /// Profile drag δ0.
    pub delta0: f64,
    /// Lift-dependent profile drag δ2.
    pub delta2: f64,
    /// Forward shaft tilt γs (rad).
    pub shaft_tilt: f64,
    /// k in λ1c = k q̄, λ1s = k p̄.
    pub inflow_rate_factor: f64,
    /// Whether the wake-skew longitudinal inflow gradient λ1c = λ0 tan(χ/2) (Coleman) is added.
    pub inflow_skew_gradient: bool,
    /// Newton–Raphson damping on λ0.
    pub inflow_damping: f64,
    /// Whether ground effect is modelled.
    pub ground_effect: bool,
    /// Optional blade-section drag increment Δcd against Mach number (`compressibility_mach`,
    /// `compressibility_drag`): the drag rise of the advancing side (see
    /// `model::compressibility`); `None`: no Mach dependence (the thesis's rotor).
    pub compressibility_drag: Option<Table1>,
    /// Optional elastic ("dynamic") blade twist driven by the blade's lift (`dynamic_twist_*`;
    /// see [`DynamicTwist`]); `None`: rigid blades (the thesis's rotor).
    pub dynamic_twist: Option<DynamicTwist>,
}

/// GenHel's dynamic twist (CR-166309 pp. 5.1-24, 5.1-49, as transcribed by jgaston93/eyas
/// `data/uh60a/genhel/dynamic_twist_5_1.txt` and implemented in terragord7/J-GenHel): the
/// blades twist elastically under their load, θ_e(r) = θ_tip (f + (1 − f) sin(π r / 2R)),
/// θ_tip = K(V) F_P0, added to every blade's pitch.
/// - F_P0 is the blade's mean aerodynamic force, |(F_P, F_T)| per blade. Here it is the thrust
///   over the blade count: the in-plane force would add about 0.5 % to the magnitude in hover
///   (an estimate, not measured: the torque over 0.7 R per blade is a tenth of the lift).
/// - K(V) is scheduled on the equivalent airspeed (J-GenHel's `Veq`; eyas uses the true
///   airspeed).
/// - GenHel lags the force (J-GenHel: 0.05 s, eyas: 0.01 s, "a numerical choice"); here the
///   twist is in equilibrium with the thrust it produces, solved exactly (the main rotor's
///   evaluation).
/// - The cyclic twist terms (K_FPC, K_FPS) are zero in CR-166309 and not modelled.
/// - The controls' blade angles (the trim table's θ0.75, the recording's) are the rigid
///   blade's; the elastic part is [`MainRotorOutput::tip_twist`](super::MainRotorOutput)
///   (not recorded).
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicTwist {
    /// K (rad of tip twist per newton of blade lift) against airspeed (m/s).
    pub gain: Table1,
    /// The mode shape's value at the root, f (its tip value is 1).
    pub root_fraction: f64,
}

impl DynamicTwist {
    /// The linear twist distribution (root offset, twist) per unit of tip twist that has the
    /// same thrust and flap moments as the mode shape, ∫ r² θ dr and ∫ r³ θ dr: the closed
    /// form integrates θ0 + r θtw against exactly these two weights in its thrust and coning
    /// terms. The forces and the µ-terms weight r and r⁰ too, so there the fit is an
    /// approximation: for GenHel's f = 0.28 it is 0.510 + 0.542 r/R, off the mode shape by
    /// 0.23 θ_tip at the root, 0.12 at 0.2 R, 0.03 at 0.75 R and 0.05 at the tip.
    pub fn linear_equivalent(&self) -> (f64, f64) {
        let f = self.root_fraction;
        let a = std::f64::consts::FRAC_PI_2;
        // ∫₀¹ r² sin(a r) dr and ∫₀¹ r³ sin(a r) dr with cos a = 0, sin a = 1.
        let s2 = 2.0 / (a * a) - 2.0 / (a * a * a);
        let s3 = 3.0 / (a * a) - 6.0 / (a * a * a * a);
        let i2 = f / 3.0 + (1.0 - f) * s2;
        let i3 = f / 4.0 + (1.0 - f) * s3;
        // α/3 + β/4 = i2, α/4 + β/5 = i3.
        let det = 1.0 / 15.0 - 1.0 / 16.0;
        let alpha = (i2 / 5.0 - i3 / 4.0) / det;
        let beta = (i3 / 3.0 - i2 / 4.0) / det;
        (alpha, beta)
    }
}

/// Tail-rotor parameters (SI).
#[derive(Debug, Clone)]
pub struct TailRotorParams {
    /// Hub position relative to the CG, body axes (m).
    pub hub_body: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
    /// Rotor speed (rad/s).
    pub omega: f64,
    /// Solidity.
    pub solidity: f64,
    /// Lift-curve slope (1/rad).
    pub lift_slope: f64,
    /// Linear twist (rad).
    pub twist: f64,
    /// tan δ3, pitch-flap coupling k3.
    pub k3: f64,
    /// Cant angle Γ (rad): thrust points right and Γ up.
    pub cant: f64,
    /// Lock number at sea-level ISA density (scaled with ρ/ρ0 in flight).
    pub lock_number: f64,
    /// Profile drag δ0T.
    pub delta0: f64,
    /// Main-rotor downwash factor kλT.
    pub downwash_factor: f64,
    /// Thrust factor for fin blockage in hover.
    pub fin_blockage_factor: f64,
    /// Airspeed at which the blockage has faded out (m/s).
    pub blockage_fade_speed: f64,
}

/// Fuselage parameters (SI).
#[derive(Debug, Clone)]
pub struct FuselageParams {
    /// Aerodynamic reference point relative to the CG, body axes (m).
    pub ref_body: Vector3<f64>,
    /// Plan area Sp (m²).
    pub plan_area: f64,
    /// Side area Ss (m²).
    pub side_area: f64,
    /// Reference length lf (m).
    pub length: f64,
    /// Main-rotor downwash factor kλf.
    pub downwash_factor: f64,
    /// Cx(αF).
    pub cx: Table1,
    /// Cz(αF).
    pub cz: Table1,
    /// Cm(αF).
    pub cm: Table1,
    /// Cn(βF).
    pub cn: Table1,
    /// Drag area of what the fuselage tables leave out and sits at the main-rotor hub (hub,
    /// pylon, …), f (m²): D = ½ρ|V|V f along the air velocity, applied at `hub_body`.
    pub hub_drag_area: f64,
    /// Main-rotor hub relative to the CG, body axes (m).
    pub hub_body: Vector3<f64>,
    /// GenHel's main-rotor downwash correction terms, when the file gives them.
    pub downwash_correction: Option<DownwashCorrection>,
}

/// GenHel's main-rotor downwash correction terms (CR-166309 §5.10.5, p. 5.10-19): Sikorsky's
/// empirical side force, rolling and pitching moments from rotor-on wind-tunnel and flight
/// data, for the main rotor's wake swirl on the empennage. Each is a coefficient against the
/// fuselage sideslip βF times the free-stream dynamic pressure ½ρV², added at the CG in body
/// axes; the tables hold their end values beyond their range (GenHel: beyond ±30°).
#[derive(Debug, Clone)]
pub struct DownwashCorrection {
    /// Side force per unit dynamic pressure (m², + right) against βF (rad).
    pub side: Table1,
    /// Rolling moment per unit dynamic pressure (m³, + right wing down) against βF (rad).
    pub roll: Table1,
    /// Pitching moment per unit dynamic pressure (m³, + nose up) against βF (rad).
    pub pitch: Table1,
}

/// Horizontal stabilator parameters (SI).
#[derive(Debug, Clone)]
pub struct TailplaneParams {
    /// Aerodynamic centre relative to the CG, body axes (m).
    pub ac_body: Vector3<f64>,
    /// Area (m²).
    pub area: f64,
    /// Lift-curve slope (1/rad).
    pub lift_slope: f64,
    /// Maximum |CL|.
    pub cl_max: f64,
    /// Fixed incidence (rad, + trailing edge down), used when the schedule is off.
    pub incidence: f64,
    /// Whether the UH-60 stabilator schedule sets the incidence.
    pub schedule: bool,
    /// Incidence limits (rad).
    pub incidence_min: f64,
    /// Incidence limits (rad).
    pub incidence_max: f64,
    /// Main-rotor downwash factor kλtp inside the wake window.
    pub downwash_factor: f64,
    /// The main-rotor downwash factor against wake skew χ (rad), when the file gives one
    /// (`downwash_chi_deg`, `downwash_factors`): it replaces `downwash_factor` and the wake
    /// window.
    pub downwash_table: Option<Table1>,
    /// Dynamic-pressure ratio ηtp at the tailplane.
    pub dynamic_pressure_ratio: f64,
}

/// Vertical fin parameters (SI).
#[derive(Debug, Clone)]
pub struct FinParams {
    /// Aerodynamic centre relative to the CG, body axes (m).
    pub ac_body: Vector3<f64>,
    /// Area (m²).
    pub area: f64,
    /// Lift-curve slope (1/rad).
    pub lift_slope: f64,
    /// Maximum |CL|.
    pub cl_max: f64,
    /// Zero-lift sideslip βfn0 (rad).
    pub zero_lift_sideslip: f64,
    /// Dynamic-pressure ratio ηfn at the fin.
    pub dynamic_pressure_ratio: f64,
}

/// Control gearings (SI: radians, inches of stick kept as the gearing's unit).
#[derive(Debug, Clone)]
pub struct ControlParams {
    /// Collective travel (in).
    pub collective_travel_in: f64,
    /// Cyclic half travel (in).
    pub cyclic_half_travel_in: f64,
    /// Pedal half travel (in).
    pub pedal_half_travel_in: f64,
    /// Root collective pitch at the bottom (rad).
    pub collective_root_pitch: f64,
    /// Collective gearing (rad/in).
    pub collective_gearing: f64,
    /// Longitudinal gearing (rad/in).
    pub lon_gearing: f64,
    /// Longitudinal coupling to collective (in/in).
    pub lon_collective_coupling: f64,
    /// Longitudinal coupling to pedal (in/in).
    pub lon_pedal_coupling: f64,
    /// Lateral gearing (rad/in).
    pub lat_gearing: f64,
    /// Lateral coupling to collective (in/in).
    pub lat_collective_coupling: f64,
    /// Tail-rotor pitch at pedal centre with collective down (rad).
    pub tr_pitch_centre: f64,
    /// Tail-rotor gearing (rad/in).
    pub tr_gearing: f64,
    /// Tail-rotor coupling to collective (in/in).
    pub tr_collective_coupling: f64,
    /// Cyclic mixing angle Ψf (rad).
    pub mixing_angle: f64,
    /// Actuator time constant τ (s).
    pub actuator_tau: f64,
    /// Whether the TM-85890 pitch-bias actuator (Fig. 11) is active.
    pub pitch_bias_actuator: bool,
    /// SCAS on/off.
    pub scas_enabled: bool,
    /// SCAS gain kθ (rad/rad).
    pub k_theta: f64,
    /// SCAS gain kq (rad/(rad/s)).
    pub k_q: f64,
    /// SCAS gain kφ (rad/rad).
    pub k_phi: f64,
    /// SCAS gain kp (rad/(rad/s)).
    pub k_p: f64,
}

/// One wheel and its strut (SI, body axes about the CG).
#[derive(Debug, Clone)]
pub struct WheelParams {
    /// Name: `left_main`, `right_main`, `tail`.
    pub name: &'static str,
    /// Contact point on the static ground line (m).
    pub static_contact_body: Vector3<f64>,
    /// Centre of the tyre sphere with the strut fully extended (m).
    pub centre_body: Vector3<f64>,
    /// Tyre radius (m).
    pub radius: f64,
    /// Strut + tyre stiffness (N/m).
    pub stiffness: f64,
    /// Strut damping (N s/m).
    pub damping: f64,
    /// Stroke before the strut bottoms (m).
    pub stroke: f64,
    /// Extra stiffness once bottomed (N/m).
    pub bottoming_stiffness: f64,
    /// Whether the wheel has a brake (the mains).
    pub brakes: bool,
}

/// Landing gear (body axes about the CG, m; SI).
#[derive(Debug, Clone)]
pub struct GearParams {
    /// Left main, right main, tail wheel.
    pub wheels: [WheelParams; 3],
    /// Height of the CG above the wheel contact points (m), level attitude.
    pub cg_above_wheels: f64,
    /// Static friction coefficient μ_s.
    pub friction_static: f64,
    /// Sliding friction coefficient μ_d.
    pub friction_dynamic: f64,
    /// Rolling-resistance coefficient μ_r of a free main wheel.
    pub rolling_resistance: f64,
    /// Tangential (tyre) stiffness while sticking (N/m).
    pub tangential_stiffness: f64,
    /// Tangential damping while sticking (N s/m).
    pub tangential_damping: f64,
    /// Whether the tail wheel is locked (resists rolling sideways and along).
    pub tail_wheel_locked: bool,
    /// Touchdown sink rate above which a landing is hard (m/s).
    pub hard_landing_sink_rate: f64,
}

/// Every parameter the model uses, in SI units and body axes.
#[derive(Debug, Clone)]
pub struct HelicopterParams {
    /// Mass and inertia.
    pub mass: MassParams,
    /// Main rotor.
    pub main_rotor: MainRotorParams,
    /// Tail rotor.
    pub tail_rotor: TailRotorParams,
    /// Fuselage.
    pub fuselage: FuselageParams,
    /// Horizontal stabilator.
    pub tailplane: TailplaneParams,
    /// Vertical fin.
    pub fin: FinParams,
    /// Controls.
    pub controls: ControlParams,
    /// The UH-60A SAS, when the file has a `[sas]` section (engaged or not).
    pub sas: Option<super::sas::SasParams>,
    /// Landing gear.
    pub gear: GearParams,
    /// Model choices.
    pub dynamics: DynamicsParams,
    /// Drive train and engines.
    pub drive_train: DriveTrainParams,
    /// Validity envelope.
    pub envelope: EnvelopeParams,
    /// The pilot's head relative to the CG, body axes (m): where motion cues are felt.
    pub pilot_station: Vector3<f64>,
}

/// The bundled UH-60A parameter file (TM-85890 configuration).
pub const UH60A_TOML: &str = include_str!("../../assets/helicopters/uh60a.toml");

/// The bundled UH-60A of Ballin's flight test (TM-88360): `uh60a.toml` with GenHel's collective
/// rigging and the whole aircraft's drag (the file's header says what and why).
pub const UH60A_BALLIN_TOML: &str = include_str!("../../assets/helicopters/uh60a-ballin.toml");

impl HelicopterParams {
    /// The bundled UH-60A (TM-85890, 16,400 lb).
    pub fn uh60a() -> Self {
        // The bundled file is validated by the test suite (tests/sim/assets.rs); a failure here
        // is a build defect, not user input.
        Self::from_toml_str(UH60A_TOML, "assets/helicopters/uh60a.toml")
            .unwrap_or_else(|e| panic!("bundled parameter file is invalid: {e}"))
    }

    /// Parses and validates a parameter file; `source_name` labels errors (usually the path).
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, ParamsError> {
        Self::from_toml_str_with_cg(text, source_name, None, None)
    }

    /// As [`HelicopterParams::from_toml_str`], with the CG moved to this station and
    /// waterline (in; `None`: the file's) before the stations are turned into body axes.
    pub fn from_toml_str_with_cg(
        text: &str,
        source_name: &str,
        cg_station_in: Option<f64>,
        cg_waterline_in: Option<f64>,
    ) -> Result<Self, ParamsError> {
        let mut file: ParamsFile = toml::from_str(text).map_err(|e| ParamsError::Parse {
            source_name: source_name.to_string(),
            message: crate::io::files::excerpt(&e.to_string(), 600),
        })?;
        if let Some(s) = cg_station_in {
            file.cg.station_in = s;
        }
        if let Some(w) = cg_waterline_in {
            file.cg.waterline_in = w;
        }
        Self::from_file(&file, source_name)
    }

    /// Converts a parsed file to SI and validates it.
    pub fn from_file(f: &ParamsFile, source_name: &str) -> Result<Self, ParamsError> {
        let v = Validator { source_name };
        let deg = f64::to_radians;
        let cg = (&f.cg.station_in, &f.cg.waterline_in);
        v.finite("cg.station_in", f.cg.station_in)?;
        v.finite("cg.waterline_in", f.cg.waterline_in)?;
        let body = |sta: f64, bl: f64, wl: f64| {
            Vector3::new(
                (cg.0 - sta) * M_PER_IN,
                bl * M_PER_IN,
                (cg.1 - wl) * M_PER_IN,
            )
        };

        let m = &f.mass;
        // Sizes of any helicopter, from a small unmanned one to the heaviest lifter (Mi-26:
        // 56 t, 16 m rotor, 8 blades), with room: outside them the number is a unit or
        // exponent slip, which would surface only as a trim that does not converge.
        v.range("mass.mass_kg", m.mass_kg, 10.0, 200_000.0)?;
        v.positive("mass.ixx_kg_m2", m.ixx_kg_m2)?;
        v.positive("mass.iyy_kg_m2", m.iyy_kg_m2)?;
        v.positive("mass.izz_kg_m2", m.izz_kg_m2)?;
        v.finite("mass.ixz_kg_m2", m.ixz_kg_m2)?;
        if m.ixz_kg_m2 * m.ixz_kg_m2 >= m.ixx_kg_m2 * m.izz_kg_m2 {
            return Err(v.invalid(
                "mass.ixz_kg_m2",
                "Ixz^2 must be below Ixx*Izz (positive-definite inertia)",
            ));
        }

        let r = &f.main_rotor;
        v.finite("main_rotor.station_in", r.station_in)?;
        v.finite("main_rotor.waterline_in", r.waterline_in)?;
        v.range("main_rotor.radius_m", r.radius_m, 0.3, 30.0)?;
        v.positive("main_rotor.omega_rad_s", r.omega_rad_s)?;
        v.tip_speed("main_rotor", r.omega_rad_s, r.radius_m)?;
        if !(2..=8).contains(&r.blades) {
            return Err(v.invalid(
                "main_rotor.blades",
                &format!("must be 2 to 8, got {}", r.blades),
            ));
        }
        v.positive("main_rotor.chord_m", r.chord_m)?;
        v.positive("main_rotor.lift_slope_per_rad", r.lift_slope_per_rad)?;
        v.range("main_rotor.twist_deg", r.twist_deg, -40.0, 40.0)?;
        v.positive("main_rotor.lock_number", r.lock_number)?;
        v.range(
            "main_rotor.flap_frequency_ratio_sq",
            r.flap_frequency_ratio_sq,
            1.0,
            2.0,
        )?;
        v.positive("main_rotor.flap_inertia_kg_m2", r.flap_inertia_kg_m2)?;
        v.range(
            "main_rotor.profile_drag_delta0",
            r.profile_drag_delta0,
            0.0,
            0.1,
        )?;
        v.range(
            "main_rotor.profile_drag_delta2",
            r.profile_drag_delta2,
            0.0,
            1000.0,
        )?;
        v.range("main_rotor.shaft_tilt_deg", r.shaft_tilt_deg, -15.0, 15.0)?;
        v.range(
            "main_rotor.inflow_rate_factor",
            r.inflow_rate_factor,
            0.0,
            1.0,
        )?;
        v.range("main_rotor.inflow_damping", r.inflow_damping, 0.05, 1.0)?;
        let omega = r.omega_rad_s;
        let main_rotor = MainRotorParams {
            hub_body: body(r.station_in, 0.0, r.waterline_in),
            radius: r.radius_m,
            omega,
            blades: f64::from(r.blades),
            solidity: f64::from(r.blades) * r.chord_m / (std::f64::consts::PI * r.radius_m),
            lift_slope: r.lift_slope_per_rad,
            twist: deg(r.twist_deg),
            lock_number: r.lock_number,
            flap_frequency_ratio_sq: r.flap_frequency_ratio_sq,
            hub_stiffness: (r.flap_frequency_ratio_sq - 1.0) * r.flap_inertia_kg_m2 * omega * omega,
            delta0: r.profile_drag_delta0,
            delta2: r.profile_drag_delta2,
            shaft_tilt: deg(r.shaft_tilt_deg),
            inflow_rate_factor: r.inflow_rate_factor,
            inflow_skew_gradient: r.inflow_skew_gradient,
            inflow_damping: r.inflow_damping,
            ground_effect: r.ground_effect,
            compressibility_drag: v.optional_table(
                (
                    "main_rotor.compressibility_mach",
                    &r.compressibility_mach,
                    Some((0.0, 2.0)),
                ),
                (
                    "main_rotor.compressibility_drag",
                    &r.compressibility_drag,
                    (0.0, 1.0),
                ),
                false,
            )?,
            dynamic_twist: v.dynamic_twist(r)?,
        };

        let t = &f.tail_rotor;
        for (k, x) in [
            ("tail_rotor.station_in", t.station_in),
            ("tail_rotor.waterline_in", t.waterline_in),
            ("tail_rotor.butt_line_in", t.butt_line_in),
        ] {
            v.finite(k, x)?;
        }
        v.range("tail_rotor.radius_m", t.radius_m, 0.05, 10.0)?;
        v.positive("tail_rotor.omega_rad_s", t.omega_rad_s)?;
        v.tip_speed("tail_rotor", t.omega_rad_s, t.radius_m)?;
        v.range("tail_rotor.solidity", t.solidity, 0.01, 0.5)?;
        v.positive("tail_rotor.lift_slope_per_rad", t.lift_slope_per_rad)?;
        v.range("tail_rotor.twist_deg", t.twist_deg, -40.0, 40.0)?;
        v.range("tail_rotor.delta3_deg", t.delta3_deg, 0.0, 60.0)?;
        v.range("tail_rotor.cant_deg", t.cant_deg, -45.0, 45.0)?;
        v.positive("tail_rotor.lock_number", t.lock_number)?;
        v.range(
            "tail_rotor.profile_drag_delta0",
            t.profile_drag_delta0,
            0.0,
            0.1,
        )?;
        v.range("tail_rotor.downwash_factor", t.downwash_factor, 0.0, 3.0)?;
        v.range(
            "tail_rotor.fin_blockage_factor",
            t.fin_blockage_factor,
            0.5,
            1.0,
        )?;
        v.positive(
            "tail_rotor.blockage_fade_speed_kt",
            t.blockage_fade_speed_kt,
        )?;
        let tail_rotor = TailRotorParams {
            hub_body: body(t.station_in, t.butt_line_in, t.waterline_in),
            radius: t.radius_m,
            omega: t.omega_rad_s,
            solidity: t.solidity,
            lift_slope: t.lift_slope_per_rad,
            twist: deg(t.twist_deg),
            k3: deg(t.delta3_deg).tan(),
            cant: deg(t.cant_deg),
            lock_number: t.lock_number,
            delta0: t.profile_drag_delta0,
            downwash_factor: t.downwash_factor,
            fin_blockage_factor: t.fin_blockage_factor,
            blockage_fade_speed: t.blockage_fade_speed_kt * crate::io::units::MPS_PER_KT,
        };

        let fu = &f.fuselage;
        v.finite("fuselage.station_in", fu.station_in)?;
        v.finite("fuselage.waterline_in", fu.waterline_in)?;
        v.positive("fuselage.plan_area_m2", fu.plan_area_m2)?;
        v.positive("fuselage.side_area_m2", fu.side_area_m2)?;
        v.positive("fuselage.length_m", fu.length_m)?;
        v.range("fuselage.downwash_factor", fu.downwash_factor, 0.0, 3.0)?;
        v.range("fuselage.hub_drag_area_m2", fu.hub_drag_area_m2, 0.0, 20.0)?;
        let fuselage = FuselageParams {
            ref_body: body(fu.station_in, 0.0, fu.waterline_in),
            plan_area: fu.plan_area_m2,
            side_area: fu.side_area_m2,
            length: fu.length_m,
            downwash_factor: fu.downwash_factor,
            cx: v.table(
                ("fuselage.cx_alpha_deg", &fu.cx_alpha_deg),
                ("fuselage.cx", &fu.cx),
            )?,
            cz: v.table(
                ("fuselage.cz_alpha_deg", &fu.cz_alpha_deg),
                ("fuselage.cz", &fu.cz),
            )?,
            cm: v.table(
                ("fuselage.cm_alpha_deg", &fu.cm_alpha_deg),
                ("fuselage.cm", &fu.cm),
            )?,
            cn: v.table(
                ("fuselage.cn_beta_deg", &fu.cn_beta_deg),
                ("fuselage.cn", &fu.cn),
            )?,
            hub_drag_area: fu.hub_drag_area_m2,
            hub_body: body(f.main_rotor.station_in, 0.0, f.main_rotor.waterline_in),
            downwash_correction: v.downwash_correction(fu)?,
        };

        let tp = &f.tailplane;
        v.finite("tailplane.station_in", tp.station_in)?;
        v.finite("tailplane.waterline_in", tp.waterline_in)?;
        v.positive("tailplane.area_m2", tp.area_m2)?;
        v.positive("tailplane.lift_slope_per_rad", tp.lift_slope_per_rad)?;
        v.range("tailplane.cl_max", tp.cl_max, 0.1, 3.0)?;
        v.range("tailplane.incidence_deg", tp.incidence_deg, -45.0, 45.0)?;
        v.range(
            "tailplane.incidence_min_deg",
            tp.incidence_min_deg,
            -45.0,
            45.0,
        )?;
        v.range(
            "tailplane.incidence_max_deg",
            tp.incidence_max_deg,
            tp.incidence_min_deg,
            45.0,
        )?;
        v.range("tailplane.downwash_factor", tp.downwash_factor, 0.0, 3.0)?;
        v.range(
            "tailplane.dynamic_pressure_ratio",
            tp.dynamic_pressure_ratio,
            0.0,
            2.0,
        )?;
        let tailplane = TailplaneParams {
            ac_body: body(tp.station_in, 0.0, tp.waterline_in),
            area: tp.area_m2,
            lift_slope: tp.lift_slope_per_rad,
            cl_max: tp.cl_max,
            incidence: deg(tp.incidence_deg),
            schedule: tp.schedule,
            incidence_min: deg(tp.incidence_min_deg),
            incidence_max: deg(tp.incidence_max_deg),
            downwash_factor: tp.downwash_factor,
            downwash_table: v.optional_table(
                ("tailplane.downwash_chi_deg", &tp.downwash_chi_deg, None),
                (
                    "tailplane.downwash_factors",
                    &tp.downwash_factors,
                    (0.0, 3.0),
                ),
                true,
            )?,
            dynamic_pressure_ratio: tp.dynamic_pressure_ratio,
        };

        let fi = &f.fin;
        v.finite("fin.station_in", fi.station_in)?;
        v.finite("fin.waterline_in", fi.waterline_in)?;
        v.positive("fin.area_m2", fi.area_m2)?;
        v.positive("fin.lift_slope_per_rad", fi.lift_slope_per_rad)?;
        v.range("fin.cl_max", fi.cl_max, 0.1, 3.0)?;
        v.range(
            "fin.zero_lift_sideslip_deg",
            fi.zero_lift_sideslip_deg,
            -20.0,
            20.0,
        )?;
        v.range(
            "fin.dynamic_pressure_ratio",
            fi.dynamic_pressure_ratio,
            0.0,
            2.0,
        )?;
        let fin = FinParams {
            ac_body: body(fi.station_in, 0.0, fi.waterline_in),
            area: fi.area_m2,
            lift_slope: fi.lift_slope_per_rad,
            cl_max: fi.cl_max,
            zero_lift_sideslip: deg(fi.zero_lift_sideslip_deg),
            dynamic_pressure_ratio: fi.dynamic_pressure_ratio,
        };

        let c = &f.controls;
        v.positive("controls.collective_travel_in", c.collective_travel_in)?;
        v.positive("controls.cyclic_half_travel_in", c.cyclic_half_travel_in)?;
        v.positive("controls.pedal_half_travel_in", c.pedal_half_travel_in)?;
        // The cyclic mixing phase: the UH-60A's is 10°; beyond ±45° lateral and longitudinal
        // would trade places.
        v.range(
            "controls.mixing_angle_rad",
            c.mixing_angle_rad,
            -std::f64::consts::FRAC_PI_4,
            std::f64::consts::FRAC_PI_4,
        )?;
        for (k, x) in [
            (
                "controls.collective_root_pitch_deg",
                c.collective_root_pitch_deg,
            ),
            (
                "controls.collective_gearing_deg_per_in",
                c.collective_gearing_deg_per_in,
            ),
            (
                "controls.longitudinal_gearing_deg_per_in",
                c.longitudinal_gearing_deg_per_in,
            ),
            (
                "controls.longitudinal_collective_coupling",
                c.longitudinal_collective_coupling,
            ),
            (
                "controls.longitudinal_pedal_coupling",
                c.longitudinal_pedal_coupling,
            ),
            (
                "controls.lateral_gearing_deg_per_in",
                c.lateral_gearing_deg_per_in,
            ),
            (
                "controls.lateral_collective_coupling",
                c.lateral_collective_coupling,
            ),
            (
                "controls.tail_rotor_pitch_centre_deg",
                c.tail_rotor_pitch_centre_deg,
            ),
            (
                "controls.tail_rotor_gearing_deg_per_in",
                c.tail_rotor_gearing_deg_per_in,
            ),
            (
                "controls.tail_rotor_collective_coupling",
                c.tail_rotor_collective_coupling,
            ),
            ("scas.k_theta", f.scas.k_theta),
            ("scas.k_q", f.scas.k_q),
            ("scas.k_phi", f.scas.k_phi),
            ("scas.k_p", f.scas.k_p),
        ] {
            v.finite(k, x)?;
        }
        v.range(
            "controls.actuator_time_constant_s",
            c.actuator_time_constant_s,
            1e-3,
            1.0,
        )?;
        let controls = ControlParams {
            collective_travel_in: c.collective_travel_in,
            cyclic_half_travel_in: c.cyclic_half_travel_in,
            pedal_half_travel_in: c.pedal_half_travel_in,
            collective_root_pitch: deg(c.collective_root_pitch_deg),
            collective_gearing: deg(c.collective_gearing_deg_per_in),
            lon_gearing: deg(c.longitudinal_gearing_deg_per_in),
            lon_collective_coupling: c.longitudinal_collective_coupling,
            lon_pedal_coupling: c.longitudinal_pedal_coupling,
            lat_gearing: deg(c.lateral_gearing_deg_per_in),
            lat_collective_coupling: c.lateral_collective_coupling,
            tr_pitch_centre: deg(c.tail_rotor_pitch_centre_deg),
            tr_gearing: deg(c.tail_rotor_gearing_deg_per_in),
            tr_collective_coupling: c.tail_rotor_collective_coupling,
            mixing_angle: c.mixing_angle_rad,
            actuator_tau: c.actuator_time_constant_s,
            pitch_bias_actuator: c.pitch_bias_actuator,
            scas_enabled: f.scas.enabled,
            k_theta: f.scas.k_theta,
            k_q: f.scas.k_q,
            k_phi: f.scas.k_phi,
            k_p: f.scas.k_p,
        };

        let sas = match &f.sas {
            Some(file) => Some(sas_params(file, &v, &body)?),
            None => None,
        };

        let g = &f.gear;
        for (k, x) in [
            ("gear.main_wheel_station_in", g.main_wheel_station_in),
            ("gear.main_wheel_butt_line_in", g.main_wheel_butt_line_in),
            ("gear.tail_wheel_station_in", g.tail_wheel_station_in),
            ("gear.ground_line_waterline_in", g.ground_line_waterline_in),
        ] {
            v.finite(k, x)?;
        }
        if g.ground_line_waterline_in >= f.cg.waterline_in {
            return Err(v.invalid(
                "gear.ground_line_waterline_in",
                "the ground line must be below the CG waterline",
            ));
        }
        for (k, x) in [
            ("gear.main_tyre_radius_m", g.main_tyre_radius_m),
            ("gear.tail_tyre_radius_m", g.tail_tyre_radius_m),
            ("gear.main_stiffness_n_per_m", g.main_stiffness_n_per_m),
            ("gear.tail_stiffness_n_per_m", g.tail_stiffness_n_per_m),
            ("gear.main_stroke_m", g.main_stroke_m),
            ("gear.tail_stroke_m", g.tail_stroke_m),
            (
                "gear.tangential_stiffness_n_per_m",
                g.tangential_stiffness_n_per_m,
            ),
            (
                "gear.hard_landing_sink_rate_m_s",
                g.hard_landing_sink_rate_m_s,
            ),
        ] {
            v.positive(k, x)?;
        }
        for (k, x) in [
            ("gear.main_damping_n_s_per_m", g.main_damping_n_s_per_m),
            ("gear.tail_damping_n_s_per_m", g.tail_damping_n_s_per_m),
            (
                "gear.tangential_damping_n_s_per_m",
                g.tangential_damping_n_s_per_m,
            ),
            (
                "gear.bottoming_stiffness_factor",
                g.bottoming_stiffness_factor,
            ),
            ("gear.rolling_resistance", g.rolling_resistance),
        ] {
            v.range(k, x, 0.0, 1.0e9)?;
        }
        v.range("gear.friction_static", g.friction_static, 0.0, 2.0)?;
        v.range(
            "gear.friction_dynamic",
            g.friction_dynamic,
            0.0,
            g.friction_static,
        )?;
        let main_wheels_body = [
            body(
                g.main_wheel_station_in,
                -g.main_wheel_butt_line_in,
                g.ground_line_waterline_in,
            ),
            body(
                g.main_wheel_station_in,
                g.main_wheel_butt_line_in,
                g.ground_line_waterline_in,
            ),
        ];
        let tail_wheel_body = body(g.tail_wheel_station_in, 0.0, g.ground_line_waterline_in);
        // Static load shares from the wheel stations (moments about the CG, level aircraft):
        // the struts are extended below the static ground line by their static deflection, so
        // the aircraft at rest on flat ground sits on the ground line.
        let (x_main, x_tail) = (main_wheels_body[0].x, tail_wheel_body.x);
        if !(x_main > 0.0 && x_tail < 0.0) {
            return Err(v.invalid(
                "gear.main_wheel_station_in",
                "the main wheels must be ahead of the CG and the tail wheel behind it",
            ));
        }
        let weight = m.mass_kg * super::atmosphere::G0;
        let tail_share = x_main / (x_main - x_tail);
        let wheel = |name, contact: Vector3<f64>, radius, k: f64, c, stroke, load: f64, brakes| {
            let extended = contact + Vector3::new(0.0, 0.0, load / k);
            WheelParams {
                name,
                static_contact_body: contact,
                centre_body: extended - Vector3::new(0.0, 0.0, radius),
                radius,
                stiffness: k,
                damping: c,
                stroke,
                bottoming_stiffness: k * g.bottoming_stiffness_factor,
                brakes,
            }
        };
        let main_load = 0.5 * (1.0 - tail_share) * weight;
        let gear = GearParams {
            wheels: [
                wheel(
                    "left_main",
                    main_wheels_body[0],
                    g.main_tyre_radius_m,
                    g.main_stiffness_n_per_m,
                    g.main_damping_n_s_per_m,
                    g.main_stroke_m,
                    main_load,
                    true,
                ),
                wheel(
                    "right_main",
                    main_wheels_body[1],
                    g.main_tyre_radius_m,
                    g.main_stiffness_n_per_m,
                    g.main_damping_n_s_per_m,
                    g.main_stroke_m,
                    main_load,
                    true,
                ),
                wheel(
                    "tail",
                    tail_wheel_body,
                    g.tail_tyre_radius_m,
                    g.tail_stiffness_n_per_m,
                    g.tail_damping_n_s_per_m,
                    g.tail_stroke_m,
                    tail_share * weight,
                    false,
                ),
            ],
            cg_above_wheels: (f.cg.waterline_in - g.ground_line_waterline_in) * M_PER_IN,
            friction_static: g.friction_static,
            friction_dynamic: g.friction_dynamic,
            rolling_resistance: g.rolling_resistance,
            tangential_stiffness: g.tangential_stiffness_n_per_m,
            tangential_damping: g.tangential_damping_n_s_per_m,
            tail_wheel_locked: g.tail_wheel_locked,
            hard_landing_sink_rate: g.hard_landing_sink_rate_m_s,
        };
        let d = &f.drive_train;
        for (k, x) in [
            ("drive_train.rotor_inertia_kg_m2", d.rotor_inertia_kg_m2),
            ("drive_train.engine_power_max_kw", d.engine_power_max_kw),
            ("drive_train.engine_lag_s", d.engine_lag_s),
            ("drive_train.failed_engine_decay_s", d.failed_engine_decay_s),
            ("drive_train.torque_100pct_n_m", d.torque_100pct_n_m),
            ("drive_train.primary_servo_s2", d.primary_servo_s2),
            ("drive_train.primary_servo_s", d.primary_servo_s),
        ] {
            v.positive(k, x)?;
        }
        for (k, x) in [
            ("drive_train.engine_inertia_kg_m2", d.engine_inertia_kg_m2),
            ("drive_train.gearbox_damping_n_m_s", d.gearbox_damping_n_m_s),
            ("drive_train.accessory_power_kw", d.accessory_power_kw),
            (
                "drive_train.governor_kp_w_per_rad_s",
                d.governor_kp_w_per_rad_s,
            ),
            ("drive_train.governor_ki_w_per_rad", d.governor_ki_w_per_rad),
            (
                "drive_train.governor_kd_w_per_rad_s2",
                d.governor_kd_w_per_rad_s2,
            ),
        ] {
            v.range(k, x, 0.0, 1e12)?;
        }
        if !(1..=2).contains(&d.engines) {
            return Err(v.invalid("drive_train.engines", "1 or 2 engines are modelled"));
        }
        v.range(
            "drive_train.minimum_rotor_speed_ratio",
            d.minimum_rotor_speed_ratio,
            0.05,
            0.9,
        )?;
        let drive_train = DriveTrainParams {
            rotor_inertia: d.rotor_inertia_kg_m2,
            engine_inertia: d.engine_inertia_kg_m2,
            gearbox_damping: d.gearbox_damping_n_m_s,
            accessory_power: d.accessory_power_kw * 1e3,
            engines: d.engines as usize,
            engine_power_max: d.engine_power_max_kw * 1e3,
            engine_lag: d.engine_lag_s,
            failed_engine_decay: d.failed_engine_decay_s,
            governor_kp: d.governor_kp_w_per_rad_s,
            governor_ki: d.governor_ki_w_per_rad,
            governor_kd: d.governor_kd_w_per_rad_s2,
            torque_100pct: d.torque_100pct_n_m,
            minimum_rotor_speed_ratio: d.minimum_rotor_speed_ratio,
            servo_a2: d.primary_servo_s2,
            servo_a1: d.primary_servo_s,
        };
        let dy = &f.dynamics;
        let e = &f.envelope;
        for (k, x) in [
            ("envelope.max_angular_rate_deg_s", e.max_angular_rate_deg_s),
            ("envelope.max_inflow_m_s", e.max_inflow_m_s),
            (
                "envelope.max_thrust_coefficient_over_solidity",
                e.max_thrust_coefficient_over_solidity,
            ),
            (
                "envelope.max_main_rotor_power_kw",
                e.max_main_rotor_power_kw,
            ),
            ("envelope.max_airspeed_kt", e.max_airspeed_kt),
        ] {
            v.positive(k, x)?;
        }
        v.range(
            "envelope.rotor_speed_min_pct",
            e.rotor_speed_min_pct,
            0.0,
            100.0,
        )?;
        v.range(
            "envelope.rotor_speed_max_pct",
            e.rotor_speed_max_pct,
            100.0,
            1000.0,
        )?;
        let envelope = EnvelopeParams {
            max_angular_rate: e.max_angular_rate_deg_s.to_radians(),
            rotor_speed_ratio: [e.rotor_speed_min_pct / 100.0, e.rotor_speed_max_pct / 100.0],
            max_inflow: e.max_inflow_m_s,
            max_ct_over_sigma: e.max_thrust_coefficient_over_solidity,
            max_main_rotor_power: e.max_main_rotor_power_kw * 1e3,
            max_airspeed: e.max_airspeed_kt * crate::io::units::MPS_PER_KT,
        };
        let pre = DynamicsParams::preset(dy.model);
        let dynamics = DynamicsParams {
            preset: dy.model,
            flap: dy.flap.unwrap_or(pre.flap),
            inflow: dy.inflow.unwrap_or(pre.inflow),
            servo: dy.servo.unwrap_or(pre.servo),
            rotor_speed: dy.rotor_speed.unwrap_or(pre.rotor_speed),
        };
        let ps = &f.pilot_station;
        for (k, x) in [
            ("pilot_station.station_in", ps.station_in),
            ("pilot_station.butt_line_in", ps.butt_line_in),
            ("pilot_station.waterline_in", ps.waterline_in),
        ] {
            v.range(k, x, -2000.0, 2000.0)?;
        }
        let pilot_station = body(ps.station_in, ps.butt_line_in, ps.waterline_in);
        Ok(Self {
            gear,
            dynamics,
            drive_train,
            envelope,
            pilot_station,
            mass: MassParams {
                mass: m.mass_kg,
                ixx: m.ixx_kg_m2,
                iyy: m.iyy_kg_m2,
                izz: m.izz_kg_m2,
                ixz: m.ixz_kg_m2,
            },
            main_rotor,
            tail_rotor,
            fuselage,
            tailplane,
            fin,
            controls,
            sas,
        })
    }

    /// The UH-60A SAS when the file has one and it is engaged.
    pub fn engaged_sas(&self) -> Option<&super::sas::SasParams> {
        self.sas.as_ref().filter(|s| s.enabled)
    }

    /// The same parameters with every model choice set to `preset`'s.
    pub fn with_preset(mut self, preset: ModelPreset) -> Self {
        self.dynamics = DynamicsParams::preset(preset);
        self
    }

    /// Scales the mass to `mass_kg` and the inertias in proportion (as J-SimpleHel does for W).
    pub fn with_mass(mut self, mass_kg: f64) -> Self {
        let k = mass_kg / self.mass.mass;
        self.mass.mass = mass_kg;
        self.mass.ixx *= k;
        self.mass.iyy *= k;
        self.mass.izz *= k;
        self.mass.ixz *= k;
        self
    }
}

/// The least value a positive-only parameter may take.
const POSITIVE_FLOOR: f64 = 1e-6;

struct Validator<'a> {
    source_name: &'a str,
}

/// `[sas]`: every constant of [`super::sas::SAS_KEYS`] present, a number, and of its kind.
fn sas_params(
    file: &SasFile,
    v: &Validator<'_>,
    body: &dyn Fn(f64, f64, f64) -> Vector3<f64>,
) -> Result<super::sas::SasParams, ParamsError> {
    use super::sas::{SAS_CONSTANTS, SAS_KEYS, SasKeyKind};
    if let Some(extra) = file
        .constants
        .keys()
        .find(|k| !SAS_KEYS.iter().any(|(name, _)| name == k))
    {
        return Err(v.invalid(
            &format!("sas.{extra}"),
            "unknown key: the [sas] constants are those of the bundled uh60a.toml (GenHel's names)",
        ));
    }
    let mut k = [0.0; SAS_CONSTANTS];
    for (slot, (name, kind)) in k.iter_mut().zip(SAS_KEYS) {
        let key = format!("sas.{name}");
        let value = match file.constants.get(*name) {
            None => return Err(v.invalid(&key, "missing: every [sas] constant must be given")),
            Some(toml::Value::Float(x)) => *x,
            Some(toml::Value::Integer(i)) => *i as f64,
            Some(other) => {
                return Err(v.invalid(&key, &format!("must be a number, got {}", other.type_str())));
            }
        };
        match kind {
            SasKeyKind::Gain => v.finite(&key, value)?,
            SasKeyKind::Time | SasKeyKind::Limit => v.positive(&key, value)?,
        }
        *slot = value;
    }
    v.finite(
        "sas.accelerometer_station_in",
        file.accelerometer_station_in,
    )?;
    v.finite(
        "sas.accelerometer_waterline_in",
        file.accelerometer_waterline_in,
    )?;
    Ok(super::sas::SasParams::new(
        file.enabled,
        k,
        file.digital,
        file.analog,
        body(
            file.accelerometer_station_in,
            0.0,
            file.accelerometer_waterline_in,
        ),
    ))
}

impl Validator<'_> {
    fn invalid(&self, key: &str, reason: &str) -> ParamsError {
        ParamsError::Invalid {
            source_name: self.source_name.to_string(),
            key: key.to_string(),
            reason: reason.to_string(),
        }
    }
    /// Finite and at most 1e12 in size: no quantity of the model comes near it in SI units
    /// (the bundled files' largest is below 1e8), and a value like 1e308 passed every check and
    /// surfaced only as a trim that "did not converge".
    fn finite(&self, key: &str, x: f64) -> Result<(), ParamsError> {
        if x.is_finite() && x.abs() <= 1e12 {
            Ok(())
        } else {
            Err(self.invalid(
                key,
                &format!(
                    "must be a finite number of at most 1e12 in size (SI units), got {}",
                    crate::io::units::readable(x)
                ),
            ))
        }
    }
    /// A positive value of at least 1e-6 in the key's unit: the smallest positive value in
    /// the bundled files is 0.00114 (`drive_train.primary_servo_s2`), and a value like 1e-300
    /// (a typo for 1e3, or a unit error) would surface only as a trim that did not converge.
    fn positive(&self, key: &str, x: f64) -> Result<(), ParamsError> {
        self.finite(key, x)?;
        if x >= POSITIVE_FLOOR {
            Ok(())
        } else if x > 0.0 {
            Err(self.invalid(
                key,
                &format!(
                    "must be at least {POSITIVE_FLOOR:e} in the unit its name gives, got {}: \
                     check the exponent and the unit",
                    crate::io::units::readable(x)
                ),
            ))
        } else {
            Err(self.invalid(key, &format!("must be > 0, got {x}")))
        }
    }
    /// A rotor's tip speed ΩR between 100 and 300 m/s (helicopters fly 190–240; above 300
    /// the advancing tip would be supersonic in hover-to-cruise flight): names `omega_rad_s`.
    fn tip_speed(&self, rotor: &str, omega: f64, radius: f64) -> Result<(), ParamsError> {
        let tip = omega * radius;
        if (100.0..=300.0).contains(&tip) {
            Ok(())
        } else {
            Err(self.invalid(
                &format!("{rotor}.omega_rad_s"),
                &format!(
                    "gives a tip speed omega x radius of {} m/s with radius_m = {radius}: it \
                     must be 100 to 300 m/s (check the unit: rad/s, not rpm)",
                    crate::io::units::readable(tip)
                ),
            ))
        }
    }
    fn range(&self, key: &str, x: f64, lo: f64, hi: f64) -> Result<(), ParamsError> {
        self.finite(key, x)?;
        if (lo..=hi).contains(&x) {
            Ok(())
        } else {
            Err(self.invalid(
                key,
                &format!(
                    "must be within [{lo}, {hi}], got {}",
                    crate::io::units::readable(x)
                ),
            ))
        }
    }
    fn table(
        &self,
        (x_key, x_deg): (&str, &[f64]),
        (y_key, y): (&str, &[f64]),
    ) -> Result<Table1, ParamsError> {
        self.table_in(x_key, x_deg, y_key, y, true)
    }
    /// `[fuselage] downwash_correction_*`: all four keys or none, the three coefficient
    /// tables on the one sideslip breakpoint list, turned into SI (m², m³ against rad).
    fn downwash_correction(
        &self,
        fu: &FuselageFile,
    ) -> Result<Option<DownwashCorrection>, ParamsError> {
        let beta = (
            "fuselage.downwash_correction_beta_deg",
            &fu.downwash_correction_beta_deg,
        );
        let (ft2, ft3) = (crate::io::units::M2_PER_FT2, crate::io::units::M3_PER_FT3);
        let columns = [
            (
                "fuselage.downwash_correction_side_ft2",
                &fu.downwash_correction_side_ft2,
                ft2,
            ),
            (
                "fuselage.downwash_correction_roll_ft3",
                &fu.downwash_correction_roll_ft3,
                ft3,
            ),
            (
                "fuselage.downwash_correction_pitch_ft3",
                &fu.downwash_correction_pitch_ft3,
                ft3,
            ),
        ];
        if beta.1.is_empty() && columns.iter().all(|(_, c, _)| c.is_empty()) {
            return Ok(None);
        }
        if let Some((key, _, _)) = columns.iter().find(|(_, c, _)| c.is_empty()) {
            return Err(self.invalid(
                key,
                "the downwash correction needs all four keys: the sideslip breakpoints \
                 (downwash_correction_beta_deg) and the side, roll and pitch coefficients; \
                 give this one too, or remove the others",
            ));
        }
        for &b in beta.1 {
            self.range(beta.0, b, -180.0, 180.0)?;
        }
        let table = |(key, c, k): (&str, &Vec<f64>, f64)| -> Result<Table1, ParamsError> {
            for &value in c.iter() {
                self.range(key, value, -1.0e4, 1.0e4)?;
            }
            let mut t = self.table_in(beta.0, beta.1, key, c, true)?;
            t.y.iter_mut().for_each(|y| *y *= k);
            Ok(t)
        };
        let [side, roll, pitch] = columns;
        Ok(Some(DownwashCorrection {
            side: table(side)?,
            roll: table(roll)?,
            pitch: table(pitch)?,
        }))
    }

    /// `[main_rotor] dynamic_twist_*`: all three keys or none.
    fn dynamic_twist(&self, r: &MainRotorFile) -> Result<Option<DynamicTwist>, ParamsError> {
        let gain = self.optional_table(
            (
                "main_rotor.dynamic_twist_speed_kt",
                &r.dynamic_twist_speed_kt,
                Some((0.0, 400.0)),
            ),
            (
                "main_rotor.dynamic_twist_gain_deg_per_lbf",
                &r.dynamic_twist_gain_deg_per_lbf,
                (-0.01, 0.0),
            ),
            false,
        )?;
        let key = "main_rotor.dynamic_twist_root_fraction";
        match (gain, r.dynamic_twist_root_fraction) {
            (None, None) => Ok(None),
            (Some(mut gain), Some(f)) => {
                self.range(key, f, 0.0, 1.0)?;
                let mps_per_kt = crate::io::units::MPS_PER_KT;
                let n_per_lbf = crate::io::units::N_PER_LBF;
                gain.x.iter_mut().for_each(|x| *x *= mps_per_kt);
                gain.y
                    .iter_mut()
                    .for_each(|y| *y = y.to_radians() / n_per_lbf);
                Ok(Some(DynamicTwist {
                    gain,
                    root_fraction: f,
                }))
            }
            (Some(_), None) => Err(self.invalid(
                key,
                "the dynamic twist's mode shape at the root is missing: give it with the \
                 dynamic_twist_speed_kt / dynamic_twist_gain_deg_per_lbf table (GenHel: 0.28)",
            )),
            (None, Some(_)) => Err(self.invalid(
                "main_rotor.dynamic_twist_gain_deg_per_lbf",
                "dynamic_twist_root_fraction needs the gain table: give \
                 dynamic_twist_speed_kt and dynamic_twist_gain_deg_per_lbf too, or remove it",
            )),
        }
    }

    /// An optional table given as two keys, `None` when both are empty: each breakpoint
    /// within its range (when one is given), each value within its range, then
    /// [`Self::table_in`]'s checks. Errors name the key that is wrong.
    fn optional_table(
        &self,
        (x_key, x, x_range): (&str, &[f64], Option<(f64, f64)>),
        (y_key, y, (y_lo, y_hi)): (&str, &[f64], (f64, f64)),
        degrees: bool,
    ) -> Result<Option<Table1>, ParamsError> {
        if x.is_empty() && y.is_empty() {
            return Ok(None);
        }
        if let Some((lo, hi)) = x_range {
            for &b in x {
                self.range(x_key, b, lo, hi)?;
            }
        }
        for &value in y {
            self.range(y_key, value, y_lo, y_hi)?;
        }
        self.table_in(x_key, x, y_key, y, degrees).map(Some)
    }
    /// A table from breakpoints `x` (key `x_key`) and values `y` (key `y_key`); the
    /// breakpoints are turned from degrees into radians when `degrees`. A length mismatch
    /// names the values' key, a bad breakpoint the breakpoints' key, a bad value the values'.
    fn table_in(
        &self,
        x_key: &str,
        x: &[f64],
        y_key: &str,
        y: &[f64],
        degrees: bool,
    ) -> Result<Table1, ParamsError> {
        if x.len() != y.len() || x.len() < 2 {
            return Err(self.invalid(
                y_key,
                &format!(
                    "its {} values and the {} breakpoints of {x_key} must have the same length >= 2",
                    y.len(),
                    x.len()
                ),
            ));
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(self.invalid(x_key, "table holds a non-finite number (nan or inf)"));
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(self.invalid(y_key, "table holds a non-finite number (nan or inf)"));
        }
        if x.windows(2).any(|w| w[1] <= w[0]) {
            return Err(self.invalid(x_key, "breakpoints must be strictly increasing"));
        }
        Ok(Table1 {
            x: x.iter()
                .map(|&d| if degrees { d.to_radians() } else { d })
                .collect(),
            y: y.to_vec(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::Table1;

    /// The lookup before the scan was rewritten (a `take_while` count after a NaN test): the
    /// reference the rewrite must match to the bit.
    fn reference(t: &Table1, x: f64) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        let n = t.x.len();
        if x <= t.x[0] {
            return t.y[0];
        }
        if x >= t.x[n - 1] {
            return t.y[n - 1];
        }
        let i = 1 + t.x[1..].iter().take_while(|&&b| b <= x).count();
        let s = (x - t.x[i - 1]) / (t.x[i] - t.x[i - 1]);
        t.y[i - 1] + s * (t.y[i] - t.y[i - 1])
    }

    #[test]
    fn table_lookup_holds_the_ends_interpolates_and_passes_nan() {
        // uh60a.toml's fuselage cm(alpha) breakpoints (deg) and values.
        let deg = [
            -205.0, -160.0, -130.0, -60.0, -25.0, 25.0, 60.0, 130.0, 155.0, 200.0,
        ];
        let t = Table1 {
            x: deg.iter().map(|d: &f64| d.to_radians()).collect(),
            y: vec![0.02, -0.03, 0.1, 0.1, -0.04, 0.02, -0.1, -0.1, 0.02, -0.03],
        };
        assert_eq!(t.eval(-4.0), 0.02);
        assert_eq!(t.eval(4.0), -0.03);
        assert_eq!(t.eval(t.x[3]), 0.1);
        assert_eq!(t.eval(f64::INFINITY), -0.03);
        assert!(t.eval(f64::NAN).is_nan());
        // Every breakpoint, its neighbours one ulp away, and 4,001 points across the range:
        // the same bits as the reference.
        let mut xs: Vec<f64> = (0..=4000).map(|k| -3.8 + 7.6 * k as f64 / 4000.0).collect();
        for &b in &t.x {
            xs.extend([b, b.next_down(), b.next_up()]);
        }
        for x in xs {
            assert_eq!(t.eval(x).to_bits(), reference(&t, x).to_bits(), "at {x}");
        }
    }

    #[test]
    fn sizes_out_of_any_helicopters_range_are_refused_by_key() {
        // Each was accepted and surfaced as a trim that did not converge, naming no key, or
        // (the mixing angle) silently gave other trims.
        let file = crate::model::UH60A_TOML;
        for (from, to, key) in [
            ("mass_kg = 7438.9", "mass_kg = 1.0", "mass.mass_kg"),
            ("mass_kg = 7438.9", "mass_kg = 1e11", "mass.mass_kg"),
            ("blades = 4 ", "blades = 1000000 ", "main_rotor.blades"),
            (
                "radius_m = 8.178",
                "radius_m = 1000.0",
                "main_rotor.radius_m",
            ),
            (
                "omega_rad_s = 27.0",
                "omega_rad_s = 1e6",
                "main_rotor.omega_rad_s",
            ),
            (
                "omega_rad_s = 27.0",
                "omega_rad_s = 257.8",
                "main_rotor.omega_rad_s",
            ),
            ("radius_m = 1.676", "radius_m = 1e-6", "tail_rotor.radius_m"),
            (
                "mixing_angle_rad = 0.175",
                "mixing_angle_rad = 1e6",
                "controls.mixing_angle_rad",
            ),
        ] {
            let text = file.replacen(from, to, 1);
            assert_ne!(text, file, "the edit {from} must change the file");
            let err = super::HelicopterParams::from_toml_str(&text, "f.toml")
                .expect_err(to)
                .to_string();
            assert!(err.contains("f.toml") && err.contains(key), "{to}: {err}");
        }
    }

    #[test]
    fn the_downwash_correction_needs_all_four_keys_and_finite_values() {
        let file = crate::model::UH60A_BALLIN_TOML;
        let p = super::HelicopterParams::from_toml_str(file, "ballin").expect("bundled file");
        let c = p.fuselage.downwash_correction.expect("terms");
        // -19.45 ft^2 and -70 ft^3 at zero sideslip, in SI.
        assert!((c.side.eval(0.0) + 19.45 * 0.3048f64.powi(2)).abs() < 1e-12);
        assert!((c.roll.eval(0.0) + 70.0 * 0.3048f64.powi(3)).abs() < 1e-12);
        assert_eq!(c.pitch.eval(0.0), 0.0);
        // One key left out: the error names it.
        let line = file
            .lines()
            .find(|l| l.starts_with("downwash_correction_pitch_ft3"))
            .expect("key in the file");
        let err = super::HelicopterParams::from_toml_str(&file.replace(line, ""), "cut")
            .expect_err("a missing key");
        assert!(
            err.to_string()
                .contains("fuselage.downwash_correction_pitch_ft3"),
            "{err}"
        );
        // A value of the wrong kind or a length that does not match: named too.
        let short = file.replace(line, "downwash_correction_pitch_ft3 = [0.0, 1.0]");
        let err = super::HelicopterParams::from_toml_str(&short, "short").expect_err("length");
        assert!(
            err.to_string().contains("downwash_correction_pitch_ft3"),
            "{err}"
        );
        let nan = file.replace(
            line,
            "downwash_correction_pitch_ft3 = [nan, 0.0, 0.0, 0.0, 0.0]",
        );
        let err = super::HelicopterParams::from_toml_str(&nan, "nan").expect_err("nan");
        assert!(
            err.to_string().contains("downwash_correction_pitch_ft3"),
            "{err}"
        );
    }
}
