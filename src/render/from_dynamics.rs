//! Conversion of a dynamics state and its evaluation into the renderer's [`HelicopterPose`]
//! (the only place where the renderer meets the flight model's types).

use crate::model::{Evaluation, Helicopter, State};
use crate::render::{Component, ForceArrow, HelicopterPose, RotorState};

/// Pose, flapping and per-component force arrows for `state` (body axes, NED world).
pub fn helicopter_pose(heli: &Helicopter, state: &State, eval: &Evaluation) -> HelicopterPose {
    let p = heli.params();
    let q = state.world_from_body.quaternion();
    let arrow =
        |component, point: nalgebra::Vector3<f64>, force: nalgebra::Vector3<f64>| ForceArrow {
            component,
            point_body_m: [point.x, point.y, point.z],
            force_body_n: [force.x, force.y, force.z],
        };
    let l = &eval.loads;
    let mut forces = vec![
        arrow(
            Component::MainRotor,
            p.main_rotor.hub_body,
            l.main_rotor.force,
        ),
        arrow(
            Component::TailRotor,
            p.tail_rotor.hub_body,
            l.tail_rotor.force,
        ),
        arrow(Component::Fuselage, p.fuselage.ref_body, l.fuselage.force),
        arrow(Component::Tailplane, p.tailplane.ac_body, l.tailplane.force),
        arrow(Component::Fin, p.fin.ac_body, l.fin.force),
    ];
    // One arrow per wheel on the ground.
    forces.extend(
        eval.gear
            .wheels
            .iter()
            .filter(|w| w.normal_force > 0.0)
            .map(|w| arrow(Component::Gear, w.point_body, w.force_body)),
    );
    HelicopterPose {
        position_ned: [
            state.position_ned.x,
            state.position_ned.y,
            state.position_ned.z,
        ],
        world_from_body: [q.w, q.i, q.j, q.k],
        rotor: RotorState {
            beta0_rad: eval.main_rotor.beta0,
            beta1c_rad: eval.main_rotor.beta1c,
            beta1s_rad: eval.main_rotor.beta1s,
            azimuth_rad: (p.main_rotor.omega * state.time).rem_euclid(std::f64::consts::TAU),
        },
        forces,
    }
}

/// The scene of `state` (with its evaluation `eval`) over `course`, seen from `camera`, at
/// `time_s` (the sky's and rotor's clock), with or without the force arrows.
pub fn scene_of(
    heli: &Helicopter,
    state: &State,
    eval: &Evaluation,
    course: Option<&crate::world::course::Course>,
    camera: crate::render::CameraKind,
    show_forces: bool,
    time_s: f64,
) -> crate::render::SceneSnapshot {
    let mut scene = crate::render::SceneSnapshot::new(helicopter_pose(heli, state, eval));
    scene.course = course.cloned();
    scene.camera = camera;
    scene.show_forces = show_forces;
    scene.time_s = time_s;
    let hud = crate::viz::hud::HudFrame::flight(
        state,
        eval,
        heli.wheel_height(state),
        &crate::model::PilotInputs::default(),
    );
    scene.instruments = Some(crate::viz::instruments::InstrumentReadings::from_hud(&hud));
    scene
}
