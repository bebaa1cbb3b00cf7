//! gilrs joysticks for `fly` and `input`: finds the devices a mapping names, reads raw axis
//! values and buttons, and tracks plugging and unplugging. No device (or no gilrs backend)
//! is not an error: the keyboard flies.

use crate::pilot::input::{AxisReading, ButtonMapping, InputMapping};
use gilrs::{Axis, Button, EventType, Gamepad, Gilrs};

/// gilrs axis names accepted in mapping files.
const AXES: [(&str, Axis); 8] = [
    ("LeftStickX", Axis::LeftStickX),
    ("LeftStickY", Axis::LeftStickY),
    ("RightStickX", Axis::RightStickX),
    ("RightStickY", Axis::RightStickY),
    ("LeftZ", Axis::LeftZ),
    ("RightZ", Axis::RightZ),
    ("DPadX", Axis::DPadX),
    ("DPadY", Axis::DPadY),
];

/// gilrs button names accepted in mapping files.
const BUTTONS: [(&str, Button); 20] = [
    ("South", Button::South),
    ("East", Button::East),
    ("North", Button::North),
    ("West", Button::West),
    ("C", Button::C),
    ("Z", Button::Z),
    ("LeftTrigger", Button::LeftTrigger),
    ("LeftTrigger2", Button::LeftTrigger2),
    ("RightTrigger", Button::RightTrigger),
    ("RightTrigger2", Button::RightTrigger2),
    ("Select", Button::Select),
    ("Start", Button::Start),
    ("Mode", Button::Mode),
    ("LeftThumb", Button::LeftThumb),
    ("RightThumb", Button::RightThumb),
    ("DPadUp", Button::DPadUp),
    ("DPadDown", Button::DPadDown),
    ("DPadLeft", Button::DPadLeft),
    ("DPadRight", Button::DPadRight),
    ("Unknown", Button::Unknown),
];

/// Checks that every axis and button name in `m` is one gilrs knows (or `code:N`).
pub fn validate_names(m: &InputMapping, file: &str) -> anyhow::Result<()> {
    for (name, a) in crate::pilot::input::CONTROLS.iter().zip(m.axes.as_array()) {
        if let Some(a) = a
            && code_of(&a.axis).is_none()
            && !AXES.iter().any(|(n, _)| *n == a.axis)
        {
            anyhow::bail!(
                "{file}: axes.{name}.axis = \"{}\" is not an axis name; use one of {} or code:N (see `rotorsim input`)",
                a.axis,
                AXES.map(|(n, _)| n).join(", ")
            );
        }
    }
    let b = &m.buttons;
    for (name, bm) in [
        ("trim_release", &b.trim_release),
        ("beep_forward", &b.beep_forward),
        ("beep_aft", &b.beep_aft),
        ("beep_left", &b.beep_left),
        ("beep_right", &b.beep_right),
        ("reset", &b.reset),
        ("pause", &b.pause),
        ("camera", &b.camera),
    ] {
        if let Some(bm) = bm
            && code_of(&bm.button).is_none()
            && !BUTTONS.iter().any(|(n, _)| *n == bm.button)
        {
            anyhow::bail!(
                "{file}: buttons.{name}.button = \"{}\" is not a button name; use one of {} or code:N",
                bm.button,
                BUTTONS.map(|(n, _)| n).join(", ")
            );
        }
    }
    Ok(())
}

fn code_of(s: &str) -> Option<u32> {
    s.strip_prefix("code:").and_then(|n| n.trim().parse().ok())
}

fn matches(device: &str, pad: &Gamepad<'_>) -> bool {
    device.is_empty() || pad.name().to_lowercase().contains(&device.to_lowercase())
}

fn axis_value(pad: &Gamepad<'_>, axis: &str) -> Option<f64> {
    if let Some(code) = code_of(axis) {
        return pad
            .state()
            .axes()
            .find(|(c, _)| c.into_u32() == code)
            .map(|(_, d)| f64::from(d.value()));
    }
    let (_, a) = AXES.iter().find(|(n, _)| *n == axis)?;
    pad.axis_data(*a).map(|d| f64::from(d.value()))
}

/// The connected devices.
pub struct Joysticks {
    gilrs: Option<Gilrs>,
    seen: [bool; 4],
}

impl std::fmt::Debug for Joysticks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Joysticks")
            .field("seen", &self.seen)
            .finish_non_exhaustive()
    }
}

impl Joysticks {
    /// Opens gilrs; on failure (no udev, no permission) returns no devices and the reason.
    pub fn open() -> (Self, Option<String>) {
        match Gilrs::new() {
            Ok(g) => (
                Self {
                    gilrs: Some(g),
                    seen: [false; 4],
                },
                None,
            ),
            Err(e) => (
                Self {
                    gilrs: None,
                    seen: [false; 4],
                },
                Some(format!(
                    "joysticks unavailable ({e}); flying with the keyboard"
                )),
            ),
        }
    }

    /// The start-up alerts: each device found (or none: the keyboard flies), and each
    /// mapped axis whose device is not connected. Without a gilrs backend (its own message
    /// comes from [`Joysticks::open`]) only the mapped axes' devices, none of them connected.
    pub fn startup_messages(&self, mapping: &InputMapping) -> Vec<String> {
        let names = self.names();
        let mut out: Vec<String> = names.iter().map(|n| format!("JOYSTICK: {n}")).collect();
        if names.is_empty() && self.gilrs.is_some() {
            out.push("NO JOYSTICK - KEYBOARD (H FOR KEYS)".into());
        }
        for (i, ax) in mapping.axes.as_array().iter().enumerate() {
            let Some(ax) = ax else { continue };
            let dev = ax.device.to_lowercase();
            if !dev.is_empty() && !names.iter().any(|n| n.to_lowercase().contains(&dev)) {
                out.push(format!(
                    "{}: DEVICE '{}' NOT FOUND - KEYBOARD",
                    crate::pilot::input::CONTROLS[i].to_uppercase(),
                    ax.device
                ));
            }
        }
        out
    }

    /// Names of the connected devices.
    pub fn names(&self) -> Vec<String> {
        self.gilrs
            .iter()
            .flat_map(|g| g.gamepads().map(|(_, p)| p.name().to_string()))
            .collect()
    }

    /// Drains the event queue; returns connect/disconnect messages and the buttons pressed
    /// (name or `code:N`) in this frame.
    pub fn poll(&mut self) -> (Vec<String>, Vec<(String, u32)>) {
        let mut msgs = Vec::new();
        let mut pressed = Vec::new();
        let Some(g) = self.gilrs.as_mut() else {
            return (msgs, pressed);
        };
        while let Some(ev) = g.next_event() {
            let name = g.gamepad(ev.id).name().to_string();
            match ev.event {
                EventType::Connected => msgs.push(format!("{name} connected")),
                EventType::Disconnected => msgs.push(format!("{name} DISCONNECTED")),
                EventType::ButtonPressed(b, code) => {
                    let n = BUTTONS
                        .iter()
                        .find(|(_, x)| *x == b)
                        .map_or("Unknown", |(n, _)| *n);
                    pressed.push((n.to_string(), code.into_u32()));
                }
                _ => {}
            }
        }
        (msgs, pressed)
    }

    /// Per control: its mapped axis's raw value, or why there is none. A device that was
    /// connected once and is gone now reads [`AxisReading::Disconnected`].
    pub fn readings(&mut self, m: &InputMapping) -> [AxisReading; 4] {
        let axes = m.axes.as_array();
        std::array::from_fn(|i| {
            let Some(a) = axes[i] else {
                return AxisReading::Unmapped;
            };
            let Some(g) = self.gilrs.as_ref() else {
                return AxisReading::Unmapped;
            };
            let value = g
                .gamepads()
                .filter(|(_, p)| matches(&a.device, p))
                .find_map(|(_, p)| axis_value(&p, &a.axis));
            match value {
                Some(v) => {
                    self.seen[i] = true;
                    AxisReading::Raw(v)
                }
                None if self.seen[i] => AxisReading::Disconnected,
                None => AxisReading::Unmapped,
            }
        })
    }

    /// Whether a mapped button is held now.
    pub fn held(&self, b: Option<&ButtonMapping>) -> bool {
        let (Some(b), Some(g)) = (b, self.gilrs.as_ref()) else {
            return false;
        };
        g.gamepads()
            .filter(|(_, p)| matches(&b.device, p))
            .any(|(_, p)| {
                if let Some(code) = code_of(&b.button) {
                    p.state()
                        .buttons()
                        .any(|(c, d)| c.into_u32() == code && d.is_pressed())
                } else {
                    BUTTONS
                        .iter()
                        .find(|(n, _)| *n == b.button)
                        .is_some_and(|(_, btn)| p.is_pressed(*btn))
                }
            })
    }

    /// Whether a press event in `pressed` (from [`Joysticks::poll`]) is mapped button `b`.
    pub fn was_pressed(b: Option<&ButtonMapping>, pressed: &[(String, u32)]) -> bool {
        let Some(b) = b else { return false };
        pressed
            .iter()
            .any(|(name, code)| code_of(&b.button).map_or(*name == b.button, |c| c == *code))
    }

    /// Every axis and button of every connected device as text (for `rotorsim input`).
    pub fn describe(&self) -> Vec<String> {
        let Some(g) = self.gilrs.as_ref() else {
            return vec!["gilrs could not start: no joystick support on this machine".into()];
        };
        let mut out = Vec::new();
        for (_, p) in g.gamepads() {
            let mut axes: Vec<String> = p
                .state()
                .axes()
                .map(|(c, d)| {
                    let name = AXES
                        .iter()
                        .find(|(_, a)| p.axis_code(*a) == Some(c))
                        .map_or(String::new(), |(n, _)| format!("{n} "));
                    format!("{name}code:{} = {:+.3}", c.into_u32(), d.value())
                })
                .collect();
            axes.sort();
            let buttons: Vec<String> = p
                .state()
                .buttons()
                .filter(|(_, d)| d.is_pressed())
                .map(|(c, _)| format!("code:{}", c.into_u32()))
                .collect();
            out.push(format!(
                "{}: axes [{}] pressed [{}]",
                p.name(),
                axes.join(", "),
                buttons.join(", ")
            ));
        }
        if out.is_empty() {
            out.push(
                "no joystick connected (the keyboard flies; plug one in and run again)".into(),
            );
        }
        out
    }
}
