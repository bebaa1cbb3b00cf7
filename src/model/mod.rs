//! The pure flight-dynamics core: no GPU, window, joystick, files or clocks; f64, SI, radians.
//!
//! [`Helicopter::step`] advances a [`State`] by one fixed RK4 step given [`PilotInputs`] and an
//! [`Environment`] (terrain and obstacles for ground effect, wheel contact and rotor strikes;
//! wind). [`trim`] finds steady flight.

mod atmosphere;
pub mod compressibility;
mod controls;
mod empennage;
mod fuselage;
pub mod ground;
mod helicopter;
mod loads;
mod main_rotor;
mod params;
pub mod sas;
mod state;
mod tail_rotor;
mod trim;

use ground::{gear, terrain};

pub use atmosphere::{Air, G0, RHO0, density_altitude, isa, speed_of_sound};
pub use controls::{BladePitch, FlightControls, InputError, PilotInputs, StickInches};
pub use empennage::{Empennage, EmpennageInputs, EmpennageOutput, WakeSkew};
pub use fuselage::{Fuselage, FuselageOutput};
pub use gear::{ContactEvents, GearMemory, GearOutput, LandingGear, WheelMemory, WheelOutput};
pub use helicopter::{
    AirData, ComponentLoads, EnvelopeExit, Environment, Evaluation, Helicopter, StepError,
    StepOutput,
};
pub use loads::Loads;
pub use main_rotor::{MainRotor, MainRotorInputs, MainRotorOutput};
pub use params::{
    DownwashCorrection, DriveTrainParams, DynamicTwist, DynamicsParams, EnvelopeParams, FlapModel,
    GearParams, HelicopterParams, InflowModel, ModelPreset, ParamsError, ParamsFile,
    RotorSpeedModel, SasFile, ServoModel, Table1, UH60A_BALLIN_TOML, UH60A_TOML, WheelParams,
};
pub use state::{
    ROTOR_STATE_LEN, ROTOR_STATE_NAMES, ROTOR_STATE_OFFSET, RotorStates, SAS_STATE_LEN,
    SAS_STATE_NAMES, STATE_LEN, SasStates, State, StateVector, attitude_from_euler, join_names,
};
pub use tail_rotor::{TailRotor, TailRotorInputs, TailRotorOutput};
pub use terrain::{
    ContactWorld, FAR_ABOVE_M, FlatGround, GRID_CELL_M, Ground, Obstacle, SurfaceContact,
};
pub use trim::{
    TrimError, TrimPoint, TrimRequest, default_guess, trim, trim_after, trim_from, trim_sequence,
};
