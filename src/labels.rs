//! The words of the settings every stage shares: one text form per setting enum (the label the
//! command line accepts, the report writes and experiment files read, generated from one table
//! per enum so the three never drift apart), the error of a setting out of its range, and counted
//! nouns for messages.

/// `1 body`, `2 bodies`: a count and its noun, for messages and summaries.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A label that names no variant.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{what} '{value}': expected one of {expected}")]
#[non_exhaustive]
pub struct LabelError {
    /// What was being read (for instance `rule`).
    pub what: &'static str,
    /// The text given.
    pub value: String,
    /// The accepted labels, comma-separated.
    pub expected: String,
}

/// A setting out of its range, whichever stage refuses it: `mu = -1: must be finite and ≥ 0`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{name} = {value}: {reason}")]
#[non_exhaustive]
pub struct SettingError {
    /// The setting (for instance `spacing`).
    pub name: &'static str,
    /// Its value, as written in the message.
    pub value: String,
    /// The range it must lie in, or why the value cannot be used.
    pub reason: String,
}

/// Implements `label`, `ALL`, `Display`, `FromStr` and serde (as the label string) for a
/// field-less enum from its table of labels.
macro_rules! labelled_enum {
    ($ty:ident, $what:literal, { $($variant:ident => $label:literal),+ $(,)? }) => {
        impl $ty {
            /// Every variant, in declaration order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The label written in reports and accepted on the command line and in experiments.
            pub fn label(&self) -> &'static str {
                match self {
                    $($ty::$variant => $label),+
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.label())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::labels::LabelError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $ty::ALL
                    .iter()
                    .copied()
                    .find(|v| v.label() == s)
                    .ok_or_else(|| $crate::labels::LabelError {
                        what: $what,
                        value: s.to_string(),
                        expected: $ty::ALL
                            .iter()
                            .map(|v| v.label())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            }
        }

        $crate::labels::serde_as_text!($ty);
    };
}

/// Serializes a type as its `Display` text and reads it back through `FromStr`, so that reports,
/// experiment files and the command line share one text form.
macro_rules! serde_as_text {
    ($ty:ty) => {
        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_str(self)
            }
        }

        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = <String as serde::Deserialize>::deserialize(d)?;
                text.parse().map_err(serde::de::Error::custom)
            }
        }
    };
}

pub(crate) use labelled_enum;
pub(crate) use serde_as_text;
