//! CSV in and out, on the `csv` crate: one dialect for every table rotorsim reads or writes.
//!
//! - a header line of named columns (readers find columns by name: extra columns are
//!   ignored, the order is free);
//! - `#` lines are comments (citations, metadata): a reader skips them (and blank lines), and
//!   a writer quotes a field that holds a `#` so no data line reads as one;
//! - `,` separators, `\n` line ends (a reader also takes `\r\n`), RFC 4180 quoting where a
//!   field needs it, fields trimmed on reading;
//! - floats in shortest round-trip form (reading them gives the same `f64` bit for bit); a
//!   NaN or infinity read is an error naming the file, line and column.
//!
//! Serde rows ([`read_rows`], [`write_rows`]) where the columns are fixed; [`Table`] where
//! they are not (a study's criteria, a platform's legs). The flight recording
//! ([`crate::record`]) reads through [`untrimmed_reader`] and [`Lines`] with its own row code
//! (97 columns into the exact simulation state; its `#` metadata, reset and end lines), and
//! writes its header and text fields through a `csv` writer, its numbers as their digits
//! (they never need quoting, and the whole row through the csv writer cost twice as much).

use serde::Serialize;
use serde::de::DeserializeOwned;

/// A CSV file (or text) that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {reason}")]
pub struct CsvError {
    /// File name.
    pub file: String,
    /// 1-based line (0: the file as a whole).
    pub line: u64,
    /// What is wrong (naming the column) and what to do.
    pub reason: String,
}

/// A reader of `text` in the dialect: a header line, `#` comments skipped, fields trimmed.
/// Records of another length than the header are returned, not refused, so the caller can
/// tell a line cut off at the end of a file from a damaged one ([`check_length`]).
pub fn reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes())
}

/// [`reader`] without trimming, for a large machine-written file (a recording) whose
/// reader trims only a field that does not parse as it is.
pub fn untrimmed_reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(text.as_bytes())
}

/// A writer in the dialect onto `out`, writing no header of its own (the caller's first
/// record is the header, or [`write_rows`] writes it). The `csv` writer buffers: flush it (or
/// take it back with `into_inner`) before writing comment lines to `out`.
pub fn writer<W: std::io::Write>(out: W) -> csv::Writer<W> {
    csv::WriterBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .from_writer(out)
}

/// The lines of a text: where each starts and ends and whether it holds data (not blank, not
/// a `#` comment), to name the line of a record or error from the `csv` reader's byte
/// position. That position is where the reader began reading the record, which can be
/// before comment or blank lines it skipped, or on the `\n` of a `\r\n` it stopped at (its
/// own line count is off across comment lines between records). The table is read from its
/// header line ([`Lines::table`]), so blank or space-only lines before it are skipped too.
#[derive(Debug, Clone)]
pub struct Lines {
    starts: Vec<u64>,
    ends: Vec<u64>,
    data: Vec<bool>,
    /// Byte offset of the first data line (the header), or the text's length.
    base: u64,
}

impl Lines {
    /// The lines of `text`.
    pub fn new(text: &str) -> Self {
        let (mut starts, mut ends, mut data) = (Vec::new(), Vec::new(), Vec::new());
        let mut start = 0;
        for line in text.split_inclusive('\n') {
            let body = line.trim_end_matches(['\n', '\r']);
            starts.push(start as u64);
            ends.push((start + body.len()) as u64);
            data.push(!body.trim().is_empty() && !body.starts_with('#'));
            start += line.len();
        }
        let base = data
            .iter()
            .position(|&d| d)
            .map_or(text.len() as u64, |i| starts[i]);
        Self {
            starts,
            ends,
            data,
            base,
        }
    }

    /// The part of `text` (the text these lines are of) from its header line on.
    pub fn table<'t>(&self, text: &'t str) -> &'t str {
        text.get(self.base as usize..).unwrap_or("")
    }

    /// The 1-based line of the record that a reader of [`Lines::table`] began reading at
    /// `pos` (0: no position).
    pub fn at(&self, pos: Option<&csv::Position>) -> u64 {
        let Some(p) = pos else { return 0 };
        let byte = self.base + p.byte();
        let Some(mut i) = self.starts.partition_point(|&s| s <= byte).checked_sub(1) else {
            return 0;
        };
        // On the line end of line i: the record is on a later line.
        if byte >= self.ends[i] && i + 1 < self.data.len() {
            i += 1;
        }
        while i + 1 < self.data.len() && !self.data[i] {
            i += 1;
        }
        i as u64 + 1
    }

    /// The 1-based line a record starts on.
    pub fn of(&self, record: &csv::StringRecord) -> u64 {
        self.at(record.position())
    }
}

/// Whether a record is a blank or space-only line (the `csv` reader returns it as one
/// field).
pub fn is_blank(record: &csv::ByteRecord) -> bool {
    record.len() == 1 && record[0].trim_ascii().is_empty()
}

/// An error at `line` of `file`.
fn at(file: &str, line: u64, reason: String) -> CsvError {
    CsvError {
        file: file.into(),
        line,
        reason: crate::io::files::excerpt(&reason, 300),
    }
}

/// A `csv` error in words, naming the column where one is known.
pub fn describe(
    e: &csv::Error,
    file: &str,
    headers: &csv::StringRecord,
    lines: &Lines,
) -> CsvError {
    let line = lines.at(e.position());
    let reason = match e.kind() {
        csv::ErrorKind::Deserialize { err, .. } => match err.field() {
            Some(j) => format!(
                "column '{}': {}",
                headers.get(j as usize).unwrap_or("?"),
                err.kind()
            ),
            None => format!("{}: check the header line's column names", err.kind()),
        },
        csv::ErrorKind::Utf8 { err, .. } => format!(
            "column '{}' is not UTF-8 text",
            headers.get(err.field()).unwrap_or("?")
        ),
        csv::ErrorKind::Io(io) => format!("cannot be read: {io}"),
        _ => e.to_string(),
    };
    at(file, line, reason)
}

/// The header record of `rd`: an error when the text has none.
pub fn headers(rd: &mut csv::Reader<&[u8]>, file: &str) -> Result<csv::StringRecord, CsvError> {
    let h = rd
        .headers()
        .map_err(|e| at(file, 0, format!("the header line cannot be read: {e}")))?
        .clone();
    if h.is_empty() || h.iter().all(str::is_empty) {
        return Err(at(
            file,
            0,
            "no header line of column names: empty or not a CSV table".into(),
        ));
    }
    Ok(h)
}

/// An error unless `record` has as many fields as `headers`.
pub fn check_length(
    record: &csv::StringRecord,
    headers: &csv::StringRecord,
    file: &str,
    lines: &Lines,
) -> Result<(), CsvError> {
    if record.len() == headers.len() {
        return Ok(());
    }
    Err(at(
        file,
        lines.of(record),
        format!(
            "{} fields, the header has {}: a damaged or hand-edited line",
            record.len(),
            headers.len()
        ),
    ))
}

/// An error if a field of `record` is a NaN or infinity (any spelling `f64` parses); text
/// fields that are not numbers pass.
pub fn check_finite(
    record: &csv::StringRecord,
    headers: &csv::StringRecord,
    file: &str,
    lines: &Lines,
) -> Result<(), CsvError> {
    for (j, f) in record.iter().enumerate() {
        if f.parse::<f64>().is_ok_and(|v| !v.is_finite()) {
            return Err(at(
                file,
                lines.of(record),
                format!(
                    "column '{}' holds {f}: NaN and infinity are not accepted (a failed \
                     computation upstream?)",
                    headers.get(j).unwrap_or("?")
                ),
            ));
        }
    }
    Ok(())
}

/// Every row of `text` as `T` (its fields named as the header's columns), with the line it
/// starts on; `file` names the text in errors. A row of another length than the header, a
/// field that does not parse, a NaN or infinity, and a table without rows are errors.
pub fn read_rows<T: DeserializeOwned>(text: &str, file: &str) -> Result<Vec<(u64, T)>, CsvError> {
    let lines = Lines::new(text);
    let mut rd = reader(lines.table(text));
    let headers = headers(&mut rd, file)?;
    let mut rows = Vec::new();
    for record in rd.records() {
        let record = record.map_err(|e| describe(&e, file, &headers, &lines))?;
        if record.len() == 1 && record[0].is_empty() {
            continue; // a space-only line (fields are trimmed)
        }
        check_length(&record, &headers, file, &lines)?;
        check_finite(&record, &headers, file, &lines)?;
        let row = record
            .deserialize(Some(&headers))
            .map_err(|e| describe(&e, file, &headers, &lines))?;
        rows.push((lines.of(&record), row));
    }
    if rows.is_empty() {
        return Err(at(file, 0, "no data rows after the header line".into()));
    }
    Ok(rows)
}

/// `comments` (each a `# ` line), then a header of `T`'s field names and one line per row.
/// No rows: the comments only (a serde row names its columns when it is written).
pub fn write_rows<T: Serialize>(
    comments: &[&str],
    rows: impl IntoIterator<Item = T>,
) -> Result<String, csv::Error> {
    let mut out = Vec::new();
    for c in comments {
        out.extend_from_slice(format!("# {c}\n").as_bytes());
    }
    let mut w = csv::WriterBuilder::new()
        .comment(Some(b'#'))
        .from_writer(out);
    for r in rows {
        w.serialize(r)?;
    }
    finish(w)
}

/// The text a writer onto a buffer wrote.
fn finish(w: csv::Writer<Vec<u8>>) -> Result<String, csv::Error> {
    let out = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    String::from_utf8(out).map_err(|e| csv::Error::from(std::io::Error::other(e)))
}

/// A table whose columns are known only at run time, written in the dialect: a header, then
/// rows of text cells (numbers through [`Table::num`]).
#[derive(Debug, Clone, Default)]
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these columns.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Adds a row (as many cells as the header: checked when written).
    pub fn push<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.rows.push(cells.into_iter().map(Into::into).collect());
    }

    /// A number as a cell: shortest round-trip digits, as the serde rows write them (ryu,
    /// the `csv` crate's own); empty for `None`.
    pub fn num(v: impl Into<Option<f64>>) -> String {
        v.into()
            .map_or(String::new(), |v| ryu::Buffer::new().format(v).to_string())
    }

    /// The CSV text. A row of another length than the header is an error.
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        let mut w = writer(Vec::new());
        w.write_record(&self.header)?;
        for r in &self.rows {
            w.write_record(r)?;
        }
        finish(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Deserialize, serde::Serialize)]
    struct Point {
        name: String,
        x_m: f64,
        note: String,
    }

    #[test]
    fn rows_read_by_name_with_comments_and_extra_columns() {
        let text = "# source: a test\nextra,x_m,name,note\n1, 2.5 ,a,\n# mid comment\n3,-0.1,\"b, c\",\"# not a comment\"\n";
        let rows: Vec<(u64, Point)> = read_rows(text, "t.csv").expect("read");
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].0, 3);
        assert_eq!(rows[1].0, 5);
        assert_eq!(rows[0].1.x_m, 2.5);
        assert_eq!(rows[1].1.name, "b, c");
        assert_eq!(rows[1].1.note, "# not a comment");
    }

    #[test]
    fn crlf_blank_and_space_only_lines_keep_the_line_numbers() {
        let text = "  \r\n# c\r\nname,x_m,note\r\na,1,\r\n\r\n   \r\n# c\r\nb,2,\r\nc,x,\r\n";
        let e = read_rows::<Point>(text, "t.csv").unwrap_err();
        assert_eq!(e.line, 9, "{e}");
        let rows = read_rows::<Point>(&text.replace("c,x,", "c,3,"), "t.csv").expect("read");
        let lines: Vec<u64> = rows.iter().map(|r| r.0).collect();
        assert_eq!(lines, [4, 8, 9]);
    }

    #[test]
    fn bad_fields_name_the_file_line_and_column() {
        let e = read_rows::<Point>("name,x_m,note\na,1,\nb,1.2.3,\n", "t.csv").unwrap_err();
        assert_eq!((e.line, e.file.as_str()), (3, "t.csv"));
        assert!(e.reason.contains("'x_m'"), "{e}");
        let e = read_rows::<Point>("name,x_m,note\na,NaN,\n", "t.csv").unwrap_err();
        assert!(e.reason.contains("'x_m' holds NaN"), "{e}");
        let e = read_rows::<Point>("name,x_m,note\na,1\n", "t.csv").unwrap_err();
        assert!(e.reason.contains("2 fields, the header has 3"), "{e}");
        let e = read_rows::<Point>("name,note\na,1\n", "t.csv").unwrap_err();
        assert!(e.reason.contains("x_m"), "{e}");
        assert!(read_rows::<Point>("# only a comment\n", "t.csv").is_err());
        assert!(read_rows::<Point>("name,x_m,note\n", "t.csv").is_err());
    }

    #[test]
    fn written_rows_read_back_bit_for_bit() {
        let pts: Vec<Point> = [0.1, 1e-300, -2.0 / 3.0, 123_456_789.012_345_67]
            .iter()
            .map(|&x| Point {
                name: "a,\"b\"".into(),
                x_m: x,
                note: "#hash".into(),
            })
            .collect();
        let text = write_rows(&["made by a test"], &pts).expect("write");
        assert!(
            text.starts_with("# made by a test\nname,x_m,note\n"),
            "{text}"
        );
        let back: Vec<Point> = read_rows::<Point>(&text, "t.csv")
            .expect("read")
            .into_iter()
            .map(|(_, p)| p)
            .collect();
        for (a, b) in pts.iter().zip(&back) {
            assert_eq!(a.x_m.to_bits(), b.x_m.to_bits());
            assert_eq!(a.name, b.name);
            assert_eq!(a.note, b.note);
        }
    }

    #[test]
    fn a_table_quotes_what_needs_it_and_checks_lengths() {
        let mut t = Table::new(["a", "b"]);
        t.push([Table::num(0.5), "x,y".to_string()]);
        t.push([Table::num(None), "#z".to_string()]);
        assert_eq!(t.to_csv().expect("csv"), "a,b\n0.5,\"x,y\"\n,\"#z\"\n");
        t.push(["1"]);
        assert!(t.to_csv().is_err());
    }
}
