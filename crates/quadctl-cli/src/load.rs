//! Reading a scenario: the library's loader (`quadctl::scenario::load`, the `toml` feature),
//! which the campaigns and the Python package share, so every front end accepts the same files
//! with the same messages.

pub use quadctl::scenario::load::{load, parse, LoadError as InputError, Source};
