//! Mesh generators shared by the Python builder, the tests and the benchmarks.

pub mod sphere;
