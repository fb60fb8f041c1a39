//! Finite elements. Each kernel gathers its nodes, computes, and writes its own
//! force buffer; the solver sums buffers into nodes in a fixed order.

pub mod cable;
pub mod hex8;
pub mod solid;
