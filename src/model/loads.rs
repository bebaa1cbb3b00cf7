//! Forces and moments about the CG in body axes: what every component model returns.

use nalgebra::Vector3;

/// A force and a moment about the CG, body axes (N, N m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Moment about the CG (N m).
    pub moment: Vector3<f64>,
}

impl Loads {
    /// A force applied at `point_body` (m from the CG).
    pub fn at_point(force: Vector3<f64>, point_body: Vector3<f64>) -> Self {
        Self {
            force,
            moment: point_body.cross(&force),
        }
    }
}

impl std::ops::Add for Loads {
    type Output = Loads;
    fn add(self, o: Loads) -> Loads {
        Loads {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl std::iter::Sum for Loads {
    fn sum<I: Iterator<Item = Loads>>(iter: I) -> Loads {
        iter.fold(Loads::default(), |a, b| a + b)
    }
}
