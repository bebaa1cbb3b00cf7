//! Seeded Dryden turbulence, MIL-F-8785C / MIL-HDBK-1797 low-altitude form (pure,
//! reproducible bit for bit from the seed).
//!
//! Scale lengths and intensities from the height h above ground (ft, clamped to 10–1000) and
//! the wind at 20 ft W20 (light 15, moderate 30, severe 45 kt):
//! L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2; σ_w = 0.1 W20,
//! σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4.
//! Spectra: H_u = σ_u √(2L_u/πV) / (1 + (L_u/V)s), H_v = σ_v √(L_v/πV) (1 + √3 (L_v/V)s) /
//! (1 + (L_v/V)s)² (and H_w likewise), discretised exactly for any step (the filters are
//! sampled as Ornstein–Uhlenbeck processes, so the variance and correlation are right at
//! 256 Hz and at 10 Hz). The speed through the air V is floored at W20 so that a hover still
//! sees turbulence (an assumption: the Dryden forms are for forward flight). Only the linear
//! gust velocities are modelled (no angular gusts); the gust is the same over the aircraft,
//! added to the wind of the step, so the rotor and the airframe see one air mass.

use crate::io::units::{M_PER_FT, MPS_PER_KT};

/// Turbulence severity (W20).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Intensity {
    /// W20 = 15 kt.
    Light,
    /// W20 = 30 kt.
    Moderate,
    /// W20 = 45 kt.
    Severe,
}

impl Intensity {
    /// Wind speed at 20 ft (m/s).
    pub fn w20_m_s(self) -> f64 {
        MPS_PER_KT
            * match self {
                Intensity::Light => 15.0,
                Intensity::Moderate => 30.0,
                Intensity::Severe => 45.0,
            }
    }

    /// The name used in recordings and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Intensity::Light => "light",
            Intensity::Moderate => "moderate",
            Intensity::Severe => "severe",
        }
    }
}

/// xoshiro256** seeded through splitmix64, with Marsaglia-polar normals: no dependency, the
/// same stream on every platform.
#[derive(Debug, Clone, PartialEq)]
pub struct Rng {
    s: [u64; 4],
    spare: Option<f64>,
}

impl Rng {
    /// The generator of `seed`.
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let r = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        r
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        loop {
            let (a, b) = (2.0 * self.uniform() - 1.0, 2.0 * self.uniform() - 1.0);
            let s = a * a + b * b;
            if s > 0.0 && s < 1.0 {
                let k = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(b * k);
                return a * k;
            }
        }
    }
}

/// Scale lengths (m) and intensities (m/s) of the three components at a height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenScales {
    /// L_u, L_v, L_w (m).
    pub length_m: [f64; 3],
    /// σ_u, σ_v, σ_w (m/s).
    pub sigma_m_s: [f64; 3],
}

impl DrydenScales {
    /// The low-altitude scales at `height_m` above ground for `intensity`.
    pub fn at(height_m: f64, intensity: Intensity) -> Self {
        let h = (height_m / M_PER_FT).clamp(10.0, 1000.0);
        let k = 0.177 + 0.000823 * h;
        let lu = h / k.powf(1.2) * M_PER_FT;
        let sw = 0.1 * intensity.w20_m_s();
        let su = sw / k.powf(0.4);
        Self {
            length_m: [lu, lu, h * M_PER_FT],
            sigma_m_s: [su, su, sw],
        }
    }
}

/// The Dryden gust generator.
#[derive(Debug, Clone, PartialEq)]
pub struct Dryden {
    intensity: Intensity,
    seed: u64,
    rng: Rng,
    /// u: one unit OU state; v, w: (y1, y2) pairs.
    x_u: f64,
    y_v: [f64; 2],
    y_w: [f64; 2],
    started: bool,
}

impl Dryden {
    /// Turbulence of `intensity` from `seed`.
    pub fn new(intensity: Intensity, seed: u64) -> Self {
        Self {
            intensity,
            seed,
            rng: Rng::new(seed),
            x_u: 0.0,
            y_v: [0.0; 2],
            y_w: [0.0; 2],
            started: false,
        }
    }

    /// The severity.
    pub fn intensity(&self) -> Intensity {
        self.intensity
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Back to the first sample of the seed.
    pub fn reset(&mut self) {
        *self = Self::new(self.intensity, self.seed);
    }

    /// Advances `dt` seconds at `height_m` above ground flying at `speed_m_s` through the air;
    /// returns the gust (u along the flight path, v to its right, w down; m/s).
    pub fn step(&mut self, dt: f64, height_m: f64, speed_m_s: f64) -> [f64; 3] {
        let sc = DrydenScales::at(height_m, self.intensity);
        let v = speed_m_s.max(self.intensity.w20_m_s());
        let n: [f64; 5] = std::array::from_fn(|_| self.rng.normal());
        if !self.started {
            // Stationary start.
            self.started = true;
            self.x_u = n[0];
            self.y_v = [n[1], 0.5 * n[1] + 0.5 * n[2]];
            self.y_w = [n[3], 0.5 * n[3] + 0.5 * n[4]];
        } else {
            let e = (-dt * v / sc.length_m[0]).exp();
            self.x_u = e * self.x_u + (1.0 - e * e).sqrt() * n[0];
            for (y, l, (n1, n2)) in [
                (&mut self.y_v, sc.length_m[1], (n[1], n[2])),
                (&mut self.y_w, sc.length_m[2], (n[3], n[4])),
            ] {
                let ah = dt * v / l;
                let e = (-ah).exp();
                let ee = e * e;
                let q11 = 1.0 - ee;
                let q12 = 0.5 * (1.0 - ee * (1.0 + 2.0 * ah));
                let q22 = 0.5 * (1.0 - ee * (1.0 + 2.0 * ah + 2.0 * ah * ah));
                let c11 = q11.sqrt();
                let c21 = if c11 > 0.0 { q12 / c11 } else { 0.0 };
                let c22 = (q22 - c21 * c21).max(0.0).sqrt();
                let y1 = e * y[0];
                let y2 = e * (ah * y[0] + y[1]);
                y[0] = y1 + c11 * n1;
                y[1] = y2 + c21 * n1 + c22 * n2;
            }
        }
        let s3 = 3f64.sqrt();
        let mix = |y: [f64; 2]| (s3 * y[0] + (1.0 - s3) * y[1]) / 2f64.sqrt();
        [
            sc.sigma_m_s[0] * self.x_u,
            sc.sigma_m_s[1] * mix(self.y_v),
            sc.sigma_m_s[2] * mix(self.y_w),
        ]
    }
}

/// The command line's turbulence options (`--turbulence light|moderate|severe --seed N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::Args)]
pub struct TurbulenceOptions {
    /// Dryden turbulence (MIL-HDBK-1797 low altitude); default: calm air.
    #[arg(long, value_enum)]
    pub turbulence: Option<Intensity>,
    /// Seed of the turbulence (the same seed gives the same air, bit for bit; recorded).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl TurbulenceOptions {
    /// The generator, if turbulence is asked for.
    pub fn dryden(&self) -> Option<Dryden> {
        self.turbulence.map(|i| Dryden::new(i, self.seed))
    }

    /// Records the seed and severity in a recording's metadata (the gusts themselves are in
    /// its wind columns).
    pub fn record(&self, meta: &mut crate::record::Meta) {
        if let Some(i) = self.turbulence {
            meta.seed = self.seed;
            meta.extra.push(("turbulence".into(), i.as_str().into()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generator_matches_its_reference_values() {
        // The reference C of Vigna's splitmix64.c and xoshiro256starstar.c (prng.di.unimi.it),
        // compiled and run on 2026-12-24: splitmix64 from 0 gives e220a8397b1dcdaf then
        // 6e789e6aa1b965f4, which `Rng::new(0)` must take as its first two state words; the
        // generator seeded so from 42 gives 15780b2e0c2ec716 then 6104d9866d113a7e.
        let r0 = Rng::new(0);
        assert_eq!(r0.s[0], 0xe220_a839_7b1d_cdaf);
        assert_eq!(r0.s[1], 0x6e78_9e6a_a1b9_65f4);
        let mut r = Rng::new(42);
        assert_eq!(r.next_u64(), 0x1578_0b2e_0c2e_c716);
        assert_eq!(r.next_u64(), 0x6104_d986_6d11_3a7e);
    }
}
