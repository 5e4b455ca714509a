"""Fragment operations: from a primitive's fragments to pixels in the render target and depth.

For each fragment, in primitive order (``FragmentQueue`` explains how a whole draw's fragments
are applied at once with the same result):

1. **Colour.** diffuse from the interpolated varyings (or the lighting equation per pixel);
   with D3DRS_SPECULARENABLE the specular rgb is added (docs/behaviour.md §2.8; no textures, no fog).
2. **Depth test** (D3DRS_ZENABLE with a depth surface bound): z is clamped to [0, 1] and, for
   the unorm formats, quantised to d = floor(z (2^n - 1) + 1/2) — D16, D24 (bits 31..8 of
   D24S8 / D24X8; the low byte, the stencil, is kept), D32; D32F_LOCKABLE stores the float32.
   The fragment passes if ``d ZFUNC stored``.
3. **Alpha test** (D3DRS_ALPHATESTENABLE): round-half-even(sat(alpha) 255) ALPHAFUNC
   (ALPHAREF & 0xFF), as DXVK compares (docs/behaviour.md §2.5).
4. **Depth write** (D3DRS_ZWRITEENABLE) for fragments that passed both tests.
5. **Blend** (D3DRS_ALPHABLENDENABLE, docs/behaviour.md §2.6): out = S Fs (op) D Fd, with S the colour
   clamped to [0, 1] and D the stored pixel (alpha 1 on an X8R8G8B8 target); MIN and MAX ignore
   the factors; D3DRS_SEPARATEALPHABLENDENABLE gives alpha its own factors and operation.
6. **Write**: each channel to 8 bits as floor(sat(c) 255 + 1/2) (NaN -> 0), only the channels
   D3DRS_COLORWRITEENABLE allows; an X8R8G8B8 target gets 0xFF in its unused byte.

Values outside the D3D9 enumerations behave like the C device: an unknown compare function
passes, an unknown blend factor is ONE and an unknown blend operation is ADD.
"""
import numpy as np

from .._ffi import lib
from .lighting import sat


def compare(func, a, b):
    """a FUNC b for a D3DCMPFUNC, elementwise."""
    if func == lib.D3DCMP_NEVER:
        return np.zeros(np.broadcast(a, b).shape, bool)
    if func == lib.D3DCMP_LESS:
        return a < b
    if func == lib.D3DCMP_EQUAL:
        return a == b
    if func == lib.D3DCMP_LESSEQUAL:
        return a <= b
    if func == lib.D3DCMP_GREATER:
        return a > b
    if func == lib.D3DCMP_NOTEQUAL:
        return a != b
    if func == lib.D3DCMP_GREATEREQUAL:
        return a >= b
    return np.ones(np.broadcast(a, b).shape, bool)         # ALWAYS (and anything unknown)


def blend_factor(f, src, dst, constant):
    """The (m, 4) factor of a D3DBLEND for source and destination colours (m, 4)."""
    one = np.ones_like(src)
    if f == lib.D3DBLEND_ZERO:
        return np.zeros_like(src)
    if f == lib.D3DBLEND_SRCCOLOR:
        return src
    if f == lib.D3DBLEND_INVSRCCOLOR:
        return 1.0 - src
    if f == lib.D3DBLEND_SRCALPHA:
        return src[:, 3:4] * one
    if f == lib.D3DBLEND_INVSRCALPHA:
        return (1.0 - src[:, 3:4]) * one
    if f == lib.D3DBLEND_DESTALPHA:
        return dst[:, 3:4] * one
    if f == lib.D3DBLEND_INVDESTALPHA:
        return (1.0 - dst[:, 3:4]) * one
    if f == lib.D3DBLEND_DESTCOLOR:
        return dst
    if f == lib.D3DBLEND_INVDESTCOLOR:
        return 1.0 - dst
    if f == lib.D3DBLEND_SRCALPHASAT:
        x = np.minimum(src[:, 3:4], 1.0 - dst[:, 3:4])
        return np.concatenate([x, x, x, np.ones_like(x)], axis=1)
    if f == lib.D3DBLEND_BLENDFACTOR:
        return constant * one
    if f == lib.D3DBLEND_INVBLENDFACTOR:
        return (1.0 - constant) * one
    return one                                              # ONE (and anything unknown)


def blend_op(op, s, fs, d, fd):
    if op == lib.D3DBLENDOP_SUBTRACT:
        return s * fs - d * fd
    if op == lib.D3DBLENDOP_REVSUBTRACT:
        return d * fd - s * fs
    if op == lib.D3DBLENDOP_MIN:
        return np.minimum(s, d)
    if op == lib.D3DBLENDOP_MAX:
        return np.maximum(s, d)
    return s * fs + d * fd                                  # ADD


def to_unorm8(c):
    """floor(sat(c) 255 + 1/2) as uint32."""
    return np.floor(sat(c) * 255.0 + 0.5).astype(np.uint32)


def unpack_argb(p):
    """A8R8G8B8 pixels (m,) -> (m, 4) floats (r, g, b, a)."""
    p = p.astype(np.uint32)
    return np.stack([(p >> 16) & 0xFF, (p >> 8) & 0xFF, p & 0xFF, (p >> 24) & 0xFF], axis=1) / 255.0


class Target:
    """The render target and depth surface a draw writes into (numpy views of their pixels)."""

    def __init__(self, device):
        self.color = device._render_target.pixels()
        self.depth = device._depth.pixels() if device._depth is not None else None


def depth_values(state, z):
    """Clamped depth -> the value stored in the depth buffer's format (and compared).
    (A NaN depth cannot reach here — cuts and vertices inside the clip volume have finite
    z/w — but it would clamp to 0, as in C.)"""
    z = sat(z)
    bits = state.depth_bits
    if bits == 0:
        return z.astype(np.float32)
    return np.floor(z * float((1 << bits) - 1) + 0.5).astype(np.uint64)


class FragmentQueue:
    """The fragments of a draw's primitives, in primitive order, applied to the target together.

    Fragment operations only interact through the pixel they read and write, so the order that
    matters is, per pixel, the order of the primitives that covered it. ``flush`` therefore
    computes every fragment's colour at once (shading is independent of the target), sorts the
    fragments by pixel — stably, so each pixel keeps its primitives' order — and applies them
    in *layers*: layer k holds the k-th fragment of every pixel, all at distinct pixels, and
    sees the target as the layers before it left it. The result is exactly that of drawing the
    primitives one after the other."""

    LIMIT = 1 << 18            # fragments held before an early flush (memory stays bounded)

    def __init__(self, state, target, shader):
        self.state, self.target, self.shader = state, target, shader
        self.parts, self.held = [], 0

    def add(self, frags):
        """Queue Fragments (in primitive order, each primitive's pixels distinct). Returns how
        many are inside the raster rectangle — the ones that reach the depth test."""
        x0, y0, x1, y1 = self.state.rect
        inside = (frags.x >= x0) & (frags.x < x1) & (frags.y >= y0) & (frags.y < y1)
        if frags.ccw is None:
            frags.ccw = np.zeros(len(frags.x), bool)
        if not inside.all():
            frags = frags.select(inside)
        if len(frags):
            self.parts.append(frags)
            # fragments carrying their quads hold four times the varyings: flush them sooner
            self.held += len(frags) * (4 if frags.quad is not None else 1)
            if self.held >= self.LIMIT:
                self.flush()
        return len(frags)

    def flush(self):
        """Apply every queued fragment, in order."""
        if not self.parts:
            return
        x = np.concatenate([f.x for f in self.parts])
        y = np.concatenate([f.y for f in self.parts])
        z = np.concatenate([f.z for f in self.parts])
        vary = np.concatenate([np.asarray(f.vary) for f in self.parts])
        quad = None
        if getattr(self.state, "needs_quads", False):
            quad = np.concatenate([f.quad for f in self.parts])
        ccw = np.concatenate([f.ccw for f in self.parts])
        self.parts, self.held = [], 0
        if getattr(self.shader, "ps", None) is not None or getattr(self.shader, "textured", False):
            # the pixel shader (or the textured stage cascade, ref/texstage.py) on every
            # fragment, then the tests (R24: killed fragments write nothing; oDepth replaces
            # the interpolated depth). Running it before the depth test gives what early
            # depth would: a pixel shader has no other effect.
            color, depth, killed = self.shader.run_pixel(x, y, vary, quad)
            if depth is not None:
                z = depth
            keep = ~killed
            if not keep.all():
                x, y, z, color, ccw = x[keep], y[keep], z[keep], color[keep], ccw[keep]
            if not len(x):
                return
        else:
            color = fragment_colors(self.state, self.shader, vary)
        # layer of each fragment: how many earlier fragments hit the same pixel
        pixel = y * self.target.color.shape[1] + x
        order = np.argsort(pixel, kind="stable")
        sorted_pixel = pixel[order]
        starts = np.r_[0, np.nonzero(np.diff(sorted_pixel))[0] + 1]
        group_start = np.repeat(starts, np.diff(np.r_[starts, len(order)]))
        layer = np.empty(len(order), np.int64)
        layer[order] = np.arange(len(order)) - group_start
        for k in range(int(layer.max()) + 1):
            m = layer == k
            apply_fragments(self.state, self.target, x[m], y[m], z[m], color[m], ccw[m])


def fragment_colors(state, shader, vary):
    """Step 1: the fragments' colours from their varyings, (m, 4)."""
    with np.errstate(invalid="ignore", over="ignore"):
        diffuse, specular = shader.colors(vary)
        color = np.array(diffuse, np.float64)
        if state.specular:
            color[:, :3] += specular[:, :3]
    return color


def stencil_op(op, s, ref):
    """A D3DSTENCILOP on 8-bit stencil values s (uint32 array); unknown operations keep s."""
    if op == lib.D3DSTENCILOP_ZERO:
        return np.zeros_like(s)
    if op == lib.D3DSTENCILOP_REPLACE:
        return np.full_like(s, ref)
    if op == lib.D3DSTENCILOP_INCRSAT:
        return np.minimum(s + 1, 0xFF)
    if op == lib.D3DSTENCILOP_DECRSAT:
        return np.where(s > 0, s - 1, 0).astype(s.dtype)
    if op == lib.D3DSTENCILOP_INVERT:
        return ~s & 0xFF
    if op == lib.D3DSTENCILOP_INCR:
        return (s + 1) & 0xFF
    if op == lib.D3DSTENCILOP_DECR:
        return (s + 0xFF) & 0xFF
    return s                                                # KEEP


def stencil_stage(state, target, x, y, ccw, alive, zpass):
    """The stencil test and operations (docs/behaviour.md §2.10) for the fragments the alpha
    test kept (alive): writes the new stencil values and returns which fragments pass both the
    stencil and the depth test."""
    stored = target.depth[y, x].astype(np.uint32)
    s = stored & np.uint32(0xFF)
    new = s.copy()
    passed = np.zeros(len(x), bool)
    ref, mask, wmask = np.uint32(state.stencil_ref), np.uint32(state.stencil_mask), np.uint32(state.stencil_wmask)
    for face, on in ((0, ~ccw), (1, ccw)):
        f = state.stencil_faces[face if state.two_sided else 0]
        sel = alive & on
        if not sel.any():
            continue
        func, fail, zfail, pas = f
        spass = compare(func, ref & mask, s & mask)
        for op, which in ((fail, sel & ~spass), (zfail, sel & spass & ~zpass), (pas, sel & spass & zpass)):
            if which.any():
                new[which] = stencil_op(op, s[which], ref)
        passed |= sel & spass & zpass
    new = (new & wmask) | (s & ~wmask)
    target.depth[y, x] = (stored & np.uint32(0xFFFFFF00)) | new
    return passed


def apply_fragments(state, target, x, y, z, color, ccw=None):
    """Steps 2 to 6 for fragments at distinct pixels (x, y) with depth z and colour (m, 4)."""
    # 2. depth test
    keep = np.ones(len(x), bool)
    if state.ztest:
        d = depth_values(state, z)
        stored = target.depth[y, x]
        if state.depth_bits == 24:
            stored = stored >> 8
        stored = stored.astype(np.float32 if state.depth_bits == 0 else np.uint64)
        keep &= compare(state.zfunc, d, stored)

    # 3. alpha test (before the stencil and depth tests take effect, as in D3D9)
    alive = np.ones(len(x), bool)
    if state.alphatest:
        a8 = np.rint(sat(color[:, 3]) * 255.0)          # numpy rint rounds half to even
        alive = compare(state.alphafunc, a8, float(state.alpharef))
    if state.stencil:
        keep = stencil_stage(state, target, x, y, ccw if ccw is not None else np.zeros(len(x), bool),
                             alive, keep)
    else:
        keep &= alive

    if not keep.any():
        return
    x, y, color = x[keep], y[keep], color[keep]

    # 4. depth write (the stencil byte of D24S8 as the stencil stage left it)
    if state.zwrite:
        d = d[keep]
        if state.depth_bits == 24:
            old = target.depth[y, x]
            target.depth[y, x] = (d.astype(np.uint32) << np.uint32(8)) | (old & np.uint32(0xFF))
        else:
            target.depth[y, x] = d.astype(target.depth.dtype)

    # 5. blend
    old = target.color[y, x]
    if state.blend:
        src = sat(color)
        dst = unpack_argb(old)
        if not state.target_has_alpha:
            dst[:, 3] = 1.0
        fs, fd, op = state.blend_rgb
        fsa, fda, opa = state.blend_alpha
        k = state.blend_factor
        out = np.empty_like(src)
        out[:, :3] = blend_op(op, src, blend_factor(fs, src, dst, k), dst, blend_factor(fd, src, dst, k))[:, :3]
        out[:, 3] = blend_op(opa, src, blend_factor(fsa, src, dst, k), dst, blend_factor(fda, src, dst, k))[:, 3]
    else:
        out = color

    # 6. colour write
    q = to_unorm8(out)
    a = q[:, 3] if state.target_has_alpha else np.uint32(0xFF)
    new = (a << np.uint32(24)) | (q[:, 0] << np.uint32(16)) | (q[:, 1] << np.uint32(8)) | q[:, 2]
    keep_bits = 0
    for flag, bits in ((lib.D3DCOLORWRITEENABLE_RED, 0x00FF0000), (lib.D3DCOLORWRITEENABLE_GREEN, 0x0000FF00),
                       (lib.D3DCOLORWRITEENABLE_BLUE, 0x000000FF), (lib.D3DCOLORWRITEENABLE_ALPHA, 0xFF000000)):
        if not state.write_mask & flag:
            keep_bits |= bits
    keep_bits = np.uint32(keep_bits)
    target.color[y, x] = (new & ~keep_bits) | (old & keep_bits)
