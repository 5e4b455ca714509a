"""An independent texture sampler for the tests, one sample at a time in plain Python floats,
written from D3D9's definitions (texel centres at half-integers, addressing on texel indices,
lambda = log2 of the longer derivative in texels, mip and anisotropic rules) and not from
d3d9emu's code: the probes compare the reference device with this."""
import math

WRAP, MIRROR, CLAMP, BORDER, MIRRORONCE = 1, 2, 3, 4, 5


def wrap_index(mode, i, n):
    """(index, inside) of integer texel index i in a row of n texels."""
    if mode == WRAP:
        return i % n, True
    if mode == MIRROR:
        k = i % (2 * n)
        return (k if k < n else 2 * n - 1 - k), True
    if mode == CLAMP:
        return min(max(i, 0), n - 1), True
    if mode == BORDER:
        return min(max(i, 0), n - 1), 0 <= i < n
    j = i if i >= 0 else -1 - i                 # MIRRORONCE
    return min(j, n - 1), True


class Model:
    """levels: list of (h, w, 4) nested lists / arrays of floats (level 0 first)."""

    def __init__(self, levels, address=(WRAP, WRAP), border=(0.0, 0.0, 0.0, 0.0), mag="point", min="point",
                 mip="none", max_mip=0, bias=0.0, max_aniso=1):
        self.levels, self.address, self.border = levels, address, border
        self.mag, self.min, self.mip = mag, min, mip
        self.max_mip, self.bias, self.max_aniso = max_mip, bias, max_aniso

    def texel(self, lv, i, j):
        img = self.levels[lv]
        h, w = len(img), len(img[0])
        x, inx = wrap_index(self.address[0], i, w)
        y, iny = wrap_index(self.address[1], j, h)
        if not (inx and iny):
            return tuple(self.border)
        return tuple(float(c) for c in img[y][x])

    def level_sample(self, lv, u, v, linear):
        img = self.levels[lv]
        h, w = len(img), len(img[0])
        if not linear:
            return self.texel(lv, math.floor(u * w), math.floor(v * h))
        x, y = u * w - 0.5, v * h - 0.5
        i, j = math.floor(x), math.floor(y)
        a, b = x - i, y - j
        out = []
        for c in range(4):
            t00, t10 = self.texel(lv, i, j)[c], self.texel(lv, i + 1, j)[c]
            t01, t11 = self.texel(lv, i, j + 1)[c], self.texel(lv, i + 1, j + 1)[c]
            out.append((1 - b) * ((1 - a) * t00 + a * t10) + b * ((1 - a) * t01 + a * t11))
        return tuple(out)

    def sample(self, u, v, dudx, dvdx, dudy, dvdy):
        w, h = len(self.levels[0][0]), len(self.levels[0])
        lx = math.hypot(dudx * w, dvdx * h)
        ly = math.hypot(dudy * w, dvdy * h)
        major, minor = max(lx, ly), min(lx, ly)
        taps = 1
        if self.min == "anisotropic" and self.max_aniso > 1:
            taps = self.max_aniso if minor == 0 else min(self.max_aniso, math.ceil(major / minor))
        rho = major / taps
        lam = (math.log2(rho) if rho > 0 else -math.inf) + self.bias
        last = len(self.levels) - 1
        base = 0 if self.mip == "none" else min(self.max_mip, last)
        if lam <= 0:
            return self.level_sample(base, u, v, self.mag in ("linear", "anisotropic"))
        linear = self.min in ("linear", "anisotropic")
        du, dv = (dudx, dvdx) if lx >= ly else (dudy, dvdy)
        acc = [0.0] * 4
        for t in range(taps):
            off = (t + 0.5) / taps - 0.5 if taps > 1 else 0.0
            s = self.mip_sample(lam, u + off * du, v + off * dv, linear, base, last)
            acc = [p + q for p, q in zip(acc, s)]
        return tuple(c / taps for c in acc)

    def mip_sample(self, lam, u, v, linear, base, last):
        if self.mip == "none" or last == 0:
            return self.level_sample(base, u, v, linear)
        lam = min(max(lam, base), last)
        if self.mip == "point":
            return self.level_sample(min(int(math.floor(lam + 0.5)), last), u, v, linear)
        lo = int(math.floor(lam))
        hi = min(lo + 1, last)
        f = lam - lo
        a, b = self.level_sample(lo, u, v, linear), self.level_sample(hi, u, v, linear)
        return tuple((1 - f) * p + f * q for p, q in zip(a, b))
