//! Pilot input shaping (pure, no devices): joystick axis mapping from `assets/input/*.toml`
//! (device, axis, inversion, asymmetric dead zone, expo, range calibration), force trim and
//! beep trim, the keyboard's centre-returning rate controls, and the hot-plug policy. The
//! window layer (`rotorsim fly`, gilrs) feeds raw values in; this turns them into
//! [`PilotInputs`] in % of travel.

use std::path::Path;

use serde::Deserialize;

use crate::model::PilotInputs;

/// The four controls, in [`PilotInputs`] order.
pub const CONTROLS: [&str; 4] = ["collective", "lon_cyclic", "lat_cyclic", "pedal"];

/// The bundled default mapping.
pub const DEFAULT_MAPPING_TOML: &str = include_str!("../../assets/input/default.toml");

/// What a control does when its device is unplugged in flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OnDisconnect {
    /// Keep the last mapped value (default: no sudden input).
    #[default]
    Hold,
    /// Return to the centre (cyclic, pedal) / keep the collective.
    Centre,
}

/// One axis: which device and axis, and how its raw value is shaped.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisMapping {
    /// Case-insensitive substring of the device name; empty: the first connected device.
    #[serde(default)]
    pub device: String,
    /// Axis: a gilrs name (`LeftStickX`, `LeftStickY`, `RightStickX`, `RightStickY`,
    /// `LeftZ`, `RightZ`, `DPadX`, `DPadY`) or a raw event code `code:N`.
    pub axis: String,
    /// Reverse the axis.
    #[serde(default)]
    pub invert: bool,
    /// Dead zone below the centre, as a fraction of that half's travel.
    #[serde(default)]
    pub dead_zone_low: f64,
    /// Dead zone above the centre.
    #[serde(default)]
    pub dead_zone_high: f64,
    /// Expo: 0 linear, 1 fully cubic (y = (1 − e) x + e x³).
    #[serde(default)]
    pub expo: f64,
    /// Raw value at one end of the travel (default −1).
    #[serde(default = "minus_one")]
    pub raw_min: f64,
    /// Raw value at the centre (default 0).
    #[serde(default)]
    pub raw_centre: f64,
    /// Raw value at the other end (default 1).
    #[serde(default = "one")]
    pub raw_max: f64,
}

fn minus_one() -> f64 {
    -1.0
}

fn one() -> f64 {
    1.0
}

/// A button on a device.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ButtonMapping {
    /// Case-insensitive device-name substring; empty: any device.
    #[serde(default)]
    pub device: String,
    /// A gilrs button name (`South`, `East`, `North`, `West`, `LeftTrigger`, `RightTrigger`,
    /// `LeftTrigger2`, `RightTrigger2`, `Select`, `Start`, `DPadUp`, ...) or `code:N`.
    pub button: String,
}

/// Buttons.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Buttons {
    /// Force-trim release: hold, move the stick, release to set the new neutral.
    pub trim_release: Option<ButtonMapping>,
    /// Beep trim forward.
    pub beep_forward: Option<ButtonMapping>,
    /// Beep trim aft.
    pub beep_aft: Option<ButtonMapping>,
    /// Beep trim left.
    pub beep_left: Option<ButtonMapping>,
    /// Beep trim right.
    pub beep_right: Option<ButtonMapping>,
    /// Reset to the start.
    pub reset: Option<ButtonMapping>,
    /// Pause / resume.
    pub pause: Option<ButtonMapping>,
    /// Next camera.
    pub camera: Option<ButtonMapping>,
}

/// Keyboard rates.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyboardRates {
    /// Cyclic/pedal deflection rate while a key is held (fraction of half travel per s).
    pub deflect_per_s: f64,
    /// Return-to-centre rate when released (per s).
    pub centre_per_s: f64,
    /// Largest keyboard deflection (fraction of half travel).
    pub max_deflection: f64,
    /// Collective rate while a key is held (% of travel per s).
    pub collective_pct_per_s: f64,
}

impl Default for KeyboardRates {
    fn default() -> Self {
        Self {
            deflect_per_s: 1.5,
            centre_per_s: 3.0,
            max_deflection: 0.5,
            collective_pct_per_s: 15.0,
        }
    }
}

/// Axes per control.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Axes {
    /// Collective lever.
    pub collective: Option<AxisMapping>,
    /// Longitudinal cyclic.
    pub lon_cyclic: Option<AxisMapping>,
    /// Lateral cyclic.
    pub lat_cyclic: Option<AxisMapping>,
    /// Pedals.
    pub pedal: Option<AxisMapping>,
}

impl Axes {
    /// In [`CONTROLS`] order.
    pub fn as_array(&self) -> [Option<&AxisMapping>; 4] {
        [
            self.collective.as_ref(),
            self.lon_cyclic.as_ref(),
            self.lat_cyclic.as_ref(),
            self.pedal.as_ref(),
        ]
    }
}

/// A whole mapping file.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InputMapping {
    /// Hot-plug policy.
    #[serde(default)]
    pub on_disconnect: OnDisconnect,
    /// Beep-trim rate (fraction of half travel per s).
    #[serde(default = "default_beep")]
    pub beep_per_s: f64,
    /// Axes.
    #[serde(default)]
    pub axes: Axes,
    /// Buttons.
    #[serde(default)]
    pub buttons: Buttons,
    /// Keyboard.
    #[serde(default)]
    pub keyboard: KeyboardRates,
}

fn default_beep() -> f64 {
    0.1
}

/// A mapping file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MappingError {
    /// TOML syntax or schema error.
    #[error("{file}: {reason}")]
    Parse {
        /// File.
        file: String,
        /// What serde/toml said, with the key.
        reason: String,
    },
    /// A value out of range.
    #[error("{file}: {key} = {value}: {reason}")]
    Value {
        /// File.
        file: String,
        /// Dotted key.
        key: String,
        /// The value.
        value: f64,
        /// What is allowed.
        reason: String,
    },
    /// The file could not be read.
    #[error("cannot read input mapping {file}: {reason}")]
    Io {
        /// File.
        file: String,
        /// OS error.
        reason: String,
    },
}

impl InputMapping {
    /// The HUD alerts for the controls whose device is `missing` (in [`CONTROLS`] order):
    /// what the control does now (holds or centres).
    pub fn disconnect_alerts(&self, missing: &[bool; 4]) -> Vec<String> {
        let what = match self.on_disconnect {
            OnDisconnect::Hold => "HOLDING",
            OnDisconnect::Centre => "CENTRED",
        };
        (0..4)
            .filter(|&i| missing[i])
            .map(|i| {
                let name = CONTROLS[i].to_uppercase().replace('_', " ");
                format!("{name} DEVICE DISCONNECTED - {what}")
            })
            .collect()
    }

    /// Parses and validates; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, MappingError> {
        let m: InputMapping = toml::from_str(text).map_err(|e| MappingError::Parse {
            file: file.into(),
            reason: crate::io::files::excerpt(&e.to_string().trim_end().replace('\n', " "), 600),
        })?;
        let bad = |key: String, value: f64, reason: &str| MappingError::Value {
            file: file.into(),
            key,
            value,
            reason: reason.into(),
        };
        for (name, a) in CONTROLS.iter().zip(m.axes.as_array()) {
            let Some(a) = a else { continue };
            for (k, v) in [
                ("dead_zone_low", a.dead_zone_low),
                ("dead_zone_high", a.dead_zone_high),
            ] {
                if !(0.0..0.9).contains(&v) {
                    return Err(bad(format!("axes.{name}.{k}"), v, "must be in [0, 0.9)"));
                }
            }
            if !(0.0..=1.0).contains(&a.expo) {
                return Err(bad(
                    format!("axes.{name}.expo"),
                    a.expo,
                    "must be in [0, 1]",
                ));
            }
            for (k, v) in [
                ("raw_min", a.raw_min),
                ("raw_centre", a.raw_centre),
                ("raw_max", a.raw_max),
            ] {
                if !v.is_finite() {
                    return Err(bad(
                        format!("axes.{name}.{k}"),
                        v,
                        "must be a finite number",
                    ));
                }
            }
            let increasing = a.raw_min < a.raw_centre && a.raw_centre < a.raw_max;
            let decreasing = a.raw_min > a.raw_centre && a.raw_centre > a.raw_max;
            if !(increasing || decreasing) {
                return Err(bad(
                    format!("axes.{name}.raw_centre"),
                    a.raw_centre,
                    "must lie strictly between raw_min and raw_max",
                ));
            }
        }
        let k = &m.keyboard;
        // At most half the travel (or all of the collective) in 10 ms, a frame or two: faster
        // is a typo, and the stick or the trim would jump from end to end.
        for (key, v, max, unit) in [
            (
                "keyboard.deflect_per_s",
                k.deflect_per_s,
                100.0,
                "half travels",
            ),
            (
                "keyboard.centre_per_s",
                k.centre_per_s,
                100.0,
                "half travels",
            ),
            (
                "keyboard.collective_pct_per_s",
                k.collective_pct_per_s,
                10_000.0,
                "%",
            ),
            ("beep_per_s", m.beep_per_s, 100.0, "half travels"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(key.into(), v, "must be a positive number"));
            }
            if v > max {
                return Err(bad(
                    key.into(),
                    v,
                    &format!("must be at most {max} {unit} per second"),
                ));
            }
        }
        if !(k.max_deflection > 0.0 && k.max_deflection <= 1.0) {
            return Err(bad(
                "keyboard.max_deflection".into(),
                k.max_deflection,
                "must be in (0, 1]",
            ));
        }
        Ok(m)
    }

    /// Reads and validates a mapping file.
    pub fn load(path: &Path) -> Result<Self, MappingError> {
        let text = crate::io::files::read_text_limited(
            path,
            "an input mapping",
            crate::io::files::TEXT_FILE_LIMIT,
        )
        .map_err(|e| MappingError::Io {
            file: path.display().to_string(),
            reason: format!("{e}; the bundled mappings are in assets/input/"),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The bundled default (`assets/input/default.toml`).
    pub fn builtin() -> Self {
        Self::from_toml_str(DEFAULT_MAPPING_TOML, "assets/input/default.toml").unwrap_or_default()
    }
}

impl AxisMapping {
    /// Raw device value → shaped deflection in [−1, 1]: calibration (min/centre/max), inversion,
    /// the dead zone on each side of the centre (re-scaled so the output still reaches ±1),
    /// then expo. A non-finite raw value gives 0.
    pub fn shape(&self, raw: f64) -> f64 {
        if !raw.is_finite() {
            return 0.0;
        }
        // Piecewise-linear calibration: centre → 0, min → −1, max → +1.
        let x = if (raw - self.raw_centre) * (self.raw_max - self.raw_centre) >= 0.0 {
            (raw - self.raw_centre) / (self.raw_max - self.raw_centre)
        } else {
            -(raw - self.raw_centre) / (self.raw_min - self.raw_centre)
        };
        let mut x = x.clamp(-1.0, 1.0);
        if self.invert {
            x = -x;
        }
        let dz = if x >= 0.0 {
            self.dead_zone_high
        } else {
            self.dead_zone_low
        };
        let mag = ((x.abs() - dz) / (1.0 - dz)).max(0.0);
        let y = mag.copysign(x);
        (1.0 - self.expo) * y + self.expo * y * y * y
    }
}

/// Deflection in [−1, 1] → % of travel: the collective uses the whole axis (−1 = full down),
/// the cyclics and pedal are centred at 50 %.
pub fn to_percent(control: usize, deflection: f64) -> f64 {
    let d = deflection.clamp(-1.0, 1.0);
    if control == 0 {
        50.0 * (d + 1.0)
    } else {
        50.0 + 50.0 * d
    }
}

/// Force trim and beep trim on the cyclic and pedal (deflections in [−1, 1]; index 0 lon,
/// 1 lat, 2 pedal). With a spring-centred stick, the output is the trimmed neutral plus the
/// stick's deflection. Hold the trim-release button, fly the stick to where you want it and let
/// go: that becomes the new neutral, and the output stays there (each axis frozen) until the
/// stick has sprung back near its centre, so releasing the stick does not jerk the aircraft.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ForceTrim {
    neutral: [f64; 3],
    frozen: [bool; 3],
    held: bool,
}

/// Within this deflection a stick counts as back at its centre.
const CENTRED: f64 = 0.05;

impl ForceTrim {
    /// The trimmed neutral.
    pub fn neutral(&self) -> [f64; 3] {
        self.neutral
    }

    /// One update: `stick` deflections, whether trim release is held, beep-trim direction
    /// (lon + forward, lat + right; −1/0/1) times `beep_per_s × dt`; returns the outputs.
    pub fn update(&mut self, stick: [f64; 3], release_held: bool, beep: [f64; 2]) -> [f64; 3] {
        if self.held && !release_held {
            for ((n, f), s) in self.neutral.iter_mut().zip(&mut self.frozen).zip(stick) {
                *n = (*n + s).clamp(-1.0, 1.0);
                *f = s.abs() > CENTRED;
            }
        }
        self.held = release_held;
        for (n, b) in self.neutral.iter_mut().zip(beep) {
            *n = (*n + b).clamp(-1.0, 1.0);
        }
        std::array::from_fn(|i| {
            if self.frozen[i] && stick[i].abs() <= CENTRED {
                self.frozen[i] = false;
            }
            if self.frozen[i] {
                self.neutral[i]
            } else {
                (self.neutral[i] + stick[i]).clamp(-1.0, 1.0)
            }
        })
    }

    /// Back to centre (on reset).
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

/// Which keyboard controls are held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Keys {
    /// Cyclic forward (↑).
    pub forward: bool,
    /// Cyclic aft (↓).
    pub aft: bool,
    /// Cyclic left (←).
    pub left: bool,
    /// Cyclic right (→).
    pub right: bool,
    /// Left pedal (Z).
    pub pedal_left: bool,
    /// Right pedal (X).
    pub pedal_right: bool,
    /// Collective up (W / Page Up).
    pub collective_up: bool,
    /// Collective down (S / Page Down).
    pub collective_down: bool,
}

/// The keyboard as a pilot: centre-returning, rate-controlled cyclic and pedal; an
/// incremental collective that stays where it was left.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyboardPilot {
    rates: KeyboardRates,
    /// Lon, lat, pedal deflection in [−max, max].
    pub deflection: [f64; 3],
    /// Collective (% of travel).
    pub collective_pct: f64,
}

impl KeyboardPilot {
    /// At `collective_pct`, cyclic and pedal centred.
    pub fn new(rates: KeyboardRates, collective_pct: f64) -> Self {
        Self {
            rates,
            deflection: [0.0; 3],
            collective_pct: collective_pct.clamp(0.0, 100.0),
        }
    }

    /// Advances by `dt` (s) with `keys` held.
    pub fn update(&mut self, keys: &Keys, dt: f64) {
        let r = &self.rates;
        let dirs = [
            (keys.forward, keys.aft),
            (keys.right, keys.left),
            (keys.pedal_right, keys.pedal_left),
        ];
        for (d, (plus, minus)) in self.deflection.iter_mut().zip(dirs) {
            let cmd = f64::from(u8::from(plus)) - f64::from(u8::from(minus));
            if cmd != 0.0 {
                *d = (*d + cmd * r.deflect_per_s * dt).clamp(-r.max_deflection, r.max_deflection);
            } else {
                let step = r.centre_per_s * dt;
                *d = if d.abs() <= step {
                    0.0
                } else {
                    *d - step.copysign(*d)
                };
            }
        }
        let c = f64::from(u8::from(keys.collective_up)) - f64::from(u8::from(keys.collective_down));
        self.collective_pct =
            (self.collective_pct + c * r.collective_pct_per_s * dt).clamp(0.0, 100.0);
    }
}

/// A control's source this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxisReading {
    /// No axis is mapped for it (or no device at all): the keyboard flies it.
    Unmapped,
    /// The mapped device is connected: its raw value.
    Raw(f64),
    /// The mapped device is not connected.
    Disconnected,
}

/// Combines the joystick, the keyboard, the force trim and the hot-plug policy into
/// [`PilotInputs`]; remembers the last joystick values for unplugged devices.
#[derive(Debug, Clone)]
pub struct InputShaper {
    mapping: InputMapping,
    /// Keyboard pilot.
    pub keyboard: KeyboardPilot,
    trim: ForceTrim,
    last: [Option<f64>; 4],
}

impl InputShaper {
    /// A shaper starting at `start` inputs (the keyboard collective there, cyclic trimmed to
    /// the start's stick positions so a trimmed start flies hands-off).
    pub fn new(mapping: InputMapping, start: &PilotInputs) -> Self {
        let keyboard = KeyboardPilot::new(mapping.keyboard.clone(), start.collective_pct);
        let mut trim = ForceTrim::default();
        let s = start.to_array();
        trim.neutral = [
            (s[1] - 50.0) / 50.0,
            (s[2] - 50.0) / 50.0,
            (s[3] - 50.0) / 50.0,
        ];
        Self {
            mapping,
            keyboard,
            trim,
            last: [None; 4],
        }
    }

    /// The mapping.
    pub fn mapping(&self) -> &InputMapping {
        &self.mapping
    }

    /// One frame: joystick readings per control ([`CONTROLS`] order), trim-release held, beep
    /// direction (lon, lat), `dt`. Returns the inputs and, per control, whether its device is
    /// missing (for the HUD).
    pub fn update(
        &mut self,
        readings: [AxisReading; 4],
        trim_release: bool,
        beep: [f64; 2],
        dt: f64,
    ) -> (PilotInputs, [bool; 4]) {
        let axes = self.mapping.axes.as_array();
        let mut missing = [false; 4];
        let mut joy = [None; 4];
        for i in 0..4 {
            joy[i] = match (readings[i], axes[i]) {
                (AxisReading::Raw(raw), Some(a)) => {
                    let v = a.shape(raw);
                    self.last[i] = Some(v);
                    Some(v)
                }
                (AxisReading::Disconnected, Some(_)) => {
                    missing[i] = true;
                    match self.mapping.on_disconnect {
                        OnDisconnect::Hold => self.last[i],
                        OnDisconnect::Centre if i == 0 => self.last[i],
                        OnDisconnect::Centre => Some(0.0),
                    }
                }
                _ => None,
            };
        }
        let k = &self.keyboard;
        let stick = [
            joy[1].unwrap_or(k.deflection[0]),
            joy[2].unwrap_or(k.deflection[1]),
            joy[3].unwrap_or(k.deflection[2]),
        ];
        let rate = self.mapping.beep_per_s * dt;
        let out = self
            .trim
            .update(stick, trim_release, [beep[0] * rate, beep[1] * rate]);
        let collective = match joy[0] {
            Some(v) => to_percent(0, v),
            None => k.collective_pct,
        };
        (
            PilotInputs {
                collective_pct: collective,
                lon_cyclic_pct: to_percent(1, out[0]),
                lat_cyclic_pct: to_percent(2, out[1]),
                pedal_pct: to_percent(3, out[2]),
            },
            missing,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis() -> AxisMapping {
        AxisMapping {
            device: String::new(),
            axis: "LeftStickY".into(),
            invert: false,
            dead_zone_low: 0.0,
            dead_zone_high: 0.0,
            expo: 0.0,
            raw_min: -1.0,
            raw_centre: 0.0,
            raw_max: 1.0,
        }
    }

    #[test]
    fn dead_zone_is_asymmetric_and_rescaled() {
        let a = AxisMapping {
            dead_zone_low: 0.2,
            dead_zone_high: 0.05,
            ..axis()
        };
        assert_eq!(a.shape(0.04), 0.0);
        assert!(a.shape(0.1) > 0.0);
        assert_eq!(a.shape(-0.15), 0.0);
        assert!((a.shape(-0.6) + 0.5).abs() < 1e-12, "{}", a.shape(-0.6));
        assert_eq!(a.shape(1.0), 1.0);
        assert_eq!(a.shape(-1.0), -1.0);
    }

    #[test]
    fn expo_inversion_and_calibration() {
        let e = AxisMapping {
            expo: 1.0,
            ..axis()
        };
        assert!((e.shape(0.5) - 0.125).abs() < 1e-12);
        assert_eq!(e.shape(1.0), 1.0);
        let i = AxisMapping {
            invert: true,
            ..axis()
        };
        assert_eq!(i.shape(0.25), -0.25);
        // A throttle reading 0…65535 with its rest at 2000 and centre at 33000.
        let c = AxisMapping {
            raw_min: 2000.0,
            raw_centre: 33000.0,
            raw_max: 65535.0,
            ..axis()
        };
        assert_eq!(c.shape(2000.0), -1.0);
        assert_eq!(c.shape(33000.0), 0.0);
        assert_eq!(c.shape(65535.0), 1.0);
        assert_eq!(c.shape(0.0), -1.0, "beyond the calibration clamps");
        assert!((c.shape(17500.0) + 0.5).abs() < 1e-12);
        assert_eq!(c.shape(f64::NAN), 0.0);
    }

    #[test]
    fn force_trim_sets_a_new_neutral_without_a_jump() {
        let mut t = ForceTrim::default();
        assert_eq!(t.update([0.3, 0.0, 0.0], false, [0.0; 2])[0], 0.3);
        // Hold the release, move to 0.4, let go: the neutral is 0.4 and the output stays there
        // while the stick springs back.
        t.update([0.4, 0.0, 0.0], true, [0.0; 2]);
        let at_release = t.update([0.4, 0.0, 0.0], false, [0.0; 2]);
        assert!((at_release[0] - 0.4).abs() < 1e-12);
        assert!((t.update([0.2, 0.0, 0.0], false, [0.0; 2])[0] - 0.4).abs() < 1e-12);
        assert!((t.update([0.0, 0.0, 0.0], false, [0.0; 2])[0] - 0.4).abs() < 1e-12);
        // Once centred the stick flies about the new neutral.
        assert!((t.update([0.1, 0.0, 0.0], false, [0.0; 2])[0] - 0.5).abs() < 1e-12);
        // Beep trim nudges it.
        t.update([0.0; 3], false, [0.05, -0.05]);
        assert!((t.neutral()[0] - 0.45).abs() < 1e-12);
        assert!((t.neutral()[1] + 0.05).abs() < 1e-12);
    }

    #[test]
    fn keyboard_returns_to_centre_and_the_collective_stays() {
        let mut k = KeyboardPilot::new(KeyboardRates::default(), 40.0);
        let held = Keys {
            forward: true,
            collective_up: true,
            ..Keys::default()
        };
        for _ in 0..100 {
            k.update(&held, 0.01);
        }
        assert_eq!(k.deflection[0], 0.5, "capped at max_deflection");
        assert!((k.collective_pct - 55.0).abs() < 1e-9);
        for _ in 0..20 {
            k.update(&Keys::default(), 0.01);
        }
        assert_eq!(k.deflection[0], 0.0, "back at the centre in 0.2 s");
        assert!((k.collective_pct - 55.0).abs() < 1e-9);
    }

    #[test]
    fn an_unplugged_stick_holds_or_centres_and_unmapped_controls_use_the_keyboard() {
        let mut m = InputMapping::builtin();
        m.axes.lon_cyclic = Some(axis());
        m.axes.collective = None;
        let start = PilotInputs::default();
        let mut s = InputShaper::new(m.clone(), &start);
        let (u, missing) = s.update(
            [
                AxisReading::Unmapped,
                AxisReading::Raw(0.5),
                AxisReading::Unmapped,
                AxisReading::Unmapped,
            ],
            false,
            [0.0; 2],
            0.01,
        );
        assert_eq!(u.lon_cyclic_pct, 75.0);
        assert_eq!(u.collective_pct, 50.0, "keyboard collective");
        assert_eq!(missing, [false; 4]);
        let gone = [
            AxisReading::Unmapped,
            AxisReading::Disconnected,
            AxisReading::Unmapped,
            AxisReading::Unmapped,
        ];
        let (u, missing) = s.update(gone, false, [0.0; 2], 0.01);
        assert_eq!(u.lon_cyclic_pct, 75.0, "holds the last value");
        assert!(missing[1]);
        m.on_disconnect = OnDisconnect::Centre;
        let mut s = InputShaper::new(m, &start);
        s.update(
            [
                AxisReading::Unmapped,
                AxisReading::Raw(0.5),
                AxisReading::Unmapped,
                AxisReading::Unmapped,
            ],
            false,
            [0.0; 2],
            0.01,
        );
        assert_eq!(s.update(gone, false, [0.0; 2], 0.01).0.lon_cyclic_pct, 50.0);
    }

    #[test]
    fn bad_mapping_files_name_the_key() {
        let e =
            InputMapping::from_toml_str("[axes.pedal]\naxis = \"LeftZ\"\nexpo = 2.0\n", "m.toml")
                .unwrap_err()
                .to_string();
        assert!(e.contains("m.toml") && e.contains("axes.pedal.expo"), "{e}");
        let e =
            InputMapping::from_toml_str("[axes.pedal]\naxis = \"LeftZ\"\nexpoo = 0.1\n", "m.toml")
                .unwrap_err()
                .to_string();
        assert!(e.contains("m.toml") && e.contains("expoo"), "{e}");
        let e = InputMapping::from_toml_str(
            "[axes.collective]\naxis = \"RightZ\"\nraw_min = 0\nraw_centre = 0\nraw_max = 1\n",
            "c.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("axes.collective.raw_centre"), "{e}");
        assert!(InputMapping::from_toml_str(DEFAULT_MAPPING_TOML, "default").is_ok());
        // A rate that crosses the travel in less than 10 ms was accepted.
        let e = InputMapping::from_toml_str("beep_per_s = 1e9\n", "b.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("b.toml") && e.contains("beep_per_s") && e.contains("at most"),
            "{e}"
        );
    }
}
