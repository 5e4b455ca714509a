"""HAL against REF: render one scene on both devices and measure how far apart they are.

    python -m d3d9emu.compare                     # every hard case, a table on stdout
    python -m d3d9emu.compare fan_1000 slivers    # some of them
    python -m d3d9emu.compare --random 20 --seed 1 --out /tmp/cmp   # random scenes, with images
    python -m d3d9emu.compare --samples           # the programs in samples/, captured
    python -m d3d9emu.compare --list

A **scene** (``Scene``) is data: a frame size and formats, a clear, and a list of ``Draw``
records — vertex bytes with their FVF or declaration, optional indices, the primitive type,
and the device calls (SetRenderState, SetTransform, SetLight, ...) to make before the draw.
``render`` replays it on a fresh device of either type, through the public API only.
``capture`` turns any program (the samples) into such a scene by recording its draws.

The modules, each importing only those above it in this list::

    scene.py       Draw, Scene, Frame; replay and render a scene on a new device
    hard_cases.py  the hard cases (HARD_CASES, hard_case) and seeded random scenes
    coverage.py    the coverage-revealing form of a scene (below) and its decoding
    capture.py     a program's draws recorded as a scene (the device's recording hook)
    metrics.py     colour, coverage, counter and depth metrics of one scene; images
    cli.py         the command (``python -m d3d9emu.compare`` runs __main__.py -> cli.main)

What is compared
----------------
**Colour.** The scene as written, on both devices: per channel the maximum and mean absolute
error (in 1/255 steps), the share of pixels where any channel differs, the PSNR over all
channels, and the worst pixel (largest error) with both values.

**Coverage.** A colour comparison cannot tell "HAL drew this pixel with a slightly different
colour" from "HAL drew a different triangle here", so every scene is also rendered in a
*coverage-revealing* form, ``coverage_scene``:

* every draw is expanded into a plain list (TRIANGLELIST, LINELIST or POINTLIST) of its
  assembled primitives, in order, each corner in the assembled order (odd strip triangles
  reversed, fans as (k+1, k+2, 0)). Positions are copied bit for bit as float4 (XYZRHW stays
  pre-transformed, PSIZE is kept), so both devices transform, clip, cull and snap exactly what
  they did in the original scene;
* every primitive gets its own colour: its number (1, 2, ...) in the red, green and blue bytes
  of a flat-shaded D3DCOLOR, and alpha 1/255;
* the render states that decide *which pixels* (cull mode, fill mode, viewport, scissor,
  transforms, clipping, point sizes, LASTPIXEL) are left alone, while everything that decides
  *which fragments survive or what colour they get* is forced: no lighting, flat shading, no
  specular, no depth test (ZENABLE FALSE), no alpha test, all channels written, and blending
  with separate alpha: colour ONE/ZERO (the ID replaces what is there) and alpha ONE/ONE
  (1/255 is *added* per write) into an A8R8G8B8 target cleared to 0.

So each pixel of the coverage frame holds the number of the last primitive that covered it
(RGB) and how many primitives covered it (A). Both are exact integers on both devices, and a
coverage mismatch is any pixel where either differs: a pixel covered by one device and not
the other, by another primitive, or a different number of times (a crack or a double hit at a
shared edge). The hard cases expect 0.

(The count saturates at 255 writes; a Clear between draws, in captured programs, clears the
coverage too.)

**Counters.** Both devices count draws, vertices, triangles assembled / clipped / rasterized
and fragments the same way (``dev.stats``); any difference is reported.

Depth is compared too (``depth_max_lsb``: the largest difference of the stored depth values,
in units of the format's last bit).

**Vertex shaders.** A vertex shader positions its vertices in float32 on the C device's VM and
in float64 (rounded to float32 at the stage boundary) on REF, so the two can put a vertex an
ulp apart, and a pixel centre on an edge can change hands. Each device's coverage form then
takes its own shader positions (``shader_positions``), and the differences are reported apart:
``coverage_vs_ulp`` counts the pixels that differ where a primitive with a moved corner covers
(or, depth test on, wins) them, ``counter_vs_ulp`` the fragment counts those primitives
change, and ``color_vs_flips`` the pixels of primitives with a vertex whose shader colours
differ by more than 2/255 (a colour chosen by a comparison near its edge). Those pixels are
left out of the colour metrics; ``coverage_mismatches`` keeps the rest, which must be 0.
"""

from .scene import MAX_DIFFERING, Draw, Frame, Scene, render, replay  # noqa: F401
from .coverage import COVERAGE_STATES, assembled, coverage_maps, coverage_scene  # noqa: F401
from .capture import capture, sample_names, sample_scene  # noqa: F401
from .metrics import (COUNTERS, Comparison, color_metrics, compare_scene, depth_lsb_difference,  # noqa: F401
                      difference_image, save_images)
from .cli import HEADER, format_row, main  # noqa: F401
