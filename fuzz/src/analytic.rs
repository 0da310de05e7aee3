//! The `polygon` and `analytic` targets: arbitrary doubles into the core.

use nalgebra::{Point2, Vector2};
use trigrasp_core::{
    check_grasp_range, critical_half_angle_deg, ferrari_canny, paper_measure, paper_test,
    wrench_test, Contact, Friction, Grasp, Polygon, TorqueFrame, Verdict,
};

use crate::Mutator;

/// Builds a polygon from arbitrary doubles; a finding when a polygon is accepted with a
/// non-finite area, perimeter, extent or centroid.
pub fn polygon_case(m: &mut Mutator) -> Result<(), String> {
    let n = 3 + m.below(6);
    let scale = if m.below(4) == 0 { m.float() } else { 1.0 };
    let v: Vec<Point2<f64>> = (0..n)
        .map(|_| {
            if m.below(3) == 0 {
                Point2::new(m.float(), m.float())
            } else {
                Point2::new(m.uniform() * scale, m.uniform() * scale)
            }
        })
        .collect();
    if let Ok(p) = Polygon::new(v.clone()) {
        let c = p.centroid();
        let ok = [p.area(), p.perimeter(), p.extent(), c.x, c.y]
            .iter()
            .all(|x| x.is_finite());
        if !ok || p.area() <= 0.0 {
            return Err(format!("accepted polygon with bad derived values: {v:?}"));
        }
        // Every contact it gives is in the exact range.
        let s = m.uniform() * p.perimeter();
        if let (Ok(c), Ok(f)) = (p.contact_at_arc(s), Friction::from_half_angle_deg(10.0)) {
            if check_grasp_range(&Grasp::new([c, c, c], f)).is_err() {
                return Err(format!("contact of a valid polygon out of range: {v:?}"));
            }
        }
    }
    Ok(())
}

/// Runs both tests and the measures on an arbitrary grasp; a finding (`Err`) when a
/// measure is NaN, when the critical angle contradicts the verdict, or when a verdict
/// changes under an exact power-of-two scaling that keeps the grasp in range. A grasp on
/// which the paper's method and the exact test disagree is recorded (`Ok(Some(..))`):
/// the README documents why the paper's method is wrong on some free-contact grasps.
pub fn analytic_case(m: &mut Mutator) -> Result<Option<String>, String> {
    let contact = |m: &mut Mutator| {
        let p = Point2::new(m.float(), m.float());
        let n = Vector2::new(m.float(), m.float());
        Contact::new(p, n).ok()
    };
    let (Some(a), Some(b), Some(c)) = (contact(m), contact(m), contact(m)) else {
        return Ok(None);
    };
    let deg = match m.below(4) {
        0 => 1e-9,
        1 => 90.0 - 1e-9,
        _ => 0.5 + m.uniform() * 89.0,
    };
    let Ok(f) = Friction::from_half_angle_deg(deg) else {
        return Ok(None);
    };
    let g = Grasp::new([a, b, c], f);
    if check_grasp_range(&g).is_err() {
        return Ok(None);
    }
    let paper = paper_test(&g);
    let wrench = wrench_test(&g);
    let alpha = paper_measure(&g, &paper).alpha_deg;
    let critical = critical_half_angle_deg(&g);
    let eps = ferrari_canny(&g, &TorqueFrame::default());
    if alpha.is_nan() || critical.is_nan() || eps.l1.is_nan() || eps.linf.is_nan() {
        return Err(format!("NaN measure on {g:?}"));
    }
    // The critical angle is a rounded root of a cubic; probes stop at
    // MAX_PROBED_HALF_ANGLE_DEG, so compare below it, with a tolerance.
    if wrench.verdict == Verdict::ForceClosure
        && deg < trigrasp_core::MAX_PROBED_HALF_ANGLE_DEG - 1e-6
        && critical > deg + 1e-6
    {
        return Err(format!(
            "force closure at {deg}° but critical {critical}°: {g:?}"
        ));
    }
    // Exact invariance: scaling every point by 2^k changes no sign.
    let k = [-300, -7, 3, 300][m.below(4)];
    let s = 2f64.powi(k);
    let scaled = Grasp::new(
        g.contacts.map(|c| Contact {
            point: Point2::new(c.point.x * s, c.point.y * s),
            normal: c.normal,
        }),
        f,
    );
    let exact = scaled
        .contacts
        .iter()
        .zip(&g.contacts)
        .all(|(x, y)| x.point.x / s == y.point.x && x.point.y / s == y.point.y);
    // The paper's crossing points are rounded, and rounding of subnormals is not
    // scale-free: its verdict is compared only on normal coordinates.
    let normal = g.contacts.iter().all(|c| {
        [c.point.x, c.point.y]
            .iter()
            .all(|x| *x == 0.0 || x.is_normal())
    });
    if exact && check_grasp_range(&scaled).is_ok() {
        let (p2, w2) = (paper_test(&scaled).verdict, wrench_test(&scaled).verdict);
        if (normal && p2 != paper.verdict) || w2 != wrench.verdict {
            return Err(format!(
                "verdict changed under scaling by 2^{k}: paper {} -> {p2}, wrench {} -> {w2}: {g:?}",
                paper.verdict, wrench.verdict
            ));
        }
    }
    if paper.verdict != wrench.verdict {
        return Ok(Some(format!(
            "paper {} vs wrench {} (margin {}): {g:?}",
            paper.verdict, wrench.verdict, wrench.margin
        )));
    }
    Ok(None)
}
