//! The paper's verdict for many grasps at once: structure-of-arrays lanes, the floating-
//! point filters of [`BATCH_LANES`] grasps side by side, exact scalar code per lane where
//! they cannot decide.
// Lane loops index several arrays by the same lane index: that is what vectorises.
#![allow(clippy::needless_range_loop)]

mod candidates;
mod classes;
mod cones;
mod source;
mod survivors;
mod table;

use crate::batch_body::{compiled_copies, Body};
use crate::{FrictionCone, Grasp, GraspColumns, Verdict, VerdictsLengthError};
use cones::ContactLanes;
use source::GraspSource;
use survivors::Survivors;

/// How many grasps the batch path evaluates side by side (8 doubles: four SSE2
/// registers, two AVX2 registers, one AVX-512 register).
pub const BATCH_LANES: usize = 8;

/// One value per lane.
pub(crate) type Lane<T> = [T; BATCH_LANES];

/// The paper's verdicts of many grasps: `out[n]` is [`crate::paper_verdict`]`(&grasps[n])`,
/// bit for bit, computed [`BATCH_LANES`] grasps at a time.
///
/// ```text
/// 1. the 12 moment signs of the untrimmed cones and the orientation of the contacts,
///    every lane at once (filters only)
/// 2. what disposition H does, looked up from those 13 signs in a table built at
///    compile time from `dispose`'s own rules (every sign H asks for is one of them, see
///    `table`). Emptied → none (most random grasps end here).
/// 3. the grasps H did not empty, queued (index and signs) and, eight at a time,
///    rebuilt into full lanes with the cones H left: the 12 candidate points and
///    inequalities (4), (6), every lane at once (what the tags decide about each
///    candidate read from a second compile-time table, `classes`, by the same signs).
/// A lane with a sign the filters cannot decide is decided by the scalar test.
/// The body is compiled three times (baseline, AVX2, AVX-512), one chosen at run time.
/// ```
///
/// Every sign used is exact (a lane filter decides only what is certain, see the
/// predicate kernel; everything else goes to the scalar code), so the verdicts are those
/// of the scalar test; `core/tests/batch.rs` checks them on a million grasps. Nothing is
/// allocated.
///
/// Panics if `out` and `grasps` differ in length (a caller's bug, not an input error).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_verdict, paper_verdicts, Contact, Friction, Grasp, Verdict};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)], f);
/// let one_side = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// let grasps = [fig8a, one_side, fig8a];
/// let mut out = [Verdict::None; 3];
/// paper_verdicts(&grasps, &mut out);
/// assert_eq!(out, [Verdict::ForceClosure, Verdict::None, Verdict::ForceClosure]);
/// assert!(grasps.iter().zip(out).all(|(g, v)| paper_verdict(g) == v));
/// ```
pub fn paper_verdicts(grasps: &[Grasp], out: &mut [Verdict]) {
    assert_eq!(grasps.len(), out.len(), "one verdict per grasp");
    run_grasps(Body::best(), grasps, out);
}

/// [`paper_verdicts`] reading [`GraspColumns`]: `out[n]` is
/// [`crate::paper_verdict`]`(&grasps.grasp(n).unwrap())`, bit for bit.
///
/// ```text
/// the same stages and the same compiled copies as paper_verdicts; the stage-1 lanes are
/// loaded straight from the columns (one load per column and 8 grasps, the friction's
/// sine and cosine broadcast when the set has one friction) instead of being gathered
/// from 128-byte grasps; a lane the filters cannot decide gets the scalar verdict of the
/// grasp rebuilt from the columns, identical to the one pushed
/// ```
///
/// Nothing is allocated.
///
/// Edge cases: an empty set gives no verdicts; `out` of another length than the set is
/// refused with [`VerdictsLengthError`] (and `out` is left as it was).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_verdicts_columns, Contact, Friction, Grasp, GraspColumns, Verdict};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)], f);
/// let one_side = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// let set = GraspColumns::from_grasps(&[fig8a, one_side, fig8a]);
/// let mut out = [Verdict::Marginal; 3];
/// paper_verdicts_columns(&set, &mut out)?;
/// assert_eq!(out, [Verdict::ForceClosure, Verdict::None, Verdict::ForceClosure]);
/// assert!(paper_verdicts_columns(&set, &mut out[..2]).is_err());
/// # Ok::<(), trigrasp_core::VerdictsLengthError>(())
/// ```
pub fn paper_verdicts_columns(
    grasps: &GraspColumns,
    out: &mut [Verdict],
) -> Result<(), VerdictsLengthError> {
    if grasps.len() != out.len() {
        return Err(VerdictsLengthError {
            grasps: grasps.len(),
            verdicts: out.len(),
        });
    }
    run_columns(Body::best(), grasps, out);
    Ok(())
}

/// What stages 1 and 2 alone say about one grasp (the scalar [`crate::paper_verdict`]
/// asks this first).
// Made once per call and taken apart at once, on the stack: boxing would allocate.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Filtered {
    /// Every sign H needs is decided, and H empties a cone: verdict none.
    Emptied,
    /// Every sign H needs is decided: the cones H leaves, as [`crate::dispose`] leaves
    /// them (the table's edges, see [`table::Disposition::cones`]).
    Cones([FrictionCone; 3]),
    /// A sign H needs is undecided: the exact steps decide.
    Undecided,
}

/// Stages 1 and 2 for one grasp: its moment signs and orientation by the lane filters
/// (one lane), then disposition H from the table.
#[inline]
pub(crate) fn dispose_by_filters(grasp: &Grasp) -> Filtered {
    let first = ContactLanes::<1>::of(std::slice::from_ref(grasp)).first_pass();
    if first.scalar[0] {
        return Filtered::Undecided;
    }
    if !first.survives[0] {
        return Filtered::Emptied;
    }
    match table::DISPOSITIONS[first.code[0] as usize].cones(grasp) {
        Some(cones) => Filtered::Cones(cones),
        None => Filtered::Undecided,
    }
}

compiled_copies!(run_grasps, &[Grasp], verdicts::<[Grasp]>);
compiled_copies!(run_columns, &GraspColumns, verdicts::<GraspColumns>);

/// The body of [`paper_verdicts`] and [`paper_verdicts_columns`], inlined into each
/// compiled variant (`out` has one verdict per grasp).
#[inline(always)]
fn verdicts<S: GraspSource + ?Sized>(grasps: &S, out: &mut [Verdict]) {
    let mut survivors = Survivors::default();
    let len = grasps.count();
    if let Some(grasps) = grasps.as_grasps() {
        return verdicts_of_grasps(grasps, survivors, out);
    }
    // Whole chunks and the tail at call sites of their own, so that whole lanes are
    // single loads from the columns (lanes assembled piece by piece and read back at
    // once stall the vector loads).
    let whole = len - len % BATCH_LANES;
    for base in (0..whole).step_by(BATCH_LANES) {
        let lanes = grasps.contact_lanes(base);
        chunk(grasps, &lanes, base, BATCH_LANES, &mut survivors, out);
    }
    if whole < len {
        let lanes = grasps.tail_lanes(whole);
        chunk(grasps, &lanes, whole, len - whole, &mut survivors, out);
    }
    while survivors.pending() {
        survivors.decide(grasps, out);
    }
}

/// [`verdicts`] of grasp structs, the loop as it was before columns (the columns' loop,
/// a call site for whole chunks and one for the tail, measured about 0.5 ns per grasp
/// slower on structs, whose lanes are gathered anyway).
#[inline(always)]
fn verdicts_of_grasps(grasps: &[Grasp], mut survivors: Survivors, out: &mut [Verdict]) {
    for (n, chunk) in grasps.chunks(BATCH_LANES).enumerate() {
        let base = n * BATCH_LANES;
        let lanes: ContactLanes = ContactLanes::of(chunk);
        let first = lanes.first_pass();
        let mut undecided = false;
        for (l, &scalar) in first.scalar.iter().enumerate().take(chunk.len()) {
            out[base + l] = Verdict::None;
            undecided |= scalar;
        }
        survivors.push(&first, base, chunk.len(), grasps, out);
        if undecided {
            for (l, grasp) in chunk.iter().enumerate() {
                if first.scalar[l] {
                    out[base + l] = crate::paper_verdict_unfiltered(grasp);
                }
            }
        }
    }
    while survivors.pending() {
        survivors.decide(grasps, out);
    }
}

/// Stages 1 and 2 of the `n` grasps from `base` on, whose lanes are `lanes`: verdict
/// none, or queued for the candidate stage, or the scalar verdict.
#[inline(always)]
fn chunk<S: GraspSource + ?Sized>(
    grasps: &S,
    lanes: &ContactLanes,
    base: usize,
    n: usize,
    survivors: &mut Survivors,
    out: &mut [Verdict],
) {
    let first = lanes.first_pass();
    let mut undecided = false;
    for (l, &scalar) in first.scalar.iter().enumerate().take(n) {
        out[base + l] = Verdict::None;
        undecided |= scalar;
    }
    survivors.push(&first, base, n, grasps, out);
    if undecided {
        for l in 0..n {
            if first.scalar[l] {
                out[base + l] = grasps.scalar_verdict(base + l);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper_verdict;

    /// Every compiled copy of the body this CPU can run gives the scalar verdicts (the
    /// public function takes only the best one).
    #[test]
    fn every_body_matches_the_scalar_test() {
        let grasps = crate::batch_body::tests::grasps(0x9e37_79b9_7f4a_7c15, (1.0, 60.0));
        let scalar: Vec<Verdict> = grasps.iter().map(paper_verdict).collect();
        // The columns with a friction per grasp, and those of the grasps at 10° alone (one
        // friction for the set).
        let each = GraspColumns::from_grasps(&grasps);
        let at_10: Vec<Grasp> = grasps.iter().step_by(2).copied().collect();
        let one = GraspColumns::from_grasps(&at_10);
        assert!(each.one_friction().is_none() && one.one_friction().is_some());
        for body in Body::ALL.into_iter().filter(|b| b.supported()) {
            let mut out = vec![Verdict::Marginal; grasps.len()];
            run_grasps(body, &grasps[..], &mut out);
            for ((g, a), b) in grasps.iter().zip(&out).zip(&scalar) {
                assert_eq!(a, b, "{body:?} {g:?}");
            }
            let mut out = vec![Verdict::Marginal; grasps.len()];
            run_columns(body, &each, &mut out);
            for ((g, a), b) in grasps.iter().zip(&out).zip(&scalar) {
                assert_eq!(a, b, "columns, {body:?} {g:?}");
            }
            let mut out = vec![Verdict::Marginal; at_10.len()];
            run_columns(body, &one, &mut out);
            for ((g, a), b) in at_10.iter().zip(&out).zip(scalar.iter().step_by(2)) {
                assert_eq!(a, b, "columns at 10°, {body:?} {g:?}");
            }
        }
    }
}
