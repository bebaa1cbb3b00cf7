//! Reading configuration files (the only file I/O of the pure modules' inputs).

use std::path::Path;

use crate::io::files::{FileError, TEXT_FILE_LIMIT, excerpt, read_text_limited};
use crate::model::{HelicopterParams, ParamsError};

/// A configuration file that could not be read or is invalid.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read (or is too large, or not text).
    #[error(transparent)]
    Read(#[from] FileError),
    /// The helicopter file is invalid.
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// A flight condition is out of range.
    #[error(transparent)]
    Condition(#[from] ConditionError),
    /// Another TOML file is invalid.
    #[error("{path}: {message}")]
    Parse {
        /// The path.
        path: String,
        /// What is wrong (names the key and line).
        message: String,
    },
}

/// Reads a text file (at most [`TEXT_FILE_LIMIT`] bytes, no binary), with an error naming it.
pub fn read_text(path: &Path) -> Result<String, ConfigError> {
    Ok(read_text_limited(
        path,
        "a parameter file",
        TEXT_FILE_LIMIT,
    )?)
}

/// Loads helicopter parameters from `path`, or the bundled UH-60A when `None`.
pub fn load_helicopter(path: Option<&Path>) -> Result<HelicopterParams, ConfigError> {
    match path {
        None => Ok(HelicopterParams::uh60a()),
        Some(p) => Ok(HelicopterParams::from_toml_str(
            &read_text(p)?,
            &p.display().to_string(),
        )?),
    }
}

/// Parses any `deny_unknown_fields` TOML type, naming `source_name` in errors.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: source_name.to_string(),
        message: excerpt(&e.to_string(), 600),
    })
}

/// A helicopter parameter file's name and text, as recorded with a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigSource {
    /// The file's path, or the bundled file's name.
    pub name: String,
    /// Its text.
    pub text: String,
}

impl ConfigSource {
    /// The file at `path`, or the bundled UH-60A when none is given.
    pub fn load(path: Option<&Path>) -> Result<Self, ConfigError> {
        Ok(match path {
            Some(p) => Self {
                name: p.display().to_string(),
                text: read_text(p)?,
            },
            None => Self::bundled(),
        })
    }

    /// The bundled UH-60A (`assets/helicopters/uh60a.toml`).
    pub fn bundled() -> Self {
        Self {
            name: "assets/helicopters/uh60a.toml (bundled)".to_string(),
            text: crate::model::UH60A_TOML.to_string(),
        }
    }

    /// The parameters it holds.
    pub fn params(&self) -> Result<HelicopterParams, ConfigError> {
        Ok(HelicopterParams::from_toml_str(&self.text, &self.name)?)
    }
}

/// A flight condition that is not a start state: weight, CG and the air's density altitude
/// (the CLI's `--weight-kg`, `--cg-fs-in`, `--cg-wl-in`, `--density-altitude-ft`); every
/// value `None` keeps the parameter file's (or sea level).
#[derive(Debug, Clone, Copy, PartialEq, Default, clap::Args)]
pub struct Conditions {
    /// Gross mass in kg (inertias scale with it); default: the file's (7438.9 kg = 16,400 lb).
    #[arg(long)]
    pub weight_kg: Option<f64>,
    /// Density altitude (ft) of the air at the start condition (ISA); default: sea level at
    /// the airfield.
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["altitude_ft", "temperature_c"])]
    pub density_altitude_ft: Option<f64>,
    /// Pressure altitude (ft) of the start condition, with `--temperature-c`: the density
    /// altitude is computed from them (the model uses the air's density only).
    #[arg(long, allow_negative_numbers = true, requires = "temperature_c")]
    pub altitude_ft: Option<f64>,
    /// Outside air temperature (°C) at `--altitude-ft`.
    #[arg(long, allow_negative_numbers = true, requires = "altitude_ft")]
    pub temperature_c: Option<f64>,
    /// CG fuselage station (in, + aft); default: the file's (360.4).
    #[arg(long)]
    pub cg_fs_in: Option<f64>,
    /// CG waterline (in, + up); default: the file's (247.2).
    #[arg(long)]
    pub cg_wl_in: Option<f64>,
    /// Rotor model preset, overriding the file's `[dynamics] model`: `flight` (flap and
    /// inflow dynamics, servos, governed rotor speed) or `thesis` (quasi-steady rotor).
    #[arg(long)]
    pub model: Option<crate::model::ModelPreset>,
    /// The UH-60A SAS (GenHel's digital and analog pitch, roll and yaw channels), overriding
    /// the file's `[sas] enabled`: `on` or `off`.
    #[arg(long)]
    pub sas: Option<SasSwitch>,
}

/// `--sas on|off` (and a study file's `sas = "on"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SasSwitch {
    /// Engaged.
    On,
    /// Off.
    Off,
}

impl SasSwitch {
    /// `on` or `off`.
    pub fn name(self) -> &'static str {
        match self {
            SasSwitch::On => "on",
            SasSwitch::Off => "off",
        }
    }
}

impl std::str::FromStr for SasSwitch {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "on" => Ok(SasSwitch::On),
            "off" => Ok(SasSwitch::Off),
            _ => Err(format!("'{s}' is not a SAS setting (on or off)")),
        }
    }
}

/// A condition outside the range the model is meant for.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{option} must be within {lo}..{hi} {unit}, got {}", crate::io::units::readable(*value))]
pub struct ConditionError {
    /// The option (`--cg-fs-in`).
    pub option: &'static str,
    /// Lowest accepted.
    pub lo: f64,
    /// Highest accepted.
    pub hi: f64,
    /// Unit.
    pub unit: &'static str,
    /// What was given.
    pub value: f64,
}

/// Recording metadata keys of a condition, with their accepted ranges and units.
const CONDITION_KEYS: [(&str, &str, f64, f64, &str); 6] = [
    ("weight_kg", "--weight-kg", 1000.0, 12_000.0, "kg"),
    (
        "density_altitude_ft",
        "--density-altitude-ft",
        -2000.0,
        20_000.0,
        "ft",
    ),
    ("cg_fs_in", "--cg-fs-in", 300.0, 420.0, "in"),
    ("cg_wl_in", "--cg-wl-in", 180.0, 320.0, "in"),
    ("altitude_ft", "--altitude-ft", -1500.0, 20_000.0, "ft"),
    ("temperature_c", "--temperature-c", -60.0, 55.0, "degC"),
];

/// The range a recording's header may give a flight-condition key (`weight_kg`,
/// `field_elevation_m`, ...): the option's range, and for the field elevation what a density
/// altitude in range with a start height of a few km gives. `None`: not such a key.
pub fn recorded_condition_range(key: &str) -> Option<(f64, f64, &'static str)> {
    if key == "field_elevation_m" {
        return Some((-7000.0, 7000.0, "m"));
    }
    CONDITION_KEYS
        .iter()
        .find(|c| c.0 == key)
        .map(|c| (c.2, c.3, c.4))
}

impl Conditions {
    fn values(&self) -> [Option<f64>; 6] {
        [
            self.weight_kg,
            self.density_altitude_ft,
            self.cg_fs_in,
            self.cg_wl_in,
            self.altitude_ft,
            self.temperature_c,
        ]
    }

    /// The density altitude (ft): `--density-altitude-ft`, or computed from `--altitude-ft`
    /// and `--temperature-c`; `None`: sea level ISA.
    pub fn effective_density_altitude_ft(&self) -> Option<f64> {
        use crate::io::units::M_PER_FT;
        match (
            self.density_altitude_ft,
            self.altitude_ft,
            self.temperature_c,
        ) {
            (Some(d), _, _) => Some(d),
            (None, Some(h), Some(t)) => {
                Some(crate::model::density_altitude(h * M_PER_FT, t + 273.15) / M_PER_FT)
            }
            _ => None,
        }
    }

    /// The air and CG for a figure title: "density altitude 5250 ft, CG FS 351.0 in" (sea
    /// level and the file's CG when not given).
    pub fn label(&self) -> String {
        let mut s = match self.effective_density_altitude_ft() {
            Some(d) => format!("density altitude {d:.0} ft"),
            None => "sea level".to_string(),
        };
        if let Some(fs) = self.cg_fs_in {
            s += &format!(", CG FS {fs:.1} in");
        }
        if let Some(wl) = self.cg_wl_in {
            s += &format!(", CG WL {wl:.1} in");
        }
        s
    }

    /// Checks every given value is finite and in range.
    pub fn validate(&self) -> Result<(), ConditionError> {
        for ((_, option, lo, hi, unit), v) in CONDITION_KEYS.iter().zip(self.values()) {
            if let Some(value) = v
                && !(value.is_finite() && (*lo..=*hi).contains(&value))
            {
                return Err(ConditionError {
                    option,
                    lo: *lo,
                    hi: *hi,
                    unit,
                    value,
                });
            }
        }
        // The density altitude from pressure altitude and temperature must itself be in range.
        let (_, _, lo, hi, unit) = CONDITION_KEYS[1];
        if let Some(value) = self.effective_density_altitude_ft()
            && self.density_altitude_ft.is_none()
            && !(lo..=hi).contains(&value)
        {
            return Err(ConditionError {
                option: "--altitude-ft with --temperature-c (density altitude)",
                lo,
                hi,
                unit,
                value,
            });
        }
        Ok(())
    }

    /// The model of `config` at this weight and CG.
    pub fn helicopter(
        &self,
        config: &ConfigSource,
    ) -> Result<crate::model::Helicopter, ConfigError> {
        self.validate()?;
        let mut p = HelicopterParams::from_toml_str_with_cg(
            &config.text,
            &config.name,
            self.cg_fs_in,
            self.cg_wl_in,
        )?;
        if let Some(m) = self.weight_kg {
            p = p.with_mass(m);
        }
        if let Some(preset) = self.model {
            p = p.with_preset(preset);
        }
        if let Some(sas) = self.sas {
            match p.sas.as_mut() {
                Some(params) => params.enabled = sas == SasSwitch::On,
                None if sas == SasSwitch::On => {
                    return Err(ParamsError::Invalid {
                        source_name: config.name.clone(),
                        key: "sas".into(),
                        reason: "--sas on needs a [sas] section with the SAS constants: copy the one of the bundled assets/helicopters/uh60a.toml".into(),
                    }
                    .into());
                }
                None => {}
            }
        }
        Ok(crate::model::Helicopter::new(p))
    }

    /// The ISA elevation (m) of the airfield origin that puts air `height_m` above it at the
    /// density altitude (0 without one).
    pub fn field_elevation_m(&self, height_m: f64) -> Result<f64, ConditionError> {
        self.validate()?;
        Ok(self
            .effective_density_altitude_ft()
            .map_or(0.0, |ft| ft * crate::io::units::M_PER_FT - height_m))
    }

    /// [`Conditions::field_elevation_m`] for a trim at [`TrimRequest::level`]'s height.
    ///
    /// [`TrimRequest::level`]: crate::model::TrimRequest::level
    pub fn trim_field_elevation_m(&self) -> Result<f64, ConditionError> {
        self.field_elevation_m(crate::model::TrimRequest::level(0.0).altitude)
    }

    /// Writes the given values (and a non-zero field elevation) into a recording's metadata.
    pub fn record(&self, meta: &mut crate::record::Meta, field_elevation_m: f64) {
        for ((key, ..), v) in CONDITION_KEYS.iter().zip(self.values()) {
            if let Some(v) = v {
                meta.extra.push((key.to_string(), v.to_string()));
            }
        }
        if field_elevation_m != 0.0 {
            meta.extra
                .push(("field_elevation_m".into(), field_elevation_m.to_string()));
        }
        if let Some(m) = self.model {
            meta.extra.push(("model".into(), m.name().into()));
        }
        if let Some(s) = self.sas {
            meta.extra.push(("sas".into(), s.name().into()));
        }
    }

    /// The condition a recording was flown at.
    pub fn from_meta(meta: &crate::record::Meta) -> Self {
        let get = |k: &str| meta.extra_value(k);
        Self {
            weight_kg: get("weight_kg"),
            density_altitude_ft: get("density_altitude_ft"),
            cg_fs_in: get("cg_fs_in"),
            cg_wl_in: get("cg_wl_in"),
            altitude_ft: get("altitude_ft"),
            temperature_c: get("temperature_c"),
            model: meta.extra_value("model"),
            sas: meta.extra_value("sas"),
        }
    }

    /// The options given here that differ from `recorded` (a run's [`Conditions::from_meta`]),
    /// in words: a replay with them re-simulates another flight.
    pub fn differences(&self, recorded: &Conditions) -> Vec<String> {
        let f = |o: Option<f64>| {
            o.map_or("value (the parameter file's)".to_string(), |v| {
                v.to_string()
            })
        };
        let mut out = Vec::new();
        for (name, given, was) in [
            ("--weight-kg", self.weight_kg, recorded.weight_kg),
            (
                "--density-altitude-ft",
                self.density_altitude_ft,
                recorded.density_altitude_ft,
            ),
            ("--cg-fs-in", self.cg_fs_in, recorded.cg_fs_in),
            ("--cg-wl-in", self.cg_wl_in, recorded.cg_wl_in),
            ("--altitude-ft", self.altitude_ft, recorded.altitude_ft),
            (
                "--temperature-c",
                self.temperature_c,
                recorded.temperature_c,
            ),
        ] {
            if let Some(v) = given
                && Some(v) != was
            {
                out.push(format!("{name} {v} differs from the run's {}", f(was)));
            }
        }
        if let Some(m) = self.model
            && Some(m) != recorded.model
        {
            out.push(format!("--model {} differs from the run's", m.name()));
        }
        if let Some(s) = self.sas
            && Some(s) != recorded.sas
        {
            out.push(format!("--sas {} differs from the run's", s.name()));
        }
        out
    }

    /// These values, with `other`'s where these are not given.
    pub fn or(&self, other: &Conditions) -> Self {
        Self {
            weight_kg: self.weight_kg.or(other.weight_kg),
            density_altitude_ft: self.density_altitude_ft.or(other.density_altitude_ft),
            cg_fs_in: self.cg_fs_in.or(other.cg_fs_in),
            cg_wl_in: self.cg_wl_in.or(other.cg_wl_in),
            altitude_ft: self.altitude_ft.or(other.altitude_ft),
            temperature_c: self.temperature_c.or(other.temperature_c),
            model: self.model.or(other.model),
            sas: self.sas.or(other.sas),
        }
    }
}
