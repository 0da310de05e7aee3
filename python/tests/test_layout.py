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
