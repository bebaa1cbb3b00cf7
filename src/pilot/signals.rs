//! Open-loop test inputs added to one control axis (pure): steps and doublets.

/// A control axis (the CLI's `--axis coll|lon|lat|ped`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Axis {
    /// Collective lever.
    #[value(name = "coll", alias = "collective")]
    Collective,
    /// Longitudinal cyclic.
    #[value(name = "lon", alias = "longitudinal")]
    Longitudinal,
    /// Lateral cyclic.
    #[value(name = "lat", alias = "lateral")]
    Lateral,
    /// Pedals.
    #[value(name = "ped", alias = "pedal")]
    Pedal,
}

impl Axis {
    /// Index in [`crate::model::PilotInputs::to_array`].
    pub fn index(self) -> usize {
        match self {
            Axis::Collective => 0,
            Axis::Longitudinal => 1,
            Axis::Lateral => 2,
            Axis::Pedal => 3,
        }
    }
}

/// Shape of a test input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Shape {
    /// No input.
    None,
    /// A step held from `start`.
    Step,
    /// +A for `width`, then −A for `width`, then zero.
    Doublet,
}

/// A test input: `amplitude_pct` of travel on `axis`, starting at `start_s` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestInput {
    /// Shape.
    pub shape: Shape,
    /// Axis.
    pub axis: Axis,
    /// Amplitude (% of travel).
    pub amplitude_pct: f64,
    /// Start time (s).
    pub start_s: f64,
    /// Pulse width of each doublet half (s).
    pub width_s: f64,
}

impl TestInput {
    /// The increment (%) at time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        let dt = t - self.start_s;
        match self.shape {
            Shape::None => 0.0,
            Shape::Step if dt >= 0.0 => self.amplitude_pct,
            Shape::Doublet if (0.0..self.width_s).contains(&dt) => self.amplitude_pct,
            Shape::Doublet if (self.width_s..2.0 * self.width_s).contains(&dt) => {
                -self.amplitude_pct
            }
            _ => 0.0,
        }
    }
}
