//! Flight controls: pilot inputs in percent of travel → blade angles (thesis section 2-7,
//! TM-85890 gearings), cyclic mixing, optional SCAS, first-order actuators.
//!
//! Sign conventions of the outputs are Padfield's: θ1s > 0 tilts the disc back (nose-up),
//! θ1c > 0 tilts it to port. Forward stick therefore gives θ1s < 0 (TM's B1 = −θ1s) and right
//! stick gives θ1c < 0 (A1 = −θ1c).

use super::params::ControlParams;
use super::sas::StickOffsets;

/// Authority of the pitch-bias actuator (% of its travel).
const PBA_AUTHORITY_PCT: f64 = 15.0;

/// Pilot control positions in percent of travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PilotInputs {
    /// Collective lever, 0 = full down, 100 = full up.
    pub collective_pct: f64,
    /// Longitudinal cyclic, 50 = centred, 100 = full forward.
    pub lon_cyclic_pct: f64,
    /// Lateral cyclic, 50 = centred, 100 = full right.
    pub lat_cyclic_pct: f64,
    /// Pedals, 50 = centred, 100 = full right.
    pub pedal_pct: f64,
}

impl Default for PilotInputs {
    fn default() -> Self {
        Self {
            collective_pct: 50.0,
            lon_cyclic_pct: 50.0,
            lat_cyclic_pct: 50.0,
            pedal_pct: 50.0,
        }
    }
}

/// A pilot input that is not a finite number.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "pilot input `{axis}` is not a finite number ({value}); inputs are percent of travel, 0 to 100"
)]
pub struct InputError {
    /// Axis name.
    pub axis: &'static str,
    /// The value given.
    pub value: f64,
}

impl PilotInputs {
    /// The inputs as an array (collective, lon, lat, pedal).
    pub fn to_array(self) -> [f64; 4] {
        [
            self.collective_pct,
            self.lon_cyclic_pct,
            self.lat_cyclic_pct,
            self.pedal_pct,
        ]
    }

    /// From an array (collective, lon, lat, pedal).
    pub fn from_array(a: [f64; 4]) -> Self {
        Self {
            collective_pct: a[0],
            lon_cyclic_pct: a[1],
            lat_cyclic_pct: a[2],
            pedal_pct: a[3],
        }
    }

    /// Clamps every axis to 0…100 %; a non-finite axis is an error (never silently replaced).
    pub fn clamped(self) -> Result<Self, InputError> {
        let names = [
            "collective_pct",
            "lon_cyclic_pct",
            "lat_cyclic_pct",
            "pedal_pct",
        ];
        let mut a = self.to_array();
        for (x, axis) in a.iter_mut().zip(names) {
            if !x.is_finite() {
                return Err(InputError { axis, value: *x });
            }
            *x = x.clamp(0.0, 100.0);
        }
        Ok(Self::from_array(a))
    }
}

/// Blade angles (rad): main-rotor root collective, cyclics in hub axes, tail-rotor root pitch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BladePitch {
    /// Main-rotor collective at the blade root θ0 (rad); θ0 at 0.75 R is θ0 + 0.75 θtw.
    pub theta0: f64,
    /// Longitudinal cyclic θ1s (rad).
    pub theta1s: f64,
    /// Lateral cyclic θ1c (rad).
    pub theta1c: f64,
    /// Tail-rotor collective at the root θ0T (rad).
    pub theta0t: f64,
}

impl BladePitch {
    /// As an array (θ0, θ1s, θ1c, θ0T).
    pub fn to_array(self) -> [f64; 4] {
        [self.theta0, self.theta1s, self.theta1c, self.theta0t]
    }
    /// From an array (θ0, θ1s, θ1c, θ0T).
    pub fn from_array(a: [f64; 4]) -> Self {
        Self {
            theta0: a[0],
            theta1s: a[1],
            theta1c: a[2],
            theta0t: a[3],
        }
    }
}

/// Stick displacements in inches, TM-85890 senses (+ up, + forward, + right, + right pedal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickInches {
    /// Collective from the bottom (in).
    pub collective: f64,
    /// Longitudinal from centre, + forward (in).
    pub longitudinal: f64,
    /// Lateral from centre, + right (in).
    pub lateral: f64,
    /// Pedal from centre, + right (in).
    pub pedal: f64,
}

/// The flight-control system (mechanical gearing, mixing, SCAS and actuators).
#[derive(Debug, Clone)]
pub struct FlightControls {
    p: ControlParams,
    mix: (f64, f64),
}

impl FlightControls {
    /// Builds the control system.
    pub fn new(p: ControlParams) -> Self {
        let mix = (p.mixing_angle.cos(), p.mixing_angle.sin());
        Self { p, mix }
    }

    /// Parameters.
    pub fn params(&self) -> &ControlParams {
        &self.p
    }

    /// Percent of travel → inches (inputs already clamped).
    pub fn stick_inches(&self, u: &PilotInputs) -> StickInches {
        let p = &self.p;
        StickInches {
            collective: u.collective_pct / 100.0 * p.collective_travel_in,
            longitudinal: (u.lon_cyclic_pct - 50.0) / 50.0 * p.cyclic_half_travel_in,
            lateral: (u.lat_cyclic_pct - 50.0) / 50.0 * p.cyclic_half_travel_in,
            pedal: (u.pedal_pct - 50.0) / 50.0 * p.pedal_half_travel_in,
        }
    }

    /// Inches → percent of travel (inverse of [`Self::stick_inches`]).
    pub fn inches_to_pct(&self, s: &StickInches) -> PilotInputs {
        let p = &self.p;
        PilotInputs {
            collective_pct: s.collective / p.collective_travel_in * 100.0,
            lon_cyclic_pct: 50.0 + s.longitudinal / p.cyclic_half_travel_in * 50.0,
            lat_cyclic_pct: 50.0 + s.lateral / p.cyclic_half_travel_in * 50.0,
            pedal_pct: 50.0 + s.pedal / p.pedal_half_travel_in * 50.0,
        }
    }

    /// Commanded blade angles for clamped pilot inputs; `attitude` = (φ, θ) and `rates` = (p, q)
    /// feed the SCAS when it is enabled; `pitch_bias_pct` is the pitch-bias actuator position;
    /// `sas` what the UH-60A SAS actuators add (`None` without it engaged), ahead of the
    /// mixing.
    pub fn command(
        &self,
        u: &PilotInputs,
        attitude: (f64, f64),
        rates: (f64, f64),
        pitch_bias_pct: f64,
        sas: Option<&StickOffsets>,
    ) -> BladePitch {
        let p = &self.p;
        let mut s = self.stick_inches(u);
        if let Some(sas) = sas {
            // Percent of full travel: twice the half travel of the cyclic and the pedal.
            s.longitudinal -= sas.aft_pct / 50.0 * p.cyclic_half_travel_in;
            s.lateral += sas.right_pct / 50.0 * p.cyclic_half_travel_in;
            s.pedal += sas.pedal_right_pct / 50.0 * p.pedal_half_travel_in;
        }
        // The PBA adds −0.1 in of longitudinal stick per % (TM-85890 Fig. 11, S1).
        s.longitudinal -= 0.1 * pitch_bias_pct;
        let theta0 = p.collective_root_pitch + p.collective_gearing * s.collective;
        // TM-85890 swashplate tilts: B1 + forward, A1 + right (uh60a.md §1.7).
        let b1 = p.lon_gearing
            * (s.longitudinal
                + p.lon_collective_coupling * s.collective
                + p.lon_pedal_coupling * s.pedal);
        let a1 = p.lat_gearing * (s.lateral + p.lat_collective_coupling * s.collective);
        let mut th1s = -b1;
        let mut th1c = -a1;
        if p.scas_enabled {
            // eq. 2-106/2-107 with the signs that make positive gains stabilising in Padfield's
            // convention: nose-up θ, q want θ1s < 0; right roll φ, p want θ1c > 0.
            th1s -= p.k_theta * attitude.1 + p.k_q * rates.1;
            th1c += p.k_phi * attitude.0 + p.k_p * rates.0;
        }
        // Cyclic mixing (eq. 2-100).
        let (c, sn) = self.mix;
        let theta1s = c * th1s + sn * th1c;
        let theta1c = -sn * th1s + c * th1c;
        let theta0t =
            p.tr_pitch_centre + p.tr_gearing * (s.pedal + p.tr_collective_coupling * s.collective);
        BladePitch {
            theta0,
            theta1s,
            theta1c,
            theta0t,
        }
    }

    /// Pitch-bias actuator command (%) for pitch attitude θ, pitch rate q (rad, rad/s) and
    /// equivalent airspeed (m/s, what the airspeed system reads): TM-85890 Fig. 11 as
    /// transcribed in S1, limited to ±15 %.
    pub fn pitch_bias_command(&self, pitch: f64, q: f64, equivalent_airspeed: f64) -> f64 {
        if !self.p.pitch_bias_actuator {
            return 0.0;
        }
        let v_kt = equivalent_airspeed / crate::io::units::MPS_PER_KT;
        let pct = -0.375 * pitch.to_degrees().clamp(-20.0, 20.0)
            - 0.13125 * q.to_degrees().clamp(-34.5, 34.5)
            + 0.0525 * (v_kt - 80.0).clamp(0.0, 100.0)
            - 4.9;
        pct.clamp(-PBA_AUTHORITY_PCT, PBA_AUTHORITY_PCT)
    }

    /// PBA rate (%/s): 10 s⁻¹ first-order lag, limited to 3 %/s (TM-85890 Fig. 11, S1).
    pub fn pitch_bias_rate(&self, actual_pct: f64, commanded_pct: f64) -> f64 {
        ((commanded_pct - actual_pct) * 10.0).clamp(-3.0, 3.0)
    }

    /// Actuator rates dθ/dt = (θ_cmd − θ)/τ (eq. 2-99).
    pub fn actuator_rates(&self, actual: &BladePitch, commanded: &BladePitch) -> BladePitch {
        let k = 1.0 / self.p.actuator_tau;
        let a = actual.to_array();
        let c = commanded.to_array();
        BladePitch::from_array(std::array::from_fn(|i| (c[i] - a[i]) * k))
    }
}
