//! Where the paper's test is silent: the degenerate grasps its construction does not
//! consider, and what this implementation does there.

/// Where the paper's construction is silent (it assumes three distinct contacts and a
/// candidate point apart from the contact it is tested at), and what this implementation
/// does there, deterministically (`docs/spec.md` §2.3).
///
/// Edge cases: only the first degeneracy is reported (coincident contacts, then three
/// distinct contacts on one line, then a candidate at its third contact); three
/// identical contacts report the pair `(0, 1)` and, every candidate being the common
/// point, get verdict `None`.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_test, Contact, Degenerate, Friction, Grasp, Verdict};
/// let c = Contact::new(Point2::new(1.0, 2.0), Vector2::new(0.0, 1.0)).unwrap();
/// let p = paper_test(&Grasp::new([c; 3], Friction::from_half_angle_deg(30.0).unwrap()));
/// assert_eq!(p.trace.degenerate, Some(Degenerate::CoincidentContacts(0, 1)));
/// assert_eq!(p.verdict, Verdict::None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Degenerate {
    /// Contacts `a < b` are the same point `P`. Disposition H is applied literally: the
    /// moments about a pivot that coincides with a contact are exactly zero, so that
    /// pivot trims nothing; the four edge lines of the pair `(a, b)` all pass through `P`,
    /// which is their candidate point (unless they are parallel). A candidate of a pair
    /// `(a, c)` lies on an edge line through `P` and is tested against the cone at `b`,
    /// also at `P`: where the two cones share that edge (equal normals) it is on the
    /// boundary, so (4) holds (`Marginal`), and where the edge's direction is strictly
    /// inside the double cone at `b`, (6) holds (`ForceClosure`), although no torque
    /// about `P` comes from `a` or `b`; the exact test may say less in both cases.
    CoincidentContacts(usize, usize),
    /// The three contacts are distinct and lie on one line `L` (exactly: their orientation
    /// is zero). The paper's construction is applied literally: H moves edges onto `L`,
    /// and a candidate point on `L` lies on the boundary of every double cone with an
    /// edge moved onto `L`, so (4) can hold on lines of action alone, without the
    /// forces balancing (a `Marginal` where the exact test says `None`).
    CollinearContacts,
    /// Candidate `n` (an index into [`crate::PaperTrace::candidates`]) is its third contact:
    /// `B = C_i`, so `C_iB = 0` and `Sgn(C_iB × n_i)` is `Sgn(0)` for both edges, which
    /// the paper never considers. Decided: such a candidate satisfies neither (4) nor (6)
    /// (the lines of action of `f_j` and `f_k` meeting at `C_i` say nothing about `f_i`).
    CandidateAtThirdContact(usize),
}
