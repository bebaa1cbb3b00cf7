//! Flight recordings: a CSV stream with a `#` metadata header, one row per physics step, and
//! a strict reader that names the file, line and column of any problem.
//!
//! Loading in one line: pandas `pd.read_csv("run.csv", comment="#")`; MATLAB
//! `readtable("run.csv", "CommentStyle", "#")`. Floats are written in Rust's shortest
//! round-trip form, so the recorded state re-creates the simulation state bit for bit.
//! The writer flushes every [`FLUSH_EVERY`] rows (1 s at the default step), so a crash or
//! kill loses at most the last second; a recording file is formatted and written on a thread
//! of its own ([`BackgroundRecorder`], same bytes), which holds up to four more batches of
//! [`BATCH_ROWS`] in memory (a panic still writes them; a kill loses them). The reader accepts a file cut off mid-line and keeps
//! every complete line. The header carries the parameter file and the course flown (each
//! one's whole text and hash, so a run replays without the files); the
//! last line is an end marker (`# end = complete rows=N` or `# end = stopped rows=N: why`),
//! so a run cut short is always reported as such; a host's reset is a `# reset` line.

use std::io::Write;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::io::config::ConfigSource;
use crate::io::files::{FileError, Output, RECORDING_LIMIT, excerpt, read_text_limited_cut};
use crate::io::units::W_PER_KW;
use crate::model::{BladePitch, Environment, Evaluation, Helicopter, PilotInputs, State};
use crate::session::{Events, Sink, SinkError, StepData};

mod background;
mod verify;

pub use background::{BATCH_ROWS, BackgroundRecorder};
pub use verify::{Divergence, FIELD_NAMES, Verified, state_bits};

/// Recording format version written and accepted.
pub const FORMAT_VERSION: u32 = 4;
/// The version a recording with the SAS columns ([`SAS_COLUMNS`]) is written as, so that a
/// rotorsim without the SAS refuses it rather than replaying it without them. Also accepted.
pub const FORMAT_VERSION_SAS: u32 = 5;
/// Rows between flushes.
pub const FLUSH_EVERY: usize = 256;

/// The columns, in order ([`SAS_COLUMNS`] join them, before `phase`, for a model with the
/// UH-60A SAS engaged). The first 28, the rotor states (`flap_beta0_rad` …
/// `governor_integral_rad`), `engines_failed` and `wheel_brake` are the exact simulation state
/// and inputs; the rest are derived values for people and tools.
pub const COLUMNS: [&str; 97] = crate::model::join_names(&[
    &HEAD_COLUMNS,
    &crate::model::ROTOR_STATE_NAMES,
    &TAIL_COLUMNS,
]);
/// The columns before the rotor states.
const HEAD_COLUMNS: [&str; 74] = [
    "time_s",
    "collective_pct",
    "lon_cyclic_pct",
    "lat_cyclic_pct",
    "pedal_pct",
    "theta0_rad",
    "theta1s_rad",
    "theta1c_rad",
    "theta0t_rad",
    "pitch_bias_pct",
    "north_m",
    "east_m",
    "down_m",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "qw",
    "qx",
    "qy",
    "qz",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "lambda0_main",
    "lambda0_tail",
    "wind_north_m_s",
    "wind_east_m_s",
    "wind_down_m_s",
    "roll_deg",
    "pitch_deg",
    "heading_deg",
    "airspeed_m_s",
    "wheel_height_m",
    "beta0_rad",
    "beta1c_rad",
    "beta1s_rad",
    "main_rotor_power_kw",
    "tail_rotor_power_kw",
    "mr_fx_n",
    "mr_fy_n",
    "mr_fz_n",
    "mr_mx_nm",
    "mr_my_nm",
    "mr_mz_nm",
    "tr_fx_n",
    "tr_fy_n",
    "tr_fz_n",
    "tr_mx_nm",
    "tr_my_nm",
    "tr_mz_nm",
    "fus_fx_n",
    "fus_fy_n",
    "fus_fz_n",
    "fus_mx_nm",
    "fus_my_nm",
    "fus_mz_nm",
    "tp_fx_n",
    "tp_fy_n",
    "tp_fz_n",
    "tp_mx_nm",
    "tp_my_nm",
    "tp_mz_nm",
    "fin_fx_n",
    "fin_fy_n",
    "fin_fz_n",
    "fin_mx_nm",
    "fin_my_nm",
    "fin_mz_nm",
    "gear_fx_n",
    "gear_fy_n",
    "gear_fz_n",
    "gear_mx_nm",
    "gear_my_nm",
    "gear_mz_nm",
];
/// The columns after the rotor states.
const TAIL_COLUMNS: [&str; 7] = [
    "rotor_speed_pct",
    "engine1_torque_pct",
    "engine2_torque_pct",
    "engines_failed",
    "wheel_brake",
    "phase",
    "event",
];
/// Number of numeric columns (all but `phase` and `event`).
pub const NUMERIC: usize = COLUMNS.len() - 2;
/// Index of the first rotor-state column.
const ROTOR_COLUMN: usize = HEAD_COLUMNS.len();
/// The SAS-state columns: a recording of a model with the UH-60A SAS engaged has them between
/// `wheel_brake` and `phase` (the state the replay needs); without it, none (the same bytes as
/// before the SAS). The reader finds them by name.
pub const SAS_COLUMNS: [&str; crate::model::SAS_STATE_LEN] = crate::model::SAS_STATE_NAMES;
/// Numbers a row holds in memory: the [`NUMERIC`] columns, then the SAS states (written only
/// when the SAS is engaged).
pub const ROW_LEN: usize = NUMERIC + crate::model::SAS_STATE_LEN;

/// Metadata at the head of a recording.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Meta {
    /// Format version.
    pub format_version: u32,
    /// Version of rotorsim that wrote it.
    pub rotorsim_version: String,
    /// FNV-1a 64 hash of the helicopter parameter text (`fnv1a64:…`).
    pub model_config_hash: String,
    /// Which parameter file.
    pub model_config: String,
    /// The parameter file's text as flown (empty in recordings written before rotorsim kept
    /// it): `replay` and `cue` rebuild the model from it when no `--config` is given, so a
    /// run stays replayable after its file is edited or lost.
    pub model_config_toml: String,
    /// Integration step (s).
    pub dt_s: f64,
    /// Course name, or `none`.
    pub course: String,
    /// The course file's text, as flown (empty without a course): `score` and `replay` rebuild
    /// the course from it, so a run flown on an edited course file is scored against that.
    pub course_toml: String,
    /// Start condition in words.
    pub start: String,
    /// Seed of any random inputs (0 if none).
    pub seed: u64,
    /// Program that wrote it (`autopilot`, `simulate`, `fly`).
    pub source: String,
    /// Other `key = value` lines (ratings appended later, ...), in file order.
    pub extra: Vec<(String, String)>,
}

impl Meta {
    /// The first `# key = value` line of `key` beyond the fixed ones, parsed; `None` when it is
    /// absent or does not parse.
    pub fn extra_value<T: std::str::FromStr>(&self, key: &str) -> Option<T> {
        self.extra
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, v)| v.parse().ok())
    }

    /// The metadata of a run of the model in `config`: format and program versions, the
    /// config's name, text and hash, the step, course, start condition and writing program.
    pub fn for_run(
        config: &ConfigSource,
        dt_s: f64,
        course: &str,
        start: &str,
        source: &str,
    ) -> Self {
        Meta {
            format_version: FORMAT_VERSION,
            rotorsim_version: env!("CARGO_PKG_VERSION").into(),
            model_config_hash: config_hash(&config.text),
            model_config: config.name.clone(),
            model_config_toml: config.text.clone(),
            dt_s,
            course: course.into(),
            course_toml: String::new(),
            start: start.into(),
            seed: 0,
            source: source.into(),
            extra: Vec::new(),
        }
    }
}

impl Meta {
    /// Steps per recorded row (`# output_every = k`, written by `simulate --output-hz`; 1:
    /// every step, which replay and verification need).
    pub fn output_every(&self) -> u32 {
        self.extra_value::<u32>("output_every").unwrap_or(1).max(1)
    }

    /// Records every k-th step for an output rate of `hz` ([`output_every`] at this step;
    /// `None`: every step); returns k.
    pub fn set_output_hz(&mut self, hz: Option<f64>) -> Result<u32, RecordError> {
        let every = output_every(hz, self.dt_s)?;
        self.extra.retain(|(k, _)| k != "output_every");
        if every > 1 {
            self.extra.push(("output_every".into(), every.to_string()));
        }
        Ok(every)
    }

    /// Time between recorded rows (s): the step times [`Meta::output_every`].
    pub fn row_dt_s(&self) -> f64 {
        self.dt_s * f64::from(self.output_every())
    }

    /// Records the course flown: its name and its whole text.
    pub fn set_course(&mut self, course: &crate::world::course::Course) {
        self.course = course.name.clone();
        self.course_toml = course.source_text.clone();
    }
}

/// One line for a header value: `\\`, `\n` and `\r` escaped (undone by [`unescape`]).
fn escape(text: &str) -> String {
    text.replace('\\', "\\\\")
        .replace('\n', "\\n")
        .replace('\r', "\\r")
}

/// Inverse of [`escape`]; `None` for a stray backslash.
fn unescape(line: &str) -> Option<String> {
    let mut out = String::with_capacity(line.len());
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        out.push(match chars.next()? {
            '\\' => '\\',
            'n' => '\n',
            'r' => '\r',
            _ => return None,
        });
    }
    Some(out)
}

/// FNV-1a 64-bit hash, as `fnv1a64:<16 hex digits>` (stable across platforms and versions).
pub fn config_hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// One recorded step: the state at `state.time` and the inputs applied from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Exact state.
    pub state: State,
    /// Pilot inputs applied over the next step.
    pub inputs: PilotInputs,
    /// Wind, world NED (m/s).
    pub wind_ned: Vector3<f64>,
    /// Main-wheel brakes applied over the next step.
    pub wheel_brake: bool,
    /// Engines failed over the next step.
    pub engines_failed: [bool; 2],
    /// Heading (rad), as derived from the state.
    pub heading_rad: f64,
    /// Wheel height above flat ground (m).
    pub wheel_height_m: f64,
    /// Flapping (β0, β1c, β1s) in rad.
    pub flapping: [f64; 3],
    /// MTE phase name, or empty.
    pub phase: String,
    /// What the step into this state reported (touchdown, hard landing, rotor strike).
    pub events: Events,
}

/// A recording read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Header metadata.
    pub meta: Meta,
    /// Rows in time order.
    pub rows: Vec<Row>,
    /// Whether the last line was incomplete (the writer was killed) and dropped.
    pub truncated: bool,
    /// The end marker (`complete rows=N` or `stopped rows=N: why`); `None` when the writer
    /// never finished (a crash or kill).
    pub end: Option<String>,
    /// How many `# reset` lines the run held: `rows` is the attempt after the last one.
    pub resets: usize,
}

/// A recording that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    /// Something is wrong at a given line.
    #[error("{file}:{line}: {reason}")]
    Line {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what to do.
        reason: String,
    },
    /// The file cannot be read or written.
    #[error("{file}: {reason}")]
    Io {
        /// File name.
        file: String,
        /// What failed and what to do.
        reason: String,
    },
    /// The output file cannot be reserved or read (exists, too large, not text, ...).
    #[error(transparent)]
    Output(#[from] FileError),
    /// The file has no data.
    #[error("{file}: {reason}")]
    File {
        /// File name.
        file: String,
        /// What is wrong.
        reason: String,
    },
}

/// Streams rows to a writer: the `#` header lines, then the column header and one line per
/// row, with `# reset` and `# end` lines written between.
///
/// A row's 95 numbers never need quoting: their shortest round-trip digits go straight into
/// the line. The column header and each row's two text fields (phase, events) go through the
/// `csv` writer, which quotes a field that needs it. Formatting the whole row through the
/// csv writer cost twice as much per row (`cargo bench --bench record`: 4.9 against 2.5 µs),
/// which made the writer thread, not the physics, set the pace of a recorded run. Each
/// line is written to `out` in one `write_all`: a failed write leaves no part of a row in
/// the file, and the end marker still follows.
pub struct Recorder<W: Write> {
    out: W,
    /// Formats the header and the text fields into a buffer, taken out for each line.
    csv: csv::Writer<RowBuf>,
    rows: u64,
    bytes: u64,
    /// Why the run stopped early ([`Sink::stopped`]), for the end marker.
    stopped: Option<String>,
    ended: bool,
    rows_since_flush: usize,
    wheel_offset: f64,
    /// Whether the rows carry the SAS states ([`SAS_COLUMNS`]).
    sas: bool,
    /// The row being formatted (reused).
    line: Vec<u8>,
    /// The phase and event fields being formatted (reused).
    phase: Vec<u8>,
    events: Vec<u8>,
    /// Steps per row ([`Meta::output_every`]) and steps seen since the start or a reset.
    every: u64,
    seen: u64,
    /// Events of skipped steps, for the next row written.
    pending: Events,
}

impl<W: Write> std::fmt::Debug for Recorder<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder").finish_non_exhaustive()
    }
}

impl<W: Write> Recorder<W> {
    /// Writes the header block and the column line.
    pub fn new(mut out: W, meta: &Meta, heli: &Helicopter) -> std::io::Result<Self> {
        writeln!(out, "# rotorsim recording")?;
        let sas = heli.params().engaged_sas().is_some();
        let version = if sas {
            FORMAT_VERSION_SAS
        } else {
            FORMAT_VERSION
        };
        writeln!(out, "# format_version = {version}")?;
        writeln!(out, "# rotorsim_version = {}", meta.rotorsim_version)?;
        // With the parameter text, its hash is the text's (as the course's is): a caller's
        // stale hash must not make a file every reader refuses.
        let hash = if meta.model_config_toml.is_empty() {
            meta.model_config_hash.clone()
        } else {
            config_hash(&meta.model_config_toml)
        };
        writeln!(out, "# model_config_hash = {hash}")?;
        writeln!(out, "# model_config = {}", meta.model_config)?;
        if !meta.model_config_toml.is_empty() {
            let text = escape(&meta.model_config_toml);
            writeln!(out, "# model_config_toml = \"{text}\"")?;
        }
        writeln!(out, "# dt_s = {}", meta.dt_s)?;
        writeln!(out, "# course = {}", meta.course)?;
        if !meta.course_toml.is_empty() {
            writeln!(out, "# course_hash = {}", config_hash(&meta.course_toml))?;
            writeln!(out, "# course_toml = \"{}\"", escape(&meta.course_toml))?;
        }
        writeln!(out, "# start = {}", meta.start)?;
        writeln!(out, "# seed = {}", meta.seed)?;
        writeln!(out, "# source = {}", meta.source)?;
        for (k, v) in &meta.extra {
            writeln!(out, "# {k} = {v}")?;
        }
        let mut csv = csv::WriterBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_writer(RowBuf::default());
        if sas {
            csv.write_record(
                COLUMNS[..NUMERIC]
                    .iter()
                    .chain(&SAS_COLUMNS)
                    .chain(&COLUMNS[NUMERIC..]),
            )?;
        } else {
            csv.write_record(COLUMNS)?;
        }
        csv.flush()?;
        out.write_all(&csv.get_ref().0.take())?;
        out.flush()?;
        Ok(Self {
            out,
            csv,
            rows: 0,
            bytes: 0,
            stopped: None,
            ended: false,
            rows_since_flush: 0,
            wheel_offset: heli.params().gear.cg_above_wheels,
            sas,
            line: Vec::with_capacity(2048),
            phase: Vec::with_capacity(64),
            events: Vec::with_capacity(64),
            every: u64::from(meta.output_every()),
            seen: 0,
            pending: Events::NONE,
        })
    }

    /// Writes one row: `state` at its time, the `inputs` and environment (wind, brakes)
    /// applied from it, and `eval` (the model evaluated at `state`, e.g.
    /// `StepOutput::at_start`); `event`: what the step into this state reported
    /// ([`Events`]), empty when nothing happened.
    pub fn write(
        &mut self,
        state: &State,
        inputs: &PilotInputs,
        eval: &Evaluation,
        env: &Environment<'_>,
        phase: &str,
        events: &Events,
    ) -> std::io::Result<()> {
        let values = row_values(self.wheel_offset, state, inputs, eval, env);
        self.write_values(&values, phase, events)
    }

    /// Writes one row of [`row_values`] with its phase and events.
    pub fn write_values(
        &mut self,
        values: &RowValues,
        phase: &str,
        events: &Events,
    ) -> std::io::Result<()> {
        let take = self.seen.is_multiple_of(self.every);
        self.seen += 1;
        if !take {
            // A thinned recording keeps a skipped step's events: on the next row it writes.
            for e in events.iter() {
                self.pending.push(*e);
            }
            return Ok(());
        }
        let mut merged = std::mem::take(&mut self.pending);
        for e in events.iter() {
            merged.push(*e);
        }
        let events = &merged;
        // One reused buffer, shortest round-trip digits (zmij: parsing them gives the same
        // f64 bit for bit), one write per row: no allocation per value or row. Zeros (a
        // third of a hover row: calm wind, unloaded gear) skip the formatter: "0.0" and "-0.0"
        // are its own digits for them.
        let line = &mut self.line;
        line.clear();
        let mut digits = zmij::Buffer::new();
        let n = if self.sas { ROW_LEN } else { NUMERIC };
        for &v in &values[..n] {
            if v == 0.0 {
                line.extend_from_slice(if v.is_sign_negative() {
                    b"-0.0,"
                } else {
                    b"0.0,"
                });
            } else {
                line.extend_from_slice(digits.format(v).as_bytes());
                line.push(b',');
            }
        }
        // The phase, line ends blanked (a recording's lines are its records), and the
        // events, through the csv writer: a comma or quote in them is quoted.
        self.phase.clear();
        self.phase.extend(
            phase
                .bytes()
                .map(|c| if matches!(c, b'\n' | b'\r') { b' ' } else { c }),
        );
        self.events.clear();
        write!(self.events, "{events}")?;
        self.csv.write_record([&self.phase, &self.events])?;
        self.csv.flush()?;
        let cell = &self.csv.get_ref().0;
        let mut fields = cell.take();
        line.extend_from_slice(&fields);
        // The buffer goes back, emptied, for the next row (no allocation per row).
        fields.clear();
        cell.set(fields);
        self.bytes += line.len() as u64;
        if self.bytes > WRITE_LIMIT {
            return Err(std::io::Error::other(format!(
                "the recording reached {} MB, the most rotorsim reads back; the run stops here",
                WRITE_LIMIT / 1_000_000
            )));
        }
        self.out.write_all(line)?;
        self.rows += 1;
        self.rows_since_flush += 1;
        if self.rows_since_flush >= FLUSH_EVERY {
            self.out.flush()?;
            self.rows_since_flush = 0;
        }
        Ok(())
    }

    /// Marks a reset of the run (`# reset = after row N`) and flushes.
    fn mark_reset(&mut self) -> std::io::Result<()> {
        self.seen = 0;
        self.pending = Events::NONE;
        writeln!(self.out, "# reset = after row {}", self.rows)?;
        self.out.flush()
    }

    /// Notes why the run stopped early, for the end marker.
    fn set_stopped(&mut self, why: &str) {
        self.stopped = Some(why.replace(['\n', '\r'], " "));
    }

    /// Writes the end marker (once) and flushes: `# end = complete rows=N`, or `# end =
    /// stopped rows=N: why` after [`Sink::stopped`]. A file without it was cut off.
    fn end(&mut self) -> std::io::Result<()> {
        if !self.ended {
            self.ended = true;
            match &self.stopped {
                None => writeln!(self.out, "# end = complete rows={}", self.rows)?,
                Some(why) => writeln!(self.out, "# end = stopped rows={}: {why}", self.rows)?,
            }
        }
        self.out.flush()
    }

    /// Writes what is buffered to the file, with no end marker.
    pub(crate) fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }

    /// Writes the end marker, flushes and returns the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.end()?;
        Ok(self.out)
    }
}

/// What the csv writer of a recording formats into: the header or a row's text fields, taken
/// out by the recorder (a `Cell`: the writer lends only a shared reference to it).
#[derive(Default)]
struct RowBuf(std::cell::Cell<Vec<u8>>);

impl Write for RowBuf {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0.get_mut().extend_from_slice(bytes);
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Parses a recording; `file` names it in errors.
///
/// Two passes over the text: the `#` lines (not CSV: metadata before the column header,
/// `# reset` and `# end` lines among the rows, ratings after them), then the rows through the
/// `csv` reader ([`crate::io::csvfile`]), columns found by name in the header line. The writer
/// ends every line, so a last line without its newline was cut off mid-write (or edited): it
/// is dropped and the recording marked `truncated`, unless it is whole — an end marker whose
/// row count is the file's, or a rating whose comment has begun (its value is whole).
///
/// Checked besides: the `dt_s` line, times one row interval apart (`dt_s` × `output_every`),
/// unit orientation quaternions, finite condition values (`weight_kg`, …, `field_elevation_m`)
/// and a rotor preset for `model`, and the end marker's row count against the rows read.
pub fn parse(text: &str, file: &str) -> Result<Recording, RecordError> {
    use crate::io::csvfile;
    // Reasons quote file content: keep them short, whatever the file holds.
    let err = |line: u64, reason: String| RecordError::Line {
        file: file.to_string(),
        line: line as usize,
        reason: excerpt(&reason, 300),
    };
    // A whole text on one header line (the course's, the parameter file's).
    let quoted_text = |key: &str, v: &str, line: u64| {
        v.strip_prefix('"')
            .and_then(|v| v.strip_suffix('"'))
            .and_then(unescape)
            .ok_or_else(|| err(line, format!("{key} is not a quoted, escaped text")))
    };
    let mut meta = Meta::default();
    let mut truncated = false;
    let mut course_hash = None;
    let mut end = None;
    let ends_with_newline = text.ends_with('\n');
    // Pass 1: the `#` lines, and where the column header and the last line are.
    let mut header_line: Option<u64> = None;
    let mut end_unterminated = false;
    let mut reset_lines: Vec<u64> = Vec::new();
    let mut last_line = 0;
    let mut version_seen = false;
    let mut lines = text.lines().enumerate().peekable();
    while let Some((i, raw)) = lines.next() {
        let line_no = i as u64 + 1;
        last_line = line_no;
        let line = raw.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        let Some(rest) = line.strip_prefix('#') else {
            if header_line.is_none() && !version_seen {
                return Err(err(line_no, "no '# format_version = N' line before the column header: not a rotorsim recording".into()));
            }
            header_line.get_or_insert(line_no);
            continue;
        };
        let unterminated = lines.peek().is_none() && !ends_with_newline;
        let Some((k, v)) = rest.split_once('=') else {
            if unterminated {
                truncated = true;
                break;
            }
            continue;
        };
        let (k, v) = (k.trim(), v.trim());
        if unterminated {
            // The writer ends every line, so this one was cut mid-write or edited by hand.
            // An end marker is whole if its row count is the file's (checked after the rows);
            // a rating whose comment has begun has its value whole (a cut comment is kept).
            // Anything else is a header or reset line cut off.
            match k {
                "end" if v.starts_with("complete") || v.starts_with("stopped") => {
                    end_unterminated = true
                }
                "rating" if v.contains(" comment=") => {}
                _ => {
                    truncated = true;
                    break;
                }
            }
        }
        // A flight condition in range too: a replay would refuse it as if it were a
        // command-line option (a non-finite one is refused below, naming it as such).
        if let Some((lo, hi, unit)) = crate::io::config::recorded_condition_range(k)
            && v.parse::<f64>()
                .is_ok_and(|x| x.is_finite() && !(lo..=hi).contains(&x))
        {
            return Err(err(
                line_no,
                format!(
                    "{k} = {v} is outside {lo}..{hi} {unit}, the range rotorsim records: \
                     the header is damaged (restore the line from the run that wrote it)"
                ),
            ));
        }
        match k {
            "format_version" => {
                let n: u32 = v
                    .parse()
                    .map_err(|_| err(line_no, format!("format_version '{v}' is not a number")))?;
                if n != FORMAT_VERSION && n != FORMAT_VERSION_SAS {
                    return Err(err(
                        line_no,
                        format!(
                            "format version {n} is not supported (this rotorsim reads versions {FORMAT_VERSION} and {FORMAT_VERSION_SAS}, the latter with the SAS columns); re-record or use a matching rotorsim"
                        ),
                    ));
                }
                meta.format_version = n;
                version_seen = true;
            }
            "rotorsim_version" => meta.rotorsim_version = v.into(),
            "model_config_hash" => meta.model_config_hash = v.into(),
            "model_config" => meta.model_config = v.into(),
            "model_config_toml" => meta.model_config_toml = quoted_text(k, v, line_no)?,
            "dt_s" => {
                meta.dt_s = v
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite() && *x > 0.0)
                    .ok_or_else(|| err(line_no, format!("dt_s '{v}' is not a positive number")))?
            }
            "course" => meta.course = v.into(),
            "course_hash" => course_hash = Some(v.to_string()),
            "course_toml" => meta.course_toml = quoted_text(k, v, line_no)?,
            // The host reset the run (fly's R): the last attempt is the recording; the
            // earlier ones stay in the file.
            "reset" if header_line.is_some() => reset_lines.push(line_no),
            "end" if v.starts_with("complete") || v.starts_with("stopped") => {
                end = Some(v.to_string())
            }
            "start" => meta.start = v.into(),
            "seed" => {
                meta.seed = v
                    .parse()
                    .map_err(|_| err(line_no, format!("seed '{v}' is not an integer")))?
            }
            "source" => meta.source = v.into(),
            "output_every" if !v.parse::<u32>().is_ok_and(|n| n >= 1) => {
                return Err(err(
                    line_no,
                    format!("output_every '{v}' is not a whole number of steps >= 1"),
                ));
            }
            // The flight condition and the field: a replay rebuilds the run from them, so a
            // value that is not a number must not fall back to the file's silently.
            "weight_kg"
            | "density_altitude_ft"
            | "cg_fs_in"
            | "cg_wl_in"
            | "altitude_ft"
            | "temperature_c"
            | "field_elevation_m"
                if !v.parse::<f64>().is_ok_and(f64::is_finite) =>
            {
                return Err(err(line_no, format!("{k} '{v}' is not a finite number")));
            }
            "model" if v.parse::<crate::model::ModelPreset>().is_err() => {
                return Err(err(
                    line_no,
                    format!("model '{v}' is not a rotor model preset (flight or thesis)"),
                ));
            }
            _ => meta.extra.push((k.to_string(), v.to_string())),
        }
    }
    let no_rows = || RecordError::File {
        file: file.into(),
        reason: "the recording holds no complete data row".into(),
    };
    let Some(header_line) = header_line else {
        return Err(RecordError::File {
            file: file.into(),
            reason: "no column header line: empty or not a rotorsim recording".into(),
        });
    };
    if header_line == last_line && !ends_with_newline {
        return Err(no_rows());
    }
    // Every reader needs the step (a replay re-simulates with it, the cue filters run at it).
    if meta.dt_s == 0.0 {
        return Err(RecordError::File {
            file: file.into(),
            reason: "no '# dt_s = ...' line in the header: the recording's time step is unknown (restore the line from the run that wrote it)".into(),
        });
    }
    // Pass 2: the rows.
    let lines = csvfile::Lines::new(text);
    let mut rd = csvfile::untrimmed_reader(lines.table(text));
    let headers = csvfile::headers(&mut rd, file).map_err(|e| err(e.line, e.reason))?;
    let mut index = [0usize; COLUMNS.len()];
    for (slot, c) in index.iter_mut().zip(COLUMNS) {
        *slot = headers.iter().position(|h| h.trim() == c).ok_or_else(|| {
            err(
                header_line,
                format!(
                    "the column header has no column '{c}' (format version {FORMAT_VERSION} names {} columns): re-record, or restore the header line",
                    COLUMNS.len()
                ),
            )
        })?;
    }
    // The SAS states: all of their columns or none (a model without the SAS engaged).
    let sas_index: Vec<Option<usize>> = SAS_COLUMNS
        .iter()
        .map(|c| headers.iter().position(|h| h.trim() == *c))
        .collect();
    let sas_index: Option<Vec<usize>> = if sas_index.iter().all(Option::is_none) {
        None
    } else if let Some(k) = sas_index.iter().position(Option::is_none) {
        return Err(err(
            header_line,
            format!(
                "the column header has some SAS-state columns but not '{}': a recording has all {} or none; re-record, or restore the header line",
                SAS_COLUMNS[k],
                SAS_COLUMNS.len()
            ),
        ));
    } else {
        Some(sas_index.into_iter().flatten().collect())
    };
    let row_dt = meta.row_dt_s();
    let mut rows: Vec<Row> = Vec::new();
    // Every row read, before and after resets: what the end marker counts.
    let mut rows_in_file = 0usize;
    let mut resets = 0;
    // Bytes, not strings: the text is UTF-8 already; a field is checked where it is used.
    let mut record = csv::ByteRecord::new();
    fn field<'r>(record: &'r csv::ByteRecord, index: &[usize], j: usize) -> &'r str {
        std::str::from_utf8(&record[index[j]]).unwrap_or("\u{fffd}")
    }
    loop {
        match rd.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                let e = csvfile::describe(&e, file, &headers, &lines);
                return Err(err(e.line, e.reason));
            }
        }
        if csvfile::is_blank(&record) {
            continue;
        }
        let line_no = lines.at(record.position());
        while reset_lines.get(resets).is_some_and(|&r| r < line_no) {
            resets += 1;
            rows.clear();
        }
        let cut = line_no == last_line && !ends_with_newline;
        if record.len() != headers.len() {
            if cut {
                truncated = true;
                break;
            }
            return Err(err(
                line_no,
                format!("{} fields, the header has {}", record.len(), headers.len()),
            ));
        }
        let mut v = [0.0f64; NUMERIC];
        // Whether this row's last number was cut off. Not `truncated`: pass 1 sets that when
        // the file ends in a cut `#` line (an end marker cut mid-write), and every complete
        // row before it must still be read.
        let mut cut_in_row = false;
        for (j, x) in v.iter_mut().enumerate() {
            match number(field(&record, &index, j), COLUMNS[j], cut) {
                Ok(Some(p)) => *x = p,
                Ok(None) => {
                    cut_in_row = true;
                    break;
                }
                Err(reason) => return Err(err(line_no, reason)),
            }
        }
        let mut sas = crate::model::SasStates::default();
        if let Some(sas_index) = sas_index.as_ref().filter(|_| !cut_in_row) {
            for (k, (x, &i)) in sas.0.iter_mut().zip(sas_index).enumerate() {
                let f = std::str::from_utf8(&record[i]).unwrap_or("\u{fffd}");
                match number(f, SAS_COLUMNS[k], cut) {
                    Ok(Some(p)) => *x = p,
                    Ok(None) => {
                        cut_in_row = true;
                        break;
                    }
                    Err(reason) => return Err(err(line_no, reason)),
                }
            }
        }
        if cut_in_row || cut {
            truncated = true;
            break;
        }
        // The orientation: the writer's quaternions are unit to rounding (norm within 2.2e-16
        // of 1 over the 15,342 rows of `rotorsim autopilot`'s remask); anything else is
        // damage, and an unchecked one would draw and fly a wrong attitude.
        let norm = (v[16] * v[16] + v[17] * v[17] + v[18] * v[18] + v[19] * v[19]).sqrt();
        if (norm - 1.0).abs() > 1e-6 {
            return Err(err(
                line_no,
                format!(
                    "the orientation quaternion (qw, qx, qy, qz) has norm {norm}, not 1: the row is damaged"
                ),
            ));
        }
        // The controls: the session clamps its inputs to the travel, so a recorded value
        // outside it is damage (a replay would fly the clamped value and diverge, blaming
        // the model).
        if let Some(j) = (1..=4).find(|&j| !(0.0..=100.0).contains(&v[j])) {
            return Err(err(
                line_no,
                format!(
                    "{} = {} is outside 0..100 % of travel: the row is damaged",
                    COLUMNS[j],
                    crate::io::units::readable(v[j])
                ),
            ));
        }
        let state = State {
            time: v[0],
            position_ned: Vector3::new(v[10], v[11], v[12]),
            velocity_body: Vector3::new(v[13], v[14], v[15]),
            world_from_body: UnitQuaternion::new_unchecked(Quaternion::new(
                v[16], v[17], v[18], v[19],
            )),
            angular_velocity_body: Vector3::new(v[20], v[21], v[22]),
            blade_pitch: BladePitch::from_array([v[5], v[6], v[7], v[8]]),
            pitch_bias_pct: v[9],
            lambda0_main: v[23],
            lambda0_tail: v[24],
            gear: Default::default(),
            rotor: crate::model::RotorStates::from_array(&std::array::from_fn(|i| {
                v[ROTOR_COLUMN + i]
            })),
            sas,
        };
        let mask = v[NUMERIC - 2];
        if ![0.0, 1.0, 2.0, 3.0].contains(&mask) {
            return Err(err(
                line_no,
                format!(
                    "column 'engines_failed' holds {mask}: it is 0 (none), 1 (engine 1), 2 (engine 2) or 3 (both)"
                ),
            ));
        }
        let engines_failed = [mask == 1.0 || mask == 3.0, mask >= 2.0];
        if let Some(prev) = rows.last() {
            if state.time <= prev.state.time {
                return Err(err(
                    line_no,
                    format!(
                        "time {} s does not increase (previous row {} s)",
                        state.time, prev.state.time
                    ),
                ));
            }
            // Rows are one row interval apart (dt_s × output_every); a jump means rows were
            // lost or a time was damaged, and a replay would render the gap frame by frame.
            if state.time - prev.state.time > 1.5 * row_dt {
                return Err(err(
                    line_no,
                    format!(
                        "time jumps from {} to {} s: the rows are {row_dt} s apart (rows lost or a time damaged)",
                        prev.state.time, state.time
                    ),
                ));
            }
        }
        rows_in_file += 1;
        rows.push(Row {
            state,
            inputs: PilotInputs::from_array([v[1], v[2], v[3], v[4]]),
            wind_ned: Vector3::new(v[25], v[26], v[27]),
            wheel_brake: v[NUMERIC - 1] != 0.0,
            engines_failed,
            heading_rad: v[30].to_radians(),
            wheel_height_m: v[32],
            flapping: [v[33], v[34], v[35]],
            phase: field(&record, &index, NUMERIC).to_string(),
            events: field(&record, &index, NUMERIC + 1).trim().parse().map_err(
                |e: crate::session::EventParseError| err(line_no, format!("column 'event': {e}")),
            )?,
        });
    }
    // The end marker counts the rows written: a different count means rows were lost or
    // added after it was written (or, on an unterminated last line, that the marker was cut).
    if let Some(marker) = &end {
        let count = marker
            .split_once("rows=")
            .and_then(|(_, r)| r.split(':').next())
            .and_then(|n| n.trim().parse::<usize>().ok());
        if count != Some(rows_in_file) {
            if end_unterminated {
                end = None;
                truncated = true;
            } else if !truncated {
                return Err(RecordError::File {
                    file: file.into(),
                    reason: format!(
                        "the end marker '# end = {marker}' does not match the {rows_in_file} data rows in the file: rows were removed, added or damaged after it was written; delete the end marker line to read the file as an incomplete recording"
                    ),
                });
            }
        }
    }
    // Resets after the last row read.
    if reset_lines.len() > resets {
        resets = reset_lines.len();
        rows.clear();
    }
    if rows.is_empty() {
        return Err(no_rows());
    }
    if course_hash.as_deref()
        != (!meta.course_toml.is_empty())
            .then(|| config_hash(&meta.course_toml))
            .as_deref()
    {
        return Err(RecordError::File {
            file: file.into(),
            reason: "the recorded course text does not match its course_hash: the header was edited or damaged".into(),
        });
    }
    if !meta.model_config_toml.is_empty()
        && config_hash(&meta.model_config_toml) != meta.model_config_hash
    {
        return Err(RecordError::File {
            file: file.into(),
            reason: "the recorded parameter text does not match its model_config_hash: the header was edited or damaged".into(),
        });
    }
    Ok(Recording {
        meta,
        rows,
        truncated,
        end,
        resets,
    })
}

/// One numeric field of a row: its number; `None` when it does not parse and the row is the
/// file's cut last line (`cut`); otherwise what is wrong, naming the `column`. Trimmed only
/// when needed: rotorsim writes no spaces, a hand-edited file may.
fn number(f: &str, column: &str, cut: bool) -> Result<Option<f64>, String> {
    match f.parse::<f64>().or_else(|_| f.trim().parse()) {
        Ok(p) if p.is_finite() => Ok(Some(p)),
        Ok(_) => Err(format!(
            "column '{column}' holds {f}: recordings must not contain NaN or infinity"
        )),
        Err(_) if cut => Ok(None),
        Err(_) => Err(format!("column '{column}': '{f}' is not a number")),
    }
}

/// The numbers of one row: the numeric columns in [`COLUMNS`] order, then the SAS states
/// ([`ROW_LEN`]).
pub type RowValues = [f64; ROW_LEN];

/// The numeric columns of the row for `state` (the [`Recorder::write`] arguments; wheels
/// `wheel_offset` below the CG).
pub fn row_values(
    wheel_offset: f64,
    state: &State,
    inputs: &PilotInputs,
    eval: &Evaluation,
    env: &Environment<'_>,
) -> RowValues {
    let wind_ned = &env.wind_ned;
    let q = state.world_from_body.quaternion();
    let b = state.blade_pitch;
    let (roll, pitch, yaw) = state.euler();
    let l = &eval.loads;
    let d = &eval.drive;
    let failed = &env.engines_failed;
    let head = [
        state.time,
        inputs.collective_pct,
        inputs.lon_cyclic_pct,
        inputs.lat_cyclic_pct,
        inputs.pedal_pct,
        b.theta0,
        b.theta1s,
        b.theta1c,
        b.theta0t,
        state.pitch_bias_pct,
        state.position_ned.x,
        state.position_ned.y,
        state.position_ned.z,
        state.velocity_body.x,
        state.velocity_body.y,
        state.velocity_body.z,
        q.w,
        q.i,
        q.j,
        q.k,
        state.angular_velocity_body.x,
        state.angular_velocity_body.y,
        state.angular_velocity_body.z,
        state.lambda0_main,
        state.lambda0_tail,
        wind_ned.x,
        wind_ned.y,
        wind_ned.z,
        roll.to_degrees(),
        pitch.to_degrees(),
        yaw.to_degrees(),
        eval.air.airspeed,
        state.altitude() - wheel_offset,
        eval.main_rotor.beta0,
        eval.main_rotor.beta1c,
        eval.main_rotor.beta1s,
        eval.main_rotor.power / W_PER_KW,
        eval.tail_rotor.power / W_PER_KW,
    ];
    let tail = [
        d.rotor_speed_pct,
        d.engine_torque_pct[0],
        d.engine_torque_pct[1],
        f64::from(u8::from(failed[0]) + 2 * u8::from(failed[1])),
        if env.wheel_brake { 1.0 } else { 0.0 },
    ];
    let loads = [
        &l.main_rotor,
        &l.tail_rotor,
        &l.fuselage,
        &l.tailplane,
        &l.fin,
        &l.gear,
    ];
    let rotor = state.rotor.to_array();
    // Every value of the row in one array (no chained iterators in the hot loop).
    let mut values = [0.0; ROW_LEN];
    let mut n = 0;
    for chunk in [&head[..]]
        .into_iter()
        .chain(
            loads
                .iter()
                .flat_map(|c| [&c.force.as_slice()[..3], &c.moment.as_slice()[..3]]),
        )
        .chain([&rotor[..], &tail[..]])
    {
        values[n..n + chunk.len()].copy_from_slice(chunk);
        n += chunk.len();
    }
    debug_assert_eq!(n, NUMERIC);
    values[NUMERIC..].copy_from_slice(&state.sas.0);
    values
}

impl<W: Write> Sink for Recorder<W> {
    fn name(&self) -> &str {
        "recorder"
    }

    fn on_step(&mut self, d: &StepData<'_>) -> Result<(), SinkError> {
        self.write(d.state, d.inputs, d.eval, d.env, d.phase, d.events)
            .map_err(|e| format!("writing the recording failed: {e}").into())
    }

    fn reset(&mut self) -> Result<(), SinkError> {
        self.mark_reset()
            .map_err(|e| format!("writing the recording failed: {e}").into())
    }

    fn stopped(&mut self, why: &str) {
        self.set_stopped(why);
    }

    fn finish(&mut self) -> Result<(), SinkError> {
        self.end()
            .map_err(|e| format!("finishing the recording failed: {e}").into())
    }
}

/// Most data-row bytes a recording is given: the read limit less room for the header (a
/// course text and a parameter text of up to 4 MiB each, at most doubled by escaping), the end
/// marker and ratings, so what is written reads back.
pub const WRITE_LIMIT: u64 = RECORDING_LIMIT - (24 << 20);

/// Bytes a recording row takes at most, for the up-front size check: 97 columns of at most 24
/// characters and a separator. (The bundled remask averages 1,576 bytes per row: 24,175,764
/// bytes for 15,342 rows.)
pub const ROW_BYTES_ESTIMATE: u64 = 97 * 25;

/// Steps per recorded row for an output rate of `hz` at step `dt_s` (`None`: every step);
/// the rate must divide the step rate (`--output-hz` names the option in the error).
pub fn output_every(hz: Option<f64>, dt_s: f64) -> Result<u32, RecordError> {
    let Some(hz) = hz else { return Ok(1) };
    let steps = 1.0 / (hz * dt_s);
    let k = steps.round();
    if !(hz.is_finite() && hz > 0.0 && (1.0..=1e6).contains(&k) && (steps - k).abs() < 1e-9 * k) {
        let rate = 1.0 / dt_s;
        return Err(RecordError::File {
            file: "--output-hz".into(),
            reason: format!(
                "{hz} Hz does not divide the {rate} Hz step rate: use {rate} / k for a whole k (e.g. {}, {}, {} Hz)",
                rate / 2.0,
                rate / 4.0,
                rate / 8.0
            ),
        });
    }
    Ok(k as u32)
}

/// Refuses a run whose recording would be larger than rotorsim reads back
/// ([`RECORDING_LIMIT`]): `duration_s` at step `dt_s` of `heli` (its rows carry the SAS
/// columns when it has the SAS engaged), set by `what` (the option to change).
pub fn check_size(
    duration_s: f64,
    dt_s: f64,
    heli: &Helicopter,
    what: &str,
) -> Result<(), RecordError> {
    let rows = (duration_s / dt_s).ceil() as u64;
    let sas = heli.params().engaged_sas().is_some();
    let per_row = if sas {
        ROW_BYTES_ESTIMATE + SAS_COLUMNS.len() as u64 * 25
    } else {
        ROW_BYTES_ESTIMATE
    };
    let bytes = rows.saturating_mul(per_row);
    if bytes > WRITE_LIMIT {
        return Err(RecordError::File {
            file: what.into(),
            reason: format!(
                "{rows} rows would make a recording of up to {} MB, beyond the {} MB rotorsim reads back: shorten the run or lengthen the step",
                bytes / 1_000_000,
                WRITE_LIMIT / 1_000_000
            ),
        });
    }
    Ok(())
}

/// The buffered writer a recording file is written through (256 KiB: one system call per
/// ~160 rows rather than per 5).
pub fn file_writer(f: std::fs::File) -> std::io::BufWriter<std::fs::File> {
    std::io::BufWriter::with_capacity(256 << 10, f)
}

/// A recording being written to a file: it never replaces an existing file without `force`,
/// goes to `NAME.partial` while the run lasts, and is renamed into place by
/// [`RecordingFile::commit`] (a run that dies leaves its data in the `.partial` file).
#[derive(Debug)]
pub struct RecordingFile {
    out: Output,
}

impl RecordingFile {
    /// Reserves `path` and returns the recorder (writing on the caller's thread) to attach to
    /// the session.
    pub fn create(
        path: &std::path::Path,
        force: bool,
        meta: &Meta,
        heli: &Helicopter,
    ) -> Result<(Self, Recorder<std::io::BufWriter<std::fs::File>>), RecordError> {
        let (out, f) = Output::create(path, force)?;
        let rec = Recorder::new(file_writer(f), meta, heli).map_err(|e| RecordError::Io {
            file: out.partial().display().to_string(),
            reason: format!("cannot write the header: {e}"),
        })?;
        Ok((Self { out }, rec))
    }

    /// Reserves `path` ([`RecordingFile::create`]) for a recording of `session` and attaches
    /// the recorder; the course flown (the session's) is recorded in `meta`. The recorder
    /// formats and writes on a thread of its own ([`BackgroundRecorder`]), so a run costs
    /// little more than an unrecorded one where a core is free.
    pub fn attach(
        path: &std::path::Path,
        force: bool,
        meta: Meta,
        session: &mut crate::session::Session,
    ) -> Result<Self, RecordError> {
        Self::attach_with(path, force, meta, session, true)
    }

    /// [`RecordingFile::attach`], the recorder writing on the session's own thread when not
    /// `background` (a study's runs already keep every core busy).
    pub fn attach_with(
        path: &std::path::Path,
        force: bool,
        mut meta: Meta,
        session: &mut crate::session::Session,
        background: bool,
    ) -> Result<Self, RecordError> {
        if let Some(c) = session.scenario().course() {
            meta.set_course(c);
        }
        let (file, rec) = Self::create(path, force, &meta, session.model())?;
        if background {
            match BackgroundRecorder::spawn(rec) {
                Ok(bg) => session.attach(Box::new(bg)),
                Err(e) => {
                    let why = RecordError::Io {
                        file: file.out.partial().display().to_string(),
                        reason: format!("cannot start the recorder thread: {e}"),
                    };
                    file.discard();
                    return Err(why);
                }
            }
        } else {
            session.attach(Box::new(rec));
        }
        Ok(file)
    }

    /// Renames the recording into place (call after the session's `finish`, also when the
    /// run failed: its end marker says so).
    pub fn commit(self) -> Result<std::path::PathBuf, RecordError> {
        Ok(self.out.commit()?)
    }

    /// Removes the partial file (the run never started).
    pub fn discard(self) {
        self.out.discard();
    }

    /// Ends a recorded run whatever its outcome `run`: finishes the session's sinks (the end
    /// marker), renames the recording into place, then returns the run's own failure first
    /// (naming the file that holds the data up to it).
    pub fn end_run<T, E>(
        self,
        session: &mut crate::session::Session,
        run: Result<T, E>,
    ) -> anyhow::Result<T>
    where
        E: Into<anyhow::Error>,
    {
        use anyhow::Context;
        let finished = session.finish();
        let path = self.commit()?;
        let value = run
            .map_err(Into::into)
            .with_context(|| format!("{} holds the run up to there", path.display()))?;
        finished.with_context(|| format!("writing {}", path.display()))?;
        Ok(value)
    }
}

/// Pilot rating scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RatingScale {
    /// The IAI pilot rating scale used in the thesis for simulators without motion (1–10).
    Iai,
    /// Cooper–Harper handling-qualities rating (1–10).
    CooperHarper,
}

impl RatingScale {
    /// The name written in the `# rating = scale=...` line.
    pub fn as_str(self) -> &'static str {
        match self {
            RatingScale::Iai => "iai",
            RatingScale::CooperHarper => "cooper-harper",
        }
    }

    /// The prompt's name of the scale.
    pub fn title(self) -> &'static str {
        match self {
            RatingScale::Iai => "IAI pilot rating (1-10)",
            RatingScale::CooperHarper => "Cooper-Harper rating (1-10)",
        }
    }
}

/// Appends a pilot rating (`# rating = scale=… value=… comment=…`) to the recording at
/// `path`; appends, never rewrites, after checking the file is a readable recording.
pub fn append_rating(
    path: &std::path::Path,
    scale: RatingScale,
    value: u8,
    comment: &str,
) -> Result<(), RecordError> {
    let file = path.display().to_string();
    let io = |what: &str, e: std::io::Error| RecordError::Io {
        file: file.clone(),
        reason: format!("{what}: {e}"),
    };
    if !(1..=10).contains(&value) {
        return Err(RecordError::File {
            file,
            reason: format!("a rating must be an integer from 1 to 10, got {value}"),
        });
    }
    // Locked before it is read: a run still recording into this file holds the lock, and
    // the rating must neither land among its rows nor cut what it adds meanwhile.
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| io("cannot open it for appending", e))?;
    if !crate::io::files::lock_exclusive(&f) {
        return Err(RecordError::File {
            file,
            reason: "a run is recording into it now: rate it once that run has ended".into(),
        });
    }
    // A run re-recording this name (--force) writes NAME.partial and renames it over this
    // file when it ends: a rating here would go with the file it replaces.
    let partial = crate::io::files::partial_path(path);
    if let Ok(p) = std::fs::File::open(&partial)
        && !crate::io::files::lock_exclusive(&p)
    {
        return Err(RecordError::File {
            file,
            reason: format!(
                "a run is recording over it now ({} will replace it): rate that run once it has ended",
                partial.display()
            ),
        });
    }
    let cut = read_text_limited_cut(path, "a recording", RECORDING_LIMIT)?;
    let (text, bom) = (&cut.text, cut.bom);
    let read = parse(text, &file)?;
    let comment = comment.replace(['\n', '\r'], " ");
    // A last line without its newline: the reader dropped it when it was cut mid-row (drop
    // it here too, so the file stays readable), and kept it when it was whole (end it).
    // A file cut inside a character, or padded with NULs by a power cut: drop the bytes the
    // reader left out, or the rating after them would make the file not text. (Offsets in
    // the file are the text's after a byte-order mark.)
    if cut.dropped_tail > 0 {
        f.set_len((bom + text.len()) as u64)
            .map_err(|e| io("cannot drop the cut-off end", e))?;
    }
    let whole = text.rfind('\n').map_or(0, |i| i + 1);
    let mut sep = "";
    if whole < text.len() {
        if read.truncated {
            f.set_len((bom + whole) as u64)
                .map_err(|e| io("cannot drop the cut-off last line", e))?;
        } else {
            sep = "\n";
        }
    }
    writeln!(
        f,
        "{sep}# rating = scale={} value={value} comment={comment}",
        scale.as_str()
    )
    .map_err(|e| io("cannot append the rating", e))
}

/// Asks for a rating on `scale` (re-asking until a whole number 1–10 or an empty line) and a
/// one-line comment, reading `input` and prompting on `prompt`; `None` when skipped.
pub fn prompt_rating(
    scale: RatingScale,
    input: &mut dyn std::io::BufRead,
    prompt: &mut dyn Write,
) -> std::io::Result<Option<(u8, String)>> {
    let mut line = String::new();
    let value = loop {
        write!(prompt, "{}, Enter to skip: ", scale.title())?;
        line.clear();
        if input.read_line(&mut line)? == 0 || line.trim().is_empty() {
            return Ok(None);
        }
        match line.trim().parse::<u8>() {
            Ok(v) if (1..=10).contains(&v) => break v,
            _ => writeln!(
                prompt,
                "'{}' is not a whole number from 1 to 10",
                line.trim()
            )?,
        }
    };
    write!(prompt, "comment (one line): ")?;
    line.clear();
    input.read_line(&mut line)?;
    Ok(Some((
        value,
        line.trim_end_matches(['\n', '\r']).to_string(),
    )))
}

impl Recording {
    /// Reads and parses the recording at `path` (the only reader of recordings).
    pub fn read(path: &std::path::Path) -> Result<Recording, RecordError> {
        let file = path.display().to_string();
        // A writer killed mid-character leaves a file cut inside it: read up to it.
        let text = read_text_limited_cut(path, "a recording", RECORDING_LIMIT)?.text;
        parse(&text, &file)
    }

    /// Why the recording is not a whole run, in words; `None` when it is complete.
    pub fn incomplete(&self) -> Option<String> {
        match self.end.as_deref() {
            Some(e) if e.starts_with("complete") && !self.truncated => None,
            Some(e) if e.starts_with("complete") => Some("its last line is cut off".into()),
            Some(e) => Some(format!("the run {e}")),
            None => Some(
                "it has no end marker: the writer was killed or crashed, so the run may be cut short"
                    .into(),
            ),
        }
    }

    /// What a reader must be told before using the recording: that it is incomplete, that
    /// it was reset (only its last attempt is read).
    pub fn warnings(&self) -> Vec<String> {
        let mut w: Vec<String> = self
            .incomplete()
            .map(|i| format!("incomplete: {i}"))
            .into_iter()
            .collect();
        if self.resets > 0 {
            w.push(format!("reset {} times during the run: its last attempt is used (the earlier ones stay in the file)", self.resets));
        }
        w
    }

    /// The airfield the run was flown in: its recorded course (see [`Recording::course`])
    /// at its recorded field elevation.
    pub fn scenario(&self) -> Result<crate::session::Scenario, crate::world::course::CourseError> {
        let mut s = crate::session::Scenario::new(self.course()?);
        s.field_elevation_m = self.meta.extra_value("field_elevation_m").unwrap_or(0.0);
        Ok(s)
    }

    /// The course the run was flown on: the recorded course text, else the built-in course
    /// of the recorded name (`None` for `none`).
    pub fn course(
        &self,
    ) -> Result<Option<crate::world::course::Course>, crate::world::course::CourseError> {
        use crate::world::course::Course;
        if !self.meta.course_toml.is_empty() {
            return Course::from_toml_str(
                &self.meta.course_toml,
                &format!("the course recorded in the run ({})", self.meta.course),
            )
            .map(Some);
        }
        match self.meta.course.as_str() {
            "" | "none" => Ok(None),
            name => Course::builtin(name).map(Some),
        }
    }

    /// The `# rating = ...` lines, in file order.
    pub fn ratings(&self) -> Vec<&str> {
        self.meta
            .extra
            .iter()
            .filter(|(k, _)| k == "rating")
            .map(|(_, v)| v.as_str())
            .collect()
    }

    /// The trajectory for the scorer.
    pub fn samples(&self) -> Vec<crate::scoring::Sample> {
        self.rows
            .iter()
            .map(|r| crate::scoring::Sample::from_state(&r.state, r.wheel_height_m))
            .collect()
    }
}
