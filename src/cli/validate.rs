//! `rotorsim validate`: every bundled flight-test case, written as a report (a missed case is
//! in the report, not an error).

use std::path::PathBuf;

use rotorsim::analysis::validation::ValidationReport;

use super::{ModelArgs, ReportFormat};

/// Arguments of `rotorsim validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// Output directory: summary.md, results.json, bode_*.png|svg, trims.png|svg, climbs.png|svg
    /// (created; an earlier run's files there are replaced).
    #[arg(long)]
    pub out: PathBuf,
    /// Summary on stdout: the Markdown table (table) or the JSON.
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub figures: rotorsim::viz::figure::FigureArgs,
}

/// Runs the subcommand.
pub fn run(a: &ValidateArgs) -> anyhow::Result<()> {
    let c = &a.model.conditions;
    let given: Vec<&str> = [
        ("--weight-kg", c.weight_kg.is_some()),
        ("--density-altitude-ft", c.density_altitude_ft.is_some()),
        ("--altitude-ft", c.altitude_ft.is_some()),
        ("--temperature-c", c.temperature_c.is_some()),
        ("--cg-fs-in", c.cg_fs_in.is_some()),
        ("--cg-wl-in", c.cg_wl_in.is_some()),
    ]
    .into_iter()
    .filter_map(|(name, set)| set.then_some(name))
    .collect();
    anyhow::ensure!(
        given.is_empty(),
        "{} do not apply to validate: each flight-test case is flown at its own condition \
         (Fletcher's hover: 14,350 lb, FS 360 in, sea level; Ballin's trims: 16,000 lb, FS 351.0 / \
         WL 231.5 in, 5,250 ft density altitude); --config, --model and --sas (on Ballin's trims; \
         Fletcher's hover is flown SAS off, as it was) do",
        given.join(", ")
    );
    let src = a.model.config_source()?;
    // A bad file is bad input, not a case that misses: refuse it before any case is flown.
    let params = rotorsim::model::HelicopterParams::from_toml_str(&src.text, &src.name)?;
    anyhow::ensure!(
        params.sas.is_some() || c.sas != Some(rotorsim::io::config::SasSwitch::On),
        "{}: --sas on needs a [sas] section with the SAS constants: copy the one of the bundled \
         assets/helicopters/uh60a.toml",
        src.name
    );
    rotorsim::io::files::create_output_dir(&a.out)?;
    // One step per stage: a bar, or a line per stage off a terminal.
    let (mut bar, mut done) = (rotorsim::io::table::Progress::new("validate"), 0.0);
    let stages = rotorsim::analysis::validation::STAGES as f64;
    let choices = rotorsim::analysis::validation::Choices {
        preset: c.model,
        sas: c.sas.map(|s| s == rotorsim::io::config::SasSwitch::On),
    };
    let rep = ValidationReport::run(&src.text, &src.name, choices, &mut |s| {
        bar.update(done / stages, s);
        done += 1.0;
    })?;
    bar.update(1.0, "done");
    let write = |name: &str, bytes: &[u8]| {
        let p = a.out.join(name);
        rotorsim::io::files::write_whole(&p, bytes)
    };
    for (name, fig) in rep.figures() {
        fig.save(&a.out, &name, a.figures.figure_format)?;
    }
    let md = rep.to_markdown(a.figures.figure_format);
    let json = serde_json::to_string_pretty(&rep)?;
    write("summary.md", md.as_bytes())?;
    write("results.json", json.as_bytes())?;
    match a.format {
        ReportFormat::Json => rotorsim::outln!("{json}")?,
        ReportFormat::Table => rotorsim::out!("{md}")?,
    }
    Ok(())
}
