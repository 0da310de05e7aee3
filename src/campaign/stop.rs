//! Work that a stop (SIGINT, SIGTERM) cuts short between items, not after a whole batch.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

/// `f` of each item, in parallel, in item order (rayon's `collect` keeps it), up to the first item not begun when
/// `stop` became true: the items under way (one per thread) are finished, the rest of
/// the batch is skipped and left for a resume.
///
/// Edge cases: all of them when `stop` stays false; none when it is already true.
pub(crate) fn until_stopped<I, T, F>(items: I, stop: &AtomicBool, f: F) -> Vec<T>
where
    I: ParallelIterator,
    F: Fn(I::Item) -> T + Sync + Send,
    T: Send,
{
    let all: Vec<Option<T>> = items
        .map(|item| (!stop.load(Ordering::SeqCst)).then(|| f(item)))
        .collect();
    all.into_iter().map_while(|t| t).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stop_keeps_the_items_before_the_first_one_not_begun() {
        let stop = AtomicBool::new(false);
        assert_eq!(
            until_stopped((0..5).into_par_iter(), &stop, |i| i * 2),
            [0, 2, 4, 6, 8]
        );
        // Item 2 asks for the stop: it finishes, items begun after it are skipped, and
        // the result ends at the first skipped item (whatever ran later on other threads).
        let got = until_stopped((0..1000).into_par_iter(), &stop, |i| {
            if i == 2 {
                stop.store(true, Ordering::SeqCst);
            }
            i
        });
        assert!(got.len() >= 3 && got.len() < 1000, "{}", got.len());
        assert!(got.iter().enumerate().all(|(k, &i)| k == i));
        assert!(until_stopped((0..5).into_par_iter(), &stop, |i| i).is_empty());
    }
}
