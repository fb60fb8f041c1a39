//! A compliant court layer on the rigid plane: a Winkler foundation of springs and
//! dampers per unit area under each contact node (a clay, grass or carpet court's give).
//!
//! A node pressed a depth δ = −gap into the layer at the rate δ̇ takes the force
//! f = max(0, k_s δ + c A δ̇) along the normal, with A its share of the ball's surface
//! [m²], c the damping per unit area [N s/m³] and k_s the layer's spring k A (k the
//! stiffness per unit area [N/m³]) in series with the plane's penalty spring, so a
//! stiff layer tends to the rigid plate. The layer never pulls (the max): a ball
//! leaving faster than the damper lets the layer rise, so the damper only pushes.
//! The damper's work is dissipated, and the plane books it with its friction.

use crate::error::ModelError;

/// A compliant layer as given by the builder.
#[derive(Debug, Clone)]
pub struct LayerInput {
    /// Stiffness per unit area k [N/m³] (> 0).
    pub stiffness: f64,
    /// Damping per unit area c [N s/m³] (≥ 0).
    pub damping: f64,
}

/// The compiled layer.
#[derive(Debug, Clone)]
pub struct Layer {
    pub stiffness: f64,
    pub damping: f64,
}

/// One node's layer force: the normal force [N] (≥ 0), the elastic energy ½k_sδ² [J],
/// and the damper's part of the force [N] (negative where the max cut it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerForce {
    pub normal: f64,
    pub elastic_energy: f64,
    pub damping: f64,
}

impl Layer {
    /// The layer of `p`, or an error naming the bad input.
    pub fn new(p: LayerInput) -> Result<Self, ModelError> {
        if !(p.stiffness > 0.0 && p.stiffness.is_finite()) {
            return Err(ModelError(format!("layer stiffness = {}: allowed (0, inf) N/m^3", p.stiffness)));
        }
        if !(p.damping >= 0.0 && p.damping.is_finite()) {
            return Err(ModelError(format!("layer damping = {}: allowed [0, inf) N s/m^3", p.damping)));
        }
        Ok(Self { stiffness: p.stiffness, damping: p.damping })
    }

    /// The force on a plane node of area `area` [m²] at `depth` δ > 0 [m] into the layer,
    /// moving into it at `rate` δ̇ [m/s], with the plane's penalty stiffness `penalty` [N/m].
    pub fn force(&self, area: f64, penalty: f64, depth: f64, rate: f64) -> LayerForce {
        let k_layer = self.stiffness * area;
        let k = if k_layer > 0.0 { penalty * k_layer / (penalty + k_layer) } else { 0.0 };
        let elastic = k * depth;
        let normal = (elastic + self.damping * area * rate).max(0.0);
        LayerForce { normal, elastic_energy: 0.5 * k * depth * depth, damping: normal - elastic }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(damping: f64) -> Layer {
        Layer::new(LayerInput { stiffness: 1e8, damping }).expect("layer")
    }

    #[test]
    fn springs_in_series_with_the_penalty_and_damps_only_pushing() {
        // k A = 1e4 N/m in series with 1e4 N/m: 5e3 N/m
        let f = layer(0.0).force(1e-4, 1e4, 1e-3, 0.0);
        assert!((f.normal - 5.0).abs() < 1e-12 && (f.elastic_energy - 2.5e-3).abs() < 1e-15 && f.damping == 0.0);
        // a stiff penalty leaves the layer's own spring
        let f = layer(0.0).force(1e-4, 1e12, 1e-3, 0.0);
        assert!((f.normal - 10.0).abs() < 1e-6);
        // moving in, the damper adds c A rate; moving out fast, the layer lets go
        let f = layer(1e4).force(1e-4, 1e12, 1e-3, 2.0);
        assert!((f.damping - 2.0).abs() < 1e-6 && (f.normal - 12.0).abs() < 1e-6);
        let f = layer(1e4).force(1e-4, 1e12, 1e-3, -20.0);
        assert!(f.normal == 0.0 && (f.damping + 10.0).abs() < 1e-6);
    }

    #[test]
    fn bad_inputs_are_named() {
        let bad = |stiffness: f64, damping: f64| Layer::new(LayerInput { stiffness, damping }).err().expect("refused").0;
        assert_eq!(bad(0.0, 0.0), "layer stiffness = 0: allowed (0, inf) N/m^3");
        assert_eq!(bad(1.0, -1.0), "layer damping = -1: allowed [0, inf) N s/m^3");
    }
}
