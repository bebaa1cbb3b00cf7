//! The executive: evaluates every component in a fixed order, sums the loads, forms ẋ = F(x, u)
//! and advances the state with fixed-step RK4 (thesis eq. 2-1…2-6, 2-110).
//!
//! Order of evaluation: atmosphere → controls (blade-angle commands) → main rotor → tail rotor →
//! fuselage → empennage → sum → rigid-body equations. No component reads another's fields; the
//! executive passes what each needs (downwash, wake skew) explicitly.

use nalgebra::{Matrix3, Vector3};

use super::atmosphere::{self, G0, RHO0};
use super::controls::{BladePitch, FlightControls, InputError, PilotInputs};
use super::empennage::{Empennage, EmpennageInputs, EmpennageOutput};
use super::fuselage::{Fuselage, FuselageOutput};
use super::gear::{ContactEvents, GearOutput, LandingGear};
use super::loads::Loads;
use super::main_rotor::{MainRotor, MainRotorInputs, MainRotorOutput};
use super::params::{FlapModel, HelicopterParams, InflowModel, RotorSpeedModel, ServoModel};
use super::sas::{SAS_STATE_LEN, SasSensors};
use super::state::{
    ROTOR_STATE_LEN, ROTOR_STATE_OFFSET, RotorStates, STATE_LEN, SasStates, State, StateVector,
};
use super::tail_rotor::{TailRotor, TailRotorInputs, TailRotorOutput};
use super::terrain::{FlatGround, Ground};

/// What the world supplies to the dynamics besides the pilot.
#[derive(Clone, Copy)]
pub struct Environment<'a> {
    /// Terrain and obstacles (ground effect, wheel contact, rotor strikes).
    pub ground: &'a dyn Ground,
    /// Wind velocity, world NED (m/s): air moving towards +x is a wind *from* the south.
    pub wind_ned: Vector3<f64>,
    /// Elevation of the airfield origin above mean sea level for the ISA (m).
    pub field_elevation: f64,
    /// Main-wheel brakes applied (the pilot's toe brakes / parking brake).
    pub wheel_brake: bool,
    /// Engines failed (fuel cut: power runs down, the engine declutches); only the governed
    /// rotor-speed model has engines.
    pub engines_failed: [bool; 2],
}

impl std::fmt::Debug for Environment<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Environment")
            .field("wind_ned", &self.wind_ned)
            .finish_non_exhaustive()
    }
}

impl Default for Environment<'static> {
    fn default() -> Self {
        Self {
            ground: &FlatGround,
            wind_ned: Vector3::zeros(),
            field_elevation: 0.0,
            wheel_brake: true,
            engines_failed: [false; 2],
        }
    }
}

/// Loads of every component about the CG (body axes), for displays and recording.
#[derive(Debug, Clone, Copy, Default)]
pub struct ComponentLoads {
    /// Main rotor.
    pub main_rotor: Loads,
    /// Tail rotor.
    pub tail_rotor: Loads,
    /// Fuselage.
    pub fuselage: Loads,
    /// Horizontal stabilator.
    pub tailplane: Loads,
    /// Vertical fin.
    pub fin: Loads,
    /// Landing gear (wheels on the ground; zero in the air).
    pub gear: Loads,
    /// Sum of the aerodynamic and gear loads (no gravity).
    pub total: Loads,
}

/// Air data at the CG.
#[derive(Debug, Clone, Copy, Default)]
pub struct AirData {
    /// Air density (kg/m³).
    pub density: f64,
    /// True airspeed (m/s).
    pub airspeed: f64,
    /// Air-relative velocity, body axes (m/s).
    pub velocity_air_body: Vector3<f64>,
    /// Height of the main-rotor hub above the ground below it (m).
    pub hub_height_above_ground: f64,
}

/// Rotor speed and engines.
#[derive(Debug, Clone, Copy, Default)]
pub struct DriveOutput {
    /// Main-rotor speed Ω (rad/s).
    pub omega: f64,
    /// Rotor speed NR in % of the reference.
    pub rotor_speed_pct: f64,
    /// dΩ/dt (rad/s²).
    pub omega_dot: f64,
    /// Power each engine delivers (W); with constant rotor speed, the power required shared
    /// between the engines.
    pub engine_power: [f64; 2],
    /// Engine torque in % of `drive_train.torque_100pct_n_m`.
    pub engine_torque_pct: [f64; 2],
    /// Power the rotors, gearbox and accessories take (W).
    pub power_required: f64,
    /// Whether the governor asks more than an engine can give.
    pub power_limited: bool,
}

/// Everything computed in one evaluation of F(x, u).
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
    /// What the UH-60A SAS senses here (zero without it engaged): its states' rates are
    /// [`Helicopter::sas_rate`].
    pub sas_sensors: SasSensors,
    /// ẋ.
    pub derivative: StateVector,
    /// Per-component loads.
    pub loads: ComponentLoads,
    /// Main-rotor details (flapping, inflow, thrust, torque).
    pub main_rotor: MainRotorOutput,
    /// Tail-rotor details.
    pub tail_rotor: TailRotorOutput,
    /// Fuselage details.
    pub fuselage: FuselageOutput,
    /// Empennage details.
    pub empennage: EmpennageOutput,
    /// Landing-gear details (per-wheel penetration and forces).
    pub gear: GearOutput,
    /// Commanded blade angles (the actuators' targets).
    pub commanded_pitch: BladePitch,
    /// Air data.
    pub air: AirData,
    /// Aerodynamic specific force at the CG, body axes (m/s²): what an accelerometer reads.
    pub specific_force_body: Vector3<f64>,
    /// Rotor speed and engines.
    pub drive: DriveOutput,
}

/// A step that could not be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A pilot input was NaN or infinite.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The integrator produced a non-finite state (the model diverged).
    #[error(
        "the state is or became non-finite at t = {time:.4} s (model diverged); the last finite state is kept"
    )]
    NonFinite {
        /// Simulation time of the last finite state (s).
        time: f64,
    },
    /// The step size is not a positive finite number.
    #[error("time step must be a positive finite number of seconds, got {0}")]
    BadStep(f64),
    /// The step is longer than RK4 integrates this model stably.
    #[error(
        "time step {dt} s is longer than the {max} s RK4 integrates this model stably ({why}): use a shorter step"
    )]
    StepTooLong {
        /// The step asked for (s).
        dt: f64,
        /// The longest (s).
        max: f64,
        /// What sets it.
        why: &'static str,
    },
    /// The state left the model's validity envelope (`[envelope]` in the parameter file).
    #[error("{0}")]
    Envelope(EnvelopeExit),
}

/// Where and how a state left the validity envelope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeExit {
    /// Simulation time of the state (s).
    pub time: f64,
    /// The quantity, with its unit.
    pub quantity: &'static str,
    /// Its value there (in the quantity's unit).
    pub value: f64,
    /// The limit it passed (same unit).
    pub limit: f64,
}

impl std::fmt::Display for EnvelopeExit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the model left its validity envelope at t = {:.4} s: {} = {:.4} beyond the limit {:.4} \
             ([envelope] in the parameter file); the run stops there, the data up to it is kept",
            self.time, self.quantity, self.value, self.limit
        )
    }
}

/// Result of one integration step.
#[derive(Debug, Clone, Copy)]
pub struct StepOutput {
    /// State at t + dt.
    pub state: State,
    /// Evaluation at the start of the step (time t, the state that was passed in).
    pub at_start: Evaluation,
    /// Touchdowns, hard landings and rotor strikes in this step.
    pub events: ContactEvents,
}

/// The nonlinear UH-60A model: component models plus the rigid body.
#[derive(Debug, Clone)]
pub struct Helicopter {
    params: HelicopterParams,
    main_rotor: MainRotor,
    tail_rotor: TailRotor,
    fuselage: Fuselage,
    empennage: Empennage,
    controls: FlightControls,
    gear: LandingGear,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    /// Up the main-rotor shaft, tilted forward by i_s: (sin i_s, 0, −cos i_s) in body axes.
    shaft_axis_body: Vector3<f64>,
    aerodynamics: bool,
}

impl Helicopter {
    /// Builds the model from validated parameters.
    pub fn new(params: HelicopterParams) -> Self {
        let m = &params.mass;
        let inertia = Matrix3::new(m.ixx, 0.0, -m.ixz, 0.0, m.iyy, 0.0, -m.ixz, 0.0, m.izz);
        // Exact inverse of the x–z coupled tensor (thesis eq. 2-4…2-6 solved for ṗ, ṙ).
        let g = m.ixx * m.izz - m.ixz * m.ixz;
        let inertia_inv = Matrix3::new(
            m.izz / g,
            0.0,
            m.ixz / g,
            0.0,
            1.0 / m.iyy,
            0.0,
            m.ixz / g,
            0.0,
            m.ixx / g,
        );
        let mr = &params.main_rotor;
        Self {
            main_rotor: MainRotor::new(mr.clone()),
            tail_rotor: TailRotor::new(params.tail_rotor.clone()),
            fuselage: Fuselage::new(params.fuselage.clone()),
            empennage: Empennage::new(
                params.tailplane.clone(),
                params.fin.clone(),
                mr.hub_body,
                mr.radius,
            ),
            controls: FlightControls::new(params.controls.clone()),
            gear: LandingGear::new(params.gear.clone()),
            inertia,
            inertia_inv,
            shaft_axis_body: Vector3::new(mr.shaft_tilt.sin(), 0.0, -mr.shaft_tilt.cos()),
            aerodynamics: true,
            params,
        }
    }

    /// The bundled UH-60A.
    pub fn uh60a() -> Self {
        Self::new(HelicopterParams::uh60a())
    }

    /// The same model with every aerodynamic load switched off (a rigid body under gravity):
    /// for checks of the equations of motion against closed-form answers.
    pub fn without_aerodynamics(mut self) -> Self {
        self.aerodynamics = false;
        self
    }

    /// Parameters.
    pub fn params(&self) -> &HelicopterParams {
        &self.params
    }

    /// The flight-control system (gearings, percent ↔ inches).
    pub fn controls(&self) -> &FlightControls {
        &self.controls
    }

    /// The first way `state` (with `eval`, the model evaluated there or at the start of the
    /// step into it) is outside the validity envelope (`[envelope]`), if any: body rates,
    /// rotor speed (governed model), inflow, CT/σ, main-rotor power, airspeed.
    pub fn envelope_exit(&self, state: &State, eval: &Evaluation) -> Option<EnvelopeExit> {
        let e = &self.params.envelope;
        let mr = &self.params.main_rotor;
        let omega_ratio = state.rotor.omega / mr.omega;
        let checks = [
            (
                "body angular rate (deg/s)",
                state.angular_velocity_body.norm(),
                e.max_angular_rate,
                180.0 / std::f64::consts::PI,
            ),
            (
                "rotor speed (%)",
                omega_ratio,
                e.rotor_speed_ratio[1],
                100.0,
            ),
            (
                "rotor speed (%)",
                -omega_ratio,
                -e.rotor_speed_ratio[0],
                -100.0,
            ),
            (
                "main-rotor inflow (m/s)",
                (eval.main_rotor.lambda0 * mr.omega * mr.radius).abs(),
                e.max_inflow,
                1.0,
            ),
            (
                "main-rotor CT/sigma",
                (eval.main_rotor.ct / mr.solidity).abs(),
                e.max_ct_over_sigma,
                1.0,
            ),
            (
                "main-rotor power (kW)",
                eval.main_rotor.power.abs(),
                e.max_main_rotor_power,
                1e-3,
            ),
            (
                "airspeed (kt)",
                eval.air.airspeed,
                e.max_airspeed,
                1.0 / crate::io::units::MPS_PER_KT,
            ),
        ];
        checks
            .into_iter()
            .find(|(_, x, limit, _)| x.is_nan() || x > limit)
            .map(|(quantity, x, limit, unit)| EnvelopeExit {
                time: state.time,
                quantity,
                value: x * unit,
                limit: limit * unit,
            })
    }

    /// Height of the wheels above flat ground at `state` (m): the CG's altitude less the
    /// gear's CG-above-wheels offset.
    pub fn wheel_height(&self, state: &State) -> f64 {
        state.altitude() - self.params.gear.cg_above_wheels
    }

    /// The landing gear.
    pub fn gear(&self) -> &LandingGear {
        &self.gear
    }

    /// Main-rotor hub (world NED), shaft axis (unit, world, pointing up the shaft) and radius:
    /// the disc checked for rotor strikes.
    pub fn rotor_disc(&self, state: &State) -> (Vector3<f64>, Vector3<f64>, f64) {
        let mr = &self.params.main_rotor;
        let hub = state.position_ned + state.world_from_body * mr.hub_body;
        (hub, state.world_from_body * self.shaft_axis_body, mr.radius)
    }

    /// The aircraft at rest on its wheels on flat ground of `elevation` (m, + up) at
    /// (north, east), level, heading `heading` (rad), with the actuators settled at `inputs`
    /// (the rotor turning at its governed speed). The struts carry their static load there.
    pub fn on_ground(
        &self,
        north_east: [f64; 2],
        elevation: f64,
        heading: f64,
        inputs: &PilotInputs,
    ) -> State {
        let mut s = State {
            time: 0.0,
            position_ned: Vector3::new(
                north_east[0],
                north_east[1],
                -elevation - self.params.gear.cg_above_wheels,
            ),
            velocity_body: Vector3::zeros(),
            world_from_body: super::state::attitude_from_euler(0.0, 0.0, heading),
            angular_velocity_body: Vector3::zeros(),
            blade_pitch: Default::default(),
            pitch_bias_pct: 0.0,
            lambda0_main: 0.05,
            lambda0_tail: 0.05,
            gear: Default::default(),
            rotor: RotorStates::at_speed(self.params.main_rotor.omega),
            sas: Default::default(),
        };
        s.pitch_bias_pct = self.controls.pitch_bias_command(0.0, 0.0, 0.0);
        let u = inputs.clamped().unwrap_or_default();
        s.blade_pitch = self
            .controls
            .command(&u, (0.0, 0.0), (0.0, 0.0), s.pitch_bias_pct, None);
        self.settle_rotor(&s, &u, &Environment::default())
    }

    /// `state` with the rotor, servo and drive-train states at their steady state for the
    /// rest of it: Ω at its reference, servo rates zero, the Pitt–Peters inflow solved
    /// (Newton on its three rates), the flap states at the closed-form flapping with zero
    /// rates, each running engine delivering its share of the power required and the governor
    /// integral holding it. The `thesis` preset only sets Ω (which it does not use).
    pub fn settle_rotor(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
    ) -> State {
        let p = &self.params;
        let dy = &p.dynamics;
        let mut s = *state;
        s.rotor.omega = p.main_rotor.omega;
        s.rotor.servo_rate = [0.0; 3];
        if dy.is_thesis() {
            return s;
        }
        if dy.inflow == InflowModel::PittPeters {
            s.rotor.inflow = self.solve_pitt_peters(&s, inputs, env);
        }
        let e = self.evaluate_with(&s, inputs, env, true);
        if dy.flap == FlapModel::Multiblade {
            s.rotor.flap = e.main_rotor.flap_quasi_steady;
            s.rotor.flap_rate = [0.0; 3];
        }
        let d = &p.drive_train;
        let running: Vec<usize> = (0..d.engines).filter(|&i| !env.engines_failed[i]).collect();
        s.rotor.engine_power = [0.0; 2];
        if !running.is_empty() {
            let share = e.drive.power_required / running.len() as f64;
            for &i in &running {
                s.rotor.engine_power[i] = share;
            }
            s.rotor.governor_integral = if d.governor_ki > 0.0 {
                share / d.governor_ki
            } else {
                0.0
            };
        }
        s
    }

    /// The Pitt–Peters inflow states at which their rates vanish (quasi-steady flapping), by
    /// Newton's method from the state's inflow (or the Newton-inflow warm start).
    fn solve_pitt_peters(
        &self,
        s: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
    ) -> [f64; 3] {
        let omega_r = s.rotor.omega * self.params.main_rotor.radius;
        let mut v = s.rotor.inflow;
        if v[0] <= 0.0 || !v.iter().all(|x| x.is_finite()) {
            v = [s.lambda0_main.max(0.02) * omega_r, 0.0, 0.0];
        }
        let rates = |v: [f64; 3]| {
            let mut t = *s;
            t.rotor.inflow = v;
            self.evaluate_with(&t, inputs, env, true)
                .main_rotor
                .inflow_rate
        };
        let norm = |r: &[f64; 3]| r.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut r = rates(v);
        for _ in 0..40 {
            let h = 1e-6 * omega_r;
            let mut jac = nalgebra::Matrix3::<f64>::zeros();
            for j in 0..3 {
                let (mut vp, mut vm) = (v, v);
                vp[j] += h;
                vm[j] -= h;
                let (rp, rm) = (rates(vp), rates(vm));
                for i in 0..3 {
                    jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
                }
            }
            let Some(dv) = jac.lu().solve(&Vector3::new(-r[0], -r[1], -r[2])) else {
                break;
            };
            // Backtrack until the rates shrink (keeping the rates of the step taken).
            let mut t = 1.0;
            let (mut next, mut r_next) = (v, r);
            for _ in 0..10 {
                next = [v[0] + t * dv[0], v[1] + t * dv[1], v[2] + t * dv[2]];
                r_next = rates(next);
                if norm(&r_next) < norm(&r) {
                    break;
                }
                t *= 0.5;
            }
            let step = (t * dv.norm()) / omega_r;
            (v, r) = (next, r_next);
            if step < 1e-13 || norm(&r) < 1e-12 {
                break;
            }
        }
        v
    }

    /// The empennage model (stabilator schedule, wake window).
    pub fn empennage(&self) -> &Empennage {
        &self.empennage
    }

    /// Inertia tensor about the CG, body axes (kg m²).
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// Evaluates F(x, u) at `state` with clamped, finite `inputs`.
    pub fn evaluate(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
    ) -> Evaluation {
        self.evaluate_with(state, inputs, env, false)
    }

    /// [`Helicopter::evaluate`], with the flapping taken quasi-steady (the closed form, the
    /// flap states' steady state) when `quasi_steady_flap`: what trim solves with.
    pub(crate) fn evaluate_with(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        quasi_steady_flap: bool,
    ) -> Evaluation {
        let air = atmosphere::isa(air_altitude(state, env));
        self.evaluate_in(state, inputs, env, quasi_steady_flap, air)
    }

    /// [`Helicopter::evaluate_with`] in `air`, which must be the ISA's at [`air_altitude`]:
    /// `step` passes it in so that stages at the same altitude (to the bit, as in level
    /// flight and hover) share one ISA evaluation, a `powf`.
    fn evaluate_in(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        quasi_steady_flap: bool,
        air: atmosphere::Air,
    ) -> Evaluation {
        self.evaluate_body(state, inputs, env, quasi_steady_flap, air, Full)
    }

    /// [`Helicopter::evaluate_in`] written into `into`: the evaluation is built where it is
    /// kept, not returned and then copied (1.5 kB) into a [`StepOutput`].
    fn evaluate_into(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        air: atmosphere::Air,
        into: &mut Evaluation,
    ) {
        self.evaluate_body(state, inputs, env, false, air, WriteInto(into))
    }

    /// An RK4 stage: [`Helicopter::evaluate_in`]'s derivative and inflow, the same numbers,
    /// without building the rest of the [`Evaluation`] (about 1.5 kB that the stages throw
    /// away).
    fn stage_in(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        air: atmosphere::Air,
    ) -> Stage {
        self.evaluate_body(state, inputs, env, false, air, StageOnly)
    }

    /// The evaluation, finished by `out`: one body for [`Helicopter::evaluate_in`] and
    /// [`Helicopter::stage_in`], inlined into each so that a stage skips what it does not use.
    #[inline(always)]
    fn evaluate_body<O: Finish>(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        quasi_steady_flap: bool,
        air: atmosphere::Air,
        out: O,
    ) -> O::Output {
        let rho = air.density;
        let p = &self.params;
        let dy = &p.dynamics;
        let governed = dy.rotor_speed == RotorSpeedModel::Governed;
        let omega_ref = p.main_rotor.omega;
        let omega = if governed {
            state.rotor.omega
        } else {
            omega_ref
        };
        let body_from_world = state.world_from_body.inverse();
        // Pitch (and roll, only when the SCAS needs it) straight from the quaternion: the full
        // Euler decomposition costs two atan2 per evaluation.
        let q = state.world_from_body.quaternion();
        let pitch = (2.0 * (q.w * q.j - q.k * q.i)).clamp(-1.0, 1.0).asin();
        let sas = p.engaged_sas();
        let roll = if p.controls.scas_enabled || sas.is_some() {
            // φ = atan2(2(wx + yz), 1 − 2(x² + y²)): the roll of the ZYX decomposition alone.
            (2.0 * (q.w * q.i + q.j * q.k)).atan2(1.0 - 2.0 * (q.i * q.i + q.j * q.j))
        } else {
            0.0
        };
        let v = state.velocity_body;
        let w = state.angular_velocity_body;
        let v_air = v - body_from_world * env.wind_ned;
        let airspeed = v_air.norm();
        // What the airspeed system reads (pitot-static, no position error): the equivalent
        // airspeed. The stabilator schedule and the PBA both take it (GenHel's VXBIKT,
        // CR-166309 Figs. 5.1.4 and 5.1.7, is an indicated airspeed); at sea-level density it
        // is the true airspeed.
        let equivalent_airspeed = atmosphere::equivalent_airspeed(airspeed, rho);

        let pba_cmd = self
            .controls
            .pitch_bias_command(pitch, w.y, equivalent_airspeed);
        let pba_rate = self.controls.pitch_bias_rate(state.pitch_bias_pct, pba_cmd);
        let sas_offsets = sas.map(|s| s.offsets(&state.sas));
        let commanded_pitch = self.controls.command(
            inputs,
            (roll, pitch),
            (w.x, w.y),
            state.pitch_bias_pct,
            sas_offsets.as_ref(),
        );
        let bp = state.blade_pitch;

        let hub_world = state.position_ned + state.world_from_body * p.main_rotor.hub_body;
        // Ground effect sees whatever is under the hub: terrain, a roof, the top of the mask.
        let hub_height = env.ground.height_above_surface(&hub_world);
        let mr = self.main_rotor.evaluate(&MainRotorInputs {
            velocity_body: v_air,
            angular_velocity_body: w,
            theta0: bp.theta0,
            theta1s: bp.theta1s,
            theta1c: bp.theta1c,
            density: rho,
            temperature: air.temperature,
            hub_height_above_ground: hub_height,
            lambda0_guess: state.lambda0_main,
            omega,
            flap: (dy.flap == FlapModel::Multiblade && !quasi_steady_flap)
                .then_some((state.rotor.flap, state.rotor.flap_rate)),
            inflow: (dy.inflow == InflowModel::PittPeters).then_some(state.rotor.inflow),
        });
        let downwash = mr.lambda0 * omega * p.main_rotor.radius;
        let tr = self.tail_rotor.evaluate(&TailRotorInputs {
            velocity_body: v_air,
            angular_velocity_body: w,
            theta0: bp.theta0t,
            density: rho,
            main_rotor_downwash: downwash,
            airspeed,
            lambda0_guess: state.lambda0_tail,
            damping: p.main_rotor.inflow_damping,
            omega: p.tail_rotor.omega * (omega / omega_ref),
        });
        let fus = self.fuselage.evaluate(v_air, rho, downwash);
        let emp = self.empennage.evaluate(&EmpennageInputs {
            velocity_body: v_air,
            angular_velocity_body: w,
            density: rho,
            main_rotor_downwash: downwash,
            wake_skew: mr.wake_skew(),
            equivalent_airspeed,
            collective_pct: inputs.collective_pct,
        });
        let gear = self.gear.evaluate(
            &state.position_ned,
            &state.world_from_body,
            &v,
            &w,
            &state.gear,
            env.ground,
            env.wheel_brake,
        );
        let aero = if self.aerodynamics {
            mr.loads + tr.loads + fus.loads + emp.tailplane + emp.fin
        } else {
            Loads::default()
        };
        let total = aero + gear.loads;

        // Rigid body (eq. 2-1…2-6) with gravity resolved through the quaternion.
        let g_body = body_from_world * Vector3::new(0.0, 0.0, G0);
        let m = p.mass.mass;
        let v_dot = total.force / m + g_body - w.cross(&v);
        let w_dot = self.inertia_inv * (total.moment - w.cross(&(self.inertia * w)));
        let pos_dot = state.world_from_body * v;
        // q̇ = ½ q ⊗ (0, ω).
        let q_dot = [
            0.5 * (-q.i * w.x - q.j * w.y - q.k * w.z),
            0.5 * (q.w * w.x + q.j * w.z - q.k * w.y),
            0.5 * (q.w * w.y + q.k * w.x - q.i * w.z),
            0.5 * (q.w * w.z + q.i * w.y - q.j * w.x),
        ];
        let mut act = self
            .controls
            .actuator_rates(&bp, &commanded_pitch)
            .to_array();
        let mut rotor_dot = [0.0; ROTOR_STATE_LEN];
        if dy.servo == ServoModel::Genhel {
            // GenHel primary servo 1/(a2 s² + a1 s + 1) on θ0, θ1s, θ1c; θ0T stays first order.
            let d = &p.drive_train;
            let (cmd, pos) = (commanded_pitch.to_array(), bp.to_array());
            for i in 0..3 {
                let rate = state.rotor.servo_rate[i];
                act[i] = rate;
                rotor_dot[9 + i] = (cmd[i] - pos[i] - d.servo_a1 * rate) / d.servo_a2;
            }
        }
        if !quasi_steady_flap && dy.flap == FlapModel::Multiblade {
            rotor_dot[0..3].copy_from_slice(&state.rotor.flap_rate);
            rotor_dot[3..6].copy_from_slice(&mr.flap_acceleration);
        }
        if dy.inflow == InflowModel::PittPeters {
            rotor_dot[6..9].copy_from_slice(&mr.inflow_rate);
        }
        let drive = self.drive(state, env, mr.power + tr.power, rho, omega, &mut rotor_dot);
        let mut derivative: StateVector = [0.0; STATE_LEN];
        derivative[..ROTOR_STATE_OFFSET].copy_from_slice(&[
            pos_dot.x, pos_dot.y, pos_dot.z, v_dot.x, v_dot.y, v_dot.z, q_dot[0], q_dot[1],
            q_dot[2], q_dot[3], w_dot.x, w_dot.y, w_dot.z, act[0], act[1], act[2], act[3],
            pba_rate,
        ]);
        derivative[ROTOR_STATE_OFFSET..].copy_from_slice(&rotor_dot);
        // What the SAS senses (its states' rates come from these: `Helicopter::sas_rate`); the
        // lateral accelerometer reads the specific force where it sits.
        let sas_sensors = sas.map_or_else(SasSensors::default, |sas| {
            let r = sas.accelerometer_body;
            let f = total.force / m + w_dot.cross(&r) + w.cross(&w.cross(&r));
            SasSensors::new(w, roll, f.y, equivalent_airspeed)
        });
        out.finish(derivative, (mr.lambda0, tr.lambda0), sas_sensors, || {
            Evaluation {
                derivative,
                sas_sensors,
                loads: ComponentLoads {
                    main_rotor: mr.loads,
                    tail_rotor: tr.loads,
                    fuselage: fus.loads,
                    tailplane: emp.tailplane,
                    fin: emp.fin,
                    gear: gear.loads,
                    total,
                },
                gear,
                main_rotor: mr,
                tail_rotor: tr,
                fuselage: fus,
                empennage: emp,
                commanded_pitch,
                air: AirData {
                    density: rho,
                    airspeed,
                    velocity_air_body: v_air,
                    hub_height_above_ground: hub_height,
                },
                specific_force_body: total.force / m,
                drive,
            }
        })
    }

    /// Rotor speed, engines and governor at rotor speed `omega` (the state's, or the reference
    /// when it is constant), with the main and tail rotors taking `rotor_power` (W): fills Ω̇, the engine-power and governor-integral
    /// rates in `rotor_dot` (governed rotor speed only) and reports torque and power.
    ///
    /// I_R Ω̇ = Σ P_e/Ω − Q_MR − (P_TR + P_acc)/Ω − D Ω, with I_R the rotor and drive inertia
    /// plus each engaged engine's; per engine the TM-85890 governor P_cmd = K_P e + K_I ∫e −
    /// K_D Ω̇ (e = Ωref − Ω) through a first-order engine lag, limited to 0…P_max ρ/ρ0; the
    /// integral stops while an engine is at a limit (anti-windup). A failed engine's power runs
    /// down and it declutches (its inertia leaves the drive train; a sprag clutch never lets
    /// the rotor drive an engine).
    fn drive(
        &self,
        state: &State,
        env: &Environment<'_>,
        rotor_power: f64,
        rho: f64,
        omega: f64,
        rotor_dot: &mut [f64; ROTOR_STATE_LEN],
    ) -> DriveOutput {
        let p = &self.params;
        let d = &p.drive_train;
        let omega_ref = p.main_rotor.omega;
        let governed = p.dynamics.rotor_speed == RotorSpeedModel::Governed;
        let accessory = d.accessory_power * (1.0 + 0.1 * (omega / omega_ref - 1.0));
        let power_required = rotor_power + d.gearbox_damping * omega * omega + accessory;
        let n = d.engines;
        let pct_per_w = 100.0 / (omega * d.torque_100pct);
        let torque_pct = |pw: f64| pw * pct_per_w;
        if !governed {
            let share = power_required / n as f64;
            let mut engine_power = [0.0; 2];
            engine_power[..n].fill(share);
            return DriveOutput {
                omega,
                rotor_speed_pct: 100.0,
                omega_dot: 0.0,
                engine_power,
                engine_torque_pct: engine_power.map(torque_pct),
                power_required,
                power_limited: false,
            };
        }
        let rs = &state.rotor;
        let running = |i: usize| i < n && !env.engines_failed[i];
        let engaged = (0..n).filter(|&i| running(i)).count();
        let inertia = d.rotor_inertia + d.engine_inertia * engaged as f64;
        let delivered: f64 = (0..n).map(|i| rs.engine_power[i].max(0.0)).sum();
        let mut omega_dot = (delivered - power_required) / omega / inertia;
        if omega <= d.minimum_rotor_speed_ratio * omega_ref && omega_dot < 0.0 {
            omega_dot = 0.0;
        }
        let error = omega_ref - omega;
        let p_max = d.engine_power_max * rho / RHO0;
        let command = d.governor_kp * error + d.governor_ki * rs.governor_integral
            - d.governor_kd * omega_dot;
        let mut limited = false;
        for i in 0..n {
            let target = if running(i) {
                if command > p_max || command < 0.0 {
                    limited = true;
                }
                // Not `clamp`, which panics on a NaN limit: a diverging stage (air of NaN
                // density) must come out as a non-finite state, which `step` reports.
                command.max(0.0).min(p_max)
            } else {
                0.0
            };
            let tau = if running(i) {
                d.engine_lag
            } else {
                d.failed_engine_decay
            };
            rotor_dot[13 + i] = (target - rs.engine_power[i]) / tau;
        }
        let winding_up = (command > p_max && error > 0.0) || (command < 0.0 && error < 0.0);
        rotor_dot[12] = omega_dot;
        rotor_dot[15] = if limited && winding_up { 0.0 } else { error };
        DriveOutput {
            omega,
            rotor_speed_pct: 100.0 * omega / omega_ref,
            omega_dot,
            engine_power: rs.engine_power,
            engine_torque_pct: rs.engine_power.map(|pw| torque_pct(pw.max(0.0))),
            power_required,
            power_limited: limited,
        }
    }

    /// The longest step RK4 integrates this model stably, where something in it sets one: with
    /// the UH-60A SAS engaged, 1/64 s (its fastest state, the 5.8 ms roll-attitude lag, is at
    /// |λ| dt = 2.7 of RK4's 2.785 there), with what sets it.
    pub fn max_step(&self) -> Option<(f64, &'static str)> {
        self.params
            .engaged_sas()
            .map(|_| (1.0 / 64.0, "the UH-60A SAS's 5.8 ms roll-attitude lag"))
    }

    /// The SAS states' rates at `state`, whose evaluation is `eval`; `None` without the SAS
    /// engaged.
    pub fn sas_rate(&self, state: &State, eval: &Evaluation) -> Option<SasStates> {
        let p = self.params.engaged_sas()?;
        Some(p.derivative(&state.sas, &eval.sas_sensors))
    }

    /// Advances `state` by `dt` seconds with classical RK4. Inputs are clamped to 0…100 %;
    /// non-finite inputs, a bad `dt` or a diverged state are errors, never NaN states.
    ///
    /// ```
    /// use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};
    /// let heli = Helicopter::uh60a();
    /// let t = trim(&heli, &TrimRequest::level(0.0), &Environment::default()).unwrap();
    /// let out = heli.step(&t.state, &t.inputs, &Environment::default(), rotorsim::session::DEFAULT_DT).unwrap();
    /// assert!((out.state.velocity_body - t.state.velocity_body).norm() < 1e-3);
    /// ```
    pub fn step(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        dt: f64,
    ) -> Result<StepOutput, StepError> {
        let (u, x0) = Self::step_inputs(state, inputs, dt)?;
        let altitude = air_altitude(state, env);
        let air = atmosphere::isa(altitude);
        let mut out = StepOutput {
            state: *state,
            at_start: self.evaluate_in(state, &u, env, false, air),
            events: ContactEvents::default(),
        };
        self.integrate(state, &u, x0, env, dt, (altitude, air), &mut out)?;
        Ok(out)
    }

    /// [`Helicopter::step`] into `out`, which a host keeps from step to step: the same
    /// numbers, to the bit, without moving the 2.4 kB [`StepOutput`] out of a `Result` (and
    /// on through the caller's bindings) every step. After an error `out` means nothing: it is
    /// unchanged where the step, the inputs or the start state were refused, and partly
    /// overwritten where the step diverged on the way.
    ///
    /// ```
    /// use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};
    /// let heli = Helicopter::uh60a();
    /// let env = Environment::default();
    /// let t = trim(&heli, &TrimRequest::level(0.0), &env).unwrap();
    /// let dt = rotorsim::session::DEFAULT_DT;
    /// let mut out = heli.step(&t.state, &t.inputs, &env, dt).unwrap();
    /// let second = heli.step(&out.state, &t.inputs, &env, dt).unwrap();
    /// let first = out.state;
    /// heli.step_into(&first, &t.inputs, &env, dt, &mut out).unwrap();
    /// assert_eq!(out.state, second.state);
    /// ```
    pub fn step_into(
        &self,
        state: &State,
        inputs: &PilotInputs,
        env: &Environment<'_>,
        dt: f64,
        out: &mut StepOutput,
    ) -> Result<(), StepError> {
        let (u, x0) = Self::step_inputs(state, inputs, dt)?;
        let altitude = air_altitude(state, env);
        let air = atmosphere::isa(altitude);
        out.state = *state;
        self.evaluate_into(state, &u, env, air, &mut out.at_start);
        out.events = ContactEvents::default();
        self.integrate(state, &u, x0, env, dt, (altitude, air), out)
    }

    /// What a step checks before it evaluates: the step, the clamped inputs, and the state's
    /// vector, finite.
    #[inline(always)]
    fn step_inputs(
        state: &State,
        inputs: &PilotInputs,
        dt: f64,
    ) -> Result<(PilotInputs, StateVector), StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::BadStep(dt));
        }
        let u = inputs.clamped()?;
        let x0 = state.to_vector();
        if !(all_finite(&x0) && state.extras_finite()) {
            return Err(StepError::NonFinite { time: state.time });
        }
        Ok((u, x0))
    }

    /// RK4 from `state` (vector `x0`), whose evaluation in `air` (the ISA at `altitude`,
    /// [`air_altitude`]'s of `state`) is `out.at_start`, into `out` (whose state starts as a
    /// copy of `state`).
    #[expect(
        clippy::too_many_arguments,
        reason = "the step's pieces, passed apart so that `step` and `step_into` share them"
    )]
    #[inline(always)]
    fn integrate(
        &self,
        state: &State,
        u: &PilotInputs,
        x0: StateVector,
        env: &Environment<'_>,
        dt: f64,
        (altitude, air): (f64, atmosphere::Air),
        out: &mut StepOutput,
    ) -> Result<(), StepError> {
        // The thesis preset integrates no rotor states (their derivatives are zero): skip them.
        let n = if self.params.dynamics.is_thesis() {
            ROTOR_STATE_OFFSET
        } else {
            STATE_LEN
        };
        // The SAS's states, beside the vector, only when it is engaged.
        let sas = self.params.engaged_sas();
        // The start's evaluation went straight into the output, and the stages' derivatives
        // are read where they are: an evaluation is about 1.5 kB, and the copies this saves
        // were 3 % of the step's instructions.
        // A stage at the start's altitude (to the bit) reuses its air: the ISA is a pure
        // function of the altitude, so these are the same numbers. The stages' states are
        // written into the output's state `s` (a copy of the start's), which the end of the
        // step overwrites: no copy of a state per stage. With the SAS engaged, a stage's SAS
        // states are the start's plus h times the rates `ks`, written there too; without it
        // the start's stand.
        let eval_stage =
            |s: &mut State, k: &StateVector, ks: Option<&SasStates>, h: f64| -> Stage {
                let mut x = x0;
                // Slices of the live length: no bounds check per element (the same
                // operations, element by element: the same bits).
                for (x, k) in x[..n].iter_mut().zip(&k[..n]) {
                    *x += h * k;
                }
                s.set_vector(&x);
                s.time = state.time + h;
                if let Some(ks) = ks {
                    for ((z, z0), k) in s.sas.0.iter_mut().zip(&state.sas.0).zip(&ks.0) {
                        *z = z0 + h * k;
                    }
                }
                let a = air_altitude(s, env);
                let air = if a == altitude {
                    air
                } else {
                    atmosphere::isa(a)
                };
                self.stage_in(s, u, env, air)
            };
        let k1 = &out.at_start.derivative;
        let s = &mut out.state;
        let (e2, e3, e4) = match sas {
            None => {
                let e2 = eval_stage(s, k1, None, 0.5 * dt);
                let e3 = eval_stage(s, &e2.derivative, None, 0.5 * dt);
                let e4 = eval_stage(s, &e3.derivative, None, dt);
                (e2, e3, e4)
            }
            Some(p) => {
                // The SAS states by RK4 beside the vector, from each stage's sensors; each
                // stage's rates are taken at the SAS states the stage wrote into `s`.
                // `sum` accumulates k1 + 2 k2 + 2 k3 + k4 in that order (the same roundings
                // as the sum written out), so one buffer `ks` serves every stage.
                let mut ks = SasStates::default();
                p.derivative_into(&state.sas, &out.at_start.sas_sensors, &mut ks);
                let mut sum = ks;
                let e2 = eval_stage(s, k1, Some(&ks), 0.5 * dt);
                p.derivative_into(&s.sas, &e2.sas_sensors, &mut ks);
                sum.0.iter_mut().zip(&ks.0).for_each(|(a, k)| *a += 2.0 * k);
                let e3 = eval_stage(s, &e2.derivative, Some(&ks), 0.5 * dt);
                p.derivative_into(&s.sas, &e3.sas_sensors, &mut ks);
                sum.0.iter_mut().zip(&ks.0).for_each(|(a, k)| *a += 2.0 * k);
                let e4 = eval_stage(s, &e3.derivative, Some(&ks), dt);
                p.derivative_into(&s.sas, &e4.sas_sensors, &mut ks);
                for i in 0..SAS_STATE_LEN {
                    s.sas.0[i] = state.sas.0[i] + dt / 6.0 * (sum.0[i] + ks.0[i]);
                }
                s.sas.end_of_step();
                (e2, e3, e4)
            }
        };
        let (k2, k3, k4) = (&e2.derivative, &e3.derivative, &e4.derivative);
        let mut x = x0;
        let (k1, k2, k3, k4) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n]);
        for (i, x) in x[..n].iter_mut().enumerate() {
            *x += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let next = &mut out.state;
        // Renormalises the quaternion. The SAS states are the step's end already (without
        // the SAS, the start's: no stage wrote them).
        next.set_vector(&x);
        next.time = state.time + dt;
        next.lambda0_main = e4.lambda0_main;
        next.lambda0_tail = e4.lambda0_tail;
        // `x` differs from the new state's vector only in the renormalised quaternion.
        let q = next.world_from_body.quaternion();
        if !(all_finite(&x)
            && all_finite(&[q.w, q.i, q.j, q.k])
            && next.extras_finite()
            && all_finite(&next.sas.0))
        {
            return Err(StepError::NonFinite { time: state.time });
        }
        let (gear, events) = self.gear.update_memory(
            &next.position_ned,
            &next.world_from_body,
            &next.velocity_body,
            &next.angular_velocity_body,
            &state.gear,
            env.ground,
            env.wheel_brake,
            self.rotor_disc(next),
        );
        next.gear = gear;
        out.events = events;
        Ok(())
    }
}

/// What an RK4 stage keeps of an evaluation: the derivative, and the inflows that seed the
/// next step's iterations.
struct Stage {
    derivative: StateVector,
    lambda0_main: f64,
    lambda0_tail: f64,
    sas_sensors: SasSensors,
}

/// How [`Helicopter::evaluate_body`] finishes: the whole [`Evaluation`], or a [`Stage`].
trait Finish {
    type Output;
    /// The output from the derivative, the main and tail rotors' λ0 and, built only if
    /// needed, the whole evaluation.
    fn finish(
        self,
        derivative: StateVector,
        lambda0: (f64, f64),
        sas_sensors: SasSensors,
        whole: impl FnOnce() -> Evaluation,
    ) -> Self::Output;
}

/// Finish with the whole [`Evaluation`].
struct Full;

impl Finish for Full {
    type Output = Evaluation;
    #[inline(always)]
    fn finish(
        self,
        _: StateVector,
        _: (f64, f64),
        _: SasSensors,
        whole: impl FnOnce() -> Evaluation,
    ) -> Evaluation {
        whole()
    }
}

/// Finish by writing the whole [`Evaluation`] where it is kept.
struct WriteInto<'a>(&'a mut Evaluation);

impl Finish for WriteInto<'_> {
    type Output = ();
    #[inline(always)]
    fn finish(
        self,
        _: StateVector,
        _: (f64, f64),
        _: SasSensors,
        whole: impl FnOnce() -> Evaluation,
    ) {
        *self.0 = whole();
    }
}

/// Finish with a [`Stage`].
struct StageOnly;

impl Finish for StageOnly {
    type Output = Stage;
    #[inline(always)]
    fn finish(
        self,
        derivative: StateVector,
        lambda0: (f64, f64),
        sas_sensors: SasSensors,
        _: impl FnOnce() -> Evaluation,
    ) -> Stage {
        Stage {
            derivative,
            lambda0_main: lambda0.0,
            lambda0_tail: lambda0.1,
            sas_sensors,
        }
    }
}

/// The altitude (m, + up) the ISA is evaluated at: the field's elevation plus the state's.
fn air_altitude(state: &State, env: &Environment<'_>) -> f64 {
    env.field_elevation + state.altitude()
}

/// Whether every value is finite, without a branch per value (`State::is_finite` on a vector).
fn all_finite(x: &[f64]) -> bool {
    x.iter().fold(true, |ok, v| ok & v.is_finite())
}
