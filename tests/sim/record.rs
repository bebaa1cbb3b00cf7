//! Flight recordings: exact round trip, and clear errors (file, line, reason) for corrupt,
//! truncated, wrong-version and NaN-holding files; a file cut off mid-line keeps every
//! complete line.

use rotorsim::model::{Environment, PilotInputs};
use rotorsim::record::{COLUMNS, Meta, Recorder, config_hash, parse};
use rotorsim::session::Events;

use crate::common::{DT, heli, trim_at};

fn recording(steps: usize) -> (String, Vec<rotorsim::model::State>) {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 30.0);
    let meta = Meta {
        rotorsim_version: "test".into(),
        model_config_hash: config_hash(rotorsim::model::UH60A_TOML),
        dt_s: DT,
        course: "none".into(),
        source: "test".into(),
        ..Default::default()
    };
    let mut rec = Recorder::new(Vec::new(), &meta, &h).expect("header");
    let mut s = t.state;
    let mut states = Vec::new();
    for k in 0..steps {
        let mut u: PilotInputs = t.inputs;
        u.lat_cyclic_pct += (k as f64 * 0.05).sin();
        let out = h.step(&s, &u, &env, DT).expect("step");
        rec.write(&s, &u, &out.at_start, &env, "cruise", &Events::NONE)
            .expect("row");
        states.push(s);
        s = out.state;
    }
    (
        String::from_utf8(rec.finish().expect("finish")).expect("utf8"),
        states,
    )
}

#[test]
fn round_trip_is_exact() {
    let (text, states) = recording(300);
    let r = parse(&text, "run.csv").expect("parse");
    assert!(!r.truncated);
    assert_eq!(r.rows.len(), 300);
    for (row, s) in r.rows.iter().zip(&states) {
        assert_eq!(
            row.state.to_vector().map(f64::to_bits),
            s.to_vector().map(f64::to_bits)
        );
        assert_eq!(row.state.lambda0_main.to_bits(), s.lambda0_main.to_bits());
    }
    assert_eq!(r.meta.dt_s, DT);
    assert_eq!(
        r.meta.model_config_hash,
        config_hash(rotorsim::model::UH60A_TOML)
    );
    assert_eq!(r.rows[5].phase, "cruise");
    // pandas/MATLAB friendly: one header line of the documented columns after '#' lines.
    let header = text.lines().find(|l| !l.starts_with('#')).expect("header");
    assert_eq!(header, COLUMNS.join(","));
}

#[test]
fn a_file_cut_anywhere_keeps_every_complete_line() {
    let (text, _) = recording(50);
    let data_start = text.find("\ntime_s").expect("header") + 1;
    let header_end = data_start + text[data_start..].find('\n').expect("nl") + 1;
    // Every 97th byte, and every byte of the last 600: the last rows and the end marker (a
    // file cut while its end marker was written kept no rows before this was tested).
    let tail = text.len().saturating_sub(600).max(header_end + 1);
    let cuts = (header_end + 1..text.len())
        .step_by(97)
        .chain(tail..text.len());
    for cut in cuts {
        let part = &text[..cut];
        let r = parse(part, "cut.csv");
        let complete = part[header_end..]
            .split_inclusive('\n')
            .filter(|l| l.ends_with('\n') && !l.starts_with('#'))
            .count();
        match r {
            Ok(r) => {
                assert_eq!(r.rows.len(), complete, "cut at {cut}");
                // Whole only with the whole end marker; the marker without its newline is
                // whole (its row count is the file's), a marker cut shorter is not.
                let whole = cut >= text.len() - 1;
                assert_eq!(r.truncated, !part.ends_with('\n') && !whole, "cut at {cut}");
                assert_eq!(r.incomplete().is_none(), whole, "cut at {cut}");
            }
            Err(e) => assert!(complete == 0, "cut at {cut}: {e}"),
        }
    }
}

#[test]
fn corrupt_wrong_version_and_nan_are_named() {
    let (text, _) = recording(10);
    let lines: Vec<&str> = text.lines().collect();
    let header_idx = lines
        .iter()
        .position(|l| l.starts_with("time_s"))
        .expect("header");

    // A corrupt number in the middle (line header+4, column 11 = north_m).
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let mut cells: Vec<String> = bad[header_idx + 3].split(',').map(str::to_string).collect();
    cells[10] = "12.3.4".into();
    bad[header_idx + 3] = cells.join(",");
    let e = parse(&(bad.join("\n") + "\n"), "bad.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("bad.csv:{}", header_idx + 4)) && e.contains("north_m"),
        "{e}"
    );

    // NaN.
    let mut cells: Vec<String> = lines[header_idx + 2]
        .split(',')
        .map(str::to_string)
        .collect();
    cells[14] = "NaN".into();
    let mut nan: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    nan[header_idx + 2] = cells.join(",");
    let e = parse(&(nan.join("\n") + "\n"), "nan.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("nan.csv:") && e.contains("v_m_s") && e.contains("NaN"),
        "{e}"
    );

    // A short line in the middle is corruption, not truncation.
    let mut short: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    short[header_idx + 2] = "0.5,1,2".into();
    let e = parse(&(short.join("\n") + "\n"), "short.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("fields"), "{e}");

    // Wrong version.
    let v1 = text.replace(
        &format!("# format_version = {}", rotorsim::record::FORMAT_VERSION),
        "# format_version = 1",
    );
    let e = parse(&v1, "v1.csv").unwrap_err().to_string();
    assert!(e.contains("v1.csv:2") && e.contains("version 1"), "{e}");

    // Not a recording at all.
    assert!(parse("", "empty.csv").is_err());
    assert!(
        parse("a,b,c\n1,2,3\n", "other.csv")
            .unwrap_err()
            .to_string()
            .contains("format_version")
    );
}

#[test]
fn appended_ratings_are_kept_as_metadata() {
    let (text, _) = recording(5);
    let rated = format!("{text}# rating = scale=iai value=3 comment=smooth\n");
    let r = parse(&rated, "rated.csv").expect("parse");
    assert_eq!(r.rows.len(), 5);
    assert!(
        r.meta
            .extra
            .iter()
            .any(|(k, v)| k == "rating" && v.contains("value=3"))
    );
}

#[test]
fn a_thinned_recording_keeps_every_kth_row_and_is_never_replayed() {
    use crate::common::{Scratch, rotorsim};
    let d = Scratch::new("output-hz");
    let (full, thin) = (d.join("full.csv"), d.join("thin.csv"));
    let base = [
        "simulate",
        "--duration",
        "4",
        "--input",
        "doublet",
        "--axis",
        "lon",
    ];
    let run = |out: &std::path::Path, extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(&["--out", out.to_str().expect("path")]);
        args.extend_from_slice(extra);
        rotorsim(&args)
    };
    assert!(run(&full, &[]).0);
    let (ok, _, err) = run(&thin, &["--output-hz", "32"]);
    assert!(ok, "{err}");
    let read = |p: &std::path::Path| {
        let text = std::fs::read_to_string(p).expect("read");
        parse(&text, "run.csv").expect("parse")
    };
    let (f, t) = (read(&full), read(&thin));
    assert_eq!(t.meta.output_every(), 8);
    assert_eq!(f.rows.len(), 1024);
    assert_eq!(t.rows.len(), 128);
    // Every 8th row of the full recording, bit for bit (the same flight, thinned).
    for (k, r) in t.rows.iter().enumerate() {
        let g = &f.rows[8 * k];
        assert_eq!(r.state.time.to_bits(), g.state.time.to_bits());
        assert_eq!(
            rotorsim::record::state_bits(&r.state),
            rotorsim::record::state_bits(&g.state)
        );
    }
    assert!(t.end.as_deref().is_some_and(|e| e == "complete rows=128"));
    let text = std::fs::read_to_string(&thin).expect("read");
    let bad = text.replace("# output_every = 8", "# output_every = 0");
    let e = parse(&bad, "bad.csv").expect_err("a zero step count is refused");
    assert!(e.to_string().contains("output_every '0'"), "{e}");
    // Verification needs every step: it says so rather than reporting a divergence.
    let err = t.verify(&heli()).expect_err("refused");
    assert!(err.to_string().contains("without --output-hz"), "{err}");
    // A rate that does not divide the step rate is refused, with ones that do.
    let (ok, _, err) = run(&d.join("bad.csv"), &["--output-hz", "100"]);
    assert!(
        !ok && err.contains("--output-hz") && err.contains("64"),
        "{err}"
    );
    assert!(!d.join("bad.csv").exists());
}

/// A recording written before the CSV went through the `csv` crate (commit ac698cc, hand-
/// written rows): `rotorsim autopilot --course hover --start-hover-s 0.03 --max-duration-s
/// 0.08 --turbulence light` (the course text, phases, an extra metadata line), with a
/// `# reset` line inserted by hand after row 10 and a rating appended by hand.
const BEFORE_CSV_CRATE: &str = include_str!("../snapshots/recording_format4_ac698cc.csv");

/// The numbers, phase and events of each data line of `text`.
fn raw_rows(text: &str) -> Vec<(rotorsim::record::RowValues, String, Events)> {
    let mut rd = rotorsim::io::csvfile::reader(text);
    let _ = rd.headers().expect("header");
    let mut rows = Vec::new();
    for record in rd.records() {
        let record = record.expect("record");
        // The file has no SAS columns (the model had none engaged): its rows hold zeros.
        let mut v = [0.0; rotorsim::record::ROW_LEN];
        for (x, f) in v[..rotorsim::record::NUMERIC].iter_mut().zip(record.iter()) {
            *x = f.parse().expect("number");
        }
        let n = rotorsim::record::NUMERIC;
        rows.push((
            v,
            record[n].to_string(),
            record[n + 1].parse().expect("events"),
        ));
    }
    rows
}

#[test]
fn the_csv_writer_writes_the_old_recording_bytes_and_the_reader_reads_them() {
    let old = BEFORE_CSV_CRATE;
    let r = parse(old, "old.csv").expect("the old recording reads");
    assert_eq!(r.resets, 1);
    assert!(r.incomplete().is_none(), "{:?}", r.incomplete());
    // Rewritten from its own numbers with the csv-crate writer: the same bytes, line for line.
    let reset_at = old.find("# reset").expect("reset line");
    let (first, second) = old.split_at(reset_at);
    let after_reset = &second[second.find('\n').expect("nl") + 1..];
    let h = heli();
    // The rating was appended after the end marker, not written with the header.
    let mut meta = r.meta.clone();
    meta.extra.retain(|(k, _)| k != "rating");
    let mut rec = Recorder::new(Vec::new(), &meta, &h).expect("header");
    let attempts = [
        raw_rows(first),
        raw_rows(&format!("{}\n{after_reset}", COLUMNS.join(","))),
    ];
    assert!(attempts.iter().all(|a| a.len() > 3));
    assert_eq!(attempts[1].len(), r.rows.len());
    for (k, attempt) in attempts.iter().enumerate() {
        if k == 1 {
            rotorsim::session::Sink::reset(&mut rec).expect("reset");
        }
        for (v, phase, events) in attempt {
            rec.write_values(v, phase, events).expect("row");
        }
    }
    let new = String::from_utf8(rec.finish().expect("finish")).expect("utf8");
    let rating = old.lines().last().expect("rating line");
    assert!(rating.starts_with("# rating"));
    let expected = &old[..old.len() - rating.len() - 1];
    for (i, (a, b)) in new.lines().zip(expected.lines()).enumerate() {
        assert_eq!(a, b, "line {}", i + 1);
    }
    assert_eq!(new, expected);
    // Every value read is the written digits' f64, bit for bit.
    for (row, (v, _, _)) in r.rows.iter().zip(&attempts[1]) {
        assert_eq!(row.state.time.to_bits(), v[0].to_bits());
        assert_eq!(row.state.velocity_body.x.to_bits(), v[13].to_bits());
    }
}

#[test]
fn columns_are_found_by_name_in_any_order_with_extra_columns() {
    let (text, _) = recording(20);
    let original = parse(&text, "run.csv").expect("parse");
    // Every data line and the header reversed, and a column added by another tool.
    let edited: String = text
        .lines()
        .map(|l| {
            if l.starts_with('#') {
                format!("{l}\n")
            } else {
                let extra = if l.starts_with("time_s") { "note" } else { "x" };
                let mut cells: Vec<&str> = l.split(',').rev().collect();
                cells.insert(3, extra);
                cells.join(",") + "\n"
            }
        })
        .collect();
    let reordered = parse(&edited, "edited.csv").expect("reordered columns read");
    assert_eq!(reordered.rows, original.rows);
    // A column missing is named.
    let header = text
        .lines()
        .find(|l| l.starts_with("time_s"))
        .expect("header");
    let missing = text.replace(header, &header.replace("v_m_s", "v_mps"));
    let e = parse(&missing, "missing.csv").unwrap_err().to_string();
    assert!(e.contains("missing.csv:") && e.contains("'v_m_s'"), "{e}");
}

#[test]
fn a_phase_with_a_comma_or_quote_is_quoted_and_reads_back() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 0.0);
    let meta = Meta {
        dt_s: DT,
        ..Default::default()
    };
    let mut rec = Recorder::new(Vec::new(), &meta, &h).expect("header");
    let phase = "approach, \"low\"\nthen # hover";
    let mut s = t.state;
    for _ in 0..3 {
        let out = h.step(&s, &t.inputs, &env, DT).expect("step");
        rec.write(&s, &t.inputs, &out.at_start, &env, phase, &Events::NONE)
            .expect("row");
        s = out.state;
    }
    let text = String::from_utf8(rec.finish().expect("finish")).expect("utf8");
    assert!(
        text.contains(",\"approach, \"\"low\"\" then # hover\","),
        "{text}"
    );
    let r = parse(&text, "quoted.csv").expect("parse");
    assert_eq!(r.rows.len(), 3);
    // Line ends become spaces (a recording's lines are its records); the rest is kept.
    assert!(
        r.rows
            .iter()
            .all(|row| row.phase == "approach, \"low\" then # hover")
    );
}

#[test]
fn crlf_line_ends_and_blank_lines_read_the_same_rows_resets_and_cuts() {
    let lf = BEFORE_CSV_CRATE;
    let want = parse(lf, "lf.csv").expect("parse");
    let crlf = lf.replace('\n', "\r\n");
    // Blank and space-only lines before the header and among the rows change nothing.
    let spaced =
        lf.replacen("time_s,", "\n   \ntime_s,", 1)
            .replacen("# reset", "  \n\n# reset", 1);
    for (name, text) in [("crlf", crlf.as_str()), ("spaced", spaced.as_str())] {
        let r = parse(text, name).expect("parse");
        assert_eq!(r.rows, want.rows, "{name}");
        assert_eq!(
            (r.resets, r.truncated, &r.end),
            (1, false, &want.end),
            "{name}"
        );
        // Cut mid-row: the rows before it stay, and the file says it was cut.
        let last_row = text.rfind("\n0.").expect("a row") + 40;
        let cut = parse(&text[..last_row], name).expect("cut");
        assert!(cut.truncated, "{name}");
        assert_eq!(cut.rows.len(), want.rows.len() - 1, "{name}");
    }
    // An error names the line the damage is on, CRLF or not.
    let bad_line = 20;
    for text in [lf.to_string(), crlf] {
        let eol = if text.contains('\r') { "\r\n" } else { "\n" };
        let mut lines: Vec<String> = text.split(eol).map(str::to_string).collect();
        lines[bad_line - 1] = lines[bad_line - 1].replacen(',', ",x", 1);
        let e = parse(&lines.join(eol), "bad.csv").unwrap_err().to_string();
        assert!(e.contains(&format!("bad.csv:{bad_line}:")), "{e}");
    }
}

/// A last line without its newline that is whole (an end marker whose row count is the
/// file's, a rating whose comment has begun) is kept; `rate` used to cut such a line off. An
/// end marker that counts other rows than the file holds (rows removed by hand) is an error
/// that says what to do.
#[test]
fn a_whole_last_line_without_its_newline_is_kept_and_a_wrong_row_count_is_named() {
    let (text, _) = recording(20);
    let bare = text.trim_end_matches('\n');
    let r = parse(bare, "bare.csv").expect("reads");
    assert!(!r.truncated && r.incomplete().is_none() && r.rows.len() == 20);
    let rated = format!("{text}# rating = scale=iai value=5 comment=first pilot");
    let r = parse(&rated, "rated.csv").expect("reads");
    assert!(!r.truncated);
    assert_eq!(r.ratings(), vec!["scale=iai value=5 comment=first pilot"]);
    // `rate` appends after it and keeps it.
    let dir = crate::common::Scratch::new("rate-newline");
    let path = dir.join("run.csv");
    std::fs::write(&path, &rated).expect("write");
    rotorsim::record::append_rating(&path, rotorsim::record::RatingScale::Iai, 3, "second")
        .expect("rated");
    let r = rotorsim::record::Recording::read(&path).expect("reads");
    assert_eq!(
        r.ratings(),
        vec![
            "scale=iai value=5 comment=first pilot",
            "scale=iai value=3 comment=second"
        ]
    );
    // The last data row removed (no time gap is left): the marker's count names the damage.
    let lines: Vec<&str> = text.lines().collect();
    let end = lines
        .iter()
        .position(|l| l.starts_with("# end"))
        .expect("end marker");
    let mut cut: Vec<&str> = lines.clone();
    cut.remove(end - 1);
    let e = parse(&(cut.join("\n") + "\n"), "gap.csv")
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("rows=20") && e.contains("19 data rows") && e.contains("delete the end marker"),
        "{e}"
    );
}

/// A row whose time jumps (here to 1e12 s) made `replay` render the gap frame by frame, for
/// ever; the reader names the jump.
#[test]
fn a_time_jump_between_rows_is_named() {
    let (text, _) = recording(20);
    let bad = with_cells(&text, 10, &[("time_s", "1e12")]);
    let e = parse(&bad, "jump.csv").expect_err("refused").to_string();
    assert!(
        e.contains("time jumps") && e.contains("1000000000000"),
        "{e}"
    );
}

/// A damaged orientation (all four quaternion components 0) was read and replayed as level
/// flight, and a condition value that is not a number (`# weight_kg = heavy`, `nan`) fell back
/// to the file's silently.
#[test]
fn a_damaged_quaternion_or_condition_value_is_named() {
    let (text, _) = recording(10);
    let lines: Vec<&str> = text.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("time_s"))
        .expect("header");
    let zero = ["qw", "qx", "qy", "qz"].map(|q| (q, "0.0"));
    let e = parse(&with_cells(&text, 3, &zero), "q.csv")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("quaternion") && e.contains("norm 0"), "{e}");
    for (key, value) in [
        ("weight_kg", "heavy"),
        ("field_elevation_m", "nan"),
        ("model", "bogus"),
    ] {
        let mut with: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        with.insert(header, format!("# {key} = {value}"));
        let e = parse(&(with.join("\n") + "\n"), "c.csv")
            .expect_err("refused")
            .to_string();
        assert!(e.contains(key) && e.contains(value), "{e}");
    }
}

/// `text` with the named columns of its data row `row` (1 = the first after the header) set
/// to the given cells.
fn with_cells(text: &str, row: usize, cells: &[(&str, &str)]) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("time_s"))
        .expect("header");
    let cols: Vec<String> = lines[header].split(',').map(String::from).collect();
    let mut row_cells: Vec<String> = lines[header + row].split(',').map(String::from).collect();
    for (name, value) in cells {
        let i = cols.iter().position(|c| c == name).expect("column");
        row_cells[i] = (*value).to_string();
    }
    lines[header + row] = row_cells.join(",");
    lines.join("\n") + "\n"
}

/// What a power cut leaves on ext4 and XFS: the file cut mid-line and its last block padded
/// with NULs. It reads up to the NULs as a cut file (every complete row, "incomplete"), and a
/// rating appended to it drops the NULs so the file stays text. A byte-order mark (a
/// spreadsheet's "UTF-8 with BOM") reads as the same recording. Both were refused whole.
#[test]
fn a_nul_padded_tail_reads_as_a_cut_file_and_a_byte_order_mark_is_dropped() {
    use rotorsim::record::{RatingScale, Recording, append_rating};
    let d = crate::common::Scratch::new("nul-tail");
    let run = d.join("run.csv");
    let (text, _) = recording(20);
    let last_row = text.rfind("\n# end").expect("end marker");
    let cut = last_row - 10;
    let mut bytes = text.as_bytes()[..cut].to_vec();
    bytes.extend(std::iter::repeat_n(0u8, 4096));
    std::fs::write(&run, &bytes).expect("write");
    let r = Recording::read(&run).expect("reads up to the NULs");
    assert_eq!(r.rows.len(), 19);
    assert!(r.truncated && r.incomplete().is_some());
    append_rating(&run, RatingScale::Iai, 3, "after the cut").expect("rating");
    let after = std::fs::read(&run).expect("read");
    assert!(!after.contains(&0), "the NULs are dropped");
    let r = Recording::read(&run).expect("still readable");
    assert_eq!(r.rows.len(), 19);
    assert_eq!(r.ratings(), vec!["scale=iai value=3 comment=after the cut"]);
    // NULs with text after them are binary data, as before.
    let mut bytes = text.clone().into_bytes();
    bytes[cut] = 0;
    std::fs::write(&run, &bytes).expect("write");
    let e = Recording::read(&run).unwrap_err().to_string();
    assert!(
        e.contains("not a text file") && e.contains(&format!("byte {cut}")),
        "{e}"
    );
    // A byte-order mark: the same rows, and a rating lands after the text.
    let with_bom = [&[0xEF, 0xBB, 0xBF][..], text.as_bytes()].concat();
    std::fs::write(&run, &with_bom).expect("write");
    let r = Recording::read(&run).expect("a BOM is not text");
    assert_eq!(r.rows.len(), 20);
    assert!(r.incomplete().is_none());
    append_rating(&run, RatingScale::Iai, 6, "bom").expect("rating");
    let r = Recording::read(&run).expect("still readable");
    assert_eq!((r.rows.len(), r.ratings().len()), (20, 1));
    // A byte-order mark, a cut last row and a NUL tail: the rating drops the cut row and the
    // NULs at their place in the file (three bytes on from the text's), keeping the mark.
    let mut bytes = with_bom[..3 + cut].to_vec();
    bytes.extend(std::iter::repeat_n(0u8, 1000));
    std::fs::write(&run, &bytes).expect("write");
    append_rating(&run, RatingScale::Iai, 7, "bom cut").expect("rating");
    let after = std::fs::read(&run).expect("read");
    let whole = text[..cut].rfind('\n').expect("nl") + 1;
    assert_eq!(
        &after[..3 + whole],
        &with_bom[..3 + whole],
        "the rows before the cut are kept"
    );
    let r = Recording::read(&run).expect("still readable");
    assert_eq!((r.rows.len(), r.ratings().len()), (19, 1));
}

/// A header value outside the range rotorsim records, and a control value outside the
/// travel: refused naming the file, line and key or column (they were refused as if they
/// were command-line options, or flew clamped and diverged with the model blamed).
#[test]
fn a_damaged_header_condition_or_control_value_is_named_where_it_is() {
    let (text, _) = recording(20);
    let meta_end = text.find("\ntime_s").expect("header");
    for line in [
        "# weight_kg = 1e9",
        "# density_altitude_ft = 1e6",
        "# field_elevation_m = 1e12",
    ] {
        let bad = format!("{}\n{line}{}", &text[..meta_end], &text[meta_end..]);
        let key = line[2..].split(' ').next().expect("key");
        let at = format!("h.csv:{}:", text[..meta_end].lines().count() + 1);
        let e = parse(&bad, "h.csv").unwrap_err().to_string();
        assert!(
            e.contains(&at) && e.contains(key) && e.contains("damaged"),
            "{line}: {e} (expected {at})"
        );
    }
    let data_start = text.find("\ntime_s").expect("header") + 1;
    let row5 = text[data_start..]
        .match_indices('\n')
        .nth(5)
        .map(|(i, _)| data_start + i + 1)
        .expect("row");
    let row_end = row5 + text[row5..].find('\n').expect("nl");
    for (col, value) in [(1, "150"), (4, "-20"), (2, "1e300")] {
        let mut cells: Vec<&str> = text[row5..row_end].split(',').collect();
        cells[col] = value;
        let bad = format!("{}{}{}", &text[..row5], cells.join(","), &text[row_end..]);
        let at = format!("c.csv:{}:", text[..row5].lines().count() + 1);
        let e = parse(&bad, "c.csv").unwrap_err().to_string();
        assert!(
            e.contains(&at) && e.contains(COLUMNS[col]) && e.contains("0..100"),
            "{}: {e} (expected {at})",
            COLUMNS[col]
        );
    }
}

#[test]
fn a_file_cut_inside_a_multibyte_character_reads_up_to_it() {
    use rotorsim::record::{RatingScale, Recording, append_rating};
    let d = crate::common::Scratch::new("cut-multibyte");
    let run = d.join("run.csv");
    let (text, _) = recording(20);
    // A run stopped with a reason that holds multi-byte characters (an em dash, a degree
    // sign), the writer killed inside the em dash: the file ends in the middle of it.
    let reason = "pitch 61 ° — limit 60 °";
    let text = text.replace(
        "# end = complete rows=20",
        &format!("# end = stopped rows=20: {reason}"),
    );
    let dash = text.find('—').expect("dash");
    for cut in [dash + 1, dash + 2] {
        std::fs::write(&run, &text.as_bytes()[..cut]).expect("write");
        let r = Recording::read(&run).unwrap_or_else(|e| panic!("cut at {cut}: {e}"));
        assert_eq!(r.rows.len(), 20, "cut at {cut}");
        let why = r.incomplete().expect("a stopped run");
        assert!(why.contains("pitch 61 °"), "{why}");
        // A rating appended to it leaves the file text: the cut character's bytes go.
        append_rating(&run, RatingScale::Iai, 4, "ü").expect("rating");
        let r = Recording::read(&run).expect("still readable");
        assert_eq!(r.rows.len(), 20);
        assert_eq!(r.ratings(), vec!["scale=iai value=4 comment=ü"]);
        assert!(std::str::from_utf8(&std::fs::read(&run).expect("read")).is_ok());
    }
    // A rating's comment cut inside its last character keeps the rating.
    let whole = text.replace(&format!("stopped rows=20: {reason}"), "complete rows=20");
    let rated = format!("{whole}# rating = scale=iai value=2 comment=Maß");
    let cut = rated.len() - 1;
    std::fs::write(&run, &rated.as_bytes()[..cut]).expect("write");
    let r = Recording::read(&run).expect("reads");
    assert_eq!(r.rows.len(), 20);
    assert_eq!(r.ratings(), vec!["scale=iai value=2 comment=Ma"]);
    // The first byte of a character after the last newline (a line begun and cut at once):
    // the rating goes where the line would have begun, and the file stays text.
    let mut bytes = whole.clone().into_bytes();
    bytes.push(0xc3);
    std::fs::write(&run, &bytes).expect("write");
    assert_eq!(Recording::read(&run).expect("reads").rows.len(), 20);
    append_rating(&run, RatingScale::Iai, 5, "ok").expect("rating");
    let r = Recording::read(&run).expect("still readable");
    assert_eq!(r.ratings(), vec!["scale=iai value=5 comment=ok"]);
    assert!(std::str::from_utf8(&std::fs::read(&run).expect("read")).is_ok());
    // Invalid UTF-8 before the end is still not a recording.
    let mut bytes = whole.into_bytes();
    let at = bytes.len() / 2;
    bytes[at] = 0xff;
    std::fs::write(&run, &bytes).expect("write");
    let e = Recording::read(&run).unwrap_err().to_string();
    assert!(
        e.contains("not a text file") && e.contains(&format!("byte {at}")),
        "{e}"
    );
}

/// A run records its parameter file's text (what `replay` rebuilds the model from when the
/// file is gone: `tests/render/replay.rs`); an edited or malformed text is refused, naming it.
#[test]
fn a_recording_carries_its_parameter_text_and_refuses_an_edited_one() {
    let d = crate::common::Scratch::new("record-parameter-text");
    let custom = d.join("custom.toml");
    let text = rotorsim::model::UH60A_TOML.replacen("mass_kg = 7438.9", "mass_kg = 7500.0", 1);
    std::fs::write(&custom, &text).expect("write");
    let run = d.join("run.csv");
    let (ok, _, err) = crate::common::rotorsim(&[
        "simulate",
        "--config",
        custom.to_str().expect("utf8"),
        "--duration",
        "0.1",
        "--out",
        run.to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    let recorded = std::fs::read_to_string(&run).expect("read");
    let r = parse(&recorded, "run.csv").expect("parse");
    assert_eq!(r.meta.model_config_toml, text);
    assert_eq!(r.meta.model_config_hash, config_hash(&text));
    let line = recorded
        .lines()
        .find(|l| l.starts_with("# model_config_toml = \""))
        .expect("the text's line");
    // Written again from what was read: the same header, line for line.
    let rewritten = Recorder::new(Vec::new(), &r.meta, &heli())
        .expect("header")
        .finish()
        .expect("finish");
    let rewritten = String::from_utf8(rewritten).expect("utf8");
    let header = |t: &str| {
        t.lines()
            .take_while(|l| l.starts_with('#'))
            .filter(|l| !l.starts_with("# end ="))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    assert_eq!(header(&rewritten), header(&recorded));
    // `cue` re-evaluates the model at the recorded states: without --config it uses the
    // recorded text, so its cues after the file is gone are those of the model that flew
    // (the same bytes), and with another model it says so.
    let cue = |dir: &str, extra: &[&str]| {
        let out = d.join(dir);
        let mut args = vec![
            "cue",
            run.to_str().expect("utf8"),
            "--out",
            out.to_str().expect("utf8"),
        ];
        args.extend_from_slice(extra);
        let (ok, _, err) = crate::common::rotorsim(&args);
        assert!(ok, "{err}");
        (std::fs::read(out.join("cues.csv")).expect("cues.csv"), err)
    };
    let (flown, _) = cue("cue-flown", &["--config", custom.to_str().expect("utf8")]);
    std::fs::remove_file(&custom).expect("delete config");
    let (recorded_text, err) = cue("cue-recorded", &[]);
    assert_eq!(flown, recorded_text);
    assert!(!err.contains("note: "), "{err}");
    let bundled = d.join("bundled.toml");
    std::fs::write(&bundled, rotorsim::model::UH60A_TOML).expect("write");
    let (other, err) = cue("cue-other", &["--config", bundled.to_str().expect("utf8")]);
    assert_ne!(flown, other);
    assert!(err.contains("was recorded with model config"), "{err}");
    // One digit changed inside the text: it no longer matches its hash.
    let edited = recorded.replacen("mass_kg = 7500.0", "mass_kg = 7600.0", 1);
    assert_ne!(edited, recorded);
    let e = parse(&edited, "edited.csv")
        .expect_err("edited")
        .to_string();
    assert!(
        e.contains("edited.csv") && e.contains("model_config_hash"),
        "{e}"
    );
    // Not a quoted text: refused, naming the key.
    let broken = recorded.replacen(line, "# model_config_toml = [mass]", 1);
    let e = parse(&broken, "broken.csv")
        .expect_err("broken")
        .to_string();
    assert!(
        e.contains("broken.csv") && e.contains("model_config_toml"),
        "{e}"
    );
}

/// Any parameter text survives the one-line header: backslashes, CR LF, tabs, quotes, a line
/// that starts with `#`, non-ASCII; and the hash written is the text's, whatever the caller's.
#[test]
fn any_parameter_text_round_trips_and_carries_its_own_hash() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 0.0);
    let text = "a = \"x\\y\" # q\"\r\n\tb = 'c'\n# a comment line\n\\n not a newline \\\\ ü\n\"";
    let meta = Meta {
        model_config_hash: "fnv1a64:0000000000000000".into(),
        model_config_toml: text.into(),
        dt_s: DT,
        course: "none".into(),
        ..Default::default()
    };
    let mut rec = Recorder::new(Vec::new(), &meta, &h).expect("header");
    let out = h.step(&t.state, &t.inputs, &env, DT).expect("step");
    rec.write(&t.state, &t.inputs, &out.at_start, &env, "", &Events::NONE)
        .expect("row");
    let written = String::from_utf8(rec.finish().expect("finish")).expect("utf8");
    let r = parse(&written, "odd.csv").expect("parse");
    assert_eq!(r.meta.model_config_toml, text);
    assert_eq!(r.meta.model_config_hash, config_hash(text));
    assert_eq!(r.rows.len(), 1);
}
