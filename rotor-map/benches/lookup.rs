//! Criterion bench of one map lookup (placeholder until a map is built in
//! the bench itself).
fn main() {}
