//! The verdict-only fast paths give exactly the verdicts of the traced tests.

mod common;

use common::*;
use trigrasp_core::*;

#[test]
fn paper_verdict_and_wrench_verdict_match_the_full_tests_on_200000_grasps() {
    let mut counts = [0usize; 3];
    for g in mixed(41, 200_000) {
        let p = paper_verdict(&g);
        assert_eq!(p, paper_test(&g).verdict, "{g:?}");
        assert_eq!(wrench_verdict(&g), wrench_test(&g).verdict, "{g:?}");
        counts[p as usize] += 1;
    }
    // Both verdicts occur in quantity; marginal ones come from the hand-built cases.
    assert!(
        counts.iter().filter(|&&n| n > 10_000).count() >= 2,
        "{counts:?}"
    );
}

#[test]
fn fast_paths_agree_on_exactly_marginal_and_degenerate_grasps() {
    let f = friction(10.0);
    let cases = [
        // Three contacts on one edge pushing the same way.
        [
            contact(0.0, 0.0, 0.0, 1.0),
            contact(1.0, 0.0, 0.0, 1.0),
            contact(2.0, 0.0, 0.0, 1.0),
        ],
        // Two antipodal contacts on parallel edges, the third on the line between them.
        [
            contact(0.0, 0.0, 0.0, 1.0),
            contact(0.0, 2.0, 0.0, -1.0),
            contact(1.0, 1.0, -1.0, 0.0),
        ],
        // Coincident contacts.
        [
            contact(1.0, 0.0, 0.0, 1.0),
            contact(1.0, 0.0, 0.0, 1.0),
            contact(1.0, 2.0, 0.0, -1.0),
        ],
    ];
    for c in cases {
        let g = Grasp::new(c, f);
        assert_eq!(paper_verdict(&g), paper_test(&g).verdict, "{g:?}");
        assert_eq!(wrench_verdict(&g), wrench_test(&g).verdict, "{g:?}");
    }
}
