"""ID3DXEffect: effects (.fx) compiled in Python and run through the device's ordinary setters.

    fx, errors = D3DXCreateEffectFromFile(dev, "pointlight.fx", None, None, D3DXSHADER_DEBUG, None)
    hTech = fx.GetTechniqueByName("PointLightTech")
    fx.SetMatrix("gWVP", W * V * P)
    n = fx.Begin(0)
    for i in range(n):
        fx.BeginPass(i)
        ...; fx.CommitChanges(); mesh.DrawSubset(0)
        fx.EndPass()
    fx.End()

How it maps onto the device (the model of Wine's d3dx9 effect runtime; behaviour checked
against Wine's dlls/d3dx9_36/tests/effect.c, values recorded on Windows):

- Creation compiles every `compile` of every pass (each entry point and profile once) and
  builds the parameter tree (`effect_params`), the techniques and passes, and each pass's
  state assignments (`effect_states`). The first technique is current.
- `BeginPass(i)` applies every state of the pass in order through the device's setters
  (SetRenderState, SetTransform, LightEnable, SetVertexShader ...; light and material fields
  collect into one D3DLIGHT9 / D3DMATERIAL9, zeroed at BeginPass, sent at the end) and uploads
  the shaders' constants from the parameters by their constant tables (matrices into column
  registers as the tables say).
- Parameter setters only change the effect's copy. `CommitChanges()` sends what changed since
  the pass was applied: the constants of changed parameters (runs of adjacent registers in one
  call) and the states whose values read them. Draws read the device's registers, so a
  SetMatrix without CommitChanges leaves the old matrix on screen, as on Windows. On a device
  of the ordinary class not recording a state block, the constants are written straight into
  its register files (`_direct_device`; what the setters would store), for speed.
- `Begin(flags)` saves the state the technique's passes touch (unless D3DXFX_DONOTSAVESTATE):
  a state block recorded once per technique by applying every pass between BeginStateBlock
  and EndStateBlock, captured at each Begin and applied at `End()` (how FillMode = WireFrame is
  undone); device states no state group covers yet are saved through their getters.
"""
import ctypes
import functools
import os
import re

import numpy as np

from .._ffi import ffi
from .._ffi import lib as L
from .._args import c_int, number_array, to_bool, to_float, to_int, to_int32, to_uint
from ..hresult import D3DError
from ..hlsl import api as hlsl_api
from ..hlsl import ast as A
from ..hlsl import types as T
from ..hlsl.preprocess import FolderInclude
from ..resource import Unknown
from ..shader import rules as R
from .. import stateblock
from . import effect_params as P
from . import effect_states as S
from ..types import D3DLIGHT9, D3DMATERIAL9
from .buffer import text_buffer
from .math import D3DXMATRIX, D3DXVECTOR4

__all__ = ["D3DXCreateEffect", "D3DXCreateEffectEx", "D3DXCreateEffectFromFile", "D3DXCreateEffectFromFileEx",
           "D3DXCreateEffectPool", "ID3DXEffect", "ID3DXEffectPool", "D3DXEFFECT_DESC", "D3DXTECHNIQUE_DESC",
           "D3DXPASS_DESC", "D3DXFUNCTION_DESC", "D3DXPARAMETER_DESC"]

D3DXPARAMETER_DESC = P.D3DXPARAMETER_DESC
CREATOR = "d3d9emu HLSL compiler"
_SHADER_SETTERS = {"SetVertexShader", "SetPixelShader", "SetVertexShaderConstantF", "SetVertexShaderConstantI",
                   "SetVertexShaderConstantB", "SetPixelShaderConstantF", "SetPixelShaderConstantI",
                   "SetPixelShaderConstantB"}
_SAMPLER_SETTERS = {"SetSamplerState", "SetTexture"}


def invalid(msg):
    return D3DError(L.D3DERR_INVALIDCALL, msg)


class D3DXEFFECT_DESC:
    def __init__(self, Creator, Parameters, Techniques, Functions):
        self.Creator, self.Parameters, self.Techniques, self.Functions = Creator, Parameters, Techniques, Functions


class D3DXTECHNIQUE_DESC:
    def __init__(self, Name, Passes, Annotations):
        self.Name, self.Passes, self.Annotations = Name, Passes, Annotations


class D3DXPASS_DESC:
    def __init__(self, Name, Annotations, pVertexShaderFunction, pPixelShaderFunction):
        self.Name, self.Annotations = Name, Annotations
        self.pVertexShaderFunction = pVertexShaderFunction
        self.pPixelShaderFunction = pPixelShaderFunction


class D3DXFUNCTION_DESC:
    def __init__(self, Name, Annotations):
        self.Name, self.Annotations = Name, Annotations


# ---- techniques, passes, functions -------------------------------------------------------------
class EffectTechnique:
    def __init__(self, name, annotations):
        self.name = name
        self.annotations = annotations
        self.passes = []
        self.saved = {}          # Begin flags -> (state block, [manual saves])

    def __repr__(self):
        return "<D3DXHANDLE technique %s>" % self.name


class EffectPass:
    def __init__(self, technique, name, annotations, index):
        self.technique = technique
        self.name = name
        self.annotations = annotations
        self.index = index
        self.actions = []        # StateAction, in source order
        self.vs = None           # CompiledShader of the pass's vertex shader (None: none / fixed function)
        self.ps = None
        self.shadows = []        # register mirrors of the pass's shader constants
        self.deps = {}           # Storage -> [callable] re-run by CommitChanges (states)
        self.cdeps = {}          # Storage -> [(Shadow, ConstOp)] of its shader constants
        self.direct = None       # Storage -> [callable] writing them into the device (see _direct_writers)
        self.used = set()        # Storage of every parameter the pass reads

    def __repr__(self):
        return "<D3DXHANDLE pass %s.%s>" % (self.technique.name, self.name)


class EffectFunction:
    def __init__(self, name):
        self.name = name
        self.annotations = []

    def __repr__(self):
        return "<D3DXHANDLE function %s>" % self.name


# ---- shader constants ------------------------------------------------------------------------
class ConstOp:
    """One block of registers from one parameter: registers lo..hi, components c0..c1 of a
    float (or int) mirror = the parameter's values at `o` shaped (rows, cols), transposed for
    column-major matrices. Bool mirrors are one value per register."""
    __slots__ = ("lo", "hi", "c0", "c1", "st", "o", "rows", "cols", "trans", "src", "regset")
    FILL = {L.D3DXRS_FLOAT4: np.zeros(4, np.float32), L.D3DXRS_INT4: np.int32([0, 0, 1, 0])}

    def __init__(self, regset, lo, hi, c0, c1, st, o, rows, cols, trans):
        self.regset = regset
        self.lo, self.hi, self.c0, self.c1 = lo, hi, c0, c1
        self.st, self.o, self.rows, self.cols, self.trans = st, o, rows, cols, trans
        self.src = None
        if regset == L.D3DXRS_FLOAT4 and st.all_float:
            self.src = self._shape(st.f32)          # a live view: no work per upload

    def _shape(self, vals):
        v = vals[self.o:self.o + self.rows * self.cols]
        if self.regset == L.D3DXRS_BOOL:
            return v
        v = v.reshape(self.rows, self.cols)
        v = v.T if self.trans else v
        return v[:self.hi - self.lo]

    def write(self, arr):
        if self.regset == L.D3DXRS_BOOL:
            arr[self.lo:self.hi] = self._shape(self.st.ints())[:self.hi - self.lo] != 0
        elif self.src is not None:
            arr[self.lo:self.hi, self.c0:self.c1] = self.src
        elif self.regset == L.D3DXRS_FLOAT4:
            arr[self.lo:self.hi, self.c0:self.c1] = self._shape(self.st.floats())
        else:
            arr[self.lo:self.hi, self.c0:self.c1] = self._shape(self.st.ints())

    def writer(self, dest):
        """A callable writing the op's whole registers into `dest` (a device register file):
        the parameter's components, and the components it leaves, as the effect's mirror
        holds them (0; int registers 0, 0, 1, 0)."""
        lo, hi, c0, c1 = self.lo, self.hi, self.c0, self.c1
        if self.regset == L.D3DXRS_BOOL:
            return lambda: self.write(dest)
        src = self.src
        if src is not None and c0 == 0 and c1 == 4 and src.flags.c_contiguous:
            return functools.partial(ffi.memmove, ffi.cast("char *", dest[lo:hi].ctypes.data),
                                     ffi.cast("char *", src.ctypes.data), 16 * (hi - lo))
        part = c0 > 0 or c1 < 4
        if src is not None and not part:
            return functools.partial(np.copyto, dest[lo:hi], src)
        fill = self.FILL[self.regset]
        if not part:
            return lambda: self.write(dest)

        def write():
            dest[lo:hi] = fill
            self.write(dest)
        return write


class Shadow:
    """The effect's mirror of one register file of one pass's shader (float, int or bool
    constants of the vertex or pixel shader) and the register runs waiting to be sent."""
    __slots__ = ("setter", "regset", "arr", "pending", "ops", "kind")

    def __init__(self, setter, regset, nregs):
        self.setter = setter
        self.regset = regset
        if regset == L.D3DXRS_BOOL:
            self.arr = np.zeros(nregs, np.int32)
        elif regset == L.D3DXRS_INT4:
            self.arr = np.tile(np.int32([0, 0, 1, 0]), (nregs, 1))      # D3DX fills int registers so
        else:
            self.arr = np.zeros((nregs, 4), np.float32)
        self.pending = []
        self.ops = []
        self.kind = "vs"

    def write(self, op):
        op.write(self.arr)
        self.pending.append((op.lo, op.hi))

    def flush(self, call):
        if not self.pending:
            return
        runs = sorted(self.pending)
        self.pending = []
        lo, hi = runs[0]
        for a, b in runs[1:]:
            if a <= hi:
                hi = max(hi, b)
                continue
            call(self.setter, lo, self.arr[lo:hi], hi - lo)
            lo, hi = a, b
        call(self.setter, lo, self.arr[lo:hi], hi - lo)


def _const_ops(regset, p, td, reg, end):
    """ConstOps writing parameter p (an EffectParam) into registers from `reg` as the constant
    table's type `td` lays it out, stopping at register `end`."""
    ops = []
    st = p.store
    if td.elements > 1 and p.elements:
        etd = type(td)(td.cls, td.type, td.rows, td.cols, 1, td.members)
        for e in p.items[:td.elements]:
            if reg >= end:
                break
            sub = _const_ops(regset, e, etd, reg, end)
            ops += sub
            reg += _natural(etd, regset)
        return ops
    if td.cls == L.D3DXPC_STRUCT:
        for (name, mtd), m in zip(td.members, p.members):
            ops += _const_ops(regset, m, mtd, reg, end)
            reg += _natural(mtd, regset) * mtd.elements
        return ops
    if reg >= end:
        return ops
    rows, cols = td.rows, td.cols
    if regset == L.D3DXRS_BOOL:
        n = min(rows * cols, end - reg)
        return [ConstOp(regset, reg, reg + n, 0, 1, st, p.offset, rows, cols, False)]
    if td.cls == L.D3DXPC_MATRIX_COLUMNS:
        n = min(cols, end - reg)
        return [ConstOp(regset, reg, reg + n, 0, rows, st, p.offset, rows, cols, True)]
    n = min(rows, end - reg)
    return [ConstOp(regset, reg, reg + n, 0, cols, st, p.offset, rows, cols, False)]


def _natural(td, regset):
    if td.cls == L.D3DXPC_STRUCT:
        return sum(_natural(m, regset) * m.elements for _, m in td.members)
    if regset == L.D3DXRS_BOOL:
        return td.rows * td.cols
    return td.cols if td.cls == L.D3DXPC_MATRIX_COLUMNS else td.rows


# ---- state values ------------------------------------------------------------------------------
class _Value:
    """A compiled state value: `get()` returns numbers (a float64 array), an int, an object or
    None; `deps` the Storage objects it reads."""

    def __init__(self, get, deps=(), const=False):
        self.get = get
        self.deps = set(deps)
        self.const = const


def _const(v):
    return _Value(lambda: v, (), True)


class StateAction:
    """One assignment of a pass: `sdef` (effect_states.StateDef), `index`, `value` (a _Value),
    or for shader states `shader` (a CompiledShader, or None for NULL)."""
    __slots__ = ("sdef", "index", "value", "shader", "where", "kind")

    def __init__(self, sdef, index, value, where, shader=None):
        self.sdef = sdef
        self.kind = sdef.kind
        self.index = index
        self.value = value
        self.shader = shader
        self.where = where


# ---- the pool ----------------------------------------------------------------------------------
class ID3DXEffectPool(Unknown):
    """Parameters declared `shared` live here, one per name and type, for every effect created
    with the pool (Wine test_effect_shared_parameters: same value seen by all of them; a changed
    value reaches each effect's CommitChanges; the parameter goes away with its last effect)."""
    _interface = "ID3DXEffectPool"

    def __init__(self):
        super().__init__()
        self._shared = {}        # (name, type signature) -> Storage


def D3DXCreateEffectPool():
    """A new ID3DXEffectPool (the out-parameter returned)."""
    return ID3DXEffectPool()


# ---- the effect ------------------------------------------------------------------------------
class ID3DXEffect(Unknown):
    _interface = "ID3DXEffect"

    def __init__(self, device, front, flags, pool, skip, source):
        super().__init__()
        self._device = device
        self._front = front
        self._flags = int(flags)
        self._pool = pool
        self._source = source            # (data, filename, defines, include) for CloneEffect
        self._skip_text = skip
        self._dirty = set()
        self._shader_objects = {}        # id(CompiledShader) -> device shader object
        self._compiled = {}              # (entry, profile, args text) -> CompiledShader
        self._begun = False
        self._begin_flags = 0
        self._active = None              # the active EffectPass
        self._saved = None
        self._lights = {}
        self._material = None
        self._lights_dirty = False
        self._recording = False
        self._manual = None
        self._direct = _direct_device(device)
        self.params = []
        self.techniques = []
        self.functions = []
        self._build_parameters()
        self._skipped = self._skip_set(skip)
        self._build_techniques()
        if front.diags.has_errors():
            raise _compile_error(front.diags.text())
        for t in self.techniques:
            for p in t.passes:
                self._build_uploads(p)
        self._technique = self.techniques[0] if self.techniques else None
        self.functions = [EffectFunction(name) for name in front.module.functions]
        self._own_handles = None
        self._own_handles = self._owned()
        if pool is not None:
            pool.AddRef()
        device.AddRef()

    # ---- building ----------------------------------------------------------------------------
    def _build_parameters(self):
        for sym in self._front.module.parameters:
            d = sym.decl
            flags = 0
            if "shared" in d.storage:
                flags |= L.D3DX_PARAMETER_SHARED
            if "const" in d.storage or "const" in d.type.modifiers:
                flags |= L.D3DX_PARAMETER_LITERAL
            st, fresh = self._storage_for(sym, flags)
            p = P.build_param(sym.name, sym.type, d.semantic, flags, st)
            p.decl = d
            p.init = d.init
            if isinstance(d.init, A.SamplerState):
                p.sampler_states = d.init.states
            elif fresh and d.init is not None:
                self._initialise(p, d.init, sym.type)
            p.annotations = self._annotations(d.annotations, p.full_name)
            st.dirty.append(self._dirty)
            self.params.append(p)

    def _storage_for(self, sym, flags):
        if self._pool is not None and flags & L.D3DX_PARAMETER_SHARED:
            key = (sym.name, _signature(sym.type))
            st = self._pool._shared.get(key)
            if st is not None:
                st.users += 1
                return st, False
            st = P.make_storage(sym.type)
            st.key = key
            st.users = 1
            self._pool._shared[key] = st
            return st, True
        st = P.make_storage(sym.type)
        st.users = 1
        return st, True

    def _initialise(self, p, init, t):
        if isinstance(init, A.Literal) and init.kind == "string":
            p.store.objects[0] = init.value
            return
        if isinstance(init, A.Compile):
            return          # a shader parameter: compiled when a pass uses it
        if isinstance(init, A.InitList) and p.cls == P.OBJECT:
            for i, it in enumerate(init.items):
                if isinstance(it, A.Literal) and it.kind == "string":
                    p.store.objects[p.obj_offset + i] = it.value
            return
        vals = hlsl_api._const_values(init)
        if vals is None:
            vals = _static_values(init)
        if vals is not None:
            if len(vals) == 1 and p.dwords > 1:
                vals = vals * p.dwords
            P.fill(p, vals)

    def _annotations(self, decls, owner):
        out = []
        for a in decls:
            t = a.resolved_type
            st = P.make_storage(t)
            ap = P.build_param(a.name, t, None, L.D3DX_PARAMETER_ANNOTATION, st,
                               full_name="%s@%s" % (owner, a.name))
            if a.init is not None:
                self._initialise(ap, a.init, t)
            out.append(ap)
        return out

    def _skip_set(self, skip):
        """D3DXCreateEffectEx's pSkipConstants: parameters the effect leaves to the program.
        A skipped parameter must have an explicit register, and no pass state may read it
        (Wine test_effect_skip_constants); names that are not parameters are ignored."""
        out = set()
        if not skip:
            return out
        if isinstance(skip, bytes):
            skip = skip.decode()
        if not isinstance(skip, str):
            raise TypeError("pSkipConstants must be a str (names separated by ';') or None, not %s"
                            % type(skip).__name__)
        names = [n for n in re.split(r"[^A-Za-z0-9_]+", skip) if n]
        for n in names:
            p = next((q for q in self.params if q.name == n), None)
            if p is None:
                continue
            out.add(p.store)
        return out

    def _build_techniques(self):
        module = self._front.module
        for td in module.techniques:
            t = EffectTechnique(td.name or "", self._annotations(td.annotations, td.name or ""))
            for k, pd in enumerate(td.passes):
                ep = EffectPass(t, pd.name or "", self._annotations(pd.annotations, pd.name or ""), k)
                for s in pd.states:
                    act = self._state_action(s, ep)
                    if act is not None:
                        ep.actions.append(act)
                t.passes.append(ep)
            self.techniques.append(t)

    def _error(self, loc, code, msg):
        self._front.diags.error(loc, code, msg)

    def _state_action(self, s, ep):
        sdef = S.lookup(s.name)
        where = "pass '%s' of technique '%s'" % (ep.name, ep.technique.name)
        if sdef is None:
            self._error(s.loc, "X3000", "unrecognized state '%s'" % s.name)
            return None
        index = 0
        if s.index is not None:
            v = _static_values(s.index)
            if v is None or len(v) != 1 or v[0] != int(v[0]) or v[0] < 0:
                self._error(s.index.loc, "X3000", "the index of state '%s' must be a non-negative integer "
                            "constant" % s.name)
                return None
            index = int(v[0])
        if sdef.kind in ("vs", "ps"):
            shader = self._shader_value(s.value, sdef.kind, ep)
            if shader is False:
                return None
            if sdef.kind == "vs":
                ep.vs = shader
            else:
                ep.ps = shader
            return StateAction(sdef, index, None, where, shader)
        value = self._compile_value(s.value, sdef, s)
        if value is None:
            return None
        act = StateAction(sdef, index, value, where)
        for st in value.deps:
            ep.used.add(st)
            if st in self._skipped:
                raise invalid("pSkipConstants: '%s' is read by the state '%s' of %s" % (
                    self._param_of_storage(st).name, s.name, where))
            ep.deps.setdefault(st, []).append(lambda a=act: self._apply_action(a))
        return act

    def _param_of_storage(self, st):
        return next(p for p in self.params if p.store is st)

    def _shader_value(self, v, stage, ep):
        """The CompiledShader a VertexShader/PixelShader state names (None for NULL), or False
        after reporting an error."""
        if isinstance(v, A.Compile):
            if v.function is None:
                return False
            if not v.profile.lower().startswith(stage):
                self._error(v.loc, "X3000", "a %s cannot be set from a %s profile (%s)" % (
                    "vertex shader" if stage == "vs" else "pixel shader", v.profile[:2], v.profile))
                return False
            return self._compile(v)
        if isinstance(v, A.Ident) and v.name.lower() == "null" and v.symbol is None:
            return None
        if isinstance(v, A.Literal) and v.kind == "int" and v.value == 0:
            return None
        sym = getattr(v, "symbol", None)
        if sym is not None and isinstance(getattr(sym.decl, "init", None), A.Compile):
            return self._compile(sym.decl.init)
        self._error(v.loc, "X3000", "a shader state takes compile <profile> <function>(), a shader "
                    "parameter or NULL")
        return False

    def _compile(self, c):
        key = (c.entry, c.profile.lower(), tuple(_args_text(a) for a in c.args))
        sh = self._compiled.get(key)
        if sh is None:
            sh = hlsl_api.compile_entry(self._front, c.entry, c.profile, self._flags, c.args, c.entry_loc)
            if sh is None:
                return False
            self._compiled[key] = sh
        return sh

    def _compile_value(self, node, sdef, s):
        try:
            return _compile_value(self, node, sdef)
        except _ValueError as e:
            self._error(getattr(e.node, "loc", None) or s.loc, "X3000", "state '%s': %s" % (s.name, e))
            return None

    def _build_uploads(self, ep):
        """The register mirrors and ConstOps of the pass's shaders' constants."""
        for stage, sh in (("Vertex", ep.vs), ("Pixel", ep.ps)):
            if sh is None or sh is False:
                continue
            by_set = {}
            for c in sh.constants:
                p = next((q for q in self.params if q.name == c.name), None)
                if p is not None and p.store in self._skipped and not p.decl.register:
                    raise invalid("pSkipConstants: '%s' is a constant of a shader but has no register binding "
                                  "(: register(cN)), so the program could not set it" % p.name)
                if p is None or p.store in self._skipped or c.regset == L.D3DXRS_SAMPLER:
                    continue
                ops = _const_ops(c.regset, p, c.tdesc, c.index, c.index + c.count)
                by_set.setdefault(c.regset, []).append((p.store, ops))
                ep.used.add(p.store)
            for regset, items in by_set.items():
                suffix = {L.D3DXRS_FLOAT4: "F", L.D3DXRS_INT4: "I", L.D3DXRS_BOOL: "B"}[regset]
                n = max(op.hi for _, ops in items for op in ops) if any(ops for _, ops in items) else 0
                if n == 0:
                    continue
                sh_ = Shadow("Set%sShaderConstant%s" % (stage, suffix), regset, n)
                ep.shadows.append(sh_)
                sh_.kind = "vs" if stage == "Vertex" else "ps"
                for st, ops in items:
                    sh_.ops += ops
                    ep.cdeps.setdefault(st, []).extend((sh_, op) for op in ops)

    # ---- handles -----------------------------------------------------------------------------
    def _strings_ok(self):
        return not self._flags & L.D3DXFX_LARGEADDRESSAWARE

    def _owned(self):
        """Every parameter handle of this effect: members, elements, annotations included."""
        own = self._own_handles
        if own is None:
            own = set()
            todo = list(self.params)
            for t in self.techniques:
                todo += t.annotations
                for ps in t.passes:
                    todo += ps.annotations
            while todo:
                p = todo.pop()
                if id(p) in own:
                    continue
                own.add(id(p))
                todo += p.members + p.items + p.annotations
            self._own_handles = own
        return own

    def _param(self, h, what="parameter"):
        if isinstance(h, P.EffectParam):
            if id(h) not in self._own_handles:
                # D3DX would write through the pointer into the other effect's parameter
                raise invalid("%r is a handle of another effect" % (h,))
            return h
        if isinstance(h, (str, bytes)) and self._strings_ok():
            p = self.GetParameterByName(None, h)
            if p is not None:
                return p
            raise invalid("unknown %s %r" % (what, h))
        if h is None or h == 0:
            raise invalid("the %s handle is NULL" % what)
        raise invalid("%r is not a parameter handle" % (h,))

    def _param_or_none(self, h):
        try:
            return self._param(h)
        except D3DError:
            return None

    def _tech(self, h):
        if isinstance(h, EffectTechnique):
            # another effect's technique is not this effect's (D3DX would follow the pointer)
            return h if any(t is h for t in self.techniques) else None
        if isinstance(h, (str, bytes)) and self._strings_ok():
            name = h.decode() if isinstance(h, bytes) else h
            t = next((t for t in self.techniques if t.name == name), None)
            if t is not None:
                return t
        return None

    def _pass(self, h):
        return h if isinstance(h, EffectPass) else None

    # ---- descriptions -------------------------------------------------------------------------
    def GetDesc(self):
        return D3DXEFFECT_DESC(CREATOR, len(self.params), len(self.techniques), len(self.functions))

    def GetParameterDesc(self, hParameter):
        return self._param(hParameter).desc()

    def GetTechniqueDesc(self, hTechnique):
        t = self._tech(hTechnique)
        if t is None:
            raise invalid("GetTechniqueDesc: unknown technique %r" % (hTechnique,))
        return D3DXTECHNIQUE_DESC(t.name, len(t.passes), len(t.annotations))

    def GetPassDesc(self, hPass):
        p = self._pass(hPass)
        if p is None:
            raise invalid("GetPassDesc: %r is not a pass handle" % (hPass,))
        vs = p.vs.bytes if p.vs else None
        ps = p.ps.bytes if p.ps else None
        return D3DXPASS_DESC(p.name, len(p.annotations), vs, ps)

    def GetFunctionDesc(self, hFunction):
        f = hFunction if isinstance(hFunction, EffectFunction) else self.GetFunctionByName(hFunction)
        if f is None:
            raise invalid("GetFunctionDesc: unknown function %r" % (hFunction,))
        return D3DXFUNCTION_DESC(f.name, 0)

    # ---- finding handles ---------------------------------------------------------------------
    def GetParameter(self, hParameter, Index):
        """A top-level parameter (hParameter None) or a member of a struct parameter."""
        Index = to_int(Index, "Index")
        if hParameter is None or hParameter == 0:
            return self.params[Index] if 0 <= Index < len(self.params) else None
        p = self._param_or_none(hParameter)
        if p is None or p.elements or not 0 <= Index < len(p.members):
            return None
        return p.members[Index]

    def GetParameterByName(self, hParameter, pName):
        if isinstance(pName, bytes):
            pName = pName.decode()
        if hParameter is None or hParameter == 0:
            return P.find(self.params, pName) if pName is not None else None
        if isinstance(hParameter, (str, bytes)):
            name = hParameter.decode() if isinstance(hParameter, bytes) else hParameter
            parent = P.find(self.params, name) if self._strings_ok() else None
        else:
            parent = hParameter if isinstance(hParameter, P.EffectParam) else None
        if parent is None:
            return None
        if pName is None:
            return parent
        return P.find(parent.members if not parent.elements else [], pName)

    def GetParameterBySemantic(self, hParameter, pSemantic):
        if isinstance(pSemantic, bytes):
            pSemantic = pSemantic.decode()
        if pSemantic is None:
            return None
        if hParameter is None or hParameter == 0:
            pool = self.params
        else:
            p = self._param_or_none(hParameter)
            if p is None:
                return None
            pool = p.members if not p.elements else []
        return next((p for p in pool if p.semantic and p.semantic.upper() == pSemantic.upper()), None)

    def GetParameterElement(self, hParameter, Index):
        Index = to_int(Index, "Index")
        p = self._param_or_none(hParameter)
        if p is None or not 0 <= Index < p.elements:
            return None
        return p.items[Index]

    def GetTechnique(self, Index):
        Index = to_int(Index, "Index")
        return self.techniques[Index] if 0 <= Index < len(self.techniques) else None

    def GetTechniqueByName(self, pName):
        if isinstance(pName, bytes):
            pName = pName.decode()
        return next((t for t in self.techniques if t.name == pName), None)

    def GetPass(self, hTechnique, Index):
        Index = to_int(Index, "Index")
        t = self._tech(hTechnique)
        if t is None or not 0 <= Index < len(t.passes):
            return None
        return t.passes[Index]

    def GetPassByName(self, hTechnique, pName):
        t = self._tech(hTechnique)
        if isinstance(pName, bytes):
            pName = pName.decode()
        if t is None:
            return None
        return next((p for p in t.passes if p.name == pName), None)

    def GetFunction(self, Index):
        Index = to_int(Index, "Index")
        return self.functions[Index] if 0 <= Index < len(self.functions) else None

    def GetFunctionByName(self, pName):
        if isinstance(pName, bytes):
            pName = pName.decode()
        return next((f for f in self.functions if f.name == pName), None)

    def _annotations_of(self, h):
        if isinstance(h, (EffectTechnique, EffectPass, EffectFunction)):
            return h.annotations
        p = self._param_or_none(h) if h is not None else None
        if p is not None:
            return p.annotations
        t = self._tech(h)
        return t.annotations if t is not None else None

    def GetAnnotation(self, hObject, Index):
        Index = to_int(Index, "Index")
        anns = self._annotations_of(hObject)
        if anns is None or not 0 <= Index < len(anns):
            return None
        return anns[Index]

    def GetAnnotationByName(self, hObject, pName):
        if isinstance(pName, bytes):
            pName = pName.decode()
        anns = self._annotations_of(hObject)
        if anns is None or pName is None:
            return None
        return P.find(anns, pName)

    # ---- values --------------------------------------------------------------------------------
    def SetValue(self, hParameter, pData, Bytes):
        Bytes = to_uint(Bytes, "Bytes")
        if type(hParameter) is P.EffectParam and id(hParameter) in self._own_handles:
            n = hParameter.fast_n
            if n and n <= Bytes:
                t = type(pData)
                size = _CT_SIZE.get(t)
                if size is None:
                    size = _ct_size(t)
                if size >= n:                   # a ctypes structure or array: copy its bytes
                    _ffi_memmove(hParameter.fast_dst, pData, n)
                    st = hParameter.store
                    for d in st.dirty:
                        d.add(st)
                    return L.D3D_OK
        P.set_value(self._param(hParameter), pData, Bytes)
        return L.D3D_OK

    def GetValue(self, hParameter, pData=None, Bytes=None):
        """The parameter's packed bytes (objects: the object or a list of them). With a writable
        pData (bytearray, numpy array, ctypes structure) the bytes are also copied into it."""
        p = self._param(hParameter)
        if Bytes is None:
            Bytes, pData = (pData, None) if isinstance(pData, int) else (p.bytes, pData)
        out = P.get_value(p, Bytes)
        if pData is not None and isinstance(out, bytes):
            try:
                dst = memoryview(pData).cast("B")
                if dst.readonly or len(dst) < len(out):
                    raise TypeError
                dst[:len(out)] = out
            except TypeError:
                raise TypeError("GetValue: pData must be a writable buffer of at least %d bytes (a bytearray, "
                                "numpy array or ctypes structure) or omitted, not %s" % (len(out),
                                                                                        type(pData).__name__)) from None
        return out

    def SetBool(self, hParameter, b):
        P.set_scalar(self._param(hParameter), 1 if to_bool(b, "b") else 0, P.BOOL, "SetBool")
        return L.D3D_OK

    def GetBool(self, hParameter):
        return bool(P.get_scalar(self._param(hParameter), "GetBool"))

    def SetBoolArray(self, hParameter, pb, Count):
        P.set_array(self._param(hParameter), number_array(pb, "pb", True), Count, P.BOOL, "SetBoolArray")
        return L.D3D_OK

    def GetBoolArray(self, hParameter, pb, Count=None):
        return self._get_array(hParameter, pb, Count, P.BOOL, "GetBoolArray", np.int32)

    def SetInt(self, hParameter, n):
        P.set_scalar(self._param(hParameter), to_int32(c_int(n, "n"), "n"), P.INT, "SetInt")
        return L.D3D_OK

    def GetInt(self, hParameter):
        return int(P.get_scalar(self._param(hParameter), "GetInt"))

    def SetIntArray(self, hParameter, pn, Count):
        P.set_array(self._param(hParameter), number_array(pn, "pn", True), Count, P.INT, "SetIntArray")
        return L.D3D_OK

    def GetIntArray(self, hParameter, pn, Count=None):
        return self._get_array(hParameter, pn, Count, P.INT, "GetIntArray", np.int32)

    def SetFloat(self, hParameter, f):
        P.set_scalar(self._param(hParameter), to_float(f, "f"), P.FLOAT, "SetFloat")
        return L.D3D_OK

    def GetFloat(self, hParameter):
        return float(np.float32(P.get_scalar(self._param(hParameter), "GetFloat")))

    def SetFloatArray(self, hParameter, pf, Count):
        P.set_array(self._param(hParameter), number_array(pf, "pf"), Count, P.FLOAT, "SetFloatArray")
        return L.D3D_OK

    def GetFloatArray(self, hParameter, pf, Count=None):
        return self._get_array(hParameter, pf, Count, P.FLOAT, "GetFloatArray", np.float32)

    def _get_array(self, h, out, count, outtype, what, dtype):
        """Get*Array(h, Count) returns a numpy array; Get*Array(h, buffer, Count) also fills it."""
        if count is None:
            out, count = None, out
        vals = np.asarray(P.get_array(self._param(h), count, outtype, what), dtype)
        if out is not None:
            if isinstance(out, list):
                out[:len(vals)] = vals.tolist()
            elif isinstance(out, np.ndarray) and out.flags.writeable and out.flags.c_contiguous and out.size >= len(vals):
                out.reshape(-1)[:len(vals)] = vals
            else:
                raise TypeError("%s: the output must be a list or a writable contiguous numpy array of at least %d "
                                "items, or omitted, not %s" % (what, len(vals), type(out).__name__))
        return vals

    def SetVector(self, hParameter, pVector):
        P.set_vector(self._param(hParameter), pVector)
        return L.D3D_OK

    def GetVector(self, hParameter):
        return D3DXVECTOR4(*P.get_vector(self._param(hParameter)))

    def SetVectorArray(self, hParameter, pVector, Count):
        P.set_vector_array(self._param(hParameter), pVector, Count)
        return L.D3D_OK

    def GetVectorArray(self, hParameter, Count):
        return [D3DXVECTOR4(*v) for v in P.get_vector_array(self._param(hParameter), Count)]

    def SetMatrix(self, hParameter, pMatrix):
        if (type(hParameter) is P.EffectParam and hParameter.fast_mat and type(pMatrix) is D3DXMATRIX
                and id(hParameter) in self._own_handles):
            _ffi_memmove(hParameter.fast_dst, pMatrix, 64)      # D3DXMATRIX is row-major as the storage
            st = hParameter.store
            for d in st.dirty:
                d.add(st)
            return L.D3D_OK
        P.set_matrix(self._param(hParameter), pMatrix)
        return L.D3D_OK

    def GetMatrix(self, hParameter):
        return _matrix(P.get_matrix(self._param(hParameter)))

    def SetMatrixArray(self, hParameter, pMatrix, Count):
        P.set_matrix_array(self._param(hParameter), pMatrix, Count)
        return L.D3D_OK

    def GetMatrixArray(self, hParameter, Count):
        return [_matrix(m) for m in P.get_matrix_array(self._param(hParameter), Count)]

    def SetMatrixPointerArray(self, hParameter, ppMatrix, Count):
        P.set_matrix_array(self._param(hParameter), ppMatrix, Count, what="SetMatrixPointerArray")
        return L.D3D_OK

    def GetMatrixPointerArray(self, hParameter, Count):
        if hParameter is None and Count == 0:
            return []
        return [_matrix(m) for m in P.get_matrix_array(self._param(hParameter), Count, what="GetMatrixPointerArray")]

    def SetMatrixTranspose(self, hParameter, pMatrix):
        P.set_matrix(self._param(hParameter), pMatrix, True, "SetMatrixTranspose")
        return L.D3D_OK

    def GetMatrixTranspose(self, hParameter):
        return _matrix(P.get_matrix(self._param(hParameter), True, "GetMatrixTranspose"))

    def SetMatrixTransposeArray(self, hParameter, pMatrix, Count):
        P.set_matrix_array(self._param(hParameter), pMatrix, Count, True, "SetMatrixTransposeArray")
        return L.D3D_OK

    def GetMatrixTransposeArray(self, hParameter, Count):
        return [_matrix(m) for m in P.get_matrix_array(self._param(hParameter), Count, True,
                                                        "GetMatrixTransposeArray")]

    def SetMatrixTransposePointerArray(self, hParameter, ppMatrix, Count):
        P.set_matrix_array(self._param(hParameter), ppMatrix, Count, True, "SetMatrixTransposePointerArray")
        return L.D3D_OK

    def GetMatrixTransposePointerArray(self, hParameter, Count):
        if hParameter is None and Count == 0:
            return []
        return [_matrix(m) for m in P.get_matrix_array(self._param(hParameter), Count, True,
                                                        "GetMatrixTransposePointerArray")]

    def SetString(self, hParameter, pString):
        p = self._param(hParameter)
        if p.type != L.D3DXPT_STRING or p.elements:
            raise invalid("SetString: '%s' is not a string parameter" % p.full_name)
        P.put_object(p, 0, pString)
        p.store.touch()
        return L.D3D_OK

    def GetString(self, hParameter):
        p = self._param(hParameter)
        if p.type != L.D3DXPT_STRING or p.elements:
            raise invalid("GetString: '%s' is not a string parameter" % p.full_name)
        return p.store.objects[p.obj_offset]

    def SetTexture(self, hParameter, pTexture):
        p = self._param(hParameter)
        if p.type not in P.TEXTURE_TYPES or p.elements:
            raise invalid("SetTexture: '%s' is not a texture parameter" % p.full_name)
        P.put_object(p, 0, pTexture)
        p.store.touch()
        return L.D3D_OK

    def GetTexture(self, hParameter):
        p = self._param(hParameter)
        if p.type not in P.TEXTURE_TYPES or p.elements:
            raise invalid("GetTexture: '%s' is not a texture parameter" % p.full_name)
        t = p.store.objects[p.obj_offset]
        if t is not None and hasattr(t, "AddRef"):
            t.AddRef()
        return t

    def GetVertexShader(self, hParameter):
        return self._shader_param(hParameter, "vs")

    def GetPixelShader(self, hParameter):
        return self._shader_param(hParameter, "ps")

    def _shader_param(self, h, stage):
        p = self._param(h)
        want = L.D3DXPT_VERTEXSHADER if stage == "vs" else L.D3DXPT_PIXELSHADER
        if p.type != want:
            raise invalid("'%s' is not a %s parameter" % (p.full_name, "vertexshader" if stage == "vs"
                                                          else "pixelshader"))
        init = p.init
        if isinstance(init, A.Compile):
            sh = self._compile(init)
            return self._shader_object(sh, stage) if sh else None
        return p.store.objects[p.obj_offset]

    # ---- techniques --------------------------------------------------------------------------
    def SetTechnique(self, hTechnique):
        t = self._tech(hTechnique)
        if t is None:
            raise invalid("SetTechnique: unknown technique %r" % (hTechnique,))
        self._technique = t
        return L.D3D_OK

    def GetCurrentTechnique(self):
        return self._technique

    def ValidateTechnique(self, hTechnique):
        """D3D_OK when the device can run every pass (its shader versions within the caps);
        E_FAIL otherwise; an unknown technique is INVALIDCALL."""
        t = self._tech(hTechnique)
        if t is None:
            raise invalid("ValidateTechnique: unknown technique %r" % (hTechnique,))
        if not self._valid(t):
            raise D3DError(L.E_FAIL, "technique '%s' needs shader versions the device does not have" % t.name)
        return L.D3D_OK

    def _valid(self, t):
        caps = self._device.GetDeviceCaps()
        for p in t.passes:
            for sh, cap in ((p.vs, caps.VertexShaderVersion), (p.ps, caps.PixelShaderVersion)):
                if sh:
                    v = sh.program.version
                    if (v.major, v.minor) > ((cap >> 8) & 0xFF, cap & 0xFF):
                        return False
        return True

    def FindNextValidTechnique(self, hTechnique):
        """The next technique after hTechnique (None: from the first) the device can run, or
        None when there is none."""
        if hTechnique is None or hTechnique == 0:
            start = 0
        else:
            t = self._tech(hTechnique)
            if t is None:
                raise invalid("FindNextValidTechnique: unknown technique %r" % (hTechnique,))
            start = next(i for i, x in enumerate(self.techniques) if x is t) + 1
        for t in self.techniques[start:]:
            if self._valid(t):
                return t
        return None

    def IsParameterUsed(self, hParameter, hTechnique):
        p = self._param_or_none(hParameter)
        t = self._tech(hTechnique)
        if p is None or t is None:
            return False
        return any(p.store in ps.used for ps in t.passes)

    # ---- the device ------------------------------------------------------------------------
    def _call(self, name, *args):
        """A device setter. While the Begin state block is recorded, a setter no state group
        records is not called; its state is saved through its getter instead."""
        dev = self._device
        if self._recording:
            if name not in dev.__dict__:
                self._manual_key(name, args)
                return L.D3D_OK
            return dev.__dict__[name](*args)
        fn = getattr(dev, name, None)
        if fn is None:
            raise D3DError(L.E_NOTIMPL, "the effect calls %s, which the device does not have yet" % name)
        return fn(*args)

    def _manual_key(self, name, args):
        if self._manual is None:
            return
        if name in ("SetVertexShader", "SetPixelShader", "SetNPatchMode"):
            key = (name,)
        elif name.startswith(("SetVertexShaderConstant", "SetPixelShaderConstant")):
            start, count = args[0], args[2]
            for r in range(start, start + count):
                self._manual.add((name, r))
            return
        elif name in ("SetTexture",):
            key = (name, args[0])
        elif name in ("SetSamplerState", "SetTextureStageState"):
            key = (name, args[0], args[1])
        else:
            key = (name,) + tuple(args[:1])
        self._manual.add(key)

    def _shader_object(self, sh, stage):
        obj = self._shader_objects.get(id(sh))
        if obj is None:
            create = getattr(self._device, "CreateVertexShader" if stage == "vs" else "CreatePixelShader", None)
            if create is None:
                raise D3DError(L.E_NOTIMPL, "the device has no %s yet: the effect's shaders cannot run" % (
                    "CreateVertexShader" if stage == "vs" else "CreatePixelShader"))
            obj = create(sh.tokens)
            self._shader_objects[id(sh)] = obj
        return obj

    def _apply_action(self, a):
        k = a.kind
        if k == "rs":
            self._call("SetRenderState", a.sdef.op, _state_dword(a.value.get(), a.sdef))
        elif k in ("vs", "ps"):
            obj = self._shader_object(a.shader, k) if a.shader else None
            self._call("SetVertexShader" if k == "vs" else "SetPixelShader", obj)
        elif k == "transform":
            m = _numbers(a.value.get(), 16, a)
            state = a.sdef.op + a.index if a.sdef.op != L.D3DTS_WORLD else 256 + a.index
            self._call("SetTransform", state, D3DXMATRIX(*[float(x) for x in m]))
        elif k == "light":
            light = self._lights.get(a.index)
            if light is None:
                light = self._lights[a.index] = D3DLIGHT9()
            _set_field(light, a.sdef, a.value.get(), a)
            self._lights_dirty = True
        elif k == "material":
            if self._material is None:
                self._material = D3DMATERIAL9()
            _set_field(self._material, a.sdef, a.value.get(), a)
            self._lights_dirty = True
        elif k == "lightenable":
            self._call("LightEnable", a.index, 1 if _first(a.value.get(), a) else 0)
        elif k in ("vsconst", "psconst"):
            vals = np.asarray(a.value.get(), np.float64).ravel()
            n = max(1, -(-len(vals) // 4))
            if a.sdef.count > 1:
                n = a.sdef.count
            stage = "Vertex" if k == "vsconst" else "Pixel"
            buf = np.zeros(4 * n, np.float64)
            buf[:min(len(vals), 4 * n)] = vals[:4 * n]
            dt = np.float32 if a.sdef.op == "F" else np.int32
            data = buf.astype(dt) if a.sdef.op != "B" else (buf[:n] != 0).astype(np.int32)
            self._call("Set%sShaderConstant%s" % (stage, a.sdef.op), a.index, data, n)
        elif k == "tss":
            self._call_texture("SetTextureStageState", a, a.index, a.sdef.op, _state_dword(a.value.get(), a.sdef))
        elif k == "samp":
            self._call_texture("SetSamplerState", a, a.index, a.sdef.op, _state_dword(a.value.get(), a.sdef))
        elif k == "texture":
            self._call_texture("SetTexture", a, a.index, a.value.get())
        elif k == "sampler":
            self._apply_sampler(a)
        elif k == "fvf":
            self._call("SetFVF", int(_first(a.value.get(), a)))
        elif k == "npatch":
            self._call("SetNPatchMode", float(_first(a.value.get(), a)))

    def _call_texture(self, name, a, *args):
        if self._recording or hasattr(self._device, name):
            self._call(name, *args)
            return
        raise D3DError(L.E_NOTIMPL, "%s sets '%s[%d]', but the device has no %s yet (textures are not "
                       "implemented in d3d9emu): the effect keeps the state and applies it once they are" % (
                           a.where, a.sdef.name, a.index, name))

    def _apply_sampler(self, a):
        p = a.value.get()
        if not isinstance(p, P.EffectParam) or p.sampler_states is None:
            raise invalid("%s: 'Sampler[%d]' needs a sampler parameter with a sampler_state" % (a.where, a.index))
        for s in p.sampler_states:
            sdef = S.lookup(s.name)
            if sdef is None or sdef.kind not in ("samp", "texture"):
                continue
            v = _compile_value(self, s.value, sdef)
            if sdef.kind == "texture":
                self._call_texture("SetTexture", a, a.index, v.get())
            else:
                self._call_texture("SetSamplerState", a, a.index, sdef.op, _state_dword(v.get(), sdef))

    def _flush_lights(self):
        for idx, light in self._lights.items():
            if light.Type not in (L.D3DLIGHT_POINT, L.D3DLIGHT_SPOT, L.D3DLIGHT_DIRECTIONAL):
                raise invalid("the pass sets fields of light %d but not its LightType" % idx)
            self._call("SetLight", idx, light)
        if self._material is not None:
            self._call("SetMaterial", self._material)

    def _apply_pass(self, ep):
        """Every state of the pass, then every shader constant."""
        self._lights = {}
        self._material = None
        for a in ep.actions:
            self._apply_action(a)
        self._flush_lights()
        if self._direct is not None and not self._recording and getattr(self._device, "_sb_recording", None) is None:
            writers, files = self._direct_writers(ep)
            for f in writers:
                f()
            for cf in files:
                cf.serial += 1
            return
        for sh in ep.shadows:
            for op in sh.ops:
                sh.write(op)
            sh.flush(self._call)

    def _direct_writers(self, ep):
        """(every writer, the device's constant files) of the pass's constants written straight
        into the device's register files: what Set*ShaderConstant* would store, without its
        argument checks (the registers are the validated shader's own). Only on a device of
        the ordinary class, not recording a state block (see _direct_device)."""
        if ep.direct is None:
            ep.direct = {}
            ep.direct_all = []
            files = {}
            for st, items in ep.cdeps.items():
                for sh, op in items:
                    cf = self._direct.file(sh.kind)
                    files[id(cf)] = cf
                    dest = cf.f if sh.regset == L.D3DXRS_FLOAT4 else cf.i if sh.regset == L.D3DXRS_INT4 else cf.b
                    w = op.writer(dest)
                    ep.direct.setdefault(st, []).append(w)
                    ep.direct_all.append(w)
            for st, ws in ep.direct.items():         # one callable per parameter
                ep.direct[st] = ws[0] if len(ws) == 1 else (lambda ws=tuple(ws): [f() for f in ws])
            ep.direct_files = list(files.values())
        return ep.direct_all, ep.direct_files

    # ---- Begin / passes / End --------------------------------------------------------------
    def Begin(self, Flags=0):
        """Start the current technique: returns the number of passes. Saves the state its
        passes set unless D3DXFX_DONOTSAVESTATE (shader state too unless
        D3DXFX_DONOTSAVESHADERSTATE)."""
        self._check_alive()
        t = self._technique
        if t is None:
            raise invalid("Begin: the effect has no technique")
        flags = to_uint(Flags or 0, "Flags")
        self._begin_flags = flags
        self._saved = None
        if not flags & L.D3DXFX_DONOTSAVESTATE:
            key = flags & (L.D3DXFX_DONOTSAVESHADERSTATE | L.D3DXFX_DONOTSAVESAMPLERSTATE)
            saved = t.saved.get(key)
            if saved is None:
                saved = t.saved[key] = self._record(t, key)
            block, manual = saved
            block.Capture()
            values = [(k, _get_manual(self._device, k)) for k in manual]
            self._saved = (block, [(k, v) for k, v in values if v is not _MISSING])
        self._begun = True
        return len(t.passes)

    def _record(self, t, key):
        """The state block of every state the technique's passes set (and the states no state
        group covers, saved by getter)."""
        dev = self._device
        manual = set()
        self._manual = manual
        dev.BeginStateBlock()
        self._recording = True
        lights, material = self._lights, self._material
        try:
            for ep in t.passes:
                self._apply_pass(ep)
        finally:
            self._recording = False
            self._lights, self._material = lights, material
            self._manual = None
            block = dev.EndStateBlock()
        drop = set()
        if key & L.D3DXFX_DONOTSAVESHADERSTATE:
            drop |= _SHADER_SETTERS
        if key & L.D3DXFX_DONOTSAVESAMPLERSTATE:
            drop |= _SAMPLER_SETTERS
        if drop:
            sel = {g: keys for g, keys in block.state_keys().items()
                   if not set(stateblock.group(g).setters) <= drop}
            block.Release()
            block = stateblock.block_for(dev, sel)
            manual = {k for k in manual if k[0] not in drop}
        return block, sorted(manual, key=repr)

    def BeginPass(self, Pass):
        self._check_alive()
        if not self._begun:
            raise invalid("BeginPass(%r) outside Begin/End" % (Pass,))
        if self._active is not None:
            raise invalid("BeginPass(%r) while pass '%s' is active (EndPass first)" % (Pass, self._active.name))
        t = self._technique
        Pass = to_int(Pass, "Pass")
        if not 0 <= Pass < len(t.passes):
            raise invalid("BeginPass: technique '%s' has %d passes, not %r" % (t.name, len(t.passes), Pass))
        ep = t.passes[Pass]
        self._apply_pass(ep)
        self._dirty.clear()
        self._active = ep
        return L.D3D_OK

    def CommitChanges(self):
        """Send the states and constants of the active pass that read parameters changed since
        the pass was applied (nothing outside a pass)."""
        ep = self._active
        dirty = self._dirty
        if ep is None or not dirty:
            return L.D3D_OK
        deps = ep.deps
        self._lights_dirty = False
        if deps:
            for st in dirty:
                acts = deps.get(st)
                if acts:
                    for f in acts:
                        f()
        if self._direct is not None and getattr(self._device, "_sb_recording", None) is None:
            if ep.direct is None:
                self._direct_writers(ep)
            direct = ep.direct
            wrote = False
            for st in dirty:
                f = direct.get(st)
                if f is not None:
                    wrote = True
                    f()
            dirty.clear()
            if wrote:
                for cf in ep.direct_files:
                    cf.serial += 1
        else:
            cdeps = ep.cdeps
            for st in dirty:
                ops = cdeps.get(st)
                if ops:
                    for sh, op in ops:
                        sh.write(op)
            dirty.clear()
            call = self._call
            for sh in ep.shadows:
                if sh.pending:
                    sh.flush(call)
        if self._lights_dirty:
            self._flush_lights()
        return L.D3D_OK

    def EndPass(self):
        if self._active is None:
            raise invalid("EndPass without BeginPass")
        self._active = None
        return L.D3D_OK

    def End(self):
        """Restore the state Begin saved (D3D_OK also without Begin, as D3DX)."""
        self._active = None
        if not self._begun:
            return L.D3D_OK
        self._begun = False
        saved, self._saved = self._saved, None
        if saved is not None:
            block, manual = saved
            block.Apply()
            for k, v in manual:
                _set_manual(self._device, k, v)
        return L.D3D_OK

    # ---- lifetime --------------------------------------------------------------------------
    def OnLostDevice(self):
        """Release the D3DPOOL_DEFAULT textures the parameters hold (D3DX; Wine test_refcount)."""
        for p in self.params:
            if p.type in P.TEXTURE_TYPES:
                for i in range(max(1, p.elements)):
                    tex = p.store.objects[p.obj_offset + i]
                    if tex is not None and _pool_of(tex) == L.D3DPOOL_DEFAULT:
                        P.put_object(p, i, None)
        return L.D3D_OK

    def OnResetDevice(self):
        return L.D3D_OK

    def GetDevice(self):
        self._device.AddRef()
        return self._device

    def GetPool(self):
        return self._pool

    def CloneEffect(self, pDevice):
        """A new effect from the same source on pDevice, with this effect's parameter values."""
        if pDevice is None:
            raise invalid("CloneEffect: pDevice is None")
        if self._flags & L.D3DXFX_NOT_CLONEABLE:
            raise D3DError(L.E_FAIL, "CloneEffect: the effect was created with D3DXFX_NOT_CLONEABLE")
        data, filename, defines, include = self._source
        clone, _ = _create(pDevice, data, filename, defines, include, self._skip_text, self._flags, self._pool)
        for src, dst in zip(self.params, clone.params):
            if dst.store is src.store:
                continue
            dst.store.raw[:] = src.store.raw
            if dst.cls == P.OBJECT:
                for i, o in enumerate(src.store.objects):
                    P.put_object(dst, i, o)
        if self._technique is not None:
            clone._technique = clone.techniques[self.techniques.index(self._technique)]
        return clone

    def _destroy(self):
        for p in self.params:
            st = p.store
            if self._dirty in st.dirty:
                st.dirty.remove(self._dirty)
            st.users -= 1
            if st.users <= 0:
                for o in st.objects:
                    if o is not None and hasattr(o, "Release") and not isinstance(o, str):
                        o.Release()
                if self._pool is not None and st.key is not None and self._pool._shared.get(st.key) is st:
                    del self._pool._shared[st.key]
        for t in self.techniques:
            for block, _ in t.saved.values():
                if not block.released:
                    block.Release()
        self._shader_objects.clear()
        if self._pool is not None and not self._pool.released:
            self._pool.Release()
        if not self._device.released:
            self._device.Release()

    # ---- state manager (not supported) -------------------------------------------------------
    def GetStateManager(self):
        return None


# ---- helpers for values ------------------------------------------------------------------------
class _ValueError(Exception):
    def __init__(self, msg, node=None):
        super().__init__(msg)
        self.node = node


_MISSING = object()


def _get_manual(dev, key):
    name = key[0]
    getter = getattr(dev, "G" + name[1:], None)
    if getter is None:
        return _MISSING
    if name.startswith(("SetVertexShaderConstant", "SetPixelShaderConstant")):
        return np.array(getter(key[1], 1))
    return getter(*key[1:])


def _set_manual(dev, key, value):
    name = key[0]
    setter = getattr(dev, name)
    if name.startswith(("SetVertexShaderConstant", "SetPixelShaderConstant")):
        setter(key[1], value, 1)
    else:
        setter(*(key[1:] + (value,)))


_ffi_memmove = ffi.memmove
_CT_SIZE = {}


def _ct_size(t):
    """sizeof of a ctypes structure or array type (cached), -1 for any other type."""
    size = ctypes.sizeof(t) if isinstance(t, type) and issubclass(t, (ctypes.Structure, ctypes.Array)) else -1
    _CT_SIZE[t] = size
    return size


_CONST_SETTERS = tuple("Set%sShaderConstant%s" % (st, t) for st in ("Vertex", "Pixel") for t in "FIB")


def _direct_device(dev):
    """The device's shader bindings (d3d9emu.shader.objects.ShaderBindings) when the effect may
    write constants into its register files itself: a device whose class keeps the
    d3d9emu.device.Device constant setters (a subclass that logs or changes them gets its
    setters called). None otherwise."""
    from ..device import IDirect3DDevice9 as Device
    shaders = getattr(dev, "_shaders", None)
    if shaders is None or not isinstance(dev, Device) or not hasattr(shaders, "file"):
        return None
    if any(getattr(type(dev), n, None) is not getattr(Device, n) for n in _CONST_SETTERS):
        return None
    return shaders


def _pool_of(tex):
    try:
        return tex.GetLevelDesc(0).Pool
    except Exception:               # an object without levels: not a D3DPOOL_DEFAULT texture
        return None


def _matrix(m):
    return D3DXMATRIX(*[float(x) for x in np.asarray(m, np.float64).ravel()])


def _signature(t):
    return str(t) + "/" + type(t).__name__ + ("/" + ",".join("%s:%s" % (n, _signature(ft))
                                                              for n, ft, _ in t.fields)
                                              if isinstance(t, T.Struct) else "")


def _args_text(a):
    v = _static_values(a)
    return tuple(v) if v is not None else repr(a)


def _static_values(e):
    """Flat numbers of a constant expression (literals, constructors, init lists, - and static
    const globals), or None."""
    if isinstance(e, A.Literal):
        return [float(e.value)] if e.kind != "string" else None
    if isinstance(e, A.Unary) and e.op in ("-", "+"):
        v = _static_values(e.operand)
        return None if v is None else [-x if e.op == "-" else x for x in v]
    if isinstance(e, (A.Constructor, A.InitList)):
        out = []
        for it in (e.args if isinstance(e, A.Constructor) else e.items):
            v = _static_values(it)
            if v is None:
                return None
            out += v
        return out
    if isinstance(e, A.Cast):
        return _static_values(e.operand)
    if isinstance(e, A.Ident) and e.symbol is not None and e.symbol.kind == "global" and not e.symbol.uniform:
        init = getattr(e.symbol.decl, "init", None)
        return _static_values(init) if init is not None else None
    return None


def _first(v, a):
    if isinstance(v, np.ndarray):
        if v.size == 0:
            raise invalid("%s: state '%s' has no value" % (a.where, a.sdef.name))
        return v.ravel()[0]
    return v


def _numbers(v, n, a):
    arr = np.asarray(v, np.float64).ravel()
    if arr.size < n:
        raise invalid("%s: state '%s' needs %d numbers, got %d" % (a.where, a.sdef.name, n, arr.size))
    return arr[:n]


def _state_dword(v, sdef):
    """The DWORD a render / sampler / texture stage state gets from a value."""
    if isinstance(v, np.ndarray):
        if sdef.vtype == "color" and v.size >= 3:
            return P._color_pack(list(v[:4])) & 0xFFFFFFFF
        v = float(v.ravel()[0]) if v.size else 0.0
    if sdef.vtype == "float":
        return int(np.float32(v).view(np.uint32))
    if isinstance(v, float):
        return int(v) & 0xFFFFFFFF
    return int(v) & 0xFFFFFFFF


def _set_field(obj, sdef, v, a):
    field = sdef.op
    if sdef.vtype == "vector":
        cur = getattr(obj, field)
        names = [f for f, _ in type(cur)._fields_]
        vals = np.asarray(v, np.float64).ravel()
        for i, n in enumerate(names[:len(vals)]):
            setattr(cur, n, float(vals[i]))
        setattr(obj, field, cur)
    elif sdef.vtype == "float":
        setattr(obj, field, float(_first(np.asarray(v, np.float64), a)))
    else:
        setattr(obj, field, int(_first(np.asarray(v, np.float64) if not isinstance(v, int) else v, a)))


def _compile_value(effect, node, sdef):
    """A _Value for a state's right-hand side."""
    if isinstance(node, A.AngleRef):
        p = effect._param_or_none(node.name)
        if p is None:
            raise _ValueError("unknown parameter '%s'" % node.name, node)
        return _param_value(p, sdef)
    if isinstance(node, A.Ident) and (node.symbol is None or node.symbol.kind != "global"):
        v = sdef.values.get(node.name.upper())
        if v is None:
            v = S.BOOL.get(node.name.upper())
        if v is None:
            raise _ValueError("'%s' is not a value of this state (%s)" % (
                node.name, ", ".join(sorted(sdef.values)) or "numbers"), node)
        return _const(v)
    if isinstance(node, A.Literal) and node.kind == "string":
        return _const(node.value)
    path = _param_path(effect, node)
    if path is not None:
        return _param_value(path, sdef)
    fn, deps = _expr(effect, node)
    if not deps:
        v = fn()
        return _const(v)
    return _Value(fn, deps)


def _param_value(p, sdef):
    st = p.store
    if p.cls == P.OBJECT:
        if p.type in P.SAMPLER_TYPES:
            return _Value(lambda: p, (st,))
        return _Value(lambda: st.objects[p.obj_offset], (st,))
    n = p.dwords
    o = p.offset
    return _Value(lambda: np.asarray(st.floats()[o:o + n], np.float64), (st,))


def _param_path(effect, node):
    """The EffectParam an expression names directly (gX, gS.m, gArr[2]), or None."""
    if isinstance(node, A.Ident) and node.symbol is not None and node.symbol.kind == "global" and node.symbol.uniform:
        return effect._param_or_none(node.name)
    if isinstance(node, A.Member) and node.swizzle is None:
        base = _param_path(effect, node.obj)
        if base is None:
            return None
        return next((m for m in base.members if m.name == node.name), None)
    if isinstance(node, A.Index):
        base = _param_path(effect, node.obj)
        v = _static_values(node.index)
        if base is None or v is None or not base.elements:
            return None
        k = int(v[0])
        return base.items[k] if 0 <= k < base.elements else None
    return None


_BINOPS = {"+": lambda a, b: R.add(a, b), "-": lambda a, b: R.sub(a, b), "*": lambda a, b: R.mul(a, b),
           "/": lambda a, b: R.mul(a, R.rcp(b)), "<": lambda a, b: (a < b) * 1.0, ">": lambda a, b: (a > b) * 1.0,
           "<=": lambda a, b: (a <= b) * 1.0, ">=": lambda a, b: (a >= b) * 1.0,
           "==": lambda a, b: (a == b) * 1.0, "!=": lambda a, b: (a != b) * 1.0,
           "|": lambda a, b: (a.astype(np.int64) | b.astype(np.int64)).astype(np.float32),
           "&": lambda a, b: (a.astype(np.int64) & b.astype(np.int64)).astype(np.float32)}
_CALLS = {"abs": np.abs, "rcp": R.rcp, "rsqrt": R.rsq, "sqrt": lambda x: R.rcp(R.rsq(x)), "frac": R.frc,
          "saturate": R.sat, "sin": lambda x: R.sincos(x)[1], "cos": lambda x: R.sincos(x)[0],
          "exp2": R.exp2, "log2": R.log2}


def _expr(effect, node):
    """(function returning float32 numbers, Storage deps) for an expression of parameters,
    evaluated by the D3D9 rules in float32 (docs/shader-arithmetic.md), the precision shaders
    compute in."""
    if isinstance(node, A.Literal):
        v = np.float32([float(node.value)])
        return (lambda: v), set()
    path = _param_path(effect, node)
    if path is not None:
        if path.cls == P.OBJECT:
            raise _ValueError("'%s' is an object and cannot be computed with" % path.full_name, node)
        st, o, n = path.store, path.offset, path.dwords
        return (lambda: st.floats()[o:o + n].astype(np.float32)), {st}
    if isinstance(node, A.Ident):
        v = _static_values(node)
        if v is not None:
            arr = np.float32(v)
            return (lambda: arr), set()
        raise _ValueError("'%s' cannot be read in a state" % node.name, node)
    if isinstance(node, (A.Constructor, A.InitList)):
        parts = [_expr(effect, it) for it in (node.args if isinstance(node, A.Constructor) else node.items)]
        deps = set().union(*[d for _, d in parts]) if parts else set()
        return (lambda: np.concatenate([f() for f, _ in parts]).astype(np.float32)), deps
    if isinstance(node, A.Cast):
        f, d = _expr(effect, node.operand)
        n = node.type.components() if isinstance(node.type, T.Numeric) else None

        def cast():
            v = f()
            return np.resize(v, n) if n and v.size == 1 else v[:n] if n else v
        return cast, d
    if isinstance(node, A.Unary) and node.op in ("-", "+", "!"):
        f, d = _expr(effect, node.operand)
        if node.op == "-":
            return (lambda: -f()), d
        if node.op == "!":
            return (lambda: (f() == 0) * np.float32(1)), d
        return f, d
    if isinstance(node, A.Binary) and node.op in _BINOPS:
        fa, da = _expr(effect, node.left)
        fb, db = _expr(effect, node.right)
        op = _BINOPS[node.op]

        def binary():
            a, b = fa(), fb()
            if a.size == 1 and b.size > 1:
                a = np.resize(a, b.size)
            elif b.size == 1 and a.size > 1:
                b = np.resize(b, a.size)
            n = min(a.size, b.size)
            return np.asarray(op(a[:n].astype(np.float32), b[:n].astype(np.float32)), np.float32)
        return binary, da | db
    if isinstance(node, A.Member) and node.swizzle is not None:
        f, d = _expr(effect, node.obj)
        sw = list(node.swizzle)
        return (lambda: f()[sw]), d
    if isinstance(node, A.Index):
        f, d = _expr(effect, node.obj)
        v = _static_values(node.index)
        if v is None:
            raise _ValueError("a state can only index with constants", node)
        k = int(v[0])
        return (lambda: f()[k:k + 1]), d
    if isinstance(node, A.Call) and node.name in _CALLS and len(node.args) == 1:
        f, d = _expr(effect, node.args[0])
        fn = _CALLS[node.name]
        return (lambda: np.asarray(fn(f()), np.float32)), d
    if isinstance(node, A.Call) and node.name in ("min", "max", "dot") and len(node.args) == 2:
        fa, da = _expr(effect, node.args[0])
        fb, db = _expr(effect, node.args[1])
        if node.name == "dot":
            def dot():
                a, b = fa(), fb()
                return np.float32([R.dp(a, b, min(len(a), len(b)))])
            return dot, da | db
        fn = R.vmin if node.name == "min" else R.vmax
        return (lambda: np.asarray(fn(fa(), fb()), np.float32)), da | db
    raise _ValueError("this expression cannot be evaluated for a state", node)


# ---- creation ------------------------------------------------------------------------------
def _compile_error(text):
    err = D3DError(L.E_FAIL, text.rstrip("\n") or "effect compilation failed")
    err.errors = text_buffer(text)
    return err


def _source_bytes(pSrcData, SrcDataLen):
    if isinstance(pSrcData, str):
        data = pSrcData.encode("utf-8")
    elif hasattr(pSrcData, "GetBufferPointer"):
        data = bytes(pSrcData.GetBufferPointer())
    elif isinstance(pSrcData, (bytes, bytearray, memoryview)):
        data = bytes(pSrcData)
    else:
        raise TypeError("pSrcData must be a str, bytes or an ID3DXBuffer, not %s" % type(pSrcData).__name__)
    n = _src_len(SrcDataLen)
    if n is not None and 0 <= n < len(data):
        data = data[:n]
    return data


def _src_len(SrcDataLen):
    from .._args import to_int
    return None if SrcDataLen is None else to_int(SrcDataLen, "SrcDataLen")


def _flags(Flags):
    from .._args import to_dword
    return to_dword(Flags or 0, "Flags")


def _create(device, data, filename, pDefines, pInclude, skip, flags, pool):
    if device is None:
        raise invalid("D3DXCreateEffect: pDevice is None")
    if not hasattr(device, "CreateVertexShader"):
        raise TypeError("pDevice must be an IDirect3DDevice9, not %s" % type(device).__name__)
    if pool is not None and not isinstance(pool, ID3DXEffectPool):
        raise invalid("pPool is not an ID3DXEffectPool")
    front = hlsl_api.parse_source(data, filename, pDefines, pInclude, flags)
    if front.diags.has_errors():
        raise _compile_error(front.diags.text())
    if not front.module.techniques:
        raise _compile_error("%s: error X3000: the effect has no technique\n" % filename)
    effect = ID3DXEffect(device, front, flags, pool, skip, (data, filename, pDefines, pInclude))
    text = front.diags.text()
    return effect, (text_buffer(text) if text else None)


def D3DXCreateEffect(pDevice, pSrcData, SrcDataLen, pDefines, pInclude, Flags, pPool):
    """(ID3DXEffect, ID3DXBuffer of warnings or None) from effect source in memory."""
    if pSrcData is None:
        raise invalid("D3DXCreateEffect: pSrcData is None")
    if _src_len(SrcDataLen) == 0:
        raise D3DError(L.E_FAIL, "D3DXCreateEffect: SrcDataLen is 0")
    return _create(pDevice, _source_bytes(pSrcData, SrcDataLen), "memory", pDefines, pInclude, None,
                   _flags(Flags), pPool)


def D3DXCreateEffectEx(pDevice, pSrcData, SrcDataLen, pDefines, pInclude, pSkipConstants, Flags, pPool):
    """D3DXCreateEffect with pSkipConstants: parameters (by name, separated by ';') whose shader
    constants the effect does not set."""
    if pSrcData is None:
        raise invalid("D3DXCreateEffectEx: pSrcData is None")
    if _src_len(SrcDataLen) == 0:
        raise D3DError(L.E_FAIL, "D3DXCreateEffectEx: SrcDataLen is 0")
    return _create(pDevice, _source_bytes(pSrcData, SrcDataLen), "memory", pDefines, pInclude, pSkipConstants,
                   _flags(Flags), pPool)


def _read_file(pSrcFile, what):
    try:
        path = os.fspath(pSrcFile)
    except TypeError:
        raise TypeError("%s: pSrcFile must be a path (str), not %s" % (what, type(pSrcFile).__name__)) from None
    try:
        with open(path, "rb") as f:
            return path, f.read()
    except ValueError as e:            # a NUL in the name
        raise D3DError(L.D3DXERR_INVALIDDATA, "%s: cannot read %r (%s)" % (what, path, e)) from None
    except OSError as e:
        raise D3DError(L.D3DXERR_INVALIDDATA, "%s: cannot read '%s' (%s)" % (what, path, e.strerror))


def D3DXCreateEffectFromFile(pDevice, pSrcFile, pDefines, pInclude, Flags, pPool):
    """(ID3DXEffect, ID3DXBuffer of warnings or None) from an .fx file; `#include "x"` is read
    beside it unless an include handler is given; a missing file is D3DXERR_INVALIDDATA."""
    return D3DXCreateEffectFromFileEx(pDevice, pSrcFile, pDefines, pInclude, None, Flags, pPool)


def D3DXCreateEffectFromFileEx(pDevice, pSrcFile, pDefines, pInclude, pSkipConstants, Flags, pPool):
    if pDevice is None:
        raise invalid("D3DXCreateEffectFromFile: pDevice is None")
    path, data = _read_file(pSrcFile, "D3DXCreateEffectFromFile")
    inc = pInclude if pInclude is not None else FolderInclude(os.path.dirname(os.path.abspath(path)))
    return _create(pDevice, data, path, pDefines, inc, pSkipConstants, _flags(Flags), pPool)
