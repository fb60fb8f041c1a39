//! The watchdog: turns a diverging run into a diagnosis instead of numbers.

use crate::error::{DivergenceKind, SimulationError};
use crate::model::Model;
use crate::state::State;
use crate::Vec3;

fn part_of_node(model: &Model, node: usize) -> Option<(String, usize)> {
    let entries = &model.node_hex[model.node_hex_start[node]..model.node_hex_start[node + 1]];
    entries.first().map(|&e| {
        let hex = (e / 8) as usize;
        (model.parts[model.hex_part[hex] as usize].name.clone(), hex)
    })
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
