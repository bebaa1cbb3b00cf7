//! Motion platforms: the washout tuning and the limits of a motion base, from a platform file
//! (`assets/motion/*.toml`, every value with its source or `[A]`), and the inverse kinematics
//! of a Stewart platform (leg lengths from the pose).
//!
//! Platform frame: x forward, y right, z down (NED-like), origin at the platform's neutral
//! pose; angles roll, pitch, yaw (rad) in the aerospace z-y-x order.

use nalgebra::{Rotation3, Vector3};
use serde::Deserialize;

/// Six degrees of freedom: surge, sway, heave (m, z down), roll, pitch, yaw (rad).
pub type Pose = [f64; 6];

/// Names of the six degrees of freedom, in [`Pose`] order.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// The bundled platforms: name, file, text.
const BUILTIN: [(&str, &str, &str); 2] = [
    (
        "hexapod",
        "assets/motion/hexapod.toml",
        include_str!("../../assets/motion/hexapod.toml"),
    ),
    (
        "cms",
        "assets/motion/cms.toml",
        include_str!("../../assets/motion/cms.toml"),
    ),
];

/// `[washout]`: the classical washout's tuning (Reid & Nahon structure), per axis x, y, z.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WashoutParams {
    /// Scale on the aircraft's specific-force changes from 1 g (per body axis).
    pub specific_force_scale: [f64; 3],
    /// Limit on the scaled specific-force changes (m/s²).
    pub specific_force_limit_m_s2: [f64; 3],
    /// Scale on the aircraft's angular rates.
    pub angular_rate_scale: [f64; 3],
    /// Limit on the scaled angular rates (deg/s).
    pub angular_rate_limit_deg_s: [f64; 3],
    /// Translational high-pass: second-order natural frequency (rad/s).
    pub translational_wn_rad_s: [f64; 3],
    /// Translational high-pass: damping ratio.
    pub translational_zeta: [f64; 3],
    /// Translational high-pass: first-order break (rad/s), the third order.
    pub translational_wb_rad_s: [f64; 3],
    /// Tilt coordination low-pass natural frequency (rad/s).
    pub tilt_wn_rad_s: f64,
    /// Tilt coordination low-pass damping ratio.
    pub tilt_zeta: f64,
    /// Tilt rate limit (deg/s), below the semicircular canals' threshold.
    pub tilt_rate_limit_deg_s: f64,
    /// Tilt angle limit (deg).
    pub tilt_angle_limit_deg: f64,
    /// Tilt angular-acceleration limit (deg/s²): the rate limit is reached smoothly, so the
    /// platform's angular acceleration stays bounded.
    pub tilt_acceleration_limit_deg_s2: f64,
    /// Rotational first-order high-pass break per Euler axis (rad/s).
    pub rotational_wb_rad_s: [f64; 3],
}

/// `[limits]`: per degree of freedom (surge, sway, heave in m; roll, pitch, yaw in deg).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsFile {
    /// Largest excursion from neutral (m, deg).
    pub position: [f64; 6],
    /// Largest speed (m/s, deg/s).
    pub velocity: [f64; 6],
    /// Largest acceleration (m/s², deg/s²).
    pub acceleration: [f64; 6],
}

/// `[hexapod]`: a Stewart platform's joint geometry and leg limits.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HexapodFile {
    /// Radius of the base joint circle (m).
    pub base_radius_m: f64,
    /// Radius of the platform joint circle (m).
    pub platform_radius_m: f64,
    /// Angle between the two joints of a base pair (deg).
    pub base_joint_separation_deg: f64,
    /// Angle between the two joints of a platform pair (deg).
    pub platform_joint_separation_deg: f64,
    /// Height of the platform joint plane above the base joint plane at neutral (m).
    pub neutral_height_m: f64,
    /// Usable leg stroke, centred on the neutral leg length (m, total).
    pub leg_stroke_m: f64,
    /// Largest leg speed (m/s).
    pub leg_velocity_limit_m_s: f64,
    /// Largest leg acceleration (m/s²).
    pub leg_acceleration_limit_m_s2: f64,
}

/// `[perception]`: the thresholds a delivered cue is judged by (pilot, not platform).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerceptionFile {
    /// Specific-force threshold (m/s²).
    pub specific_force_m_s2: f64,
    /// Angular-rate threshold (deg/s).
    pub angular_rate_deg_s: f64,
}

/// Kinds of platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlatformKind {
    /// A Stewart platform: legs with stroke, speed and acceleration limits.
    Hexapod,
    /// Independent per-axis limits (a serial robot or rail approximated).
    Cartesian,
}

/// A platform file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    /// Short name (`hexapod`, `cms`).
    pub name: String,
    /// What it is.
    pub kind: PlatformKind,
    /// Where its numbers come from.
    pub source: String,
    /// The washout tuning.
    pub washout: WashoutParams,
    /// Per-axis limits.
    pub limits: LimitsFile,
    /// Perception thresholds for the false-cue count.
    pub perception: PerceptionFile,
    /// Stewart-platform geometry (`kind = "hexapod"` only).
    #[serde(default)]
    pub hexapod: Option<HexapodFile>,
}

/// A platform file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlatformError {
    /// Unknown bundled name.
    #[error("unknown platform '{name}': use one of {valid:?} or a platform file (.toml)")]
    Unknown {
        /// The name given.
        name: String,
        /// The bundled names.
        valid: Vec<&'static str>,
    },
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] crate::io::files::FileError),
    /// Malformed or invalid.
    #[error("{file}: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// What is wrong (names the key).
        message: String,
    },
}

/// A platform ready to use (SI, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct Platform {
    /// The file's content.
    pub file: PlatformFile,
    /// Where it came from.
    pub source_name: String,
    /// Limits in SI: position, velocity, acceleration per DOF (m, rad).
    pub position_limit: Pose,
    /// Speed limits (m/s, rad/s).
    pub velocity_limit: Pose,
    /// Acceleration limits (m/s², rad/s²).
    pub acceleration_limit: Pose,
    /// Base joints (platform frame, m), for a hexapod.
    pub base_joints: Vec<Vector3<f64>>,
    /// Platform joints (moving frame, m), for a hexapod.
    pub platform_joints: Vec<Vector3<f64>>,
    /// Neutral leg length (m), for a hexapod.
    pub neutral_leg_m: f64,
}

impl Platform {
    /// The names of the bundled platforms.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _, _)| *n).collect()
    }

    /// A bundled platform by name, or a platform file (a path ending in `.toml`).
    pub fn by_name_or_file(name: &str) -> Result<Platform, PlatformError> {
        if let Some((_, file, text)) = BUILTIN.iter().find(|(n, _, _)| *n == name) {
            return Self::from_toml_str(text, file);
        }
        if name.ends_with(".toml") || std::path::Path::new(name).exists() {
            let path = std::path::Path::new(name);
            let text = crate::io::files::read_text_limited(
                path,
                "a platform file",
                crate::io::files::TEXT_FILE_LIMIT,
            )?;
            return Self::from_toml_str(&text, name);
        }
        Err(PlatformError::Unknown {
            name: name.into(),
            valid: Self::builtin_names(),
        })
    }

    /// Parses and checks a platform file; `source_name` names it in errors.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Platform, PlatformError> {
        let invalid = |message: String| PlatformError::Invalid {
            file: source_name.into(),
            message,
        };
        let file: PlatformFile = toml::from_str(text)
            .map_err(|e| invalid(crate::io::files::excerpt(&e.to_string(), 600)))?;
        let w = &file.washout;
        let mut positive: Vec<(String, f64)> = Vec::new();
        let mut push3 = |k: &str, v: &[f64; 3]| {
            for (i, x) in v.iter().enumerate() {
                positive.push((format!("washout.{k}[{i}]"), *x));
            }
        };
        push3("specific_force_limit_m_s2", &w.specific_force_limit_m_s2);
        push3("angular_rate_limit_deg_s", &w.angular_rate_limit_deg_s);
        push3("translational_wn_rad_s", &w.translational_wn_rad_s);
        push3("translational_zeta", &w.translational_zeta);
        push3("translational_wb_rad_s", &w.translational_wb_rad_s);
        push3("rotational_wb_rad_s", &w.rotational_wb_rad_s);
        for (k, x) in [
            ("tilt_wn_rad_s", w.tilt_wn_rad_s),
            ("tilt_zeta", w.tilt_zeta),
            ("tilt_rate_limit_deg_s", w.tilt_rate_limit_deg_s),
            (
                "tilt_acceleration_limit_deg_s2",
                w.tilt_acceleration_limit_deg_s2,
            ),
        ] {
            positive.push((format!("washout.{k}"), x));
        }
        positive.push((
            "perception.specific_force_m_s2".into(),
            file.perception.specific_force_m_s2,
        ));
        positive.push((
            "perception.angular_rate_deg_s".into(),
            file.perception.angular_rate_deg_s,
        ));
        let l = &file.limits;
        for (k, v) in [
            ("position", &l.position),
            ("velocity", &l.velocity),
            ("acceleration", &l.acceleration),
        ] {
            for (i, x) in v.iter().enumerate() {
                positive.push((format!("limits.{k}[{i}] ({})", DOF_NAMES[i]), *x));
            }
        }
        if let Some(h) = &file.hexapod {
            for (k, x) in [
                ("base_radius_m", h.base_radius_m),
                ("platform_radius_m", h.platform_radius_m),
                ("neutral_height_m", h.neutral_height_m),
                ("leg_stroke_m", h.leg_stroke_m),
                ("leg_velocity_limit_m_s", h.leg_velocity_limit_m_s),
                ("leg_acceleration_limit_m_s2", h.leg_acceleration_limit_m_s2),
            ] {
                positive.push((format!("hexapod.{k}"), x));
            }
        }
        if let Some((k, x)) = positive.iter().find(|(_, x)| !(x.is_finite() && *x > 0.0)) {
            return Err(invalid(format!("{k} = {x}: must be a positive number")));
        }
        let finite = w
            .specific_force_scale
            .iter()
            .chain(&w.angular_rate_scale)
            .all(|x| x.is_finite() && (0.0..=1.0).contains(x));
        if !finite {
            return Err(invalid(
                "washout.specific_force_scale and angular_rate_scale must be within 0..1".into(),
            ));
        }
        if !(w.tilt_angle_limit_deg.is_finite() && (0.0..60.0).contains(&w.tilt_angle_limit_deg)) {
            return Err(invalid(
                "washout.tilt_angle_limit_deg must be within 0..60".into(),
            ));
        }
        let si = |v: &[f64; 6]| -> Pose {
            std::array::from_fn(|i| if i < 3 { v[i] } else { v[i].to_radians() })
        };
        let (mut base_joints, mut platform_joints, mut neutral_leg_m) =
            (Vec::new(), Vec::new(), 0.0);
        match (file.kind, &file.hexapod) {
            (PlatformKind::Hexapod, Some(h)) => {
                // Joint pairs: base pairs centred on 0°, 120°, 240°; platform pairs on 60°,
                // 180°, 300°, so each leg runs from a base pair to the neighbouring platform pair.
                for k in 0..3 {
                    for side in [-1.0, 1.0] {
                        let a = (120.0 * k as f64 + side * 0.5 * h.base_joint_separation_deg)
                            .to_radians();
                        base_joints.push(Vector3::new(
                            h.base_radius_m * a.cos(),
                            h.base_radius_m * a.sin(),
                            0.0,
                        ));
                        let b = (120.0 * k as f64
                            + side * (60.0 - 0.5 * h.platform_joint_separation_deg))
                            .to_radians();
                        platform_joints.push(Vector3::new(
                            h.platform_radius_m * b.cos(),
                            h.platform_radius_m * b.sin(),
                            0.0,
                        ));
                    }
                }
                let p = Platform {
                    file: file.clone(),
                    source_name: source_name.into(),
                    position_limit: si(&l.position),
                    velocity_limit: si(&l.velocity),
                    acceleration_limit: si(&l.acceleration),
                    base_joints: base_joints.clone(),
                    platform_joints: platform_joints.clone(),
                    neutral_leg_m: 0.0,
                };
                neutral_leg_m = p.leg_lengths(&[0.0; 6])[0];
                if 0.5 * h.leg_stroke_m >= neutral_leg_m {
                    return Err(invalid(
                        "hexapod.leg_stroke_m: half the stroke must be shorter than the neutral leg".into(),
                    ));
                }
            }
            (PlatformKind::Hexapod, None) => {
                return Err(invalid(
                    "kind = \"hexapod\" needs a [hexapod] section".into(),
                ));
            }
            (PlatformKind::Cartesian, Some(_)) => {
                return Err(invalid("[hexapod] is only for kind = \"hexapod\"".into()));
            }
            (PlatformKind::Cartesian, None) => {}
        }
        Ok(Platform {
            position_limit: si(&l.position),
            velocity_limit: si(&l.velocity),
            acceleration_limit: si(&l.acceleration),
            file,
            source_name: source_name.into(),
            base_joints,
            platform_joints,
            neutral_leg_m,
        })
    }

    /// The platform's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// Leg lengths (m) of a hexapod at `pose`; empty for other kinds. A leg runs from base
    /// joint i to platform joint i: `|t + R p_i − b_i|`, with the platform joint plane at
    /// `neutral_height_m` above the base (z down) plus the heave.
    pub fn leg_lengths(&self, pose: &Pose) -> Vec<f64> {
        let Some(h) = &self.file.hexapod else {
            return Vec::new();
        };
        let r = Rotation3::from_euler_angles(pose[3], pose[4], pose[5]);
        let t = Vector3::new(pose[0], pose[1], pose[2] - h.neutral_height_m);
        self.base_joints
            .iter()
            .zip(&self.platform_joints)
            .map(|(b, p)| (t + r * p - b).norm())
            .collect()
    }

    /// A hexapod's leg limits: half the stroke (m, either way from the neutral length), speed
    /// (m/s) and acceleration (m/s²); `None` for other kinds.
    pub fn leg_limits(&self) -> Option<[f64; 3]> {
        self.file.hexapod.as_ref().map(|h| {
            [
                0.5 * h.leg_stroke_m,
                h.leg_velocity_limit_m_s,
                h.leg_acceleration_limit_m_s2,
            ]
        })
    }
}
