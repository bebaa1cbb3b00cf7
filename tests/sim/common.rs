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

#[path = "../support/scratch.rs"]
mod scratch;
pub use scratch::Scratch;

/// Runs the `rotorsim` binary: (success, stdout, stderr).
pub fn rotorsim(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rotorsim"))
        .args(args)
        .output()
        .expect("run rotorsim");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// GenHel's dynamic-twist keys (CR-166309 p. 5.1-49 as transcribed by jgaston93/eyas:
/// K_FP0 = −0.0003 deg/lbf to 100 kt, −0.00052 from 150 kt; mode 0.28 + 0.72 sin(90° r/R)),
/// spliced into a bundled file's `[main_rotor]`.
pub fn with_dynamic_twist(toml: &str) -> String {
    let keys = "dynamic_twist_speed_kt = [100.0, 150.0]\n\
                dynamic_twist_gain_deg_per_lbf = [-0.0003, -0.00052]\n\
                dynamic_twist_root_fraction = 0.28\n\n";
    let at = toml.find("[tail_rotor]").expect("a [tail_rotor] section");
    format!("{}{keys}{}", &toml[..at], &toml[at..])
}
