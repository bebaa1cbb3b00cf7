//! Classical washout (Reid & Nahon, UTIAS Report 296, 1985; Nahon & Reid, J. Guidance 13(2),
//! 1990): the aircraft's cue at the pilot station to a platform command within a small
//! workspace.
//!
//! - Translational channel: the specific force's change from 1 g, scaled and limited, turned to
//!   the inertial frame through the platform attitude with gravity added back (a = L_IS f + g,
//!   so what the tilt already renders is not cued twice), a third-order high-pass
//!   s²/(s² + 2ζωn s + ωn²) · s/(s + ωb) per axis, integrated twice to platform position.
//! - Tilt coordination: the scaled surge and sway specific force, low-passed (second order,
//!   unit gain), rendered as pitch θ = asin(f_x/g) and roll φ = −asin(f_y/g), rate- and
//!   angle-limited, so a sustained acceleration is felt through gravity.
//! - Rotational channel: scaled, limited body rates turned to Euler rates through the platform
//!   attitude, a first-order high-pass s/(s + ωb) per axis, integrated, plus the tilt.
//!
//! The first cue primes every filter at its steady state (a run starting in a trim starts
//! without a transient). Every filter is the bilinear (Tustin) transform of its continuous form at the step size;
//! the integrations are trapezoidal. Pure and deterministic: same inputs, same bits.

use nalgebra::{Rotation3, Vector3};

use super::cues::Cue;
use super::platform::{Pose, WashoutParams};
use crate::model::G0;

/// A continuous (b2 s² + b1 s + b0)/(a2 s² + a1 s + a0) filter, discretised with Tustin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
}

impl Biquad {
    fn new(num: [f64; 3], den: [f64; 3], dt: f64) -> Self {
        let k = 2.0 / dt;
        let k2 = k * k;
        let z = |c: [f64; 3]| {
            [
                c[2] * k2 + c[1] * k + c[0],
                2.0 * c[0] - 2.0 * c[2] * k2,
                c[2] * k2 - c[1] * k + c[0],
            ]
        };
        let (n, d) = (z(num), z(den));
        Biquad {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a: [d[1] / d[0], d[2] / d[0]],
            x: [0.0; 2],
            y: [0.0; 2],
        }
    }

    /// s² / (s² + 2ζωn s + ωn²).
    fn high_pass_2(wn: f64, zeta: f64, dt: f64) -> Self {
        Self::new([0.0, 0.0, 1.0], [wn * wn, 2.0 * zeta * wn, 1.0], dt)
    }

    /// s / (s + ωb).
    fn high_pass_1(wb: f64, dt: f64) -> Self {
        Self::new([0.0, 1.0, 0.0], [wb, 1.0, 0.0], dt)
    }

    /// ωn² / (s² + 2ζωn s + ωn²).
    fn low_pass_2(wn: f64, zeta: f64, dt: f64) -> Self {
        Self::new([wn * wn, 0.0, 0.0], [wn * wn, 2.0 * zeta * wn, 1.0], dt)
    }

    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }
}

/// One step's platform command and what it delivers to the pilot.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlatformCommand {
    /// Pose: surge, sway, heave (m, z down), roll, pitch, yaw (rad).
    pub pose: Pose,
    /// Pose rate (m/s, rad/s Euler rates).
    pub velocity: Pose,
    /// Pose acceleration (m/s², rad/s²; the angular part by difference of the rates).
    pub acceleration: Pose,
    /// The specific force the platform gives the pilot (platform axes, m/s²).
    pub delivered_specific_force: Vector3<f64>,
    /// The body angular rate the platform gives the pilot (rad/s).
    pub delivered_angular_rate: Vector3<f64>,
    /// The tilt-coordination part of roll and pitch (rad).
    pub tilt: [f64; 2],
}

/// The classical washout's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassicalWashout {
    p: WashoutParams,
    dt: f64,
    hp2: [Biquad; 3],
    hp1: [Biquad; 3],
    tilt_lp: [Biquad; 2],
    rot_hp: [Biquad; 3],
    acc: Vector3<f64>,
    vel: Vector3<f64>,
    pos: Vector3<f64>,
    euler_rate_hp: Vector3<f64>,
    euler_hp: Vector3<f64>,
    tilt: [f64; 2],
    tilt_rate: [f64; 2],
    started: bool,
    last: PlatformCommand,
}

impl ClassicalWashout {
    /// A washout at rest (platform neutral) for steps of `dt` seconds.
    pub fn new(p: &WashoutParams, dt: f64) -> Self {
        let hp2 = std::array::from_fn(|i| {
            Biquad::high_pass_2(p.translational_wn_rad_s[i], p.translational_zeta[i], dt)
        });
        let hp1 = std::array::from_fn(|i| Biquad::high_pass_1(p.translational_wb_rad_s[i], dt));
        let tilt_lp = std::array::from_fn(|_| Biquad::low_pass_2(p.tilt_wn_rad_s, p.tilt_zeta, dt));
        let rot_hp = std::array::from_fn(|i| Biquad::high_pass_1(p.rotational_wb_rad_s[i], dt));
        ClassicalWashout {
            p: p.clone(),
            dt,
            hp2,
            hp1,
            tilt_lp,
            rot_hp,
            acc: Vector3::zeros(),
            vel: Vector3::zeros(),
            pos: Vector3::zeros(),
            euler_rate_hp: Vector3::zeros(),
            euler_hp: Vector3::zeros(),
            tilt: [0.0; 2],
            tilt_rate: [0.0; 2],
            started: false,
            last: PlatformCommand {
                delivered_specific_force: Vector3::new(0.0, 0.0, -G0),
                ..Default::default()
            },
        }
    }

    /// The last command.
    pub fn command(&self) -> &PlatformCommand {
        &self.last
    }

    /// Back to neutral, filters at rest.
    pub fn reset(&mut self) {
        *self = Self::new(&self.p.clone(), self.dt);
    }

    /// The scaled, limited change of specific force from 1 g (body axes).
    fn scaled_force(&self, cue: &Cue) -> Vector3<f64> {
        let p = &self.p;
        let df = cue.specific_force - Vector3::new(0.0, 0.0, -G0);
        Vector3::from_fn(|i, _| {
            (p.specific_force_scale[i] * df[i]).clamp(
                -p.specific_force_limit_m_s2[i],
                p.specific_force_limit_m_s2[i],
            )
        })
    }

    /// The platform acceleration the translational channel asks for (inertial, z down): the
    /// scaled specific force turned through the platform attitude `att`, plus gravity (Reid &
    /// Nahon's a = L_IS f + g), so the part the tilt renders through gravity is not cued twice.
    fn inertial(att: &Rotation3<f64>, f: &Vector3<f64>) -> Vector3<f64> {
        att * (f + Vector3::new(0.0, 0.0, -G0)) + Vector3::new(0.0, 0.0, G0)
    }

    /// The scaled, limited body rates of `cue` as Euler rates at roll `phi`, pitch `theta`.
    fn euler_rates(&self, cue: &Cue, phi: f64, theta: f64) -> Vector3<f64> {
        let p = &self.p;
        let w: Vector3<f64> = Vector3::from_fn(|i, _| {
            let lim = p.angular_rate_limit_deg_s[i].to_radians();
            (p.angular_rate_scale[i] * cue.angular_rate[i]).clamp(-lim, lim)
        });
        super::cues::euler_rates(&w, phi, theta)
    }

    /// Puts every filter at its steady state for `cue` (the run's first), so a run that
    /// starts in a trim starts without a transient: the tilt already renders the trim's
    /// steady specific force (the UH-60A hovers 5.7° nose up), the high-passes output zero.
    fn prime(&mut self, cue: &Cue) {
        let f = self.scaled_force(cue);
        let lim = self.p.tilt_angle_limit_deg.to_radians();
        let g_sin = |x: f64| (x / G0).clamp(-lim.sin(), lim.sin()).asin();
        for (lp, x) in self.tilt_lp.iter_mut().zip([f.x, f.y]) {
            (lp.x, lp.y) = ([x; 2], [x; 2]);
        }
        self.tilt = [-g_sin(f.y), g_sin(f.x)];
        let att = Rotation3::from_euler_angles(self.tilt[0], self.tilt[1], 0.0);
        let a_in = Self::inertial(&att, &f);
        for (hp, x) in self.hp2.iter_mut().zip(a_in.iter()) {
            hp.x = [*x; 2];
        }
        let er = self.euler_rates(cue, self.tilt[0], self.tilt[1]);
        for (hp, x) in self.rot_hp.iter_mut().zip(er.iter()) {
            hp.x = [*x; 2];
        }
        let pose = [0.0, 0.0, 0.0, self.tilt[0], self.tilt[1], 0.0];
        let r = Rotation3::from_euler_angles(pose[3], pose[4], pose[5]);
        self.last = PlatformCommand {
            pose,
            delivered_specific_force: r.inverse() * Vector3::new(0.0, 0.0, -G0),
            tilt: self.tilt,
            ..Default::default()
        };
    }

    /// One step: the aircraft's `cue` to the platform command.
    pub fn step(&mut self, cue: &Cue) -> PlatformCommand {
        if !self.started {
            self.prime(cue);
            self.started = true;
        }
        let f = self.scaled_force(cue);
        let p = &self.p;
        let dt = self.dt;
        let prev = self.last;
        // Tilt coordination on the surge and sway channels.
        let g_sin = |x: f64, limit: f64| (x / G0).clamp(-limit.sin(), limit.sin()).asin();
        let lim = p.tilt_angle_limit_deg.to_radians();
        let rate_lim = p.tilt_rate_limit_deg_s.to_radians();
        let acc_lim = p.tilt_acceleration_limit_deg_s2.to_radians();
        let target = [
            -g_sin(self.tilt_lp[1].step(f.y), lim),
            g_sin(self.tilt_lp[0].step(f.x), lim),
        ];
        for ((t, rate), goal) in self.tilt.iter_mut().zip(&mut self.tilt_rate).zip(target) {
            // Toward the goal at most at the rate limit, slowing so as to stop on it, with
            // the rate changing at most at the acceleration limit.
            let e = goal - *t;
            let wanted = e.signum()
                * rate_lim
                    .min((2.0 * acc_lim * e.abs()).sqrt())
                    .min(e.abs() / dt);
            *rate += (wanted - *rate).clamp(-acc_lim * dt, acc_lim * dt);
            *t = (*t + *rate * dt).clamp(-lim, lim);
        }
        // Translational channel: the specific-force change in the platform's inertial frame.
        let att = Rotation3::from_euler_angles(prev.pose[3], prev.pose[4], prev.pose[5]);
        let a_in = Self::inertial(&att, &f);
        let a: Vector3<f64> = Vector3::from_fn(|i, _| self.hp1[i].step(self.hp2[i].step(a_in[i])));
        let vel = self.vel + 0.5 * dt * (a + self.acc);
        let pos = self.pos + 0.5 * dt * (vel + self.vel);
        (self.acc, self.vel, self.pos) = (a, vel, pos);
        // Rotational channel: scaled, limited body rates to Euler rates, high-passed.
        let euler_rate = self.euler_rates(cue, prev.pose[3], prev.pose[4]);
        let er: Vector3<f64> = Vector3::from_fn(|i, _| self.rot_hp[i].step(euler_rate[i]));
        self.euler_hp += 0.5 * dt * (er + self.euler_rate_hp);
        self.euler_rate_hp = er;
        let pose: Pose = [
            pos.x,
            pos.y,
            pos.z,
            self.euler_hp.x + self.tilt[0],
            self.euler_hp.y + self.tilt[1],
            self.euler_hp.z,
        ];
        let velocity: Pose = std::array::from_fn(|i| match i {
            0..=2 => vel[i],
            _ => (pose[i] - prev.pose[i]) / dt,
        });
        let acceleration: Pose = std::array::from_fn(|i| match i {
            0..=2 => a[i],
            _ => (velocity[i] - prev.velocity[i]) / dt,
        });
        // What the pilot gets: the platform's specific force in its own axes, and its body rate.
        let r = Rotation3::from_euler_angles(pose[3], pose[4], pose[5]);
        let delivered_specific_force = r.inverse() * (a - Vector3::new(0.0, 0.0, G0));
        let (dphi, dtheta, dpsi) = (velocity[3], velocity[4], velocity[5]);
        let (sp, cp) = pose[3].sin_cos();
        let (st, ct) = pose[4].sin_cos();
        let delivered_angular_rate = Vector3::new(
            dphi - dpsi * st,
            dtheta * cp + dpsi * ct * sp,
            -dtheta * sp + dpsi * ct * cp,
        );
        self.last = PlatformCommand {
            pose,
            velocity,
            acceleration,
            delivered_specific_force,
            delivered_angular_rate,
            tilt: self.tilt,
        };
        self.last
    }
}
