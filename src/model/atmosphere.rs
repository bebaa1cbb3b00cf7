//! International Standard Atmosphere (troposphere, ISO 2533).

/// Sea-level density ρ0 (kg/m³).
pub const RHO0: f64 = 1.225;
/// Standard gravity g (m/s²).
pub const G0: f64 = 9.80665;
const T0: f64 = 288.15;
const P0: f64 = 101_325.0;
const LAPSE: f64 = 0.0065;
const R_AIR: f64 = 287.052_87;

/// Air state at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Temperature (K).
    pub temperature: f64,
    /// Static pressure (Pa).
    pub pressure: f64,
}

/// Earth radius for the geopotential altitude (m), ISO 2533.
const EARTH_RADIUS: f64 = 6_356_766.0;

/// ISA at geometric altitude `altitude` (m), clamped to −500…11,000 m (the troposphere).
pub fn isa(altitude: f64) -> Air {
    let z = altitude.clamp(-500.0, 11_000.0);
    let h = EARTH_RADIUS * z / (EARTH_RADIUS + z); // geopotential altitude
    let temperature = T0 - LAPSE * h;
    let pressure = P0 * (temperature / T0).powf(G0 / (LAPSE * R_AIR));
    Air {
        density: pressure / (R_AIR * temperature),
        temperature,
        pressure,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn isa_reference_points() {
        // ISO 2533 table (geometric altitude): ρ(0) = 1.2250, ρ(1000 m) = 1.1117,
        // ρ(5000 m) = 0.7364 kg/m³, given to 4 decimals.
        assert!((isa(0.0).density - 1.2250).abs() < 1e-4);
        assert!((isa(1000.0).density - 1.1117).abs() < 1e-4);
        assert!((isa(5000.0).density - 0.7364).abs() < 1e-4);
    }
}
