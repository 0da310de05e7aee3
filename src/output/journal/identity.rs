//! What makes two runs the same run, and the hash that names it.

use serde::{Deserialize, Serialize};

/// What makes two runs the same run: the tool version, the command, and every input that
/// changes what is written (a hash of the scenario file's bytes, the seed, the counts,
/// the physics). A run can only be resumed by the same identity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// `trigrasp`'s version.
    pub version: String,
    /// The command (`validate`, `sweep`).
    pub command: String,
    /// The command's parameters (any JSON; object keys are sorted, so it is canonical).
    pub params: serde_json::Value,
}

impl RunIdentity {
    /// The identity of `command` with `params`, for this version of the tool.
    ///
    /// ```
    /// let a = trigrasp::output::journal::RunIdentity::new("validate", serde_json::json!({"seed": 1}));
    /// let b = trigrasp::output::journal::RunIdentity::new("validate", serde_json::json!({"seed": 2}));
    /// assert_ne!(a.hash(), b.hash());
    /// ```
    pub fn new(command: &str, params: serde_json::Value) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            command: command.to_string(),
            params,
        }
    }

    /// FNV-1a (64 bit) of the canonical JSON of the identity, as 16 hex digits.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        format!("{:016x}", fnv1a64(text.as_bytes()))
    }

    /// The first thing that differs from `other`, for an error message.
    pub(crate) fn difference(&self, other: &RunIdentity) -> String {
        if self.version != other.version {
            return format!("trigrasp version {} vs {}", other.version, self.version);
        }
        if self.command != other.command {
            return format!("command {} vs {}", other.command, self.command);
        }
        if let (Some(a), Some(b)) = (self.params.as_object(), other.params.as_object()) {
            for (k, v) in a {
                if b.get(k) != Some(v) {
                    return k.to_string();
                }
            }
            for k in b.keys() {
                if !a.contains_key(k) {
                    return k.to_string();
                }
            }
        }
        "parameters".into()
    }
}

/// FNV-1a, 64 bit: a stable, dependency-free hash for identities (not for security).
///
/// ```text
/// h = 0xcbf29ce484222325;  for each byte b:  h = (h ^ b) · 0x100000001b3  (mod 2^64)
/// ```
///
/// ```
/// assert_eq!(trigrasp::output::journal::fnv1a64(b""), 0xcbf29ce484222325);
/// assert_eq!(trigrasp::output::journal::fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
/// ```
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
