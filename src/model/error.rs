use std::path::PathBuf;

/// Why a model could not be loaded, configured or sampled.
///
/// Every variant names the file (`<memory>` for models built in code) and the offending element
/// or value, so the binary can print it as one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The file could not be read (missing, a directory, unreadable, not UTF-8).
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// The text is not well-formed XML, or not a `<robot>` document.
    #[error("{file}: {reason}")]
    Xml {
        /// The file.
        file: PathBuf,
        /// The parser's message, with line and column where known.
        reason: String,
    },
    /// The URDF parser rejected an element or value.
    #[error("{file}: invalid URDF: {reason}")]
    Urdf {
        /// The file.
        file: PathBuf,
        /// The parser's message.
        reason: String,
    },
    /// The URDF is well formed but describes something chaingrasp cannot analyse, or is
    /// inconsistent (a missing link, two roots, a cycle, a non-parallel axis, ...).
    #[error("{file}: {element}: {reason}")]
    Invalid {
        /// The file.
        file: PathBuf,
        /// The element at fault, such as `joint 'elbow'` or `link 'blade'`.
        element: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A feature that is recognised but not supported (yet).
    #[error("{file}: {element}: {what} is not supported{hint}")]
    Unsupported {
        /// The file.
        file: PathBuf,
        /// The element at fault.
        element: String,
        /// What is not supported.
        what: String,
        /// A hint on what to do instead, starting with `; ` (or empty).
        hint: String,
    },
    /// A joint value of a configuration is unknown or out of range.
    #[error("{file}: joint '{joint}': {reason}")]
    Configuration {
        /// The model's file.
        file: PathBuf,
        /// The joint named by the configuration.
        joint: String,
        /// What is wrong with the value.
        reason: String,
    },
    /// A setting passed to sampling or construction is out of range.
    #[error("{name} = {value}: {reason}")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The range it must lie in.
        reason: String,
    },
}
