"""Texture sampling on the reference device, in float64, by D3D9's definitions
(docs/behaviour.md §13.3):

* **Texel space.** Level L of a W x H texture has W_L = max(1, W >> L) columns; a coordinate u
  is x = u W_L in texel space, and texel i covers [i, i + 1): texel *centres* are at
  half-integers (the half-pixel offset of D3D9 texturing). POINT takes texel floor(x);
  LINEAR the four texels around x - 1/2, weighted by the fractions.
* **Addressing** acts on the integer texel index i (W texels): WRAP i mod W, MIRROR the
  period-2W reflection, CLAMP clip(i, 0, W - 1), BORDER the border colour outside [0, W),
  MIRRORONCE i for i >= 0 and -1 - i below, then clamped. Huge coordinates stay exact as far as
  float64 holds them; a NaN coordinate reads texel 0.
* **Level of detail.** From the derivatives of (u, v) in level-0 texels across a 2x2 quad,
  rho = max(|d/dx|, |d/dy|) and lambda = log2(rho) + MIPMAPLODBIAS (+ the texldb bias).
  lambda <= 0 magnifies (MAGFILTER at the base level); above, MINFILTER and the mip filter:
  NONE the base level, POINT level floor(lambda + 1/2), LINEAR the two levels around lambda,
  blended by its fraction; the levels are clamped to [base, last], base = max(MAXMIPLEVEL,
  the texture's LOD) (MIPFILTER NONE: the texture's LOD alone). ANISOTROPIC minification takes N = min(ceil(major / minor),
  MAXANISOTROPY) samples evenly along the major axis of the footprint, at the level of
  major / N; ANISOTROPIC magnification is LINEAR, and NONE is POINT.
* **SRGBTEXTURE** converts the texels' rgb from sRGB to linear before filtering.

``sample(tex, states, uv, ddx, ddy, bias=None, lod=None)`` -> (m, 4) RGBA; uv, ddx, ddy are
(m, 2) in normalised coordinates; ``lod`` (texldl) replaces the derivatives' level.
``sample_cube`` samples cube maps (the face of the direction's major axis, CLAMP on the face,
no filtering across faces); ``sample_any`` either, by the texture's type.
"""
import numpy as np

from .._ffi import lib
from ..hresult import D3DError
from .state import color_from_dword, dword_to_float

R = lib


def is_cube(tex):
    from ..texture import IDirect3DCubeTexture9
    return isinstance(tex, IDirect3DCubeTexture9)


def levels_of(tex, face=0):
    """The float64 RGBA levels of a texture (of one cube face), decoded once per change and
    cached on it."""
    cached = getattr(tex, "_ref_levels", None)
    if cached is None or cached[0] != tex.serial or tex._stale_mips:
        if tex._stale_mips:
            tex.sampling_levels()
        cached = (tex.serial, {})
        tex._ref_levels = cached
    faces = cached[1]
    if face not in faces:
        faces[face] = [s.to_float() for s in tex.sampling_levels(face)]
    return faces[face]


def address(mode, i, size):
    """Integer texel indices (float64 integers) -> (int64 indices in [0, size), inside mask);
    inside is False only for BORDER texels outside the texture."""
    i = np.where(np.isfinite(i), i, 0.0)
    n = float(size)
    inside = np.ones(i.shape, bool)
    if mode == R.D3DTADDRESS_MIRROR:
        m = np.mod(i, 2.0 * n)
        j = np.where(m < n, m, 2.0 * n - 1.0 - m)
    elif mode == R.D3DTADDRESS_CLAMP:
        j = np.clip(i, 0.0, n - 1.0)
    elif mode == R.D3DTADDRESS_BORDER:
        inside = (i >= 0.0) & (i < n)
        j = np.clip(i, 0.0, n - 1.0)
    elif mode == R.D3DTADDRESS_MIRRORONCE:
        j = np.clip(np.where(i >= 0.0, i, -1.0 - i), 0.0, n - 1.0)
    else:                                                   # WRAP
        j = np.mod(i, n)
    return np.clip(j, 0.0, n - 1.0).astype(np.int64), inside


class _Sampler:
    def __init__(self, tex, states, face=0):
        self.levels = levels_of(tex, face)
        self.srgb = bool(states[R.D3DSAMP_SRGBTEXTURE])
        if self.srgb:
            self.levels = [_srgb_to_linear(a) for a in self.levels]
        self.au, self.av = int(states[R.D3DSAMP_ADDRESSU]), int(states[R.D3DSAMP_ADDRESSV])
        if is_cube(tex):
            self.au = self.av = R.D3DTADDRESS_CLAMP          # a cube face's texels end at its edges
        self.border = color_from_dword(int(states[R.D3DSAMP_BORDERCOLOR]))
        self.mag = int(states[R.D3DSAMP_MAGFILTER])
        self.min = int(states[R.D3DSAMP_MINFILTER])
        self.mip = int(states[R.D3DSAMP_MIPFILTER])
        self.bias = dword_to_float(int(states[R.D3DSAMP_MIPMAPLODBIAS]))
        self.max_aniso = max(1, int(states[R.D3DSAMP_MAXANISOTROPY]))
        last = len(self.levels) - 1
        # MAXMIPLEVEL only limits mipmapping: with MIPFILTER NONE level 0 (or the texture's
        # LOD) is sampled whatever it says (Wine visual.c maxmip_test, on Windows)
        top = int(tex._lod) if self.mip == R.D3DTEXF_NONE else max(int(states[R.D3DSAMP_MAXMIPLEVEL]), int(tex._lod))
        self.base = min(top, last)
        self.last = last
        self.width, self.height = self.levels[0].shape[1], self.levels[0].shape[0]

    def texel(self, level, iu, iv):
        img = self.levels[level]
        h, w = img.shape[:2]
        x, ix = address(self.au, iu, w)
        y, iy = address(self.av, iv, h)
        out = img[y, x]
        outside = ~(ix & iy)
        if outside.any():
            out = np.where(outside[:, None], self.border, out)
        return out

    def filtered(self, level, u, v, linear):
        """POINT or LINEAR sample of one level (level: (m,) int64 or an int)."""
        level = np.broadcast_to(np.asarray(level, np.int64), u.shape)
        out = np.empty((len(u), 4))
        for lv in np.unique(level):
            sel = level == lv
            img = self.levels[int(lv)]
            h, w = img.shape[:2]
            with np.errstate(invalid="ignore", over="ignore"):
                x, y = u[sel] * w, v[sel] * h
            if not linear:
                out[sel] = self.texel(int(lv), np.floor(x), np.floor(y))
                continue
            x, y = x - 0.5, y - 0.5
            x0, y0 = np.floor(x), np.floor(y)
            fx, fy = x - x0, y - y0
            fx = np.where(np.isfinite(fx), fx, 0.0)[:, None]
            fy = np.where(np.isfinite(fy), fy, 0.0)[:, None]
            t00 = self.texel(int(lv), x0, y0)
            t10 = self.texel(int(lv), x0 + 1.0, y0)
            t01 = self.texel(int(lv), x0, y0 + 1.0)
            t11 = self.texel(int(lv), x0 + 1.0, y0 + 1.0)
            out[sel] = (t00 * (1.0 - fx) + t10 * fx) * (1.0 - fy) + (t01 * (1.0 - fx) + t11 * fx) * fy
        return out

    def mipmapped(self, lam, u, v, linear):
        """A minified sample at level of detail lam (m,) with the mip filter."""
        if self.mip == R.D3DTEXF_NONE or self.last == 0:
            return self.filtered(self.base, u, v, linear)
        lam = np.clip(np.where(np.isfinite(lam), lam, 0.0), float(self.base), float(self.last))
        if self.mip == R.D3DTEXF_POINT:
            lv = np.minimum(np.floor(lam + 0.5), self.last).astype(np.int64)
            return self.filtered(lv, u, v, linear)
        l0 = np.floor(lam).astype(np.int64)
        l1 = np.minimum(l0 + 1, self.last)
        f = (lam - l0)[:, None]
        a = self.filtered(l0, u, v, linear)
        b = self.filtered(l1, u, v, linear)
        return a * (1.0 - f) + b * f

    def sample(self, uv, ddx, ddy, bias=None, lod=None):
        u, v = uv[:, 0].astype(np.float64), uv[:, 1].astype(np.float64)
        m = len(u)
        W, H = float(self.width), float(self.height)
        n_aniso = np.ones(m)
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            if lod is not None:
                lam = np.asarray(lod, np.float64) + self.bias
                major_dir = np.zeros((m, 2))
            else:
                ax, ay = ddx[:, 0] * W, ddx[:, 1] * H
                bx, by = ddy[:, 0] * W, ddy[:, 1] * H
                lx, ly = np.hypot(ax, ay), np.hypot(bx, by)
                major = np.maximum(lx, ly)
                if self.min == R.D3DTEXF_ANISOTROPIC and self.max_aniso > 1:
                    minor = np.minimum(lx, ly)
                    ratio = np.where(minor > 0, major / minor, float(self.max_aniso))
                    n_aniso = np.clip(np.ceil(ratio), 1.0, float(self.max_aniso))
                    n_aniso = np.where(np.isfinite(n_aniso), n_aniso, 1.0)
                    rho = major / n_aniso
                else:
                    rho = major
                lam = np.log2(rho) + self.bias
                # the major axis in normalised coordinates (for the anisotropic taps)
                use_x = (lx >= ly)[:, None]
                major_dir = np.where(use_x, ddx[:, :2], ddy[:, :2])
            if bias is not None:
                lam = lam + np.asarray(bias, np.float64)
        lam = np.where(np.isnan(lam), -np.inf, lam)      # zero derivatives: magnification
        out = np.empty((m, 4))
        mag = lam <= 0.0
        if mag.any():
            linear = self.mag in (R.D3DTEXF_LINEAR, R.D3DTEXF_ANISOTROPIC)
            out[mag] = self.filtered(self.base, u[mag], v[mag], linear)
        mn = ~mag
        if mn.any():
            linear = self.min in (R.D3DTEXF_LINEAR, R.D3DTEXF_ANISOTROPIC)
            lm, um, vm, nm, dm = lam[mn], u[mn], v[mn], n_aniso[mn], major_dir[mn]
            res = np.zeros((len(um), 4))
            for n in np.unique(nm):
                sel = nm == n
                k = int(n)
                acc = np.zeros((int(sel.sum()), 4))
                for t in range(k):
                    # taps at the centres of k equal parts of the footprint's major axis
                    off = (t + 0.5) / k - 0.5
                    acc += self.mipmapped(lm[sel], um[sel] + off * dm[sel, 0], vm[sel] + off * dm[sel, 1], linear)
                res[sel] = acc / k
            out[mn] = res
        return out


def _srgb_to_linear(img):
    out = img.copy()
    c = img[..., :3]
    out[..., :3] = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return out


def sample(tex, states, uv, ddx, ddy, bias=None, lod=None):
    """Sample a 2D texture (module docstring). states: the sampler's D3DSAMP_* values
    (indexable by state number)."""
    return _Sampler(tex, states).sample(np.asarray(uv, np.float64), np.asarray(ddx, np.float64),
                                        np.asarray(ddy, np.float64), bias, lod)


# D3D9's cube faces (the docs' cubic environment mapping; the same equations as GL's, with v
# growing down the face as texture rows do): for the major axis, (sc, tc) and the face
_CUBE = {  # axis, sign -> face, (component, sign) of sc, (component, sign) of tc
    (0, 1): (R.D3DCUBEMAP_FACE_POSITIVE_X, (2, -1), (1, -1)),
    (0, -1): (R.D3DCUBEMAP_FACE_NEGATIVE_X, (2, 1), (1, -1)),
    (1, 1): (R.D3DCUBEMAP_FACE_POSITIVE_Y, (0, 1), (2, 1)),
    (1, -1): (R.D3DCUBEMAP_FACE_NEGATIVE_Y, (0, 1), (2, -1)),
    (2, 1): (R.D3DCUBEMAP_FACE_POSITIVE_Z, (0, 1), (1, -1)),
    (2, -1): (R.D3DCUBEMAP_FACE_NEGATIVE_Z, (0, -1), (1, -1)),
}


def cube_face(xyz):
    """(face (m,), axis (m,), sign (m,)) of direction vectors: the largest |component| (x
    before y before z on ties)."""
    a = np.abs(xyz)
    axis = np.where((a[:, 0] >= a[:, 1]) & (a[:, 0] >= a[:, 2]), 0, np.where(a[:, 1] >= a[:, 2], 1, 2))
    sign = np.where(xyz[np.arange(len(xyz)), axis] >= 0, 1, -1)
    face = np.array([_CUBE[(int(x), int(s))][0] for x, s in zip(axis, sign)], np.int64)
    return face, axis, sign


def cube_uv(xyz, axis, sign):
    """Face coordinates (m, 2) of directions on given faces: ((sc / |ma| + 1) / 2, (tc / |ma|
    + 1) / 2)."""
    out = np.empty((len(xyz), 2))
    idx = np.arange(len(xyz))
    with np.errstate(divide="ignore", invalid="ignore"):
        ma = np.abs(xyz[idx, axis])
        for (ax, sg), (_, (sc, ss), (tc, ts)) in _CUBE.items():
            sel = (axis == ax) & (sign == sg)
            if sel.any():
                out[sel, 0] = (ss * xyz[sel, sc] / ma[sel] + 1.0) / 2.0
                out[sel, 1] = (ts * xyz[sel, tc] / ma[sel] + 1.0) / 2.0
    return out


def sample_cube(tex, states, xyz, dxyz, dyxyz, bias=None, lod=None):
    """Sample a cube texture at directions xyz (m, 3): the face of the major axis, its face
    coordinates, derivatives as the differences of the neighbours' directions projected on
    the same face, then the face as a 2D texture with CLAMP addressing."""
    xyz = np.asarray(xyz, np.float64)[:, :3]
    face, axis, sign = cube_face(xyz)
    uv = cube_uv(xyz, axis, sign)
    ddx = cube_uv(xyz + np.asarray(dxyz, np.float64)[:, :3], axis, sign) - uv
    ddy = cube_uv(xyz + np.asarray(dyxyz, np.float64)[:, :3], axis, sign) - uv
    out = np.zeros((len(xyz), 4))
    for f in np.unique(face):
        sel = face == f
        out[sel] = _Sampler(tex, states, int(f)).sample(uv[sel], ddx[sel], ddy[sel],
                                                        None if bias is None else np.asarray(bias)[sel],
                                                        None if lod is None else np.asarray(lod)[sel])
    return out


def sample_any(tex, states, coord, ddx, ddy, bias=None, lod=None):
    """A 2D texture at coord[:, :2] or a cube texture at the direction coord[:, :3]
    (derivatives with as many components)."""
    if is_cube(tex):
        return sample_cube(tex, states, coord, ddx, ddy, bias, lod)
    return sample(tex, states, np.asarray(coord)[:, :2], np.asarray(ddx)[:, :2], np.asarray(ddy)[:, :2], bias, lod)
