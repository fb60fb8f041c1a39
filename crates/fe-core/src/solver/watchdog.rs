//! The watchdog: turns a diverging run into a diagnosis instead of numbers.

use crate::error::{DivergenceKind, SimulationError};
use crate::model::Model;
use crate::solver::forces::StepLimiter;
use crate::state::State;
use crate::Vec3;

/// The part (or string) and element a node belongs to: its first hexahedron,
/// else its first cable element (named after its string).
fn part_of_node(model: &Model, node: usize) -> Option<(String, usize)> {
    let entries = &model.node_hex[model.node_hex_start[node]..model.node_hex_start[node + 1]];
    if let Some(&e) = entries.first() {
        let hex = (e / 8) as usize;
        return Some((model.parts[model.hex_part[hex] as usize].name.clone(), hex));
    }
    let c = model.cables.as_ref()?;
    c.node_cable[c.node_cable_start[node]..c.node_cable_start[node + 1]].first().map(|&e| {
        let e = (e / 2) as usize;
        (string_part(model, e), e)
    })
}

/// Part name of cable element `e`: "string '<name>'".
fn string_part(model: &Model, e: usize) -> String {
    let c = model.cables.as_ref().expect("cable element of a model with cables");
    format!("string '{}'", c.strings[c.cable_string[e] as usize].name)
}

/// Error for the element that limits the step.
pub fn limiter_error(model: &Model, state: &State, kind: DivergenceKind, limiter: StepLimiter, detail: String) -> SimulationError {
    match limiter {
        StepLimiter::Hex(e) => element_error(model, state, kind, e, detail),
        StepLimiter::Cable(e) => SimulationError {
            kind,
            time: state.time,
            step: state.step,
            part: Some(string_part(model, e)),
            element: Some(e),
            node: None,
            detail: format!("cable element {e}: {detail}"),
        },
        StepLimiter::None => SimulationError { kind, time: state.time, step: state.step, part: None, element: None, node: None, detail },
    }
}

/// Error for element `element`.
pub fn element_error(model: &Model, state: &State, kind: DivergenceKind, element: usize, detail: String) -> SimulationError {
    SimulationError {
        kind,
        time: state.time,
        step: state.step,
        part: Some(model.parts[model.hex_part[element] as usize].name.clone()),
        element: Some(element),
        node: None,
        detail,
    }
}

/// Error for an element whose volume ratio J is not positive (or not finite).
pub fn inverted(model: &Model, state: &State, b: crate::element::solid::Inverted) -> SimulationError {
    if b.volume_ratio.is_finite() {
        element_error(model, state, DivergenceKind::InvertedElement, b.element, format!("element turned inside out, volume ratio J = {:.3e}", b.volume_ratio))
    } else {
        element_error(model, state, DivergenceKind::NotFinite, b.element, "element deformation is NaN or infinite".into())
    }
}

/// First node whose position, velocity or force is not finite.
pub fn check_finite(model: &Model, state: &State, force: impl Fn(usize) -> Vec3) -> Result<(), SimulationError> {
    let bad = (0..model.node_count()).find(|&i| {
        let ok = |v: Vec3| v.x.is_finite() && v.y.is_finite() && v.z.is_finite();
        !(ok(state.node_x[i]) && ok(state.node_v[i]) && ok(force(i)))
    });
    match bad {
        None => Ok(()),
        Some(i) => {
            let (part, element) = part_of_node(model, i).map_or((None, None), |(p, e)| (Some(p), Some(e)));
            Err(SimulationError {
                kind: DivergenceKind::NotFinite,
                time: state.time,
                step: state.step,
                part,
                element,
                node: Some(i),
                detail: "position, velocity or force of this node is NaN or infinite".into(),
            })
        }
    }
}
