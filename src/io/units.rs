//! Unit conversions used at the I/O boundaries. Inside, everything is SI and radians.

/// Metres per second per knot.
pub const MPS_PER_KT: f64 = 1852.0 / 3600.0;
/// Metres per foot.
pub const M_PER_FT: f64 = 0.3048;
/// Watts per kilowatt.
pub const W_PER_KW: f64 = 1000.0;
/// Metres per second per (foot per minute).
pub const MPS_PER_FPM: f64 = M_PER_FT / 60.0;
