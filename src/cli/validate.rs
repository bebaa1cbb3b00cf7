//! `rotorsim validate`: every bundled flight-test case, written as a report (a missed case is
//! in the report, not an error).

use std::path::PathBuf;

use anyhow::Context;
use rotorsim::analysis::validation::ValidationReport;

use super::{Format, ModelArgs};

/// Arguments of `rotorsim validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// Output directory: summary.md, results.json, bode_*.png, trims.png (created).
    #[arg(long)]
    pub out: PathBuf,
    /// Summary on stdout: the Markdown table (table) or the JSON.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &ValidateArgs) -> anyhow::Result<()> {
    let src = a.model.config_source()?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let rep = ValidationReport::run(&src.text, &src.name, a.model.conditions.model, &mut |s| {
        eprintln!("validate: {s}")
    })?;
    let write = |name: &str, bytes: &[u8]| {
        let p = a.out.join(name);
        rotorsim::io::files::write_whole(&p, bytes)
    };
    for (name, fig) in rep.figures() {
        write(&name, &fig.to_png()?)?;
    }
    let (md, json) = (rep.to_markdown(), serde_json::to_string_pretty(&rep)?);
    write("summary.md", md.as_bytes())?;
    write("results.json", json.as_bytes())?;
    match a.format {
        Format::Json => rotorsim::outln!("{json}")?,
        Format::Table | Format::Csv => rotorsim::out!("{md}")?,
    }
    Ok(())
}
