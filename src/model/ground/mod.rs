//! The ground under the aircraft: terrain and obstacles as parry3d shapes
//! ([`terrain`]), and the landing gear that touches them ([`gear`]).

pub mod gear;
pub mod terrain;
