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

/// Ratio of specific heats of air γ.
const GAMMA_AIR: f64 = 1.4;

/// Speed of sound (m/s) in air at `temperature` (K): √(γ R T).
pub fn speed_of_sound(temperature: f64) -> f64 {
    (GAMMA_AIR * R_AIR * temperature).sqrt()
}

/// Equivalent airspeed (m/s) of `true_airspeed` (m/s) in air of `density` (kg/m³): what a
/// pitot-static system without position error reads, √(ρ/ρ0) V.
pub fn equivalent_airspeed(true_airspeed: f64, density: f64) -> f64 {
    true_airspeed * (density / RHO0).sqrt()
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

/// Density altitude (m): the ISA altitude whose density is that of air at pressure altitude
/// `pressure_altitude` (m, ISA pressure) and temperature `temperature` (K). Bisection over the
/// troposphere (−500…11,000 m; clamped there).
pub fn density_altitude(pressure_altitude: f64, temperature: f64) -> f64 {
    let rho = isa(pressure_altitude).pressure / (R_AIR * temperature);
    let (mut lo, mut hi) = (-500.0f64, 11_000.0f64);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        // ISA density falls with altitude.
        if isa(mid).density > rho {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_altitude_of_standard_air_is_the_altitude() {
        for h in [0.0, 1000.0, 1600.2] {
            let t = isa(h).temperature;
            assert!((density_altitude(h, t) - h).abs() < 1e-6, "{h}");
        }
        // Hot day: 5,000 ft pressure altitude at 25 °C: p = 84,307 Pa, ρ = 0.98505 kg/m³,
        // σ = 0.8041, so by the closed-form troposphere 44,331 m (1 − σ^0.235) = 7,260 ft
        // (the pilot's rule of thumb, 120 ft per °C above standard, says about 7,400).
        let hp = 5000.0 * 0.3048;
        let da = density_altitude(hp, 298.15) / 0.3048;
        assert!((da - 7_260.0).abs() < 15.0, "{da}");
    }

    #[test]
    fn isa_reference_points() {
        // ISO 2533 table (geometric altitude): ρ(0) = 1.2250, ρ(1000 m) = 1.1117,
        // ρ(5000 m) = 0.7364 kg/m³, given to 4 decimals.
        assert!((isa(0.0).density - 1.2250).abs() < 1e-4);
        assert!((isa(1000.0).density - 1.1117).abs() < 1e-4);
        assert!((isa(5000.0).density - 0.7364).abs() < 1e-4);
    }
}
