"""ID3DXFont: D3DXCreateFont / D3DXCreateFontIndirect and DrawText with real glyphs.

The glyphs are Pillow's built-in default face (Aileron Regular, rendered by FreeType at the
requested size; Pillow >= 10.1), the one font every install has, so frames are the same on
every machine. FaceName is kept (GetDesc returns it) but every face name draws with that font.
Bold weights (FW_SEMIBOLD and up) and Italic are synthesised the way GDI synthesises styles a
face lacks (a one-pixel smear, a slant); Width scales the glyphs horizontally;
NONANTIALIASED_QUALITY draws aliased glyphs. Where FreeType is missing, Pillow's bitmap
default font is scaled by whole pixels instead.

Layout follows D3DX (Wine dlls/d3dx9_36/font.c and its Windows-run tests in tests/core.c):
a line is Height pixels (TEXTMETRIC.tmHeight); '\\n' breaks lines and '\\r' is dropped
(DT_SINGLELINE: neither breaks); DT_WORDBREAK breaks before the word that does not fit, or
inside a word longer than the line; DT_LEFT/CENTER/RIGHT place each line; DT_TOP/VCENTER/BOTTOM
place the block; without DT_NOCLIP drawing stops after the line that crosses the bottom and
glyphs are clipped to the rectangle; DT_CALCRECT only computes the rectangle; DT_EXPANDTABS
sets tab stops every 8 average character widths (otherwise a tab is an empty break). The
return value is the height of the text (for VCENTER / BOTTOM: its bottom, from the rectangle's
top). D3DX ignores the other DT_ flags, and so does d3d9emu.

Text is blended into the current render target like D3DX's sprite-based text: colour times
glyph coverage, alpha-blended (SRCALPHA, INVSRCALPHA), depth ignored, clipped to the viewport
(and the scissor rectangle when SCISSORTESTENABLE is on).
"""
import collections
import operator
import re

import numpy as np

from .. import device as _device_module
from .._ffi import lib
from ..hresult import invalid_call
from ..resource import Unknown
from ..types import RECT, Structure, _struct

_CONSTANT = re.compile(r"^(DT|FW|FF|OUT)_[A-Z_]+$|^[A-Z]+_(CHARSET|QUALITY)$|^(DEFAULT|FIXED|VARIABLE)_PITCH$"
                       r"|^LF_FACESIZE$")
CONSTANTS = {n: getattr(lib, n) for n in dir(lib) if _CONSTANT.match(n) and not n.startswith("D3D")}
globals().update(CONSTANTS)


def _set_desc_field(self, name, value):
    if name == "FaceName" and isinstance(value, str):
        value = value.encode("latin-1", "replace")[:31]
    Structure.__setattr__(self, name, value)


D3DXFONT_DESC = _struct("D3DXFONT_DESC", {"__setattr__": _set_desc_field})
TEXTMETRIC = _struct("TEXTMETRIC")

_ITALIC_SLANT = 0.2            # x shift per pixel above the baseline
_NONANTIALIASED = 3            # NONANTIALIASED_QUALITY


def _trunc_div2(v):
    """C's v / 2 on ints (rounds toward zero)."""
    return -((-v) // 2) if v < 0 else v // 2


# ---------------------------------------------------------------- faces
_FREETYPE_CACHE = {}


def _freetype_font(em):
    f = _FREETYPE_CACHE.get(em)
    if f is None:
        from PIL import ImageFont
        f = ImageFont.load_default(size=em)
        _FREETYPE_CACHE[em] = f
    return f


_FREETYPE = []


def _have_freetype():
    """Pillow renders its default face with FreeType (Pillow >= 10.1 built with FreeType)."""
    if not _FREETYPE:
        try:
            from PIL import ImageFont, features
            ok = features.check("freetype2") and isinstance(_freetype_font(12), ImageFont.FreeTypeFont)
        except (ImportError, TypeError, OSError):
            ok = False
        _FREETYPE.append(ok)
    return _FREETYPE[0]


class _Face:
    """One D3DXFONT_DESC's metrics, measuring and line rendering."""

    def __init__(self, desc, bitmap=False):
        self.bitmap = bitmap or not _have_freetype()
        h = int(desc.Height)
        self.bold = desc.Weight >= lib.FW_SEMIBOLD
        self.italic = bool(desc.Italic)
        self.aliased = desc.Quality == _NONANTIALIASED
        if self.bitmap:
            self._init_bitmap(h)
        else:
            self._init_freetype(h)
        self.smear = (1 + self.em // 32) if self.bold else 0
        self.sx = 1.0
        natural_ave = self._raw_length("x")
        if desc.Width:
            self.sx = desc.Width / max(natural_ave, 1e-6)
        self.ave_width = max(1, int(round(natural_ave * self.sx)))
        self.max_width = max(int(round(self._raw_length(chr(c)) * self.sx)) for c in range(32, 127))
        self.tab = 8 * self.ave_width

    def _init_freetype(self, h):
        def cell(em):
            a, d = _freetype_font(em).getmetrics()
            return a + d
        if h > 0:              # a positive Height is the cell height (GDI), a negative one the em
            em = max(1, int(h * h / cell(h)))
            while em > 1 and cell(em) > h:
                em -= 1
            while cell(em + 1) <= h:
                em += 1
        else:
            em = -h if h < 0 else 12
        self.em = em
        self.font = _freetype_font(em)
        a, d = self.font.getmetrics()
        self.height = h if h > 0 else a + d
        self.descent = d
        self.ascent = self.height - d              # extra leading on top, as internal leading

    def _init_bitmap(self, h):
        from PIL import ImageFont
        self.font = ImageFont.load_default() if not hasattr(ImageFont, "load_default_imagefont") \
            else ImageFont.load_default_imagefont()
        box = self.font.getbbox("Ag")
        natural = max(1, box[3])
        target = h if h > 0 else (-h if h < 0 else 16)
        self.scale = max(1, int(round(target / natural)))
        self.em = natural * self.scale
        self.height = target if h > 0 else natural * self.scale
        self.ascent = min(self.height, int(round(0.8 * natural * self.scale)))
        self.descent = self.height - self.ascent

    def _raw_length(self, text):
        if not text:
            return 0.0
        if self.bitmap:
            return float(self.font.getlength(text) * self.scale)
        return float(self.font.getlength(text))

    def _segments(self, text, expand_tabs):
        """[(x, piece)] of a line: tabs jump to the next stop (DT_EXPANDTABS) or are empty."""
        out, x = [], 0
        for k, piece in enumerate(text.split("\t")):
            if k and expand_tabs:
                x = (x // self.tab + 1) * self.tab
            if piece:
                out.append((x, piece))
                x += int(round(self._raw_length(piece) * self.sx))
        return out, x

    def extent(self, text, expand_tabs=False):
        w = self._segments(text, expand_tabs)[1]
        return w + self.smear if w else 0

    def render(self, text, expand_tabs=False):
        """(coverage uint8 array of tmHeight rows, x of the pen origin in it)."""
        from PIL import Image, ImageDraw
        segs, width = self._segments(text, expand_tabs)
        pad = self.em // 2 + 2
        slant = int(np.ceil(_ITALIC_SLANT * self.ascent)) if self.italic else 0
        w = width + 2 * pad + slant + self.smear + 1
        if self.sx != 1.0:
            raw_w = int(np.ceil(w / self.sx)) + 2
        else:
            raw_w = w
        img = Image.new("L", (raw_w, self.height), 0)
        draw = ImageDraw.Draw(img)
        if self.aliased:
            draw.fontmode = "1"
        for x, piece in segs:
            px = (pad + x) / self.sx              # the pen at pad once scaled by Width
            if self.bitmap:
                self._draw_bitmap(img, px, piece)
            else:
                draw.text((px, self.ascent), piece, font=self.font, fill=255, anchor="ls")
        if self.sx != 1.0:
            img = img.resize((w, self.height), Image.NEAREST if self.aliased else Image.BILINEAR)
        if self.italic:
            img = img.transform(img.size, Image.AFFINE, (1, _ITALIC_SLANT, -_ITALIC_SLANT * self.ascent, 0, 1, 0),
                                Image.NEAREST if self.aliased else Image.BILINEAR)
        cov = np.asarray(img, np.uint8).copy()
        if self.smear:
            smeared = cov.copy()
            for k in range(1, self.smear + 1):
                np.maximum(smeared[:, k:], cov[:, :-k], out=smeared[:, k:])
            cov = smeared
        return cov, pad

    def _draw_bitmap(self, img, px, piece):
        from PIL import Image, ImageDraw
        n = self.scale
        small = Image.new("L", (int(self.font.getlength(piece)) + 2, max(1, self.height // n) + 2), 0)
        ImageDraw.Draw(small).text((0, 0), piece, font=self.font, fill=255)
        big = small.resize((small.width * n, small.height * n), Image.NEAREST)
        img.paste(big, (int(round(px)), self.ascent - int(round(0.8 * self.em))), big)


# ---------------------------------------------------------------- ID3DXFont
class ID3DXFont(Unknown):
    _interface = "ID3DXFont"
    _CACHE_LINES = 256

    def __init__(self, device, desc):
        super().__init__()
        self._device = device
        self._desc = D3DXFONT_DESC.from_buffer_copy(desc)
        self._face = _Face(self._desc)
        self._lines = collections.OrderedDict()
        device.AddRef()                 # Wine core.c test_ID3DXFont: the font holds its device

    def _destroy(self):
        self._lines.clear()
        if not self._device.released:
            self._device.Release()

    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device

    def GetDesc(self):
        self._check_alive()
        return D3DXFONT_DESC.from_buffer_copy(self._desc)

    def GetTextMetrics(self):
        """-> TEXTMETRIC of the font (C: GetTextMetrics(&tm) returning TRUE)."""
        self._check_alive()
        f, d = self._face, self._desc
        tm = TEXTMETRIC()
        tm.tmHeight, tm.tmAscent, tm.tmDescent = f.height, f.ascent, f.descent
        tm.tmInternalLeading = max(0, f.height - f.em)
        tm.tmAveCharWidth, tm.tmMaxCharWidth = f.ave_width, f.max_width
        tm.tmWeight = d.Weight if d.Weight else lib.FW_NORMAL
        tm.tmOverhang = f.smear
        tm.tmDigitizedAspectX = tm.tmDigitizedAspectY = 96
        tm.tmFirstChar, tm.tmLastChar, tm.tmDefaultChar, tm.tmBreakChar = 32, 255, 63, 32
        tm.tmItalic = int(f.italic)
        tm.tmPitchAndFamily = d.PitchAndFamily
        tm.tmCharSet = d.CharSet
        return tm

    def GetDC(self):
        self._check_alive()
        return None           # there is no GDI device context headless

    def OnLostDevice(self):
        """Nothing is in D3DPOOL_DEFAULT; the cached glyph lines are dropped."""
        self._check_alive()
        self._lines.clear()
        return lib.D3D_OK

    def OnResetDevice(self):
        self._check_alive()
        return lib.D3D_OK

    def PreloadText(self, pString, Count):
        """Render the text's lines ahead of DrawText (D3DX fills its glyph textures)."""
        self._check_alive()
        if pString is None:
            if Count == 0:
                return lib.D3D_OK
            raise invalid_call("PreloadText of a NULL string with Count %d" % Count)
        for line in _text(pString, Count).replace("\r", "").split("\n"):
            if line:
                self._line(line, False)
        return lib.D3D_OK

    def PreloadCharacters(self, First, Last):
        self._check_alive()
        from .._args import to_uint
        First, Last = to_uint(First, "First"), to_uint(Last, "Last")
        if Last - First > 0x10FFFF or Last > 0x10FFFF:
            raise invalid_call("PreloadCharacters %d..%d: beyond the Unicode range" % (First, Last))
        for c in range(First, Last + 1):
            self._line(chr(c), False)
        return lib.D3D_OK

    def PreloadGlyphs(self, First, Last):
        self._check_alive()
        return lib.D3D_OK      # glyph indices belong to GDI; lines are rendered on first use

    def _line(self, text, expand_tabs):
        key = (text, expand_tabs)
        hit = self._lines.get(key)
        if hit is not None:
            self._lines.move_to_end(key)
            return hit
        hit = self._face.render(text, expand_tabs)
        self._lines[key] = hit
        if len(self._lines) > self._CACHE_LINES:
            self._lines.popitem(last=False)
        return hit

    # -------------------------------------------------------------- layout
    def _read_line(self, s, pos, width, fmt):
        """One line from s[pos:]: (text, width in pixels, next position or None)."""
        n = len(s)
        single = fmt & lib.DT_SINGLELINE
        tabs = bool(fmt & lib.DT_EXPANDTABS)
        chars, src = [], []
        i = pos
        while i < n and (s[i] != "\n" or single):
            if s[i] not in "\r\n":
                chars.append(s[i])
                src.append(i)
            i += 1
        line = "".join(chars)
        face = self._face
        cx = face.extent(line, tabs)
        if fmt & lib.DT_WORDBREAK and width >= 0 and cx > width:
            fit = 0
            while fit < len(line) and face.extent(line[:fit + 1], tabs) <= width:
                fit += 1
            # break before the last word start that fits (Uniscribe soft breaks), else
            # inside the word; trailing blanks go
            k = fit
            while k > 0 and not _soft_break(line, k):
                k -= 1
            if not _soft_break(line, k):
                k = fit
            used = k + 1 if k < len(line) and line[k].isspace() else k
            end = k
            while end > 0 and line[end - 1].isspace():
                end -= 1
            if used == 0:          # not even one character fits: take one, to progress
                used = end = 1
            i = src[used] if used < len(src) else i
            line = line[:end]
            cx = face.extent(line, tabs)
        if i < n and s[i] == "\n":
            i += 1
        return line, cx, (i if i < n else None)

    def _layout(self, s, rect, fmt, top):
        """Lines (text, cx) until the text ends or (without DT_NOCLIP) a line crosses the
        bottom; and the y below the last line."""
        lh = self._face.height
        width = rect.right - rect.left
        lines, pos, y = [], 0, top
        while pos is not None:
            text, cx, pos = self._read_line(s, pos, width, fmt)
            lines.append((text, cx))
            y += lh
            if not fmt & lib.DT_NOCLIP and y > rect.bottom:
                break
        return lines, y

    def _compute_rect(self, s, rect, fmt):
        top = rect.top
        lines, y = self._layout(s, rect, fmt, top)
        widest = max(cx for _, cx in lines)
        if fmt & lib.DT_CENTER:
            rect.left += _trunc_div2(rect.right - rect.left - widest)
            rect.right = rect.left + widest
        elif fmt & lib.DT_RIGHT:
            rect.left = rect.right - widest
        else:
            rect.right = rect.left + widest
        if fmt & lib.DT_VCENTER:
            rect.top += _trunc_div2(rect.bottom - y)
            rect.bottom = rect.top + y - top
        elif fmt & lib.DT_BOTTOM:
            rect.top += rect.bottom - y
        else:
            rect.bottom = y
        return rect.bottom - top

    # -------------------------------------------------------------- DrawText
    def DrawText(self, pSprite, pString, Count, pRect, Format, Color):
        """Draw text into the current render target; returns the text's height in pixels.
        DT_CALCRECT writes the text's rectangle into pRect and draws nothing."""
        self._check_alive()
        from .._args import null, to_color, to_dword
        pSprite, pRect = null(pSprite), null(pRect)
        if pSprite is not None:
            raise invalid_call("d3d9emu has no ID3DXSprite: DrawText takes None (NULL) as pSprite")
        fmt = to_dword(Format, "Format")
        Color = to_color(Color, "Color")
        if pString is None:
            return 0
        s = _text(pString, Count)
        if not s:
            return 0
        if fmt & lib.DT_CALCRECT:
            fmt |= lib.DT_NOCLIP
        if fmt & lib.DT_SINGLELINE:
            fmt &= ~lib.DT_WORDBREAK
        if pRect is not None and not isinstance(pRect, RECT):
            raise invalid_call("pRect must be a RECT or None")
        rect = pRect
        if rect is None or fmt & (lib.DT_CALCRECT | lib.DT_VCENTER | lib.DT_BOTTOM):
            if rect is None:
                rect = RECT(0, 0, 0, 0)
                fmt |= lib.DT_NOCLIP
            elif not fmt & lib.DT_CALCRECT:
                rect = RECT.from_buffer_copy(rect)
            top = rect.top
            height = self._compute_rect(s, rect, fmt)
            if fmt & lib.DT_CALCRECT:
                return height
        else:
            top = rect.top
        lines, y = self._layout(s, rect, fmt, rect.top)
        color = operator.index(Color) & 0xFFFFFFFF
        recorder = _device_module._recorder
        if recorder is not None and hasattr(recorder, "text"):
            # d3d9emu.compare.capture records the text to replay it (device.set_recorder)
            recorder.text(self._device, self._desc, s, RECT.from_buffer_copy(rect), fmt, color)
        tabs = bool(fmt & lib.DT_EXPANDTABS)
        clip = None if fmt & lib.DT_NOCLIP else (rect.left, rect.top, rect.right, rect.bottom)
        ly = rect.top
        for text, cx in lines:
            if text:
                if fmt & lib.DT_CENTER:
                    x = _trunc_div2(rect.left + rect.right - cx)
                elif fmt & lib.DT_RIGHT:
                    x = rect.right - cx
                else:
                    x = rect.left
                cov, origin = self._line(text, tabs)
                self._blend(cov, x - origin, ly, color, clip)
            ly += self._face.height
        return y - top

    def _blend(self, cov, x0, y0, color, clip):
        dev = self._device
        rt = dev._render_target
        vp = dev._state.viewport
        l, t, r, b = vp.X, vp.Y, vp.X + vp.Width, vp.Y + vp.Height
        if dev._rs[lib.D3DRS_SCISSORTESTENABLE]:
            sc = dev._state.scissor
            l, t, r, b = max(l, sc.left), max(t, sc.top), min(r, sc.right), min(b, sc.bottom)
        if clip is not None:
            l, t, r, b = max(l, clip[0]), max(t, clip[1]), min(r, clip[2]), min(b, clip[3])
        h, w = cov.shape
        l, t = max(l, x0, 0), max(t, y0, 0)
        r, b = min(r, x0 + w, rt.width), min(b, y0 + h, rt.height)
        if r <= l or b <= t:
            return
        c = cov[t - y0:b - y0, l - x0:r - x0]
        if not c.any():
            return
        alpha = ((color >> 24) & 0xFF) / 255.0
        a = c.astype(np.float32) * np.float32(alpha / 255.0)          # source alpha per pixel
        px = rt._data[:, :rt.width * 4].reshape(rt.height, rt.width, 4)[t:b, l:r]
        src = np.array([color & 0xFF, (color >> 8) & 0xFF, (color >> 16) & 0xFF], np.float32)
        dst = px[..., :3].astype(np.float32)
        a3 = a[..., None]
        px[..., :3] = np.rint(src * a3 + dst * (1.0 - a3)).astype(np.uint8)
        if rt.format == lib.D3DFMT_A8R8G8B8:
            # one blend for all four channels (no separate alpha blend): a*a + dst*(1 - a)
            da = px[..., 3].astype(np.float32)
            px[..., 3] = np.rint(255.0 * a * a + da * (1.0 - a)).astype(np.uint8)


def _soft_break(line, k):
    """A line may break before line[k]: the start of a word after blanks."""
    return 0 < k < len(line) and line[k - 1].isspace() and not line[k].isspace()


def _text(pString, Count):
    if isinstance(pString, (bytes, bytearray)):
        pString = bytes(pString).decode("latin-1")
    elif not isinstance(pString, str):
        raise TypeError("pString must be a str or bytes, not %s" % type(pString).__name__)
    from .._args import c_int
    Count = c_int(Count, "Count")
    if Count < 0:
        nul = pString.find("\0")
        return pString if nul < 0 else pString[:nul]
    return pString[:Count]


def D3DXCreateFontIndirect(pDevice, pDesc):
    """-> ID3DXFont for a D3DXFONT_DESC (C: D3DXCreateFontIndirect(dev, &desc, &font))."""
    from ..device import IDirect3DDevice9
    if not isinstance(pDevice, IDirect3DDevice9):
        raise invalid_call("D3DXCreateFontIndirect needs a device")
    pDevice._check_alive()
    if not isinstance(pDesc, D3DXFONT_DESC):
        raise invalid_call("D3DXCreateFontIndirect needs a D3DXFONT_DESC")
    return ID3DXFont(pDevice, pDesc)


def D3DXCreateFont(pDevice, Height, Width, Weight, MipLevels, Italic, CharSet, OutputPrecision, Quality,
                   PitchAndFamily, pFaceName):
    """-> ID3DXFont (C: D3DXCreateFont(dev, ..., "Times New Roman", &font))."""
    from .._args import c_int
    d = D3DXFONT_DESC()
    d.Height, d.Width, d.Weight, d.MipLevels = (c_int(Height, "Height"), c_int(Width, "Width"),
                                                c_int(Weight, "Weight"), c_int(MipLevels, "MipLevels"))
    d.Italic = int(bool(c_int(Italic, "Italic")))
    d.CharSet, d.OutputPrecision = c_int(CharSet, "CharSet"), c_int(OutputPrecision, "OutputPrecision")
    d.Quality, d.PitchAndFamily = c_int(Quality, "Quality"), c_int(PitchAndFamily, "PitchAndFamily")
    if pFaceName is not None and not isinstance(pFaceName, (str, bytes)):
        raise TypeError("pFaceName must be a str, not %s" % type(pFaceName).__name__)
    d.FaceName = pFaceName if pFaceName is not None else ""
    return D3DXCreateFontIndirect(pDevice, d)


__all__ = sorted(CONSTANTS) + ["D3DXFONT_DESC", "TEXTMETRIC", "ID3DXFont", "D3DXCreateFont",
                               "D3DXCreateFontIndirect"]
