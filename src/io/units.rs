//! Unit conversions used at the I/O boundaries. Inside, everything is SI and radians.

/// Metres per second per knot.
pub const MPS_PER_KT: f64 = 1852.0 / 3600.0;
/// Metres per foot.
pub const M_PER_FT: f64 = 0.3048;
/// Watts per kilowatt.
pub const W_PER_KW: f64 = 1000.0;
/// Newtons per pound-force (0.453 592 37 kg × 9.806 65 m/s²).
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// Metres per second per (foot per minute).
pub const MPS_PER_FPM: f64 = M_PER_FT / 60.0;
/// Square metres per square foot.
pub const M2_PER_FT2: f64 = M_PER_FT * M_PER_FT;
/// Cubic metres per cubic foot.
pub const M3_PER_FT3: f64 = M_PER_FT * M_PER_FT * M_PER_FT;

/// The first command-line argument that is a non-finite number (`nan`, `inf`, `-inf`, also
/// as `--flag=nan`), as an error message naming its option; `None` when there is none. No
/// option of rotorsim takes one, and a NaN would otherwise pass range checks silently.
pub fn non_finite_argument(args: &[String]) -> Option<String> {
    let mut prev = "";
    for a in args.iter().skip(1) {
        let (name, value) = match a.split_once('=') {
            Some((n, v)) if a.starts_with("--") => (n, v),
            _ => (prev, a.as_str()),
        };
        // Free text may say anything.
        let text = name == "--comment";
        if !text && value.parse::<f64>().is_ok_and(|x| !x.is_finite()) {
            let name = if name.starts_with("--") {
                name
            } else {
                "an argument"
            };
            return Some(format!(
                "{name} {value}: not a finite number (NaN and infinity are not accepted)"
            ));
        }
        prev = a.as_str();
    }
    None
}

/// Checks a command-line number: `option`'s `value` must be finite and within `lo..=hi`
/// (above `lo`, not at it, when `lo_open`), in `unit`.
pub fn check_range(
    option: &str,
    value: f64,
    (lo, hi): (f64, f64),
    lo_open: bool,
    unit: &str,
) -> Result<(), String> {
    let above = if lo_open { value > lo } else { value >= lo };
    if value.is_finite() && above && value <= hi {
        return Ok(());
    }
    let open = if lo_open { "(" } else { "[" };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(format!(
        "{option} must be within {open}{lo}, {hi}]{unit}, got {}",
        readable(value)
    ))
}

/// `x` for a message: plain, or in exponent form when plain would be a wall of digits.
pub fn readable(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-4..1e9).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
