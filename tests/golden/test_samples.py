"""The samples' frames: golden images plus probes of what a person checks at a glance
(README.md's samples table says what a correct frame shows)."""

import numpy as np
import pytest



def test_color_triangle(matches_golden, sample):
    img = sample("color_triangle")
    matches_golden(img, "color_triangle", 2)
    # probes of book 1's coloured triangles: left triangle (50,240)-(170,120)-(290,240) solid red,
    # right one (350,240)-(470,120)-(590,240) blended, centroid about (85,85,85); white around
    assert tuple(img[200, 170, :3]) == (255, 0, 0)
    assert tuple(img[235, 60, :3]) == (255, 0, 0) and tuple(img[235, 280, :3]) == (255, 0, 0)
    assert tuple(img[20, 20, :3]) == (255, 255, 255) and tuple(img[300, 320, :3]) == (255, 255, 255)
    assert np.abs(img[200, 470, :3].astype(int) - 85).max() <= 6
    assert img[238, 353, 0] > 220 and img[125, 470, 1] > 220 and img[238, 587, 2] > 220


def test_color_cube(matches_golden, sample):
    img = sample("color_cube")
    matches_golden(img, "color_cube", 2)
    # the lecture's colour cube: background 0xEEEEEE; nearest edge black at the top (about
    # (417, 279)), white at the bottom (about (415, 406)); cyan corner about (387, 208)
    assert tuple(img[10, 10, :3]) == (0xEE, 0xEE, 0xEE)
    assert img[282, 414, :3].max() < 40
    assert img[398, 414, :3].min() > 215
    c = img[213, 388, :3].astype(int)
    assert c[0] < 60 and c[1] > 190 and c[2] > 190
