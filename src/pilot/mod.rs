//! Who flies: the thesis's PID holds ([`autopilot`]), the scripted MTE pilot ([`guidance`]:
//! course route → autopilot targets), open-loop test inputs ([`signals`]), and the human
//! pilot's input shaping ([`input`]: joystick mapping, dead zones, expo, trim, keyboard —
//! no device code; `joystick` (feature `window`) reads gilrs devices into it).

pub mod autopilot;
pub mod guidance;
pub mod input;
#[cfg(feature = "window")]
pub mod joystick;
pub mod signals;
