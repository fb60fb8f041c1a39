//! Benchmarks of the tennis-fe core live in benches/.
