//! Shared helpers for the sim tests.

use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{
    Environment, Helicopter, ModelPreset, PilotInputs, State, TrimPoint, TrimRequest, trim,
};
use rotorsim::pilot::autopilot::{Autopilot, AutopilotGains, Targets};

/// Default integration step (s).
pub const DT: f64 = rotorsim::session::DEFAULT_DT;

/// The bundled UH-60A.
pub fn heli() -> Helicopter {
    Helicopter::uh60a()
}

/// Level trim at `kt` knots, out of ground effect.
pub fn trim_at(heli: &Helicopter, kt: f64) -> TrimPoint {
    trim(
        heli,
        &TrimRequest::level(kt * MPS_PER_KT),
        &Environment::default(),
    )
    .expect("trim converges")
}

/// Hover-hold targets over the current point.
pub fn hover_targets(s: &State) -> Targets {
    Targets {
        forward_speed: Some(0.0),
        lateral_speed: Some(0.0),
        heading: Some(s.euler().2),
        height: Some(s.altitude()),
        ..Default::default()
    }
}

/// A fresh autopilot about a trim.
pub fn autopilot(t: &TrimPoint) -> Autopilot {
    Autopilot::new(AutopilotGains::uh60a(), t.inputs)
}

/// Steps `n` times with a control law; returns every state (including the first).
pub fn fly(
    heli: &Helicopter,
    start: State,
    n: usize,
    env: &Environment<'_>,
    mut control: impl FnMut(&State) -> PilotInputs,
) -> Vec<State> {
    let mut out = Vec::with_capacity(n + 1);
    let mut s = start;
    out.push(s);
    for _ in 0..n {
        let u = control(&s);
        s = heli.step(&s, &u, env, DT).expect("step").state;
        out.push(s);
    }
    out
}

/// The bundled UH-60A with the seed thesis's quasi-steady rotor (`model = "thesis"`), for the
/// tests of the thesis model's own properties.
pub fn thesis_heli() -> Helicopter {
    Helicopter::new(rotorsim::model::HelicopterParams::uh60a().with_preset(ModelPreset::Thesis))
}

/// A test's scratch directory under cargo's target/tmp (never the system /tmp), empty at the
/// start and removed when the test ends (kept only when it fails, for a look).
pub struct Scratch(std::path::PathBuf);

impl Scratch {
    /// `target/tmp/<name>-<pid>`, fresh.
    pub fn new(name: &str) -> Self {
        let d = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("scratch dir");
        Scratch(d)
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
