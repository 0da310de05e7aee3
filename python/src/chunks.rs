//! Work split over all cores: grasps in chunks, each chunk one rayon task, results in
//! input order, the first error (the lowest bad index) reported.

use std::ops::Range;

use rayon::prelude::*;

use crate::error::InputError;

/// Grasps per rayon task: as many as `sample` evaluates together (the paper's batch path
/// runs on a whole chunk).
pub const CHUNK: usize = 1024;

/// `f` on the chunks of `0..n`, in parallel; the results concatenated in order, or the
/// error of the first chunk that has one (each chunk stops at its first bad grasp, so it
/// is the error of the lowest bad index).
pub fn map_chunks<T: Send>(
    n: usize,
    f: impl Fn(Range<usize>) -> Result<Vec<T>, InputError> + Sync,
) -> Result<Vec<T>, InputError> {
    let parts: Vec<Result<Vec<T>, InputError>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| f(c * CHUNK..((c + 1) * CHUNK).min(n)))
        .collect();
    let mut out = Vec::with_capacity(n);
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// `f` on the chunks of `out` (`CHUNK` elements each, chunk `c` holding the results of
/// grasps `c * CHUNK..`), in parallel, each call with a scratch value made by `init` once
/// per rayon job and reused by its chunks; the error of the first chunk that has one
/// (the lowest bad index, as [`map_chunks`]).
pub fn fill_chunks<T: Send, S>(
    out: &mut [T],
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, Range<usize>, &mut [T]) -> Result<(), InputError> + Sync + Send,
) -> Result<(), InputError> {
    let parts: Vec<Result<(), InputError>> = out
        .par_chunks_mut(CHUNK)
        .enumerate()
        .map_init(init, |scratch, (c, o)| {
            f(scratch, c * CHUNK..c * CHUNK + o.len(), o)
        })
        .collect();
    parts.into_iter().collect()
}
