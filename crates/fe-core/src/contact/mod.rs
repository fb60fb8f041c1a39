//! Contact passes: penalty normal force and Coulomb friction with a tangential
//! history (elastic stick, slip on the friction cone).

pub mod friction;
pub mod plane;
