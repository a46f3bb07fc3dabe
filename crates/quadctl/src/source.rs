//! Reading "a built-in name or a file" (the `toml` feature): the one reader of the built-in
//! scenarios and campaigns and of the files that stand for them.
//!
//! [`Builtins::builtin`] reads an embedded file by name only, [`read_file`] a file by path
//! only (a file called `circle` is read as that file), and [`Builtins::builtin_or_file`] is the
//! command line's convenience: an argument that does not look like a path (no `/` or `\`, no
//! `.toml` ending) and is a built-in name is the built-in, anything else the file at that path.
//! A file is read only if it is a regular file of at most 16 MiB (a FIFO or `/dev/zero` would
//! block or never end) in UTF-8.
//!
//! ```
//! use quadctl::scenario::builtin::SCENARIOS;
//! let s = SCENARIOS.builtin_or_file("circle").unwrap();
//! assert_eq!(s.name, "circle (built-in)");
//! let e = SCENARIOS.builtin_or_file("no-such-scenario").unwrap_err();
//! assert!(e.to_string().starts_with("no such file, and no built-in scenario of that name"));
//! // As a path, `circle` is a file (here: none).
//! let e = quadctl::source::read_file(std::path::Path::new("circle")).unwrap_err();
//! assert!(e.to_string().starts_with("cannot read the file"));
//! ```

use std::path::Path;
use thiserror::Error;

/// Largest file read (a scenario or a campaign is a few kB).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// A set of files embedded at build time, by name.
#[derive(Debug, Clone, Copy)]
pub struct Builtins {
    /// What they are, for messages: `scenario`, `campaign`.
    pub what: &'static str,
    /// (name, file text) of each.
    pub files: &'static [(&'static str, &'static str)],
}

/// A text read, with a name for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    /// `circle (built-in)` or the file path.
    pub name: String,
    /// The text.
    pub text: String,
}

/// Why a name or a file cannot be read (the message says it without the name or path, which
/// the caller puts before it).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReadError {
    /// A name that is not built in, asked for as a built-in.
    #[error("no built-in {what} named \"{name}\" (built-in: {names})")]
    NoBuiltin {
        /// `scenario` or `campaign`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The built-in names, comma-separated.
        names: String,
    },
    /// Neither a built-in name nor an existing file.
    #[error("no such file, and no built-in {what} of that name (built-in: {names})")]
    Neither {
        /// `scenario` or `campaign`.
        what: &'static str,
        /// The built-in names, comma-separated.
        names: String,
    },
    /// The operating system refused (no such file, no permission, …).
    #[error("cannot read the file: {0}")]
    Unreadable(String),
    /// A directory, FIFO or device.
    #[error("cannot read the file: not a regular file")]
    NotAFile,
    /// Larger than [`MAX_FILE_BYTES`].
    #[error("the file is larger than {} MiB", MAX_FILE_BYTES >> 20)]
    TooLarge,
    /// Not UTF-8.
    #[error("the file is not valid UTF-8 (first bad byte at offset {offset})")]
    NotUtf8 {
        /// The first invalid byte.
        offset: usize,
    },
}

impl Builtins {
    /// The text of the built-in `name`.
    pub fn find(&self, name: &str) -> Option<&'static str> {
        self.files.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// The built-in names, comma-separated, for messages.
    pub fn names(&self) -> String {
        self.files
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The built-in `name`, named `NAME (built-in)`.
    ///
    /// # Errors
    /// [`ReadError::NoBuiltin`] when there is none of that name.
    pub fn builtin(&self, name: &str) -> Result<Source, ReadError> {
        match self.find(name) {
            Some(text) => Ok(Source {
                name: format!("{name} (built-in)"),
                text: text.to_string(),
            }),
            None => Err(ReadError::NoBuiltin {
                what: self.what,
                name: name.to_string(),
                names: self.names(),
            }),
        }
    }

    /// `spec` as the command line takes it: a built-in name, or a path.
    ///
    /// # Errors
    /// [`ReadError::Neither`] for a name that is no built-in and no file, else as
    /// [`read_file`].
    pub fn builtin_or_file(&self, spec: &str) -> Result<Source, ReadError> {
        let looks_like_path = spec.contains('/') || spec.contains('\\') || spec.ends_with(".toml");
        if !looks_like_path {
            if let Ok(source) = self.builtin(spec) {
                return Ok(source);
            }
            if !Path::new(spec).exists() {
                return Err(ReadError::Neither {
                    what: self.what,
                    names: self.names(),
                });
            }
        }
        read_file(Path::new(spec))
    }
}

/// The text of the file at `path`, named by the path.
///
/// # Errors
/// [`ReadError::Unreadable`], [`ReadError::NotAFile`], [`ReadError::TooLarge`] or
/// [`ReadError::NotUtf8`].
pub fn read_file(path: &Path) -> Result<Source, ReadError> {
    use std::io::Read;
    let unreadable = |e: std::io::Error| ReadError::Unreadable(e.to_string());
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile);
    }
    let file = std::fs::File::open(path).map_err(unreadable)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge);
    }
    let text = String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        offset: e.utf8_error().valid_up_to(),
    })?;
    Ok(Source {
        name: path.display().to_string(),
        text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILES: Builtins = Builtins {
        what: "thing",
        files: &[("a", "text of a"), ("b", "text of b")],
    };

    #[test]
    fn a_name_is_a_builtin_and_a_path_is_a_file() {
        let dir = std::env::temp_dir().join(format!("quadctl-source-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("a");
        std::fs::write(&file, "the file a").unwrap();
        assert_eq!(FILES.builtin("a").unwrap().text, "text of a");
        assert_eq!(
            FILES.builtin("c").unwrap_err().to_string(),
            "no built-in thing named \"c\" (built-in: a, b)"
        );
        // A path that ends in a built-in name is the file.
        let path = file.to_str().unwrap();
        assert_eq!(FILES.builtin_or_file(path).unwrap().text, "the file a");
        assert_eq!(read_file(&file).unwrap().name, path);
        assert_eq!(
            FILES.builtin_or_file("c").unwrap_err(),
            ReadError::Neither {
                what: "thing",
                names: "a, b".into()
            }
        );
        assert_eq!(read_file(&dir).unwrap_err(), ReadError::NotAFile);
        std::fs::write(&file, [b'x', 0xff]).unwrap();
        assert_eq!(
            read_file(&file).unwrap_err(),
            ReadError::NotUtf8 { offset: 1 }
        );
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(matches!(
            read_file(&file).unwrap_err(),
            ReadError::Unreadable(_)
        ));
    }
}
