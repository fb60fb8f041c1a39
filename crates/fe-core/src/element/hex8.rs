//! 8-node hexahedron, one-point (mean-gradient) integration with stiffness
//! hourglass control, total-Lagrangian.
//!
//! The deformation gradient is F = Σₐ xₐ ⊗ Bₐ with the uniform gradient
//! Bₐ = (1/V₀)∫ ∂Nₐ/∂X dV of Flanagan & Belytschko (1981, IJNME 17:679), computed
//! once in the reference configuration; it makes F exact for any affine motion, so
//! the element passes the patch test on distorted meshes. The nodal forces
//! fₐ = −V₀ P Bₐ are the exact derivative of the element energy V₀Ψ(F).
//! The hourglass modes qᵅ = Σₐ xₐ γₐᵅ (γ orthogonal to every affine field) are
//! resisted by an elastic stiffness, so the hourglass energy ½kΣ|qᵅ|² is known
//! exactly and rigid motion gives zero force.

use crate::{Mat3, Vec3};

/// Natural coordinates of the 8 nodes (ξ, η, ζ), LS-DYNA / Flanagan–Belytschko order.
pub const HEX_CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Flanagan–Belytschko hourglass base vectors.
const HOURGLASS_BASE: [[f64; 8]; 4] = [
    [1.0, 1.0, -1.0, -1.0, -1.0, -1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
    [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
];

/// What one hexahedron keeps of its reference configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct HexReference {
    /// Reference volume V₀ [m³].
    pub volume: f64,
    /// Uniform gradients Bₐ [1/m], one per node.
    pub grad: [Vec3; 8],
    /// Hourglass shape vectors γₐᵅ [-], 4 modes × 8 nodes.
    pub hourglass: [[f64; 8]; 4],
    /// V₀ Σₐ|Bₐ|² [m], the geometric factor of the hourglass stiffness.
    pub hourglass_scale: f64,
}

fn shape_gradient_natural(a: usize, p: [f64; 3]) -> Vec3 {
    let c = HEX_CORNERS[a];
    Vec3::new(
        0.125 * c[0] * (1.0 + c[1] * p[1]) * (1.0 + c[2] * p[2]),
        0.125 * c[1] * (1.0 + c[0] * p[0]) * (1.0 + c[2] * p[2]),
        0.125 * c[2] * (1.0 + c[0] * p[0]) * (1.0 + c[1] * p[1]),
    )
}

/// Jacobian determinant at natural point `p` for nodes `x`.
pub fn jacobian_det(x: &[Vec3; 8], p: [f64; 3]) -> f64 {
    let mut j = Mat3::zeros();
    for a in 0..8 {
        j += x[a] * shape_gradient_natural(a, p).transpose();
    }
    j.determinant()
}

impl HexReference {
    /// Precompute from reference node positions; `None` when the element has a
    /// non-positive Jacobian at a Gauss point (inverted or badly ordered).
    pub fn new(x: &[Vec3; 8]) -> Option<Self> {
        let g = 1.0 / 3f64.sqrt();
        let mut volume = 0.0;
        let mut grad = [Vec3::zeros(); 8];
        for &gx in &[-g, g] {
            for &gy in &[-g, g] {
                for &gz in &[-g, g] {
                    let p = [gx, gy, gz];
                    let dn: Vec<Vec3> = (0..8).map(|a| shape_gradient_natural(a, p)).collect();
                    let mut jac = Mat3::zeros();
                    for a in 0..8 {
                        jac += x[a] * dn[a].transpose();
                    }
                    let det = jac.determinant();
                    if !(det > 0.0) {
                        return None;
                    }
                    let jinv_t = jac.try_inverse()?.transpose();
                    for a in 0..8 {
                        grad[a] += (jinv_t * dn[a]) * det;
                    }
                    volume += det;
                }
            }
        }
        for b in &mut grad {
            *b /= volume;
        }
        let mut hourglass = [[0.0; 8]; 4];
        for (m, base) in HOURGLASS_BASE.iter().enumerate() {
            let hx: Vec3 = (0..8).map(|a| x[a] * base[a]).sum();
            for a in 0..8 {
                hourglass[m][a] = 0.125 * (base[a] - hx.dot(&grad[a]));
            }
        }
        let hourglass_scale = volume * grad.iter().map(|b| b.norm_squared()).sum::<f64>();
        Some(Self { volume, grad, hourglass, hourglass_scale })
    }

    /// Deformation gradient F = Σ xₐ ⊗ Bₐ.
    pub fn deformation_gradient(&self, x: &[Vec3; 8]) -> Mat3 {
        let mut f = Mat3::zeros();
        for a in 0..8 {
            f += x[a] * self.grad[a].transpose();
        }
        f
    }

    /// Hourglass mode amplitudes qᵅ [m].
    pub fn hourglass_modes(&self, x: &[Vec3; 8]) -> [Vec3; 4] {
        let mut q = [Vec3::zeros(); 4];
        for m in 0..4 {
            for a in 0..8 {
                q[m] += x[a] * self.hourglass[m][a];
            }
        }
        q
    }

    /// Nodal forces [N] −V₀ P Bₐ from a first Piola–Kirchhoff stress P [Pa].
    pub fn stress_forces(&self, p: &Mat3, f: &mut [Vec3; 8]) {
        for a in 0..8 {
            f[a] -= p * self.grad[a] * self.volume;
        }
    }

    /// Nodal hourglass forces [N] for stiffness `k` [N/m]; returns the energy [J].
    pub fn hourglass_forces(&self, x: &[Vec3; 8], k: f64, f: &mut [Vec3; 8]) -> f64 {
        let q = self.hourglass_modes(x);
        for m in 0..4 {
            for a in 0..8 {
                f[a] -= q[m] * (k * self.hourglass[m][a]);
            }
        }
        0.5 * k * q.iter().map(|v| v.norm_squared()).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distorted() -> [Vec3; 8] {
        let mut x = [Vec3::zeros(); 8];
        for a in 0..8 {
            let c = HEX_CORNERS[a];
            x[a] = Vec3::new(0.5 * c[0], 0.5 * c[1], 0.5 * c[2]) * 1e-3;
        }
        x[6] += Vec3::new(0.1e-3, 0.05e-3, 0.08e-3);
        x[1] += Vec3::new(-0.05e-3, 0.02e-3, 0.0);
        x
    }

    #[test]
    fn volume_and_gradients_of_a_distorted_hex() {
        let x = distorted();
        let r = HexReference::new(&x).unwrap();
        // ΣBₐ = 0 and Σ Xₐ ⊗ Bₐ = I exactly
        let s: Vec3 = r.grad.iter().sum();
        assert!(s.norm() < 1e-6);
        let f = r.deformation_gradient(&x);
        assert!((f - Mat3::identity()).norm() < 1e-12);
        assert!(r.volume > 0.9e-9 && r.volume < 1.2e-9);
    }

    #[test]
    fn affine_motion_has_no_hourglass() {
        let x = distorted();
        let r = HexReference::new(&x).unwrap();
        let a = Mat3::new(1.1, 0.2, 0.0, -0.1, 0.9, 0.05, 0.3, 0.0, 1.2);
        let t = Vec3::new(0.3, -0.2, 0.1);
        let y: [Vec3; 8] = std::array::from_fn(|i| a * x[i] + t);
        assert!(r.hourglass_modes(&y).iter().all(|q| q.norm() < 1e-15));
        assert!((r.deformation_gradient(&y) - a).norm() < 1e-12);
    }

    #[test]
    fn inverted_hex_is_refused() {
        let mut x = distorted();
        x.swap(0, 4);
        x.swap(1, 5);
        x.swap(2, 6);
        x.swap(3, 7);
        assert!(HexReference::new(&x).is_none());
    }
}
