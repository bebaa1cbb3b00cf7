//! Terminal output at the I/O boundary: tables as text, CSV or JSON ([`print_table`]) and
//! progress reports ([`Progress`]) that stay one line per 10 % off a terminal.

/// Output format for tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned text columns.
    Table,
    /// Comma-separated values with a header line.
    Csv,
    /// JSON.
    Json,
}

/// Output format of a report that is not one table (a linear model, a validation summary):
/// its text form or JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ReportFormat {
    /// The text report (aligned tables; Markdown for `validate`).
    Table,
    /// JSON.
    Json,
}

/// Progress on stderr: an `indicatif` bar redrawn in place on a terminal; off a terminal (a
/// CI log, a file) one line per 10 %, never a carriage return.
pub struct Progress {
    /// The label.
    pub label: String,
    bar: Option<indicatif::ProgressBar>,
    last: i64,
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Progress")
            .field("label", &self.label)
            .finish_non_exhaustive()
    }
}

/// Steps of the terminal bar (0.1 %).
const BAR_STEPS: u64 = 1000;

impl Progress {
    /// A progress report labelled `label`.
    pub fn new(label: &str) -> Self {
        use std::io::IsTerminal;
        let bar = std::io::stderr().is_terminal().then(|| {
            let style = indicatif::ProgressStyle::with_template(
                "{prefix} [{bar:25}] {percent:>3}% {msg} ({elapsed}, {eta} left)",
            )
            .map_or_else(
                |_| indicatif::ProgressStyle::default_bar(),
                |s| s.progress_chars("#>."),
            );
            indicatif::ProgressBar::new(BAR_STEPS)
                .with_style(style)
                .with_prefix(label.to_string())
        });
        Self {
            label: label.into(),
            bar,
            last: -1,
        }
    }

    /// A reporter for several labelled stages: a new bar whenever the label changes.
    pub fn labelled() -> impl FnMut(&str, f64) {
        let mut bar: Option<Progress> = None;
        move |label: &str, f: f64| {
            if bar.as_ref().is_none_or(|b| b.label != label) {
                bar = Some(Progress::new(label));
            }
            if let Some(b) = bar.as_mut() {
                b.update(f, "");
            }
        }
    }

    /// Reports `fraction` (0..1) done; `what` is appended (e.g. `12/40 frames`).
    pub fn update(&mut self, fraction: f64, what: &str) {
        let fraction = if fraction.is_nan() {
            0.0
        } else {
            fraction.clamp(0.0, 1.0)
        };
        if let Some(bar) = &self.bar {
            bar.set_position((fraction * BAR_STEPS as f64).round() as u64);
            bar.set_message(what.to_string());
            if fraction >= 1.0 {
                bar.finish();
            }
            return;
        }
        let pct = (fraction * 100.0).floor() as i64;
        if pct / 10 == self.last / 10 && self.last >= 0 {
            return;
        }
        self.last = pct;
        eprintln!("{} {pct:>3}% {what}", self.label);
    }
}

/// A value's CLI name with a capital first letter (`lat` → `Lat`), as recordings name it.
pub fn title(v: impl clap::ValueEnum) -> String {
    let name = v
        .to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default();
    let mut c = name.chars();
    c.next()
        .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

/// A write to stdout (the terminal, or the pipe or file it was redirected to) that failed:
/// "cannot write to stdout: No space left on device". The I/O error is its source, so a
/// closed pipe (`rotorsim trim | head -1`) can still be told apart and end quietly.
#[derive(Debug, thiserror::Error)]
#[error("cannot write to stdout")]
pub struct StdoutError(#[source] pub std::io::Error);

/// Prints `rows` as JSON, CSV (`columns` then `cells`) or aligned text columns.
pub fn print_table<T: serde::Serialize>(
    format: Format,
    columns: &[&str],
    cells: &[Vec<String>],
    rows: &T,
) -> anyhow::Result<()> {
    use std::io::Write;
    // Everything is formatted first, then written once: one place where stdout can fail.
    let text = match format {
        Format::Json => format!("{}\n", serde_json::to_string_pretty(rows)?),
        Format::Csv => {
            let mut t = crate::io::csvfile::Table::new(columns.iter().copied());
            for r in cells {
                t.push(r.iter().map(String::as_str));
            }
            t.to_csv()?
        }
        Format::Table => {
            let widths: Vec<usize> = columns.iter().map(|c| c.len().max(8) + 1).collect();
            let line = |cells: &mut dyn Iterator<Item = &str>| {
                cells
                    .zip(&widths)
                    .map(|(c, w)| format!("{c:>w$}"))
                    .collect::<String>()
            };
            let mut text = line(&mut columns.iter().copied());
            text.push('\n');
            for r in cells {
                text.push_str(&line(&mut r.iter().map(String::as_str)));
                text.push('\n');
            }
            text
        }
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(StdoutError)?;
    Ok(())
}
