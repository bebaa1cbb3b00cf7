//! Motion cueing and live outputs: the cue at the pilot station ([`cues`]), the classical
//! washout onto a platform's workspace ([`washout`], [`platform`]), its offline figures of
//! merit ([`report`], `rotorsim cue`), and the sinks that stream RSMO motion packets and
//! FlightGear FGNetFDM over UDP while a session runs ([`stream`], [`packet`]).
//!
//! `cues`, `washout`, `platform` and `packet` are pure (no sockets, files or clocks beyond
//! reading a platform file); `stream` owns the sockets and the wall-clock pacer.

pub mod cues;
pub mod packet;
pub mod platform;
pub mod report;
pub mod stream;
pub mod washout;
