/* stencil.c - the stencil test and its operations (docs/behaviour.md §2.10).
 *
 * D3D9's order for a fragment that survived the alpha test: the stencil test
 * (ref & mask) FUNC (stored & mask); if it fails, STENCILFAIL's operation and the fragment is
 * gone; if it passes and the depth test fails, STENCILZFAIL's; if both pass, STENCILPASS's and
 * the fragment goes on to the depth write and the colour. Each operation's result is written
 * through STENCILWRITEMASK. With TWOSIDEDSTENCILMODE, counter-clockwise triangles (on screen,
 * the ones D3DCULL_CCW removes) take the CCW_STENCIL* function and operations instead; lines
 * and points are clockwise. The stencil is the low byte of a D24S8 pixel.
 */
#include "internal.h"

static inline int stencil_compare(int func, uint32_t a, uint32_t b)
{
    switch (func) {
    case D3DCMP_NEVER: return 0;
    case D3DCMP_LESS: return a < b;
    case D3DCMP_EQUAL: return a == b;
    case D3DCMP_LESSEQUAL: return a <= b;
    case D3DCMP_GREATER: return a > b;
    case D3DCMP_NOTEQUAL: return a != b;
    case D3DCMP_GREATEREQUAL: return a >= b;
    default: return 1;          /* ALWAYS, and values outside the enumeration */
    }
}

/* One D3DSTENCILOP on an 8-bit stencil value; unknown operations keep it. */
static inline uint32_t stencil_op(int op, uint32_t s, uint32_t ref)
{
    switch (op) {
    case D3DSTENCILOP_ZERO: return 0;
    case D3DSTENCILOP_REPLACE: return ref;
    case D3DSTENCILOP_INCRSAT: return s < 0xffu ? s + 1 : 0xffu;
    case D3DSTENCILOP_DECRSAT: return s > 0 ? s - 1 : 0;
    case D3DSTENCILOP_INVERT: return ~s & 0xffu;
    case D3DSTENCILOP_INCR: return (s + 1) & 0xffu;
    case D3DSTENCILOP_DECR: return (s - 1) & 0xffu;
    default: return s;          /* KEEP */
    }
}

void stencil_batch(const struct frag_state *fs, int ccw, uint32_t *dp, int n, uint8_t *m, const uint8_t *zpass)
{
    const struct stencil_face *f = &fs->sface[ccw && fs->two_sided];
    const uint32_t ref = fs->sref, mask = fs->smask, wmask = fs->swmask;
    for (int i = 0; i < n; i++) {
        if (!m[i]) continue;
        const uint32_t s = dp[i] & 0xffu;
        int op;
        if (!stencil_compare(f->func, ref & mask, s & mask)) {
            op = f->fail;
            m[i] = 0;
        } else if (!zpass[i]) {
            op = f->zfail;
            m[i] = 0;
        } else {
            op = f->pass;
        }
        const uint32_t ns = (stencil_op(op, s, ref) & wmask) | (s & ~wmask);
        dp[i] = (dp[i] & ~0xffu) | ns;
    }
}
