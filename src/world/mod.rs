//! The world the aircraft flies in: the solid airfield ([`airfield`]: reference shapes and
//! standing course markers, shared by the renderer and the contact world) and the ADS-33
//! courses ([`course`]: geometry, tolerances, provenance from `assets/courses`), and the
//! air's seeded Dryden turbulence ([`turbulence`]).

pub mod airfield;
pub mod course;
pub mod turbulence;
