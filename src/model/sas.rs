//! The UH-60A stability augmentation system (SAS): GenHel's block structure (NASA CR-166309,
//! Figs. 5.1.2 and 5.1.3, §5.5.1), a digital and an analog channel in each of pitch, roll and
//! yaw, summed through a SAS actuator into the stick and pedal inputs ahead of the mixing.
//!
//! The constants are not in code: `[sas]` of the parameter file holds them with their source
//! (the bundled files take them from jgaston93/eyas's transcription of CR-166309,
//! `data/uh60a/genhel/fig_5_1_3_sas.txt` and `fig_5_1_2_sensors.txt`).
//!
//! The block diagrams are drawn in degrees, deg/s, ft/s² and percent of SAS authority; the SAS
//! computes in those units, as drawn, and converts at its boundary ([`SasSensors::new`] takes
//! SI; [`StickOffsets`] are percent of each control's full travel). Its states (43, below)
//! are recorded in those units (the column names say which).
//!
//! Where this departs from the diagrams, and why:
//! - lags shorter than 3 ms (T2PHF1 1.54 ms, T2PHF3 1.95 ms, TLAYF1 0.1 ms) are unity gains:
//!   each costs at most 1.1° of phase at 10 rad/s and would be the stiffest states of the model
//!   (GenHel itself treats TLAYF1, below its 1 ms step, so: p. 5.5-2);
//! - the digital channels' zero-order hold (T = 25 ms, the computer's update) is its average
//!   delay as a lag of T/2: −7.1° at 10 rad/s against the hold's −7.2°, and the model stays a
//!   continuous system that `linearize` and RK4 treat like the rest (a sampled hold would be
//!   discrete memory);
//! - the 60 kt switches and the 2 s fade read the equivalent airspeed (GenHel's VXBIKT); the
//!   fade runs both ways (the diagram shows it fading in above 60 kt);
//! - the SAS percent is percent of the control's full travel (`output_travel_pct_per_pct` in
//!   the file). That is GenHel's descaling in stick inches (CR-166309 p. 5.5-20: KPCDGP,
//!   KPCDGR, KPCDGY over KXBB1S, KXAA1S, KXPTHR give 0.1, 0.1 and 0.0538 in per %); in blade
//!   pitch the yaw channel has 0.80 of GenHel's, since the bundled pedal gearing is
//!   TM-85890's (4.43 against 5.539 deg/in).
//!
//! Signs: each channel's output is + for a nose-up, right-roll or nose-right moment (every
//! rate and attitude gain then opposes the motion, as the transcription notes); so + pitch is
//! aft stick, + roll right stick, + yaw right pedal.

use nalgebra::Vector3;

use crate::io::units::MPS_PER_KT;

/// Number of SAS states.
pub const SAS_STATE_LEN: usize = 43;

/// The SAS states (units in [`SAS_STATE_NAMES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SasStates(pub [f64; SAS_STATE_LEN]);

impl Default for SasStates {
    fn default() -> Self {
        Self([0.0; SAS_STATE_LEN])
    }
}

impl SasStates {
    /// Holds the fade within 0…1 after a step. It is a ramp at a constant rate until it reaches
    /// an end, so a step that crosses the end would carry it past by up to dt / T_fade; the end
    /// is where the ramp stops, so clamping is the exact solution there.
    pub(crate) fn end_of_step(&mut self) {
        self.0[FADE] = self.0[FADE].clamp(0.0, 1.0);
    }
}

/// Names with units of the SAS states (the recording's column names), in state order.
pub const SAS_STATE_NAMES: [&str; SAS_STATE_LEN] = [
    "sas_pitch_gyro_deg_s",
    "sas_pitch_gyro_rate_deg_s2",
    "sas_pitch_ad_deg_s",
    "sas_pitch_digital_washout_deg_s",
    "sas_pitch_digital_rate_lag_deg_s",
    "sas_pitch_digital_long_lag_deg_s",
    "sas_pitch_digital_out_pct",
    "sas_pitch_analog_lag_deg_s",
    "sas_pitch_analog_washout_deg_s",
    "sas_pitch_analog_rate_lag_deg_s",
    "sas_pitch_analog_long_lag_deg_s",
    "sas_pitch_actuator_pct",
    "sas_pitch_actuator_rate_pct_s",
    "sas_roll_gyro_deg_s",
    "sas_roll_gyro_rate_deg_s2",
    "sas_roll_ad_deg_s",
    "sas_roll_digital_long_lag_deg_s",
    "sas_roll_digital_out_pct",
    "sas_roll_attitude_lag_deg",
    "sas_roll_attitude_filter_deg",
    "sas_roll_attitude_filter_rate_deg_s",
    "sas_roll_derived_rate_lag_deg",
    "sas_roll_analog_rate_lag_deg_s",
    "sas_roll_analog_long_lag_deg_s",
    "sas_roll_actuator_pct",
    "sas_roll_actuator_rate_pct_s",
    "sas_yaw_gyro_deg_s",
    "sas_yaw_gyro_rate_deg_s2",
    "sas_yaw_accel_ft_s2",
    "sas_yaw_accel_rate_ft_s3",
    "sas_yaw_ad_deg_s",
    "sas_yaw_digital_rate_lag_deg_s",
    "sas_yaw_digital_long_lag_deg_s",
    "sas_yaw_digital_washout_pct",
    "sas_yaw_digital_accel_lag_ft_s2",
    "sas_yaw_digital_out_pct",
    "sas_yaw_analog_lag_deg_s",
    "sas_yaw_analog_washout_deg_s",
    "sas_yaw_analog_rate_lag_deg_s",
    // No unit: the lag's input is the yaw rate (deg/s) below 60 kt and the lateral
    // accelerometer times KLAYF1 above it (VG60SW), so one suffix would be wrong half the time.
    "sas_yaw_analog_long_lag",
    "sas_yaw_actuator_pct",
    "sas_yaw_actuator_rate_pct_s",
    "sas_fade",
];

// State indices, each looked up by its name in `SAS_STATE_NAMES` when compiling (a name
// that is not there, or a rate that does not follow its state, does not compile): the list
// of names is the only list.
const P_GYRO: usize = with_rate("sas_pitch_gyro_deg_s", "sas_pitch_gyro_rate_deg_s2");
const P_AD: usize = index_of("sas_pitch_ad_deg_s");
const P_DWO: usize = index_of("sas_pitch_digital_washout_deg_s");
const P_DR: usize = index_of("sas_pitch_digital_rate_lag_deg_s");
const P_DL: usize = index_of("sas_pitch_digital_long_lag_deg_s");
const P_DZOH: usize = index_of("sas_pitch_digital_out_pct");
const P_AQ: usize = index_of("sas_pitch_analog_lag_deg_s");
const P_AWO: usize = index_of("sas_pitch_analog_washout_deg_s");
const P_AR: usize = index_of("sas_pitch_analog_rate_lag_deg_s");
const P_AL: usize = index_of("sas_pitch_analog_long_lag_deg_s");
const P_ACT: usize = with_rate("sas_pitch_actuator_pct", "sas_pitch_actuator_rate_pct_s");
const R_GYRO: usize = with_rate("sas_roll_gyro_deg_s", "sas_roll_gyro_rate_deg_s2");
const R_AD: usize = index_of("sas_roll_ad_deg_s");
const R_DL: usize = index_of("sas_roll_digital_long_lag_deg_s");
const R_DZOH: usize = index_of("sas_roll_digital_out_pct");
const R_F1: usize = index_of("sas_roll_attitude_lag_deg");
const R_F2: usize = with_rate(
    "sas_roll_attitude_filter_deg",
    "sas_roll_attitude_filter_rate_deg_s",
);
const R_DER: usize = index_of("sas_roll_derived_rate_lag_deg");
const R_AR: usize = index_of("sas_roll_analog_rate_lag_deg_s");
const R_AL: usize = index_of("sas_roll_analog_long_lag_deg_s");
const R_ACT: usize = with_rate("sas_roll_actuator_pct", "sas_roll_actuator_rate_pct_s");
const Y_GYRO: usize = with_rate("sas_yaw_gyro_deg_s", "sas_yaw_gyro_rate_deg_s2");
const Y_ACC: usize = with_rate("sas_yaw_accel_ft_s2", "sas_yaw_accel_rate_ft_s3");
const Y_AD: usize = index_of("sas_yaw_ad_deg_s");
const Y_DR: usize = index_of("sas_yaw_digital_rate_lag_deg_s");
const Y_DL: usize = index_of("sas_yaw_digital_long_lag_deg_s");
const Y_DWO: usize = index_of("sas_yaw_digital_washout_pct");
const Y_DAY: usize = index_of("sas_yaw_digital_accel_lag_ft_s2");
const Y_DZOH: usize = index_of("sas_yaw_digital_out_pct");
const Y_AW: usize = index_of("sas_yaw_analog_lag_deg_s");
const Y_AWO: usize = index_of("sas_yaw_analog_washout_deg_s");
const Y_AR: usize = index_of("sas_yaw_analog_rate_lag_deg_s");
const Y_AL: usize = index_of("sas_yaw_analog_long_lag");
const Y_ACT: usize = with_rate("sas_yaw_actuator_pct", "sas_yaw_actuator_rate_pct_s");
const FADE: usize = index_of("sas_fade");

/// Whether two names are the same (`==` on `str` is not `const`).
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

// Every name once: a recording's columns are told apart by them, and `index_of` finds the first.
const _: () = {
    let mut i = 0;
    while i < SAS_STATE_LEN {
        assert!(
            index_of(SAS_STATE_NAMES[i]) == i,
            "a SAS state name is listed twice"
        );
        i += 1;
    }
};

/// The index of the state `name` in [`SAS_STATE_NAMES`].
const fn index_of(name: &str) -> usize {
    let mut i = 0;
    while i < SAS_STATE_LEN {
        if same(SAS_STATE_NAMES[i], name) {
            return i;
        }
        i += 1;
    }
    panic!("not a SAS state name");
}

/// The index of the state `name` of a second-order block, whose rate `rate` is the next state.
const fn with_rate(name: &str, rate: &str) -> usize {
    let i = index_of(name);
    assert!(
        i + 1 == index_of(rate),
        "a second-order block's rate must follow its state"
    );
    i
}

macro_rules! sas_constants {
    ($($id:ident = $key:literal, $kind:ident;)*) => {
        /// Index of each constant in `SasParams::k` (GenHel's names, CR-166309 Fig. 5.1.3).
        #[derive(Debug, Clone, Copy)]
        #[allow(
            clippy::upper_case_acronyms,
            non_camel_case_types,
            reason = "GenHel's names, as CR-166309 prints them"
        )]
        enum C { $($id),* }
        /// Every `[sas]` constant: its key and what it must be.
        pub const SAS_KEYS: &[(&str, SasKeyKind)] = &[$(($key, SasKeyKind::$kind)),*];
    };
}

/// What a `[sas]` constant must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SasKeyKind {
    /// A time constant or second-order coefficient (s, s²): positive.
    Time,
    /// A gain: finite, any sign.
    Gain,
    /// A limit (%, deg) or a speed: positive.
    Limit,
}

sas_constants! {
    RG_A2 = "rate_gyro_s2", Time;
    RG_A1 = "rate_gyro_s", Time;
    LA_A2 = "lateral_accel_s2", Time;
    LA_A1 = "lateral_accel_s", Time;
    ACT_A2 = "actuator_s2", Time;
    ACT_A1 = "actuator_s", Time;
    ZOH = "zero_order_hold_s", Time;
    TRAVEL = "output_travel_pct_per_pct", Limit;
    P_AD_T = "p_ad_s", Time;
    KRQQPD = "krqqpd_pct_per_deg_s", Gain;
    TRQQPD = "trqqpd_s", Time;
    KLQQPD = "klqqpd_pct_per_deg_s", Gain;
    TLQQPD = "tlqqpd_s", Time;
    TWQQPD = "twqqpd_s", Time;
    LMPD = "lmpd_pct", Limit;
    KQQPA = "kqqpa", Gain;
    TQQPA = "tqqpa_s", Time;
    TWQQPA = "twqqpa_s", Time;
    KRQQPA = "krqqpa_pct_per_deg_s", Gain;
    TRQQPA = "trqqpa_s", Time;
    KLQQPA = "klqqpa_pct_per_deg_s", Gain;
    TLQQPA = "tlqqpa_s", Time;
    KPA_HALF = "kpa_half", Gain;
    LMPA = "lmpa_pct", Limit;
    R_AD_T = "r_ad_s", Time;
    KRPPRD = "krpprd_pct_per_deg_s", Gain;
    KLPPRD = "klpprd_pct_per_deg_s", Gain;
    TLPPRD = "tlpprd_s", Time;
    LMPHRD = "lmphrd_deg", Limit;
    KPHRD = "kphrd_pct_per_deg", Gain;
    LMRD = "lmrd_pct", Limit;
    KPHF1 = "kphf1", Gain;
    T1PHF1 = "t1phf1_s", Time;
    KPHF2 = "kphf2", Gain;
    A2PHF2 = "a2phf2_s2", Time;
    A1PHF2 = "a1phf2_s", Time;
    LMPHR1 = "lmphr1_deg", Limit;
    KPHF3 = "kphf3_s", Gain;
    T1PHF3 = "t1phf3_s", Time;
    KRPHRA = "krphra_pct_per_deg_s", Gain;
    TRPHRA = "trphra_s", Time;
    KLPHRA = "klphra_pct_per_deg_s", Gain;
    TLPHRA = "tlphra_s", Time;
    KPHR1 = "kphr1", Gain;
    LMPHRA = "lmphra_deg", Limit;
    KPHIRA = "kphira_pct_per_deg", Gain;
    LMRA = "lmra_pct", Limit;
    Y_AD_T = "y_ad_s", Time;
    KRRRYD = "krrryd_pct_per_deg_s", Gain;
    TRRRYD = "trrryd_s", Time;
    KLRRYD = "klrryd_pct_per_deg_s", Gain;
    TLRRYD = "tlrryd_s", Time;
    TWRRYD = "twrryd_s", Time;
    KLAYYD = "klayyd_pct_per_ft_s2", Gain;
    TLAYYD = "tlayyd_s", Time;
    KRPPYD = "krppyd_pct_per_deg_s", Gain;
    LMYD = "lmyd_pct", Limit;
    KRRFI = "krrfi", Gain;
    TRRFI = "trrfi_s", Time;
    TWRRYA = "twrrya_s", Time;
    KRRRYA = "krrrya_pct_per_deg_s", Gain;
    TRRRYA = "trrrya_s", Time;
    KLAYF1 = "klayf1", Gain;
    KLAYRR = "klayrr", Gain;
    TLAYRR = "tlayrr_s", Time;
    KRPPYA = "krppya_pct_per_pct", Gain;
    KYA_HALF = "kya_half", Gain;
    LMYA = "lmya_pct", Limit;
    V_SW = "switch_speed_kt", Limit;
    T_FADE = "fade_s", Time;
}

/// Number of `[sas]` constants.
pub const SAS_CONSTANTS: usize = SAS_KEYS.len();

/// The SAS as configured: its constants (GenHel units, [`SAS_KEYS`] order), the channel gain
/// switch and where the lateral accelerometer sits.
#[derive(Debug, Clone, PartialEq)]
pub struct SasParams {
    /// Whether the SAS is engaged (`[sas] enabled`; `--sas on|off` on the commands).
    pub enabled: bool,
    k: [f64; SAS_CONSTANTS],
    /// 1/k of each constant (used for the time constants).
    inv: [f64; SAS_CONSTANTS],
    /// Digital channel gain (%/%): 1 with both channels on, 2 alone, 0 off (Fig. 5.1.3(a)).
    pub digital_gain: f64,
    /// Analog channel gain, as the digital.
    pub analog_gain: f64,
    /// The lateral accelerometer relative to the CG, body axes (m).
    pub accelerometer_body: Vector3<f64>,
}

/// What the SAS senses, in the units of its diagrams.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SasSensors {
    /// Body rates p, q, r (deg/s).
    pub rates_deg_s: [f64; 3],
    /// Roll attitude φ (deg).
    pub roll_deg: f64,
    /// Lateral specific force at the accelerometer (ft/s², + right).
    pub lateral_accel_ft_s2: f64,
    /// Equivalent airspeed (kt).
    pub airspeed_kt: f64,
}

impl SasSensors {
    /// From body rates (rad/s), roll (rad), the lateral specific force at the accelerometer
    /// (m/s²) and the equivalent airspeed (m/s).
    pub fn new(
        rates: Vector3<f64>,
        roll: f64,
        lateral_accel: f64,
        equivalent_airspeed: f64,
    ) -> Self {
        Self {
            rates_deg_s: [
                rates.x.to_degrees(),
                rates.y.to_degrees(),
                rates.z.to_degrees(),
            ],
            roll_deg: roll.to_degrees(),
            lateral_accel_ft_s2: lateral_accel / 0.3048,
            airspeed_kt: equivalent_airspeed / MPS_PER_KT,
        }
    }
}

/// The SAS actuators' positions as percent of each control's full travel: + aft stick
/// (pitch), + right stick (roll), + right pedal (yaw).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickOffsets {
    /// Longitudinal, + aft (% of full travel).
    pub aft_pct: f64,
    /// Lateral, + right (% of full travel).
    pub right_pct: f64,
    /// Pedal, + right (% of full travel).
    pub pedal_right_pct: f64,
}

/// One pass over the blocks: with `STEADY`, `out` gets each state's equilibrium for the
/// inputs; otherwise `out` gets each state's derivative at `x`. Each block returns its output.
/// Time constants come as their reciprocals (`r`, 1/s), second-order coefficients as
/// (1/a2, a1/a2): the pass multiplies.
struct Pass<'a, const STEADY: bool> {
    x: &'a [f64; SAS_STATE_LEN],
    out: &'a mut [f64; SAS_STATE_LEN],
}

impl<const STEADY: bool> Pass<'_, STEADY> {
    /// 1/(t s + 1), r = 1/t.
    #[inline(always)]
    fn lag(&mut self, i: usize, u: f64, r: f64) -> f64 {
        if STEADY {
            self.out[i] = u;
            u
        } else {
            self.out[i] = (u - self.x[i]) * r;
            self.x[i]
        }
    }
    /// t s/(t s + 1): the output is u less a lag of u.
    #[inline(always)]
    fn washout(&mut self, i: usize, u: f64, r: f64) -> f64 {
        if STEADY {
            self.out[i] = u;
            0.0
        } else {
            self.out[i] = (u - self.x[i]) * r;
            u - self.x[i]
        }
    }
    /// s/(t s + 1): the rate of a lag of u.
    #[inline(always)]
    fn rate(&mut self, i: usize, u: f64, r: f64) -> f64 {
        if STEADY {
            self.out[i] = u;
            0.0
        } else {
            let d = (u - self.x[i]) * r;
            self.out[i] = d;
            d
        }
    }
    /// 1/(a2 s² + a1 s + 1), states i (output) and i + 1 (its rate); `(1/a2, a1/a2)`.
    #[inline(always)]
    fn second(&mut self, i: usize, u: f64, (inv_a2, a1_a2): (f64, f64)) -> f64 {
        if STEADY {
            self.out[i] = u;
            self.out[i + 1] = 0.0;
            u
        } else {
            self.out[i] = self.x[i + 1];
            self.out[i + 1] = (u - self.x[i]) * inv_a2 - a1_a2 * self.x[i + 1];
            self.x[i]
        }
    }
    /// The fade of the above-60 kt paths (0 below, 1 above), at rate `r` (1/s).
    #[inline(always)]
    fn fade(&mut self, above: bool, r: f64) -> f64 {
        if STEADY {
            let f = if above { 1.0 } else { 0.0 };
            self.out[FADE] = f;
            f
        } else {
            let f = self.x[FADE].clamp(0.0, 1.0);
            self.out[FADE] = match (above, f) {
                (true, f) if f < 1.0 => r,
                (false, f) if f > 0.0 => -r,
                _ => 0.0,
            };
            f
        }
    }
}

fn limit(x: f64, l: f64) -> f64 {
    x.clamp(-l, l)
}

impl SasParams {
    /// From the constants in [`SAS_KEYS`] order (checked by the parameter file's loader) and
    /// the channel switches.
    pub fn new(
        enabled: bool,
        k: [f64; SAS_CONSTANTS],
        digital: bool,
        analog: bool,
        accelerometer_body: Vector3<f64>,
    ) -> Self {
        let (digital_gain, analog_gain) = match (digital, analog) {
            (true, true) => (1.0, 1.0),
            (true, false) => (2.0, 0.0),
            (false, true) => (0.0, 2.0),
            (false, false) => (0.0, 0.0),
        };
        Self {
            enabled,
            k,
            inv: k.map(|v| 1.0 / v),
            digital_gain,
            analog_gain,
            accelerometer_body,
        }
    }

    fn c(&self, key: C) -> f64 {
        self.k[key as usize]
    }

    /// The state derivatives at `x` for what the SAS senses.
    pub fn derivative(&self, x: &SasStates, s: &SasSensors) -> SasStates {
        let mut out = SasStates::default();
        self.derivative_into(x, s, &mut out);
        out
    }

    /// [`SasParams::derivative`] written into `out` (every element: the pass sets each state's
    /// rate), where a step's stages keep it without a copy.
    pub fn derivative_into(&self, x: &SasStates, s: &SasSensors, out: &mut SasStates) {
        let mut pass = Pass::<false> {
            x: &x.0,
            out: &mut out.0,
        };
        self.run(&mut pass, s);
    }

    /// The states at which every derivative vanishes for constant sensor readings `s` (a trim).
    pub fn steady(&self, s: &SasSensors) -> SasStates {
        let zero = [0.0; SAS_STATE_LEN];
        let mut out = SasStates::default();
        let mut pass = Pass::<true> {
            x: &zero,
            out: &mut out.0,
        };
        self.run(&mut pass, s);
        out
    }

    /// What the SAS actuators at `x` add to the pilot's controls.
    pub fn offsets(&self, x: &SasStates) -> StickOffsets {
        let t = self.c(C::TRAVEL);
        StickOffsets {
            aft_pct: t * x.0[P_ACT],
            right_pct: t * x.0[R_ACT],
            pedal_right_pct: t * x.0[Y_ACT],
        }
    }

    #[inline(always)]
    fn run<const STEADY: bool>(&self, b: &mut Pass<'_, STEADY>, s: &SasSensors) {
        use C::*;
        let c = |k: C| self.c(k);
        // 1/t of a time constant; (1/a2, a1/a2) of a second-order block.
        let rc = |k: C| self.inv[k as usize];
        let so = |a1: C, a2: C| (rc(a2), c(a1) * rc(a2));
        let (sw_d, sw_a) = (self.digital_gain, self.analog_gain);
        // The hold as a lag of half its period: 1/(T/2).
        let hold = 2.0 * rc(ZOH);
        let [p, q, r] = s.rates_deg_s; // deg/s
        let phi = s.roll_deg;
        let above = s.airspeed_kt >= c(V_SW);
        let fade = b.fade(above, rc(T_FADE));

        // ---- Pitch (Fig. 5.1.3(a)) ----
        let qs = b.second(P_GYRO, q, so(RG_A1, RG_A2));
        let q1 = b.lag(P_AD, qs, rc(P_AD_T));
        let qw = b.washout(P_DWO, q1, rc(TWQQPD));
        let dig = c(KRQQPD) * b.lag(P_DR, qw, rc(TRQQPD)) + c(KLQQPD) * b.lag(P_DL, qw, rc(TLQQPD));
        let dig = b.lag(P_DZOH, limit(sw_d * dig, c(LMPD)), hold);
        let q2 = c(KQQPA) * b.lag(P_AQ, qs, rc(TQQPA));
        let q2 = b.washout(P_AWO, q2, rc(TWQQPA));
        let ana = c(KRQQPA) * b.lag(P_AR, q2, rc(TRQQPA)) + c(KLQQPA) * b.lag(P_AL, q2, rc(TLQQPA));
        let ana = limit(sw_a * c(KPA_HALF) * ana, c(LMPA));
        b.second(P_ACT, dig + ana, so(ACT_A1, ACT_A2));

        // ---- Roll (Fig. 5.1.3(b)) ----
        let ps = b.second(R_GYRO, p, so(RG_A1, RG_A2));
        let p1 = b.lag(R_AD, ps, rc(R_AD_T));
        let dig = c(KRPPRD) * p1
            + c(KLPPRD) * b.lag(R_DL, p1, rc(TLPPRD))
            + c(KPHRD) * limit(phi, c(LMPHRD));
        let dig = b.lag(R_DZOH, limit(sw_d * dig, c(LMRD)), hold);
        // Roll rate derived from the vertical gyro (T2PHF1 and T2PHF3 as unity: module doc).
        let f1 = b.lag(R_F1, c(KPHF1) * phi, rc(T1PHF1));
        let g = limit(b.second(R_F2, c(KPHF2) * f1, so(A1PHF2, A2PHF2)), c(LMPHR1));
        let p2 = c(KPHF3) * b.rate(R_DER, g, rc(T1PHF3));
        let r_a = c(KRPHRA) * b.lag(R_AR, p2, rc(TRPHRA));
        let ana = r_a
            + c(KLPHRA) * b.lag(R_AL, p2, rc(TLPHRA))
            + c(KPHIRA) * limit(c(KPHR1) * f1, c(LMPHRA));
        let ana = limit(sw_a * ana, c(LMRA));
        b.second(R_ACT, dig + ana, so(ACT_A1, ACT_A2));

        // ---- Yaw (Fig. 5.1.3(c)) ----
        let rs = b.second(Y_GYRO, r, so(RG_A1, RG_A2));
        let ys = b.second(Y_ACC, s.lateral_accel_ft_s2, so(LA_A1, LA_A2));
        let r1 = b.lag(Y_AD, rs, rc(Y_AD_T));
        let low = if above { 0.0 } else { 1.0 };
        let s1 =
            c(KRRRYD) * b.lag(Y_DR, r1, rc(TRRRYD)) + low * c(KLRRYD) * b.lag(Y_DL, r1, rc(TLRRYD));
        let s1 = b.washout(Y_DWO, s1, rc(TWRRYD));
        let s2 = fade * (c(KLAYYD) * b.lag(Y_DAY, ys, rc(TLAYYD)) + c(KRPPYD) * p1);
        let dig = b.lag(Y_DZOH, limit(sw_d * (s1 + s2), c(LMYD)), hold);
        let w = c(KRRFI) * b.lag(Y_AW, rs, rc(TRRFI));
        let w = b.washout(Y_AWO, w, rc(TWRRYA));
        // VG60SW: the rate below 60 kt, the accelerometer (TLAYF1 as unity) above.
        let u = if above { c(KLAYF1) * ys } else { w };
        let s3 = c(KYA_HALF)
            * (c(KRRRYA) * b.lag(Y_AR, w, rc(TRRRYA)) + c(KLAYRR) * b.lag(Y_AL, u, rc(TLAYRR)));
        let ana = limit(sw_a * (s3 + fade * c(KRPPYA) * r_a), c(LMYA));
        b.second(Y_ACT, dig + ana, so(ACT_A1, ACT_A2));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bundled file's constants (a copy would drift: read them from it).
    fn bundled() -> SasParams {
        crate::model::HelicopterParams::uh60a()
            .sas
            .expect("uh60a.toml has a [sas] section")
    }

    fn sensors(p: f64, q: f64, r: f64, phi: f64, ay: f64, v: f64) -> SasSensors {
        SasSensors {
            rates_deg_s: [p, q, r],
            roll_deg: phi,
            lateral_accel_ft_s2: ay,
            airspeed_kt: v,
        }
    }

    #[test]
    fn the_steady_state_has_no_derivative() {
        let sas = bundled();
        for s in [
            sensors(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            sensors(1.0, -2.0, 3.0, 5.0, 0.7, 40.0),
            sensors(-3.0, 1.5, -6.0, -20.0, -2.0, 120.0),
        ] {
            let x = sas.steady(&s);
            let d = sas.derivative(&x, &s);
            for (i, v) in d.0.iter().enumerate() {
                assert!(v.abs() < 1e-9, "{}: {v} at {s:?}", SAS_STATE_NAMES[i]);
            }
        }
    }

    #[test]
    fn derivative_into_writes_every_state_and_equals_derivative() {
        // A step keeps each stage's rates in a reused buffer: a state the pass did not write
        // would keep the buffer's old value (NaN here) instead of its rate.
        let sas = bundled();
        let s = sensors(1.0, -2.0, 3.0, 5.0, 0.7, 80.0);
        let mut x = sas.steady(&sensors(0.5, 0.0, -1.0, 2.0, 0.1, 70.0));
        x.0[FADE] = 0.5;
        let mut out = SasStates([f64::NAN; SAS_STATE_LEN]);
        sas.derivative_into(&x, &s, &mut out);
        assert_eq!(out, sas.derivative(&x, &s));
        assert!(out.0.iter().all(|v| v.is_finite()), "{out:?}");
    }

    #[test]
    fn the_rate_channels_wash_out_and_the_attitude_and_accelerometer_paths_stay() {
        let sas = bundled();
        // A steady pitch rate is washed out; a steady yaw rate too (both channels).
        let x = sas.steady(&sensors(0.0, 5.0, 5.0, 0.0, 0.0, 100.0));
        let o = sas.offsets(&x);
        assert_eq!((o.aft_pct, o.pedal_right_pct), (0.0, 0.0));
        // Roll attitude: digital KPHRD + analog KPHIRA KPHR1 KPHF1, both opposing the bank.
        let x = sas.steady(&sensors(0.0, 0.0, 0.0, 2.0, 0.0, 100.0));
        let expected = 2.0 * (-0.139 + 2.413 * -0.703 * 0.0885);
        assert!((sas.offsets(&x).right_pct - expected).abs() < 1e-12);
        // Above 60 kt the lateral accelerometer: digital KLAYYD, analog KYA_HALF KLAYRR KLAYF1.
        let x = sas.steady(&sensors(0.0, 0.0, 0.0, 0.0, 1.0, 100.0));
        let expected = -1.1 + 0.5 * -28.11 * 0.0876;
        assert!((sas.offsets(&x).pedal_right_pct - expected).abs() < 1e-12);
        // Below 60 kt it is off.
        let x = sas.steady(&sensors(0.0, 0.0, 0.0, 0.0, 1.0, 40.0));
        assert_eq!(sas.offsets(&x).pedal_right_pct, 0.0);
    }

    #[test]
    fn a_rate_opposes_itself_and_the_authority_is_limited() {
        let sas = bundled();
        // Integrate a held rate of 2 deg/s (Euler, 1 ms) for 0.3 s, the roll attitude with it
        // (the analog roll channel derives its rate from the vertical gyro): each axis opposes
        // its rate, both channels together (the roll digital alone gives -0.46 %).
        for axis in 0..3 {
            let mut rates = [0.0; 3];
            rates[axis] = 2.0;
            let mut x = SasStates::default();
            for k in 0..300 {
                let phi = rates[0] * f64::from(k) * 1e-3;
                let s = sensors(rates[0], rates[1], rates[2], phi, 0.0, 30.0);
                let d = sas.derivative(&x, &s);
                for i in 0..SAS_STATE_LEN {
                    x.0[i] += 1e-3 * d.0[i];
                }
            }
            let o = sas.offsets(&x);
            let out = [o.right_pct, o.aft_pct, o.pedal_right_pct][axis];
            assert!(out < -0.6, "axis {axis}: {out} %");
        }
        // A large rate saturates both channels: 5 + 5.5 % at most (the actuator overshoots
        // the sum by its damping ratio 0.70's 4.6 % at most).
        let s = sensors(0.0, 100.0, 0.0, 0.0, 0.0, 30.0);
        let mut x = SasStates::default();
        let mut worst: f64 = 0.0;
        for _ in 0..3000 {
            let d = sas.derivative(&x, &s);
            for i in 0..SAS_STATE_LEN {
                x.0[i] += 1e-3 * d.0[i];
            }
            worst = worst.max(sas.offsets(&x).aft_pct.abs());
        }
        assert!(worst > 10.0 && worst < 10.5 * 1.05, "{worst}");
    }

    #[test]
    fn one_channel_alone_runs_at_twice_the_gain() {
        let k = bundled().k;
        let both = SasParams::new(true, k, true, true, Vector3::zeros());
        let digital = SasParams::new(true, k, true, false, Vector3::zeros());
        let off = SasParams::new(true, k, false, false, Vector3::zeros());
        let s = sensors(0.0, 0.0, 0.0, 2.0, 0.0, 100.0);
        let d = digital.offsets(&digital.steady(&s)).right_pct;
        assert!((d - 2.0 * 2.0 * -0.139).abs() < 1e-12, "{d}");
        assert!(both.offsets(&both.steady(&s)).right_pct != d);
        assert_eq!(off.offsets(&off.steady(&s)), StickOffsets::default());
    }
}
