"""The VM against the reference executor (d3d9emu.ref.shader, float64 numpy, the same rule table):
one program, the same constants and inputs, run by REF and by the lowered VM program (optimised
on both instantiations, and plain)."""
import numpy as np

from d3d9emu import D3DXAssembleShader
from d3d9emu._ffi import lib as R
from d3d9emu.ref.shader import execute
from d3d9emu.shader import load, rules
from d3d9emu.shader.objects import ConstantSnapshot
from d3d9emu.vm.lower import lower
from vmkit import canonical_nans


def assemble(src):
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    return load(buf)


def snapshot(f=None, i=None, b=None):
    fa = np.zeros((256, 4), np.float32)
    if f is not None:
        fa[:len(f)] = np.asarray(f, np.float32).reshape(-1, 4)
    ia = np.zeros((16, 4), np.int32)
    if i is not None:
        ia[:len(i)] = np.asarray(i, np.int32).reshape(-1, 4)
    ba = np.zeros(16, bool)
    if b is not None:
        ba[:len(b)] = np.asarray(b, bool)
    return ConstantSnapshot(fa, ia, ba)


def vm_runs(prog, inputs, n, snap, misc=None):
    """{name: (outputs, kill, lowered)} of the VM: optimised native and portable, plain."""
    flat = {}
    items = list(inputs.items()) + [((R.D3DSPR_MISCTYPE, k), v) for k, v in (misc or {}).items()]
    for (rt, idx), arr in items:
        arr = np.asarray(arr, np.float32).reshape(n, 4)
        for c in range(4):
            flat[(rt, idx, c)] = arr[:, c]
    runs = {}
    for name, low, portable in (("native", lower(prog), False), ("portable", lower(prog), True),
                                ("plain", lower(prog, optimize=False), False)):
        runs[name] = low.run(flat, f=snap.f, i=snap.i, b=snap.b, n=n, portable=portable) + (low,)
    return runs


def compare(prog, inputs, n, f=None, i=None, b=None, close=None, misc=None):
    """Run REF and the VM; assert the VM's outputs are REF's (bit for bit, NaN as NaN, or within
    close(key, got, want) when given) wherever REF wrote them; return (REF result, VM runs)."""
    if isinstance(prog, str):
        prog = assemble(prog)
    snap = snapshot(f, i, b)
    ref = execute(prog, snap, {k: np.asarray(v, np.float32).reshape(n, 4) for k, v in inputs.items()}, n,
                  {k: np.asarray(v, np.float32).reshape(n, 4) for k, v in misc.items()} if misc else None)
    runs = vm_runs(prog, inputs, n, snap, misc)
    for name, (out, kill, _low) in runs.items():
        assert np.array_equal(np.asarray(kill, bool), ref.killed), (name, kill, ref.killed)
        for (rt, idx), val in ref.outputs.items():
            written = ref.written.get((rt, idx))
            for c in range(4):
                if written is not None and not written[:, c].any():
                    continue
                key = (rt, idx, c)
                assert key in out, (name, key)
                want = val[:, c].astype(np.float32)
                got = out[key]
                if close is not None:
                    assert close(key, got, want), (name, key, got, want)
                else:
                    assert np.array_equal(canonical_nans(got), canonical_nans(want)), (name, key, got, want)
    return ref, runs


def v_inputs(values, n):
    return {(R.D3DSPR_INPUT, 0): np.asarray(values, np.float32).reshape(n, 4)}


# ---------------------------------------------------------------- REF rounding as float32
_ROUNDED = ("mul", "add", "sub", "rcp", "frc", "shift", "negate", "absolute", "vmax", "vmin", "slt", "sge",
            "cmp", "cnd", "sgn", "sat", "dst", "ps1_constant")


def _round32(x):
    x = np.asarray(x)
    if x.dtype.kind != "f":
        return x
    with np.errstate(over="ignore", invalid="ignore"):
        return rules.fix(x.astype(np.float32).astype(x.dtype))


def _rsq32(x):
    a = np.abs(np.asarray(x)).astype(np.float32)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        r = rules.fix(np.float32(1.0) / np.sqrt(np.where(a == 0, np.float32(1.0), a)))
    return np.where(a == 0, np.float32(rules.FLT_MAX), r).astype(np.result_type(x, np.float32))


def _nrm32(v):
    v = np.asarray(v)
    f = rules.dp(v, v, 3)
    s = _rsq32(f)
    return rules.mul(v, s[..., None])


class float32_rules:
    """Within it the reference executor rounds every operation to float32, as the VM does (the
    REF proper computes products and sums exactly in float64 and compares with tolerances):
    then the VM must give REF's bits for every instruction that R3 orders and rounds (not exp,
    log, pow, lit, sincos, whose accuracy bounds the table gives instead)."""

    def __enter__(self):
        self.saved = {name: getattr(rules, name) for name in _ROUNDED + ("rsq", "nrm")}
        for name in _ROUNDED:
            orig = self.saved[name]
            setattr(rules, name, (lambda f: lambda *a: _round32(f(*a)))(orig))
        rules.rsq, rules.nrm = _rsq32, _nrm32
        return self

    def __exit__(self, *exc):
        for name, f in self.saved.items():
            setattr(rules, name, f)
        return False
