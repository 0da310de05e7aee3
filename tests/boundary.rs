//! Contacts on the boundary (issue 14.9): a contact off the boundary is an error naming
//! the tolerance, the nearest boundary point and its edge; contacts can be given as
//! `{ edge = i, t = s }`; messages count vertices and edges from 1, in the order the
//! scenario lists them.

use trigrasp::input::Scenario;

const H: &str = "2.598076211353316";

fn scenario(vertices: &str, contacts: &str) -> Result<Scenario, String> {
    let text = format!(
        "name = \"b\"\n[object]\nvertices = {vertices}\n[friction]\nhalf_angle_deg = 10.0\n\
         [[grasps]]\ncontacts = {contacts}\n"
    );
    Scenario::parse(&text, "b.toml").map_err(|e| e.to_string())
}

fn trapezoid() -> String {
    format!("[[0.0, 0.0], [6.0, 0.0], [4.5, {H}], [1.5, {H}]]")
}

#[test]
fn a_contact_off_the_boundary_names_the_tolerance_the_nearest_point_and_edge() {
    let e = scenario(
        &trapezoid(),
        &format!("[[1.5, 0.0], [4.5, 0.01], [3.0, {H}]]"),
    )
    .unwrap_err();
    assert!(e.contains("[[grasps]] #1 contact 2"), "{e}");
    assert!(e.contains("0.01 from it"), "{e}");
    assert!(e.contains("tolerance 6.538348415e-9"), "{e}");
    assert!(
        e.contains("nearest boundary point is (4.5, 0) on edge 1 (vertex 1 to vertex 2)"),
        "{e}"
    );
}

#[test]
fn contacts_can_be_given_by_edge_and_parameter() {
    let by_point = scenario(
        &trapezoid(),
        &format!("[[1.5, 0.0], [4.5, 0.0], [3.0, {H}]]"),
    )
    .unwrap();
    let by_edge = scenario(
        &trapezoid(),
        "[{ edge = 1, t = 0.25 }, { edge = 1, t = 0.75 }, { edge = 3, t = 0.5 }]",
    )
    .unwrap();
    for (a, b) in by_point.grasps[0]
        .contacts
        .iter()
        .zip(&by_edge.grasps[0].contacts)
    {
        assert!((a.point - b.point).norm() < 1e-12, "{a:?} {b:?}");
        assert_eq!(a.normal, b.normal);
    }
    let e = scenario(
        &trapezoid(),
        "[{ edge = 5, t = 0.5 }, [4.5, 0.0], [1.0, 0.0]]",
    )
    .unwrap_err();
    assert!(e.contains("edges are 1 to 4"), "{e}");
    let e = scenario(
        &trapezoid(),
        "[{ edge = 1, t = 0.0 }, [4.5, 0.0], [1.0, 0.0]]",
    )
    .unwrap_err();
    assert!(e.contains("strictly between 0 and 1"), "{e}");
    let e = scenario(
        &trapezoid(),
        "[{ edge = 1, s = 0.5 }, [4.5, 0.0], [1.0, 0.0]]",
    )
    .unwrap_err();
    assert!(e.contains("{ edge = i, t = s }"), "{e}");
}

#[test]
fn edges_and_vertices_are_counted_from_1_in_the_listed_order() {
    // Listed clockwise: the polygon is stored counter-clockwise, messages follow the file.
    let clockwise = format!("[[0.0, 0.0], [1.5, {H}], [4.5, {H}], [6.0, 0.0]]");
    let g = scenario(
        &clockwise,
        "[{ edge = 4, t = 0.25 }, { edge = 4, t = 0.75 }, { edge = 2, t = 0.5 }]",
    )
    .unwrap();
    let c = &g.grasps[0].contacts;
    assert!(
        (c[0].point.x - 4.5).abs() < 1e-12 && c[0].normal.y == 1.0,
        "{c:?}"
    );
    assert!(
        (c[2].point.x - 3.0).abs() < 1e-12 && c[2].normal.y == -1.0,
        "{c:?}"
    );
    let e = scenario(&clockwise, &format!("[[6.0, 0.0], [4.5, 0.0], [3.0, {H}]]")).unwrap_err();
    assert!(e.contains("at vertex 4 (6, 0)"), "{e}");
    let e = scenario(&clockwise, "[[3.0, -1.0], [4.5, 0.0], [1.0, 0.0]]").unwrap_err();
    assert!(e.contains("on edge 4 (vertex 4 to vertex 1)"), "{e}");
    let bow = scenario(
        "[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]",
        "[[0.5, 0.5], [1.0, 0.5], [0.5, 1.0]]",
    )
    .unwrap_err();
    assert!(bow.contains("edges 1 and 3 intersect"), "{bow}");
}
