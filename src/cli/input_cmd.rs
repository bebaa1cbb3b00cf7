//! `rotorsim input`: lists the connected joysticks and shows their live raw axis values and the
//! mapped control values, so a user can write an input mapping.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use rotorsim::model::PilotInputs;
use rotorsim::pilot::input::{CONTROLS, InputMapping, InputShaper};

use rotorsim::pilot::joystick::{Joysticks, validate_names};

/// Arguments of `rotorsim input`.
#[derive(Debug, clap::Args)]
pub struct InputArgs {
    /// Mapping file to show the mapped values of (default: the built-in default).
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// How long to show live values (s); 0: list the devices once and quit.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
}

/// Runs the subcommand.
pub fn run(a: &InputArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.seconds.is_finite() && a.seconds >= 0.0,
        "--seconds must be >= 0"
    );
    let (mapping, name) = match &a.input {
        Some(p) => (InputMapping::load(p)?, p.display().to_string()),
        None => (
            InputMapping::builtin(),
            "assets/input/default.toml".to_string(),
        ),
    };
    validate_names(&mapping, &name)?;
    let (mut joy, msg) = Joysticks::open();
    if let Some(m) = msg {
        rotorsim::outln!("{m}")?;
    }
    let names = joy.names();
    rotorsim::outln!("mapping: {name}")?;
    if names.is_empty() {
        rotorsim::outln!("no joystick connected: `fly` uses the keyboard")?;
    } else {
        for (i, n) in names.iter().enumerate() {
            rotorsim::outln!("device {i}: {n}")?;
        }
    }
    let mut shaper = InputShaper::new(mapping.clone(), &PilotInputs::default());
    let t0 = Instant::now();
    let mut last = Instant::now();
    loop {
        let (msgs, _) = joy.poll();
        for m in msgs {
            rotorsim::outln!("{m}")?;
        }
        let r = joy.readings(&mapping);
        let (u, missing) = shaper.update(r, false, [0.0; 2], last.elapsed().as_secs_f64());
        last = Instant::now();
        for line in joy.describe() {
            rotorsim::outln!("{line}")?;
        }
        let mapped: Vec<String> = CONTROLS
            .iter()
            .zip(u.to_array())
            .zip(missing)
            .map(|((c, v), m)| format!("{c} {v:5.1}%{}", if m { " (device missing)" } else { "" }))
            .collect();
        rotorsim::outln!("mapped: {}", mapped.join("  "))?;
        if t0.elapsed().as_secs_f64() >= a.seconds {
            break;
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    Ok(())
}
