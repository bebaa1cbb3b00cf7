//! I/O boundaries: reading parameter files with errors that name the file and key
//! ([`config`]), every CSV table read or written ([`csvfile`]), terminal tables and progress ([`table`]), and the unit conversions used
//! there ([`units`]).

pub mod config;
pub mod csvfile;
pub mod files;
pub mod table;
pub mod units;
