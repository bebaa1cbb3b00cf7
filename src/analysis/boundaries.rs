//! ADS-33 Level boundaries read from data (`assets/ads33/*.toml`), never from code (pure: the
//! caller passes the text). Every file carries a `provenance` string that reports must show:
//! the bundled values are recalled, not transcribed (ads33.md §2–3).

use serde::Deserialize;

/// The bundled bandwidth / phase-delay boundaries (hover and low speed).
pub const BANDWIDTH_TOML: &str = include_str!("../../assets/ads33/bandwidth_hover.toml");
/// The bundled attitude-quickness boundaries (hover and low speed).
pub const QUICKNESS_TOML: &str = include_str!("../../assets/ads33/quickness_hover.toml");

/// ADS-33 mission-task-element category of a chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum MteCategory {
    /// Target acquisition and tracking.
    TargetAcquisition,
    /// All other MTEs (UCE 1, fully attended).
    AllOther,
}

/// The response axis of a chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ChartAxis {
    /// Roll.
    Roll,
    /// Pitch.
    Pitch,
    /// Yaw.
    Yaw,
}

/// One Level boundary on the (ωBW, τp) plane: a minimum-bandwidth line turning into a τp
/// ceiling (ads33.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandwidthCorner {
    /// Minimum bandwidth (rad/s).
    pub min_bandwidth_rad_s: f64,
    /// Phase-delay ceiling (s); absent where the source gives none.
    #[serde(default)]
    pub max_phase_delay_s: Option<f64>,
}

impl BandwidthCorner {
    /// Whether (ωBW, τp) lies on the better side of this boundary.
    pub fn contains(&self, bandwidth: f64, phase_delay: f64) -> bool {
        bandwidth >= self.min_bandwidth_rad_s
            && self.max_phase_delay_s.is_none_or(|t| phase_delay <= t)
    }
}

/// A bandwidth chart for one axis and MTE category.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandwidthChart {
    /// Axis.
    pub axis: ChartAxis,
    /// MTE category.
    pub mte: MteCategory,
    /// Level 1/2 boundary.
    pub level_1_2: BandwidthCorner,
    /// Level 2/3 boundary.
    pub level_2_3: BandwidthCorner,
}

impl BandwidthChart {
    /// The Level (1, 2 or 3) of a (ωBW, τp) point.
    pub fn level(&self, bandwidth: f64, phase_delay: f64) -> u8 {
        if self.level_1_2.contains(bandwidth, phase_delay) {
            1
        } else if self.level_2_3.contains(bandwidth, phase_delay) {
            2
        } else {
            3
        }
    }
}

/// The bandwidth boundary file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandwidthBoundaries {
    /// Where the numbers come from, shown in every report.
    pub provenance: String,
    /// Flight condition the charts apply to.
    pub condition: String,
    /// The charts.
    pub chart: Vec<BandwidthChart>,
}

/// A quickness boundary: Q (1/s) against Δ_min (deg), linear between points, constant beyond.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuicknessChart {
    /// Axis.
    pub axis: ChartAxis,
    /// MTE category.
    pub mte: MteCategory,
    /// Level 1 boundary points `[delta_min_deg, quickness_per_s]`, Δ increasing.
    pub level_1: Vec<[f64; 2]>,
}

impl QuicknessChart {
    /// Boundary quickness (1/s) at Δ_min (deg).
    pub fn level_1_at(&self, delta_min_deg: f64) -> f64 {
        let p = &self.level_1;
        if delta_min_deg <= p[0][0] {
            return p[0][1];
        }
        for s in p.windows(2) {
            if delta_min_deg <= s[1][0] {
                let a = (delta_min_deg - s[0][0]) / (s[1][0] - s[0][0]);
                return s[0][1] + a * (s[1][1] - s[0][1]);
            }
        }
        p[p.len() - 1][1]
    }
}

/// The quickness boundary file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuicknessBoundaries {
    /// Where the numbers come from, shown in every report.
    pub provenance: String,
    /// Flight condition the charts apply to.
    pub condition: String,
    /// The charts.
    pub chart: Vec<QuicknessChart>,
}

/// A boundary file is invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name}: {message}")]
pub struct BoundaryError {
    /// The file (or "bundled ...").
    pub name: String,
    /// What is wrong.
    pub message: String,
}

impl BandwidthBoundaries {
    /// Parses and checks a file's text; `name` is used in errors.
    pub fn parse(text: &str, name: &str) -> Result<Self, BoundaryError> {
        let b: Self = toml::from_str(text).map_err(|e| BoundaryError {
            name: name.into(),
            message: crate::io::files::excerpt(&e.to_string(), 600),
        })?;
        for c in &b.chart {
            let ok = |k: &BandwidthCorner| {
                k.min_bandwidth_rad_s.is_finite()
                    && k.min_bandwidth_rad_s > 0.0
                    && k.max_phase_delay_s.is_none_or(|t| t.is_finite() && t > 0.0)
            };
            if !ok(&c.level_1_2) || !ok(&c.level_2_3) {
                return Err(BoundaryError {
                    name: name.into(),
                    message: format!("{:?}/{:?}: values must be positive", c.axis, c.mte),
                });
            }
        }
        Ok(b)
    }

    /// The chart for an axis and category.
    pub fn chart(&self, axis: ChartAxis, mte: MteCategory) -> Option<&BandwidthChart> {
        self.chart.iter().find(|c| c.axis == axis && c.mte == mte)
    }
}

impl QuicknessBoundaries {
    /// Parses and checks a file's text; `name` is used in errors.
    pub fn parse(text: &str, name: &str) -> Result<Self, BoundaryError> {
        let b: Self = toml::from_str(text).map_err(|e| BoundaryError {
            name: name.into(),
            message: e.to_string(),
        })?;
        for c in &b.chart {
            if c.level_1.is_empty()
                || c.level_1.windows(2).any(|p| p[1][0] <= p[0][0])
                || c.level_1.iter().flatten().any(|v| !v.is_finite())
            {
                return Err(BoundaryError {
                    name: name.into(),
                    message: format!(
                        "{:?}/{:?}: level_1 needs finite points with increasing delta",
                        c.axis, c.mte
                    ),
                });
            }
        }
        Ok(b)
    }

    /// The chart for an axis and category.
    pub fn chart(&self, axis: ChartAxis, mte: MteCategory) -> Option<&QuicknessChart> {
        self.chart.iter().find(|c| c.axis == axis && c.mte == mte)
    }
}
