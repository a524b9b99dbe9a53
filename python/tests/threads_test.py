"""The image is the same for any thread count, and a render lets other Python threads run."""

import os
import threading
import time

import numpy as np

import phong
from phong_test_support import SCENES


def test_one_and_two_threads_give_the_same_bits():
    scene = phong.load(os.path.join(SCENES, "showcase.json"))
    one = phong.render(scene, width=96, height=72, samples=2, threads=1, layers=True)
    two = phong.render(scene, width=96, height=72, samples=2, threads=2, layers=True)
    for name in one:
        assert one[name].tobytes() == two[name].tobytes(), name
    assert np.unique(one["id"]).size > 3  # several objects in view: a real scene


def test_the_gil_is_released_while_rendering():
    """A thread that only counts runs during the render: the ticks it records fall inside the
    render's interval. Holding the GIL, the render would leave it no tick there at all."""
    scene = phong.load(os.path.join(SCENES, "showcase.json"))
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        time.sleep(0.05)
        start = time.monotonic()
        phong.render(scene, width=320, height=240, samples=3, threads=1)
        end = time.monotonic()
    finally:
        stop.set()
        counter.join()
    assert end - start > 0.1, "the render is too quick to tell"
    inside = [t for t in ticks if start + 0.2 * (end - start) < t < end - 0.2 * (end - start)]
    assert len(inside) >= 10, f"{len(inside)} ticks in the middle of a {end - start:.2f} s render"
