//! The executive: one [`Session`] that any host drives — the piloted window, the batch
//! commands, replay verification, a motion-base host, a study script.
//!
//! In the spirit of JSBSim's `FGFDMExec::Run` and bevy's fixed `App::update`: the session
//! owns the model, the scenario (course and solid airfield), the state, the pilot inputs,
//! the fixed-step clock, the scripted pilot when one flies, the live MTE detector and the
//! step events. Each fixed step runs, in this order: scripted pilot → test input → model
//! step (RK4) → every attached [`Sink`] (recorder, cues, streams) → events → live MTE
//! detector. Hosts call [`Session::step`] (batch) or [`Session::advance`] with the wall time
//! (real time, with the bounded catch-up of [`clock::FixedStepClock`]).
//!
//! Pure like the model: no files, clocks, GPU or window here; sinks do their own I/O.

pub mod clock;
mod events;
mod sink;
mod start;

pub use clock::FixedStepClock;
pub use events::{Event, EventParseError, Events};
pub use sink::{Sink, SinkError, StepCounter, StepData};
pub use start::{
    DEFAULT_HOVER_WHEEL_HEIGHT_M, LEVEL_START_WHEEL_HEIGHT_M, MAX_START_SPEED_KT, Start,
    StartCondition, StartParseError,
};

use nalgebra::Vector3;

use crate::model::{
    ContactEvents, ContactWorld, Environment, Evaluation, Helicopter, PilotInputs, State,
    StepError, StepOutput, TrimError,
};
use crate::pilot::autopilot::{Autopilot, AutopilotGains, Targets};
use crate::pilot::guidance::RoutePilot;
use crate::pilot::signals::TestInput;
use crate::scoring::{LiveDetector, Sample};
use crate::world::course::Course;

/// The physics step of every front end (s): 256 Hz.
pub const DEFAULT_DT: f64 = 1.0 / 256.0;
/// Most simulated time one [`Session::advance`] call catches up (s).
pub const MAX_CATCH_UP_S: f64 = 0.25;

/// Where a session flies: the course (if any), the solid airfield built from it (ground
/// contact, obstacles, ground effect) and the air.
#[derive(Debug, Clone)]
pub struct Scenario {
    course: Option<Course>,
    world: ContactWorld,
    /// Elevation of the airfield origin above mean sea level for the ISA (m).
    pub field_elevation_m: f64,
}

impl Scenario {
    /// The airfield with `course`'s markers standing in it (none: the bare airfield).
    pub fn new(course: Option<Course>) -> Self {
        let world = crate::world::airfield::contact_world(course.as_ref());
        Self {
            course,
            world,
            field_elevation_m: 0.0,
        }
    }

    /// The course flown, if any.
    pub fn course(&self) -> Option<&Course> {
        self.course.as_ref()
    }

    /// The solid world.
    pub fn world(&self) -> &ContactWorld {
        &self.world
    }

    /// The environment for the model with this wind, brake setting and engine failures.
    pub fn environment(
        &self,
        wind_ned: Vector3<f64>,
        wheel_brake: bool,
        engines_failed: [bool; 2],
    ) -> Environment<'_> {
        Environment {
            ground: &self.world,
            wind_ned,
            field_elevation: self.field_elevation_m,
            wheel_brake,
            engines_failed,
        }
    }
}

/// A scripted pilot flying the session.
#[derive(Debug, Clone)]
pub enum ScriptedPilot {
    /// The PID holds about fixed targets.
    Hold {
        /// The holds.
        autopilot: Autopilot,
        /// What they hold.
        targets: Targets,
    },
    /// The course's route (guidance) flown through the PID holds.
    Route {
        /// Route guidance.
        route: RoutePilot,
        /// The holds.
        autopilot: Autopilot,
    },
}

impl ScriptedPilot {
    /// The UH-60A holds about fixed `targets`, trimmed at `reference`.
    pub fn hold(targets: Targets, reference: PilotInputs) -> Self {
        ScriptedPilot::Hold {
            autopilot: Autopilot::new(AutopilotGains::uh60a(), reference),
            targets,
        }
    }

    /// The course's route after `start_hover_s` of hover, through the UH-60A holds.
    pub fn route(
        course: &Course,
        start_hover_s: f64,
        heli: &Helicopter,
        reference: PilotInputs,
    ) -> Self {
        Self::route_with(
            course,
            start_hover_s,
            heli,
            reference,
            AutopilotGains::uh60a(),
            1.0,
        )
    }

    /// [`ScriptedPilot::route`] with other `gains` and the route's speeds times `speed_scale`
    /// (a study's pilot variations).
    pub fn route_with(
        course: &Course,
        start_hover_s: f64,
        heli: &Helicopter,
        reference: PilotInputs,
        gains: AutopilotGains,
        speed_scale: f64,
    ) -> Self {
        let route = RoutePilot::new(course, start_hover_s, heli.params().gear.cg_above_wheels);
        ScriptedPilot::Route {
            route: if speed_scale == 1.0 {
                route
            } else {
                route.with_speed_scale(speed_scale)
            },
            autopilot: Autopilot::new(gains, reference),
        }
    }
}

/// What stopped a session.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// The start condition could not be trimmed.
    /// (Its message includes the trim's; not a `source`, or `{:#}` would print it twice.)
    #[error("the start condition cannot be trimmed: {0}")]
    Start(TrimError),
    /// The model refused or could not take the step (non-finite input or state).
    #[error(transparent)]
    Model(#[from] StepError),
    /// A sink failed (e.g. the recording could not be written).
    #[error("{name}: {error}")]
    Sink {
        /// The sink's name.
        name: String,
        /// What went wrong (in the message; not a `source`, which `{:#}` would print again).
        error: SinkError,
    },
}

impl From<TrimError> for SessionError {
    fn from(e: TrimError) -> Self {
        SessionError::Start(e)
    }
}

/// What one [`Session::advance`] did.
#[derive(Debug, Clone, Default)]
pub struct StepReport {
    /// Fixed steps taken.
    pub steps: usize,
    /// Events of those steps with the time of the state they led to (s).
    pub events: Vec<(f64, Event)>,
    /// The model stopped in this call (reported once; the session holds its last state
    /// until [`Session::reset`]).
    pub stopped: Option<StepError>,
}

/// Everything a renderer, HUD, recorder or motion base reads at the current state.
#[derive(Debug, Clone, Copy)]
pub struct Outputs<'a> {
    /// The model.
    pub model: &'a Helicopter,
    /// The state.
    pub state: &'a State,
    /// Inputs applied from it (with any test input).
    pub inputs: PilotInputs,
    /// The model evaluated at the state: loads, rotor, air data, gear.
    pub eval: Evaluation,
    /// Wheel height above flat ground (m).
    pub wheel_height_m: f64,
    /// What the last step reported.
    pub events: Events,
    /// MTE phase, or empty.
    pub phase: &'a str,
    /// The course, if any.
    pub course: Option<&'a Course>,
    /// Live MTE start (s), once the start box is left.
    pub mte_start_s: Option<f64>,
    /// Live MTE end (s), once stabilised in the end box.
    pub mte_end_s: Option<f64>,
    /// Main-wheel brakes on.
    pub wheel_brake: bool,
}

/// The executive.
pub struct Session {
    heli: Helicopter,
    scenario: Scenario,
    dt: f64,
    clock: FixedStepClock,
    start: Start,
    state: State,
    inputs: PilotInputs,
    applied: PilotInputs,
    wind_ned: Vector3<f64>,
    /// The turbulence's gust of the last step flown (world NED, m/s; zero in calm air): what
    /// [`Session::outputs`] shows the air doing now.
    last_gust: Vector3<f64>,
    wheel_brake: bool,
    engines_failed: [bool; 2],
    pilot: Option<ScriptedPilot>,
    pilot_at_start: Option<ScriptedPilot>,
    test_input: Option<TestInput>,
    turbulence: Option<crate::world::turbulence::Dryden>,
    live: LiveDetector,
    events: Events,
    sinks: Vec<Box<dyn Sink>>,
    failed: Option<StepError>,
    /// Where each step is written ([`Helicopter::step_into`]): kept, so that no step moves
    /// its 2.4 kB result. Read only right after a step into it succeeded; between steps its
    /// contents mean nothing. Boxed, so that the session stays small where it is moved (the
    /// builder methods take and return it).
    scratch: Box<StepOutput>,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("time", &self.state.time)
            .field(
                "sinks",
                &self
                    .sinks
                    .iter()
                    .map(|s| s.name().to_string())
                    .collect::<Vec<_>>(),
            )
            .finish_non_exhaustive()
    }
}

/// The MTE phase: the route pilot's when one flies, else the live detector's.
fn phase_of<'a>(
    pilot: &'a Option<ScriptedPilot>,
    course: Option<&Course>,
    live: &LiveDetector,
    time: f64,
) -> &'a str {
    if let Some(ScriptedPilot::Route { route, .. }) = pilot {
        return route.phase(time);
    }
    match (course.is_some(), live.start_s, live.end_s) {
        (false, _, _) => "",
        (true, _, Some(_)) => "stabilised",
        (true, Some(_), None) => "manoeuvre",
        (true, None, None) => "start",
    }
}

impl Session {
    /// A session of `heli` in `scenario`, starting at `start`, stepping at [`DEFAULT_DT`].
    pub fn new(
        heli: Helicopter,
        scenario: Scenario,
        start: StartCondition,
    ) -> Result<Self, SessionError> {
        let env = scenario.environment(Vector3::zeros(), true, [false; 2]);
        let s = start.resolve(&heli, scenario.course(), &env)?;
        // A placeholder (never read: every step overwrites it before it is read), filled as
        // `outputs` evaluates, with the inputs clamped; `Evaluation` has no default.
        let scratch = Box::new(StepOutput {
            state: s.state,
            at_start: heli.evaluate(&s.state, &s.inputs.clamped().unwrap_or(s.inputs), &env),
            events: ContactEvents::default(),
        });
        Ok(Self {
            heli,
            scenario,
            dt: DEFAULT_DT,
            clock: FixedStepClock::new(DEFAULT_DT, MAX_CATCH_UP_S),
            start: s,
            state: s.state,
            inputs: s.inputs,
            applied: s.inputs,
            wind_ned: Vector3::zeros(),
            last_gust: Vector3::zeros(),
            wheel_brake: true,
            engines_failed: [false; 2],
            pilot: None,
            pilot_at_start: None,
            test_input: None,
            turbulence: None,
            live: LiveDetector::default(),
            events: Events::NONE,
            sinks: Vec::new(),
            failed: None,
            scratch,
        })
    }

    /// Changes the fixed step (s); the real-time clock follows. Errors on a bad step.
    pub fn with_dt(mut self, dt: f64) -> Result<Self, SessionError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::BadStep(dt).into());
        }
        if let Some((max, why)) = self.heli.max_step()
            && dt > max
        {
            return Err(StepError::StepTooLong { dt, max, why }.into());
        }
        self.dt = dt;
        self.clock = FixedStepClock::new(dt, MAX_CATCH_UP_S);
        Ok(self)
    }

    /// Lets a scripted pilot fly (replaces the host's inputs each step).
    pub fn with_pilot(mut self, pilot: ScriptedPilot) -> Self {
        self.pilot_at_start = Some(pilot.clone());
        self.pilot = Some(pilot);
        self
    }

    /// Adds an open-loop test input to the applied controls.
    pub fn with_test_input(mut self, input: TestInput) -> Self {
        self.test_input = Some(input);
        self
    }

    /// Flies in seeded Dryden turbulence: each step's gust (held over the step's RK4 stages)
    /// is added to the mean wind, so the recorded wind carries it and replay needs no seed.
    /// `None` keeps calm air.
    pub fn with_turbulence(mut self, t: Option<crate::world::turbulence::Dryden>) -> Self {
        self.turbulence = t;
        self
    }

    /// The wind of the next step: the mean wind plus the turbulence's gust (advanced here).
    fn step_wind(&mut self) -> Vector3<f64> {
        let Some(t) = self.turbulence.as_mut() else {
            return self.wind_ned;
        };
        let v_air = self.state.velocity_ned() - self.wind_ned;
        let horizontal = v_air.x.hypot(v_air.y);
        // The gust axes: u along the horizontal flight path (the heading when slower than
        // 1 m/s), v to its right, w down.
        let psi = if horizontal > 1.0 {
            v_air.y.atan2(v_air.x)
        } else {
            self.state.euler().2
        };
        let height = self.state.altitude().max(0.0);
        let [u, v, w] = t.step(self.dt, height, v_air.norm());
        let (s, c) = psi.sin_cos();
        self.wind_ned + Vector3::new(c * u - s * v, s * u + c * v, w)
    }

    /// Attaches a per-step sink (called in attachment order).
    pub fn attach(&mut self, sink: Box<dyn Sink>) {
        self.sinks.push(sink);
    }

    /// Sets the host's pilot inputs (ignored while a scripted pilot flies).
    pub fn set_inputs(&mut self, inputs: PilotInputs) {
        if self.pilot.is_none() {
            self.inputs = inputs;
        }
    }

    /// Sets the (mean) wind, world NED (m/s), from the next step on.
    pub fn set_wind(&mut self, wind_ned: Vector3<f64>) {
        self.wind_ned = wind_ned;
    }

    /// Sets the main-wheel brakes from the next step on.
    pub fn set_wheel_brake(&mut self, on: bool) {
        self.wheel_brake = on;
    }

    /// Main-wheel brakes on.
    pub fn wheel_brake(&self) -> bool {
        self.wheel_brake
    }

    /// Fails (true) or restores engines 1 and 2 from the next step on (governed rotor speed
    /// only; a restored engine spools up through its lag and the governor).
    pub fn set_engines_failed(&mut self, failed: [bool; 2]) {
        self.engines_failed = failed;
    }

    /// Which engines are failed.
    pub fn engines_failed(&self) -> [bool; 2] {
        self.engines_failed
    }

    /// The failure-training cycle of a piloted session: all engines running → engine 1 failed
    /// → both failed (autorotation) → all running. Returns the new setting in words.
    pub fn cycle_engine_failure(&mut self) -> &'static str {
        let (next, words) = match self.engines_failed {
            [false, false] => ([true, false], "ENGINE 1 FAILED"),
            [true, false] => ([true, true], "BOTH ENGINES FAILED"),
            _ => ([false, false], "ENGINES RESTORED"),
        };
        self.engines_failed = next;
        words
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// The model.
    pub fn model(&self) -> &Helicopter {
        &self.heli
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The resolved start.
    pub fn start(&self) -> &Start {
        &self.start
    }

    /// The fixed step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The real-time clock (pause, time scale, catch-up statistics).
    pub fn clock(&self) -> &FixedStepClock {
        &self.clock
    }

    /// The real-time clock, to pause or scale it.
    pub fn clock_mut(&mut self) -> &mut FixedStepClock {
        &mut self.clock
    }

    /// The inputs the next step starts from (the host's, or the scripted pilot's last).
    pub fn inputs(&self) -> &PilotInputs {
        &self.inputs
    }

    /// Whether the scripted route (if one flies) has been completed.
    pub fn route_finished(&self) -> bool {
        matches!(&self.pilot, Some(ScriptedPilot::Route { route, .. }) if route.finished())
    }

    /// Whether a scripted pilot flies.
    pub fn is_scripted(&self) -> bool {
        self.pilot.is_some()
    }

    /// The model stopped (non-finite state): the error, until [`Session::reset`].
    pub fn stopped(&self) -> Option<&StepError> {
        self.failed.as_ref()
    }

    /// The MTE phase at the current state.
    pub fn phase(&self) -> &str {
        phase_of(
            &self.pilot,
            self.scenario.course(),
            &self.live,
            self.state.time,
        )
    }

    /// Everything displays and outputs read at the current state (evaluates the model once),
    /// in the mean wind plus the last step's gust (in turbulence the air data shows it).
    pub fn outputs(&self) -> Outputs<'_> {
        let env = self.scenario.environment(
            self.wind_ned + self.last_gust,
            self.wheel_brake,
            self.engines_failed,
        );
        let inputs = self.applied.clamped().unwrap_or(self.applied);
        Outputs {
            model: &self.heli,
            state: &self.state,
            inputs: self.applied,
            eval: self.heli.evaluate(&self.state, &inputs, &env),
            wheel_height_m: self.heli.wheel_height(&self.state),
            events: self.events,
            phase: self.phase(),
            course: self.scenario.course(),
            mte_start_s: self.live.start_s,
            mte_end_s: self.live.end_s,
            wheel_brake: self.wheel_brake,
        }
    }

    /// One fixed step: returns what it reported. After a model error the session keeps its
    /// last finite state and every further step returns the same error until [`Session::reset`].
    pub fn step(&mut self) -> Result<Events, SessionError> {
        if let Some(e) = &self.failed {
            return Err(e.clone().into());
        }
        let dt = self.dt;
        let mut u = match &mut self.pilot {
            Some(ScriptedPilot::Hold { autopilot, targets }) => {
                autopilot.update(&self.state, targets, &self.start.reference, dt)
            }
            Some(ScriptedPilot::Route { route, autopilot }) => {
                let t = route.targets(&self.state);
                autopilot.update(&self.state, &t, &self.start.reference, dt)
            }
            None => self.inputs,
        };
        if self.pilot.is_some() {
            self.inputs = u;
        }
        if let Some(ti) = &self.test_input {
            let mut arr = u.to_array();
            arr[ti.axis.index()] += ti.value(self.state.time);
            u = PilotInputs::from_array(arr);
        }
        // Beyond travel is clamped here, so sinks record what the model applies (a
        // non-finite input is left for the model to refuse).
        if let Ok(c) = u.clamped() {
            u = c;
        }
        let wind = self.step_wind();
        self.last_gust = wind - self.wind_ned;
        let env = self
            .scenario
            .environment(wind, self.wheel_brake, self.engines_failed);
        let stepped = self
            .heli
            .step_into(&self.state, &u, &env, dt, &mut self.scratch)
            .and_then(|()| {
                match self
                    .heli
                    .envelope_exit(&self.scratch.state, &self.scratch.at_start)
                {
                    Some(exit) => Err(StepError::Envelope(exit)),
                    None => Ok(()),
                }
            });
        let out = match stepped {
            Ok(()) => &*self.scratch,
            Err(e) => {
                for s in &mut self.sinks {
                    s.stopped(&e.to_string());
                }
                self.failed = Some(e.clone());
                return Err(e.into());
            }
        };
        let phase = phase_of(
            &self.pilot,
            self.scenario.course(),
            &self.live,
            self.state.time,
        );
        let data = StepData {
            model: &self.heli,
            state: &self.state,
            inputs: &u,
            env: &env,
            eval: &out.at_start,
            phase,
            events: &self.events,
            next: &out.state,
            dt,
        };
        let mut failed = None;
        for s in &mut self.sinks {
            if let Err(source) = s.on_step(&data) {
                failed = Some(SessionError::Sink {
                    name: s.name().to_string(),
                    error: source,
                });
                break;
            }
        }
        if let Some(e) = failed {
            // Every sink's end says the run stopped here (the recorder's end marker).
            let why = e.to_string();
            for s in &mut self.sinks {
                s.stopped(&why);
            }
            return Err(e);
        }
        self.events = Events::from(&out.events);
        self.applied = u;
        self.state = out.state;
        if let Some(d) = self.scenario.course().and_then(|c| c.detection.as_ref()) {
            let wheels = self.heli.wheel_height(&self.state);
            self.live
                .update(d, &Sample::from_state(&self.state, wheels));
        }
        Ok(self.events)
    }

    /// Batch: steps until the scripted route is finished and the course's stabilised hover
    /// and final hover (plus 15 s, so the scorer sees them whole; 20 s without a course
    /// detection) are recorded, or until `max_duration_s` of simulated time. Returns the time
    /// the route was finished, `None` if it never was.
    pub fn fly_route(&mut self, max_duration_s: f64) -> Result<Option<f64>, SessionError> {
        let hold_after = self
            .scenario
            .course()
            .and_then(|c| c.detection.as_ref())
            .map_or(5.0, |d| d.stabilized_for_s + d.final_hover_s)
            + 15.0;
        let mut finished_at = None;
        while self.state.time < max_duration_s {
            self.step()?;
            if self.route_finished() {
                let f = *finished_at.get_or_insert(self.state.time);
                if self.state.time - f >= hold_after {
                    break;
                }
            }
        }
        Ok(finished_at)
    }

    /// Real time: the fixed steps that `wall_dt` seconds of wall time owe (scaled, paused,
    /// with the catch-up bounded to [`MAX_CATCH_UP_S`]). A model stop is reported once in the
    /// report; a sink failure is an error.
    pub fn advance(&mut self, wall_dt: f64) -> Result<StepReport, SessionError> {
        let n = self.clock.advance(wall_dt);
        let mut report = StepReport::default();
        if self.failed.is_some() {
            return Ok(report);
        }
        for _ in 0..n {
            match self.step() {
                Ok(ev) => {
                    report.steps += 1;
                    report
                        .events
                        .extend(ev.iter().map(|e| (self.state.time, *e)));
                }
                Err(SessionError::Model(e)) => {
                    report.stopped = Some(e);
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        Ok(report)
    }

    /// Back to the start: state, inputs, scripted pilot, clock, live MTE detector. Sinks
    /// stay attached and are told ([`Sink::reset`]); the first sink failure is returned.
    pub fn reset(&mut self) -> Result<(), SessionError> {
        let told = self.each_sink(|s| s.reset());
        self.state = self.start.state;
        self.inputs = self.start.inputs;
        self.applied = self.start.inputs;
        self.pilot = self.pilot_at_start.clone();
        if let Some(t) = self.turbulence.as_mut() {
            t.reset();
        }
        self.last_gust = Vector3::zeros();
        self.clock.reset();
        self.live = LiveDetector::default();
        self.events = Events::NONE;
        self.failed = None;
        self.engines_failed = [false; 2];
        told
    }

    /// Ends the session: finishes every sink (flush, close), all of them even if one fails;
    /// returns the first failure.
    pub fn finish(&mut self) -> Result<(), SessionError> {
        self.each_sink(|s| s.finish())
    }

    /// Calls `f` on every sink, all of them even if one fails; returns the first failure.
    fn each_sink(
        &mut self,
        mut f: impl FnMut(&mut dyn Sink) -> Result<(), SinkError>,
    ) -> Result<(), SessionError> {
        let mut first = None;
        for s in &mut self.sinks {
            if let Err(source) = f(s.as_mut())
                && first.is_none()
            {
                first = Some(SessionError::Sink {
                    name: s.name().to_string(),
                    error: source,
                });
            }
        }
        first.map_or(Ok(()), Err)
    }
}
