"""Arrays are read in place whatever their strides, and the GIL is released."""

import threading

import numpy as np

import trigrasp as tg


def test_float64_arrays_are_not_copied_and_strides_do_not_change_results():
    p, n = tg.random_grasps(tg.Polygon.trapezoid(), 4000, seed=4)
    assert tg._floats("points", p) is p
    expected = tg.verdicts(p, n, 10.0)
    # Every other grasp, fingers reversed: a strided view, read without a copy.
    view_p, view_n = p[::2, ::-1], n[::2, ::-1]
    assert not view_p.flags.c_contiguous and tg._floats("points", view_p) is view_p
    assert np.array_equal(tg.verdicts(view_p, view_n, 10.0), expected[::2])
    fortran_p, fortran_n = np.asfortranarray(p), np.asfortranarray(n)
    assert np.array_equal(tg.verdicts(fortran_p, fortran_n, 10.0, method="paper"), tg.verdicts(p, n, 10.0, method="paper"))
    m = tg.measures(view_p, view_n, np.full(len(view_p), 10.0)[::-1], ref=np.zeros((2000, 2))[:, ::-1])
    assert np.array_equal(m["wrench"], expected[::2])


def test_the_gil_is_released_during_a_call():
    p, n = tg.random_grasps(tg.Polygon.trapezoid(), 20_000, seed=1)
    done = threading.Event()
    worker = threading.Thread(target=lambda: (tg.measures(p, n, 10.0), done.set()))
    spins = 0
    worker.start()
    while not done.is_set():
        spins += 1  # runs only while the worker's native call does not hold the GIL
    worker.join()
    # Held, the loop would get at most a few switch intervals; released, it spins freely.
    assert spins > 10_000


def test_contiguous_and_strided_reads_refuse_the_same_first_bad_grasp():
    """C-contiguous arrays are read eight grasps at a time; a strided copy of the same numbers
    is read one element at a time: the same verdicts and the same first error, wherever the
    bad grasp falls in a lane or a chunk of 1024."""
    p, n = tg.random_grasps(tg.Polygon.trapezoid(), 3000, seed=7)
    rng = np.random.default_rng(7)

    def strided(a):
        s = np.empty((a.shape[0], a.shape[1], 2 * a.shape[2]))[:, :, ::2]
        s[...] = a
        return s

    def outcome(pp, nn, h):
        try:
            return tg.verdicts(pp, nn, h, method="both")
        except ValueError as e:
            return str(e)

    for i in [0, 7, 8, 1023, 1024, 2999, *rng.integers(0, 3000, 8)]:
        for spoil in range(5):
            bp, bn, h = p.copy(), n.copy(), np.full(len(p), 10.0)
            later = min(i + 1 + int(rng.integers(0, 9)), len(p) - 1)
            for k in (i, later):  # two bad grasps: the first is reported
                f, c = int(rng.integers(0, 3)), int(rng.integers(0, 2))
                if spoil == 0:
                    bp[k, f, c] = [np.nan, np.inf, -np.inf][k % 3]
                elif spoil == 1:
                    bn[k, f] = 0.0
                elif spoil == 2:
                    bn[k, f, c] = np.nan
                elif spoil == 3:
                    h[k] = 90.0
                else:
                    bp[k, f] = 1e101
            a, b = outcome(bp, bn, h), outcome(strided(bp), strided(bn), h[::-1].copy()[::-1])
            assert isinstance(a, str) and a == b, (i, spoil, a, b)
    good_p, good_n = outcome(p, n, 10.0), outcome(strided(p), strided(n), 10.0)
    assert all(np.array_equal(x, y) for x, y in zip(good_p, good_n))
