//! The three-way answer of a force-closure test.

use std::fmt;
use std::str::FromStr;

/// The verdict of a force-closure test.
///
/// ```text
/// ForceClosure  the origin is in the interior of the hull of the primitive wrenches
/// Marginal      it is on the hull's boundary: equilibrium, but not force closure
/// None          it is outside: no equilibrium with these cones
/// ```
///
/// By the paper's Proposition 1, with three fingers in the plane a non-marginal
/// equilibrium is force closure, so these three cases are exhaustive.
///
/// ```
/// use trigrasp_core::Verdict;
/// assert_eq!(Verdict::ForceClosure.as_str(), "force_closure");
/// assert_eq!("marginal".parse::<Verdict>(), Ok(Verdict::Marginal));
/// assert!(Verdict::Marginal.is_equilibrium() && !Verdict::Marginal.is_force_closure());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// Force closure.
    ForceClosure,
    /// Equilibrium but not force closure.
    Marginal,
    /// Neither.
    None,
}

impl Verdict {
    /// All three, in output order.
    pub const ALL: [Verdict; 3] = [Verdict::ForceClosure, Verdict::Marginal, Verdict::None];

    /// The word used in CSV and JSON: `force_closure`, `marginal` or `none`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::ForceClosure => "force_closure",
            Verdict::Marginal => "marginal",
            Verdict::None => "none",
        }
    }

    /// Whether this is force closure.
    pub fn is_force_closure(self) -> bool {
        self == Verdict::ForceClosure
    }

    /// Whether this is an equilibrium (force closure or marginal).
    pub fn is_equilibrium(self) -> bool {
        self != Verdict::None
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The error of parsing a [`Verdict`] from text.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown verdict {0:?} (expected force_closure, marginal or none)")]
pub struct ParseVerdictError(pub String);

impl FromStr for Verdict {
    type Err = ParseVerdictError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Verdict::ALL
            .into_iter()
            .find(|v| v.as_str() == s)
            .ok_or_else(|| ParseVerdictError(s.to_string()))
    }
}
