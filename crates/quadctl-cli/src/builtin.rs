//! The built-in scenarios (embedded by the library: `quadctl::scenario::builtin`).

pub use quadctl::scenario::builtin::{find, names, BUILTIN};
