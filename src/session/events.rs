//! Typed step events: what one physics step reported (touchdowns, hard landings, rotor
//! strikes). `Display`/`FromStr` give the recording's `event` cell (`hard_landing:4.87`,
//! `touchdown:1.20`, `rotor_strike`, joined by `;`), and [`Event::alert`] the one HUD text
//! that `fly` and `replay` both show.

use std::fmt;
use std::str::FromStr;

use crate::model::ContactEvents;

/// One thing that happened in a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// A wheel touched down at this sink rate (m/s), below the hard-landing limit.
    Touchdown {
        /// Largest sink rate of a wheel that touched down (m/s).
        sink_rate: f64,
    },
    /// A touchdown faster than the gear's hard-landing limit.
    HardLanding {
        /// Largest sink rate of a wheel that touched down (m/s).
        sink_rate: f64,
    },
    /// The rotor disc began touching an obstacle or the ground.
    RotorStrike,
}

impl Event {
    /// The HUD alert for this event (`None` for a normal touchdown).
    pub fn alert(&self) -> Option<String> {
        match self {
            Event::Touchdown { .. } => None,
            Event::HardLanding { sink_rate } => Some(format!("HARD LANDING {sink_rate:.1} M/S")),
            Event::RotorStrike => Some("ROTOR STRIKE".to_string()),
        }
    }
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Event::Touchdown { sink_rate } => write!(f, "touchdown:{sink_rate:.2}"),
            Event::HardLanding { sink_rate } => write!(f, "hard_landing:{sink_rate:.2}"),
            Event::RotorStrike => f.write_str("rotor_strike"),
        }
    }
}

/// An event cell that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "unknown event '{0}': expected touchdown:<m/s>, hard_landing:<m/s> or rotor_strike, joined by ';'"
)]
pub struct EventParseError(pub String);

impl FromStr for Event {
    type Err = EventParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || EventParseError(s.chars().take(60).collect());
        let rate = |v: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(bad)
        };
        if s == "rotor_strike" {
            Ok(Event::RotorStrike)
        } else if let Some(v) = s.strip_prefix("touchdown:") {
            Ok(Event::Touchdown {
                sink_rate: rate(v)?,
            })
        } else if let Some(v) = s.strip_prefix("hard_landing:") {
            Ok(Event::HardLanding {
                sink_rate: rate(v)?,
            })
        } else {
            Err(bad())
        }
    }
}

/// The events of one step (at most a touchdown or hard landing, and a rotor strike); no
/// allocation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Events {
    items: [Option<Event>; 2],
}

impl Events {
    /// No events.
    pub const NONE: Events = Events {
        items: [None, None],
    };

    /// Whether nothing happened.
    pub fn is_empty(&self) -> bool {
        self.items.iter().all(Option::is_none)
    }

    /// The events in recording order.
    pub fn iter(&self) -> impl Iterator<Item = &Event> {
        self.items.iter().flatten()
    }

    /// Adds an event (ignored past two: a step reports at most two).
    pub fn push(&mut self, e: Event) {
        if let Some(slot) = self.items.iter_mut().find(|s| s.is_none()) {
            *slot = Some(e);
        }
    }
}

impl From<&ContactEvents> for Events {
    fn from(c: &ContactEvents) -> Self {
        let mut out = Events::NONE;
        if let Some(v) = c.touchdown_sink_rate {
            out.push(if c.hard_landing {
                Event::HardLanding { sink_rate: v }
            } else {
                Event::Touchdown { sink_rate: v }
            });
        }
        if c.rotor_strike {
            out.push(Event::RotorStrike);
        }
        out
    }
}

impl fmt::Display for Events {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.iter().enumerate() {
            if i > 0 {
                f.write_str(";")?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl FromStr for Events {
    type Err = EventParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let mut out = Events::NONE;
        for part in s.split(';').map(str::trim).filter(|p| !p.is_empty()) {
            if out.items[1].is_some() {
                return Err(EventParseError(s.chars().take(60).collect()));
            }
            out.push(part.parse()?);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_round_trip() {
        for cell in [
            "",
            "touchdown:1.20",
            "hard_landing:4.87;rotor_strike",
            "rotor_strike",
        ] {
            let e: Events = cell.parse().expect(cell);
            assert_eq!(e.to_string(), cell);
        }
        assert!("hard_landing:x".parse::<Events>().is_err());
        assert!("boom".parse::<Event>().is_err());
        assert!("touchdown:nan".parse::<Event>().is_err());
    }

    #[test]
    fn one_alert_format() {
        let e = Event::HardLanding { sink_rate: 4.87 };
        assert_eq!(e.alert().as_deref(), Some("HARD LANDING 4.9 M/S"));
        assert_eq!(Event::Touchdown { sink_rate: 1.0 }.alert(), None);
    }
}
