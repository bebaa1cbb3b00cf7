//! `rotorsim autopilot`, `score` and `rate`: fly, score and rate ADS-33 MTE runs.

use std::path::{Path, PathBuf};

use anyhow::Context;
use rotorsim::record::{RatingScale, Recording, RecordingFile, append_rating, check_size};
use rotorsim::scoring::{Score, score};
use rotorsim::session::{DEFAULT_DT, Scenario, ScriptedPilot, Session, StartCondition};
use rotorsim::world::course::Course;
use rotorsim::world::turbulence::TurbulenceOptions;

use super::{Format, ModelArgs};

/// Arguments of `rotorsim autopilot`.
#[derive(Debug, clap::Args)]
pub struct AutopilotArgs {
    /// Course to fly (vertical-remask, accel-decel, hover) or a course file.
    #[arg(long, default_value = "vertical-remask")]
    pub course: String,
    /// Seconds of stabilised hover at the start point before the manoeuvre.
    #[arg(long, default_value_t = 3.0)]
    pub start_hover_s: f64,
    /// Longest run (s) if the route is never completed.
    #[arg(long, default_value_t = 120.0)]
    pub max_duration_s: f64,
    /// Output recording (CSV).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// The scripted pilot's loop gains, times this (0.1 to 3; a study's `pilot_gain_scale`).
    /// With the UH-60A SAS on, the bundled gains are at their damping margin: 1.3 to 2.0
    /// fly the bundled remask adequately (README, Studies).
    #[arg(long, default_value_t = 1.0)]
    pub pilot_gain_scale: f64,
    /// The scripted pilot's route speeds and climb rates, times this (0.1 to 3; a study's
    /// `pilot_speed_scale`).
    #[arg(long, default_value_t = 1.0)]
    pub pilot_speed_scale: f64,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub streams: rotorsim::motion::stream::StreamOptions,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs `autopilot`.
pub fn run_autopilot(a: &AutopilotArgs) -> anyhow::Result<()> {
    let course = Course::by_name_or_file(&a.course)?;
    anyhow::ensure!(
        !course.route.is_empty(),
        "course '{}' has no [[route]]: the scripted pilot cannot fly it",
        course.name
    );
    let range = rotorsim::io::units::check_range;
    range("--start-hover-s", a.start_hover_s, (0.0, 600.0), false, "s")
        .map_err(anyhow::Error::msg)?;
    range("--max-duration-s", a.max_duration_s, (0.0, 1e5), true, "s")
        .map_err(anyhow::Error::msg)?;
    for (name, v) in [
        ("--pilot-gain-scale", a.pilot_gain_scale),
        ("--pilot-speed-scale", a.pilot_speed_scale),
    ] {
        range(name, v, (0.1, 3.0), false, "").map_err(anyhow::Error::msg)?;
    }
    // One reading of the parameter file for the model and the recording's text.
    let model = a.model.loaded()?;
    let heli = model.helicopter()?;
    let field = a
        .model
        .conditions
        .field_elevation_m(course.start.wheel_height_m)?;
    let start = format!(
        "trimmed hover over the course start, {} m wheel height",
        course.start.wheel_height_m
    );
    let mut meta = model.recording_meta(DEFAULT_DT, "none", &start, "autopilot", field)?;
    a.turbulence.record(&mut meta);
    for (k, v) in [
        ("pilot_speed_scale", a.pilot_speed_scale),
        ("pilot_gain_scale", a.pilot_gain_scale),
    ] {
        if v != 1.0 {
            meta.extra.push((k.into(), v.to_string()));
        }
    }
    check_size(
        a.max_duration_s + 30.0,
        DEFAULT_DT,
        &heli,
        "--max-duration-s",
    )?;
    // Flown in the solid airfield: ground contact, the mask and poles, ground effect over them.
    let mut scenario = Scenario::new(Some(course.clone()));
    scenario.field_elevation_m = field;
    let mut session = Session::new(heli, scenario, StartCondition::Hover)?;
    let reference = session.start().reference;
    let pilot = ScriptedPilot::route_with(
        &course,
        a.start_hover_s,
        session.model(),
        reference,
        rotorsim::pilot::autopilot::AutopilotGains::uh60a().scaled(a.pilot_gain_scale),
        a.pilot_speed_scale,
    );
    session = session.with_pilot(pilot);
    session = session.with_turbulence(a.turbulence.dryden());
    // Streams first: a bad URL must fail before the recording is reserved.
    let streams = a.streams.attach(&mut session)?;
    let target = RecordingFile::attach(&a.out, a.force, meta, &mut session)?;
    let run = session.fly_route(a.max_duration_s);
    let finished_at = target.end_run(&mut session, run)?;
    streams.report();
    rotorsim::outln!(
        "recorded {:.2} s of '{}' -> {}",
        session.time(),
        course.name,
        a.out.display()
    )?;
    if finished_at.is_none() {
        rotorsim::outln!("the route was not completed within {} s", a.max_duration_s)?;
    }
    // The score reads the recording back: a device or a pipe (`--out /dev/null`) has none.
    let readable = std::fs::metadata(&a.out).is_ok_and(|m| m.is_file());
    if course.detection.is_some() && !readable {
        eprintln!(
            "note: no score: {} cannot be read back (record to a file, then `rotorsim score FILE`)",
            a.out.display()
        );
    } else if course.detection.is_some() {
        let r = read_recording(&a.out)?;
        print_score(&score(&course, &r.samples())?, &r, Format::Table)?;
    }
    Ok(())
}

/// Reads a recording file; notes a cut-off last line.
pub fn read_recording(path: &Path) -> anyhow::Result<Recording> {
    let r = Recording::read(path)?;
    for w in r.warnings() {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(r)
}

/// Arguments of `rotorsim score`.
#[derive(Debug, clap::Args)]
pub struct ScoreArgs {
    /// The recording.
    pub run: PathBuf,
    /// Course (default: the one named in the recording).
    #[arg(long)]
    pub course: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write `score.png` (ground track, height, heading and speed with the tolerance bands) into
    /// this folder (created; an earlier score figure there is replaced).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figures: rotorsim::viz::figure::FigureArgs,
}

/// Runs `score`.
pub fn run_score(a: &ScoreArgs) -> anyhow::Result<()> {
    if let Some(dir) = &a.plot {
        let names = ["score.png", "score.svg"].map(|n| dir.join(n));
        rotorsim::io::files::refuse_output_over_input(&a.run, names, "score --plot")?;
    }
    let r = read_recording(&a.run)?;
    // With --course the recorded course only says whether it is the same one: one today's
    // rules refuse does not stop the scoring.
    let flown = match &a.course {
        Some(_) => r.course().ok().flatten(),
        None => r.course()?,
    };
    let c = match (&a.course, flown) {
        (Some(name), flown) => {
            let c = Course::by_name_or_file(name)?;
            if flown.is_some_and(|f| f.source_text != c.source_text) {
                eprintln!("note: scoring against {name}, not the course the run was flown on");
            }
            c
        }
        (None, Some(flown)) => flown,
        (None, None) => anyhow::bail!("{}: no course recorded; pass --course", a.run.display()),
    };
    let samples = r.samples();
    let s = score(&c, &samples).with_context(|| format!("scoring {}", a.run.display()))?;
    if let Some(dir) = &a.plot {
        rotorsim::io::files::create_output_dir(dir)?;
        let fig = rotorsim::viz::figures::score_figure(&c, &samples, &s);
        let path = fig.save(dir, "score", a.figures.figure_format)?;
        eprintln!("plot -> {}", path.display());
    }
    print_score(&s, &r, a.format)
}

fn print_score(s: &Score, r: &Recording, format: Format) -> anyhow::Result<()> {
    Ok(rotorsim::out!(
        "{}",
        s.report(format, &r.ratings(), r.incomplete().as_deref())?
    )?)
}

/// Arguments of `rotorsim rate`.
#[derive(Debug, clap::Args)]
pub struct RateArgs {
    /// The recording to attach the rating to (appended as a `# rating = ...` line).
    pub run: PathBuf,
    /// Rating scale.
    #[arg(long, value_enum)]
    pub scale: RatingScale,
    /// Rating value (integer 1..=10).
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=10))]
    pub value: u8,
    /// Free-text pilot comment.
    #[arg(long, default_value = "")]
    pub comment: String,
}

/// Runs `rate`: appends, never rewrites, so no recorded data can be lost.
pub fn run_rate(a: &RateArgs) -> anyhow::Result<()> {
    append_rating(&a.run, a.scale, a.value, &a.comment)?;
    rotorsim::outln!(
        "rated {}: {} {}",
        a.run.display(),
        a.scale.as_str(),
        a.value
    )?;
    Ok(())
}
