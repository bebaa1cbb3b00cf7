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
use super::params::HelicopterParams;
use super::state::{STATE_LEN, State, StateVector};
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

/// Everything computed in one evaluation of F(x, u).
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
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
        // Shaft tilted forward by i_s: "up the shaft" is (sin i_s, 0, −cos i_s) in body axes.
        let axis_body = Vector3::new(mr.shaft_tilt.sin(), 0.0, -mr.shaft_tilt.cos());
        (hub, state.world_from_body * axis_body, mr.radius)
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
        };
        s.pitch_bias_pct = self.controls.pitch_bias_command(0.0, 0.0, 0.0);
        s.blade_pitch = self.controls.command(
            &inputs.clamped().unwrap_or_default(),
            (0.0, 0.0),
            (0.0, 0.0),
            s.pitch_bias_pct,
        );
        s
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
        let p = &self.params;
        let body_from_world = state.world_from_body.inverse();
        // Pitch (and roll, only when the SCAS needs it) straight from the quaternion: the full
        // Euler decomposition costs two atan2 per evaluation.
        let q = state.world_from_body.quaternion();
        let pitch = (2.0 * (q.w * q.j - q.k * q.i)).clamp(-1.0, 1.0).asin();
        let roll = if p.controls.scas_enabled {
            state.euler().0
        } else {
            0.0
        };
        let v = state.velocity_body;
        let w = state.angular_velocity_body;
        let v_air = v - body_from_world * env.wind_ned;
        let air_state = atmosphere::isa(env.field_elevation + state.altitude());
        let rho = air_state.density;
        let airspeed = v_air.norm();

        let pba_cmd = self.controls.pitch_bias_command(pitch, w.y, airspeed);
        let pba_rate = self.controls.pitch_bias_rate(state.pitch_bias_pct, pba_cmd);
        let commanded_pitch =
            self.controls
                .command(inputs, (roll, pitch), (w.x, w.y), state.pitch_bias_pct);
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
            hub_height_above_ground: hub_height,
            lambda0_guess: state.lambda0_main,
        });
        let downwash = mr.lambda0 * p.main_rotor.omega * p.main_rotor.radius;
        let tr = self.tail_rotor.evaluate(&TailRotorInputs {
            velocity_body: v_air,
            angular_velocity_body: w,
            theta0: bp.theta0t,
            density: rho,
            main_rotor_downwash: downwash,
            airspeed,
            lambda0_guess: state.lambda0_tail,
            damping: p.main_rotor.inflow_damping,
        });
        let fus = self.fuselage.evaluate(v_air, rho, downwash);
        let emp = self.empennage.evaluate(&EmpennageInputs {
            velocity_body: v_air,
            angular_velocity_body: w,
            density: rho,
            main_rotor_downwash: downwash,
            wake_skew: mr.wake_skew,
            equivalent_airspeed: airspeed * (rho / RHO0).sqrt(),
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
        let act = self
            .controls
            .actuator_rates(&bp, &commanded_pitch)
            .to_array();
        let derivative: StateVector = [
            pos_dot.x, pos_dot.y, pos_dot.z, v_dot.x, v_dot.y, v_dot.z, q_dot[0], q_dot[1],
            q_dot[2], q_dot[3], w_dot.x, w_dot.y, w_dot.z, act[0], act[1], act[2], act[3],
            pba_rate,
        ];
        Evaluation {
            derivative,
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
        }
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
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::BadStep(dt));
        }
        let u = inputs.clamped()?;
        if !state.is_finite() {
            return Err(StepError::NonFinite { time: state.time });
        }
        let x0 = state.to_vector();
        let e1 = self.evaluate(state, &u, env);
        let stage = |k: &StateVector, h: f64| -> State {
            let mut x = x0;
            for i in 0..STATE_LEN {
                x[i] += h * k[i];
            }
            let mut s = state.with_vector(&x);
            s.time = state.time + h;
            s
        };
        let k1 = e1.derivative;
        let k2 = self.evaluate(&stage(&k1, 0.5 * dt), &u, env).derivative;
        let k3 = self.evaluate(&stage(&k2, 0.5 * dt), &u, env).derivative;
        let e4 = self.evaluate(&stage(&k3, dt), &u, env);
        let k4 = e4.derivative;
        let mut x = x0;
        for i in 0..STATE_LEN {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let mut next = state.with_vector(&x); // renormalises the quaternion
        next.time = state.time + dt;
        next.lambda0_main = e4.main_rotor.lambda0;
        next.lambda0_tail = e4.tail_rotor.lambda0;
        if !next.is_finite() {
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
            self.rotor_disc(&next),
        );
        next.gear = gear;
        Ok(StepOutput {
            state: next,
            at_start: e1,
            events,
        })
    }
}
