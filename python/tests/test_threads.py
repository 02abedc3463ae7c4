"""The GIL is released while rendering; renders in threads; Ctrl-C stops a render."""

import _thread
import signal
import threading
import time

import numpy as np
import pytest

import raggio


def long_scene():
    # Many small tiles of cheap pixels: a render of several seconds that can stop
    # after any tile.
    return raggio.load_dict({
        "image": {"width": 1600, "height": 1200, "pixel_size": 0.125, "samples": 64},
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 50,
                     "material": {"type": "flat", "color": [1, 0, 0]}}],
    })


def test_gil_is_released_during_a_render(lit_file):
    s = raggio.load_file(lit_file)
    counter = 0
    stop = threading.Event()

    def count():
        nonlocal counter
        while not stop.is_set():
            counter += 1

    # Baseline: how far the counter gets while this thread sleeps (GIL free).
    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    img = raggio.render(s, width=960, spp=16, threads=1)
    elapsed = time.perf_counter() - start
    stop.set()
    t.join()
    assert img.shape == (640, 960, 3)
    assert elapsed > 0.2, "the render is long enough to tell"
    # Holding the GIL, the render would let the counter run only in the watcher's brief
    # switches; released, it counts freely (millions per second).
    assert counter > 100_000 * elapsed, (counter, elapsed)


def test_concurrent_renders_equal_sequential_ones(root, lit_file):
    a_scene = raggio.load_file(lit_file)
    b_scene = raggio.load_file(root / "scenes/seed/multiple-objects-lit.toml")
    want = [raggio.render(a_scene, width=240, seed=3), raggio.render(b_scene, width=100, spp=4)]
    got = [None, None]
    errors = []

    def run(i, fn):
        try:
            got[i] = fn()
        except Exception as e:  # reported below, not lost in the thread
            errors.append(e)

    threads = [
        threading.Thread(target=run, args=(0, lambda: raggio.render(a_scene, width=240, seed=3))),
        threading.Thread(target=run, args=(1, lambda: raggio.render(b_scene, width=100, spp=4))),
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for g, w in zip(got, want):
        assert g.tobytes() == w.tobytes()


def test_scenes_load_in_worker_threads(root):
    out = [None] * 4

    def load(i):
        out[i] = raggio.load_file(root / "scenes/seed/single-sphere.toml")

    threads = [threading.Thread(target=load, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(s is not None and s.width == 200 for s in out)


@pytest.fixture
def sigint_raises():
    """SIGINT raising KeyboardInterrupt, as in an interactive Python. A shell that
    starts a job in the background without job control (as a CI runner may) leaves
    SIGINT ignored; Python then installs no handler of its own, and
    `_thread.interrupt_main` does nothing (its documentation says so)."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_keyboard_interrupt_stops_a_render(sigint_raises):
    s = long_scene()
    fired = []

    def interrupt():
        fired.append(time.perf_counter())
        _thread.interrupt_main()

    seen = []
    timer = threading.Timer(0.5, interrupt)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        raggio.render(s, threads=2, progress=lambda d, t: seen.append((d, t)))
    end = time.perf_counter()
    timer.join()
    latency = end - fired[0]
    print(f"\nRESULT interrupt_latency_s={latency:.3f} (render stopped after {end - start:.2f} s)")
    assert latency < 1.0, latency
    # The render was stopped, not finished: it had tiles left.
    done, total = seen[-1]
    assert 0 < done < total, seen[-1]


def test_interrupt_in_a_thread_render_does_not_break_the_next(sigint_raises):
    s = long_scene()
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        raggio.render(s)
    timer.join()
    img = raggio.render(s, width=32, spp=1)
    assert img.shape == (24, 32, 3) and np.isfinite(img).all()
