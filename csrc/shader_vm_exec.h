/* shader_vm_exec.h - the VM's interpreter, one source for every vector width.
 *
 * Included by shader_vm_native.c and shader_vm_portable.c with VM_VW (floats per vector: 16 with
 * AVX-512, 8 with AVX, 4 otherwise and in the portable twin) and VM_EXEC (the function's name).
 * A register is D3D9EMU_VM_LANES floats; an instruction works on NV = 16 / VM_VW vectors of it.
 * Operands are loaded into locals before any result is stored (memcpy: no aliasing assumptions,
 * no struct copies), so d == a in "mad d, a, b, d" is safe and the loops stay vectorised.
 *
 * Flow control: cond (if/else lanes) and loopm (lanes still in the current loops) are lane
 * bitmasks; exec = cond & loopm; MASKED instructions write only exec's lanes. The validator
 * (shader_vm.c) has checked the nesting, the targets and every register index, so the stacks
 * below cannot overflow and every register access is inside the register file.
 */
#include <string.h>
#include "shader_vm_internal.h"

#define NV (D3D9EMU_VM_LANES / VM_VW)
typedef float vf __attribute__((vector_size(VM_VW * 4)));
typedef int32_t vi __attribute__((vector_size(VM_VW * 4)));
#include "shader_rules.h"

static inline __attribute__((always_inline)) vf ldv(const float *p)
{
    vf v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline __attribute__((always_inline)) vi ldi(const float *p)
{
    vi v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline __attribute__((always_inline)) void stv(float *p, vf v) { memcpy(p, &v, sizeof v); }

/* Store chunk k of a result; masked: only the lanes of the execution mask. */
static inline __attribute__((always_inline)) void put(float *d, int k, vf v, int masked, const vi *ev)
{
#if !VM_HARD_FTZ
    v = rule_flush(v);
#endif
    if (masked) v = vsel(ev[k], v, ldv(d + k * VM_VW));
    stv(d + k * VM_VW, v);
}

/* Lane bits of a mask register (the sign bit: masks hold -1 / 0). */
static inline uint32_t mask_bits(const float *p)
{
    int32_t m[D3D9EMU_VM_LANES];
    memcpy(m, p, sizeof m);
    uint32_t b = 0;
    for (int j = 0; j < D3D9EMU_VM_LANES; j++) b |= (uint32_t)(m[j] < 0) << j;
    return b;
}

static inline void expand(uint32_t bits, vi *ev)
{
    vi lane;
    for (int j = 0; j < VM_VW; j++) lane[j] = 1 << j;
    for (int k = 0; k < NV; k++) ev[k] = (isplat((int32_t)(bits >> (k * VM_VW))) & lane) != 0;
}

static inline vf splat_flushed(float x) { return rule_flush(vsplat(x)); }

struct loop_frame {
    int32_t remaining, al, step, has_al;
    uint32_t loop_saved, cond_entry, cond_depth, exit;
};

#define R(i) (regs + (size_t)(i) * D3D9EMU_VM_LANES)
#define EACH for (int k = 0; k < NV; k++)
#define AT(p) ((p) + k * VM_VW)
#define PUT(d, v) put((d), k, (v), masked, execv)

/* An instruction, twice: unmasked and masked (masked is a constant in the body). */
#define OPCASE(OP, ...)                                                    \
    case D3D9EMU_VM_##OP: {                                                     \
        enum { masked = 0 };                                                    \
        __VA_ARGS__                                                             \
        pc += VM_LEN_##OP;                                                            \
        break;                                                                  \
    }                                                                           \
    case D3D9EMU_VM_##OP | D3D9EMU_VM_MASKED: {                                 \
        enum { masked = 1 };                                                    \
        __VA_ARGS__                                                             \
        pc += VM_LEN_##OP;                                                            \
        break;                                                                  \
    }

#define UNARY(OP, EXPR)                                                         \
    OPCASE(OP, float *d = R(ip[1]); const float *pa = R(ip[2]);              \
           EACH { vf a = ldv(AT(pa)); PUT(d, (EXPR)); })
#define BINARY(OP, EXPR)                                                        \
    OPCASE(OP, float *d = R(ip[1]); const float *pa = R(ip[2]), *pb = R(ip[3]); \
           EACH { vf a = ldv(AT(pa)), b = ldv(AT(pb)); PUT(d, (EXPR)); })
#define TERNARY(OP, EXPR)                                                       \
    OPCASE(OP, float *d = R(ip[1]);                                          \
           const float *pa = R(ip[2]), *pb = R(ip[3]), *pc_ = R(ip[4]);         \
           EACH { vf a = ldv(AT(pa)), b = ldv(AT(pb)), c = ldv(AT(pc_)); PUT(d, (EXPR)); })

void VM_EXEC(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, float *regs, uint32_t pc,
             uint32_t live, uint32_t *kill)
{
    const uint32_t *code = vm->code;
    uint32_t cond = live, loopm = live, exec = live;
    vi execv[NV];
    expand(exec, execv);
    uint32_t cstack[D3D9EMU_VM_MAX_IF_DEPTH];
    int csp = 0;
    struct loop_frame lstack[D3D9EMU_VM_MAX_LOOP_DEPTH];
    int lsp = 0;
    int32_t al = 0;              /* aL of the innermost loop (not rep) */
    vi executed[NV];                              /* R27: D3D9 instructions run, per lane */
    for (int k = 0; k < NV; k++) executed[k] = isplat(0);
    uint32_t alive = live;                        /* the lanes the budget has not stopped */

    for (;;) {
        const uint32_t *ip = code + pc;
        switch (ip[0]) {
        case D3D9EMU_VM_NOP:
            pc += VM_LEN_NOP;
            break;
        case D3D9EMU_VM_END:
            return;

        UNARY(MOV, a)
        OPCASE(MOVI, float *d = R(ip[1]); float x; memcpy(&x, &ip[2], 4);
               vf v = splat_flushed(x); EACH PUT(d, v);)
        OPCASE(LDC, float *d = R(ip[1]); uint32_t i = ip[2];
               vf v = splat_flushed(i / 4 < u->nf ? u->f[i] : 0.0f); EACH PUT(d, v);)
        OPCASE(LDCL, float *d = R(ip[1]); int64_t i = (int64_t)al + ip[2];
               vf v = splat_flushed(i >= 0 && i < u->nf ? u->f[i * 4 + ip[3]] : 0.0f); EACH PUT(d, v);)
        OPCASE(LDCR, float *d = R(ip[1]);
               int32_t a0[D3D9EMU_VM_LANES];
               float g[D3D9EMU_VM_LANES];
               memcpy(a0, R(ip[2]), sizeof a0);
               for (int j = 0; j < D3D9EMU_VM_LANES; j++) {
                   int64_t i = (int64_t)a0[j] + ip[3];
                   g[j] = i >= 0 && i < u->nf ? u->f[i * 4 + ip[4]] : 0.0f;
               }
               EACH PUT(d, rule_flush(ldv(AT(g))));)
        OPCASE(LDB, float *d = R(ip[1]); uint32_t i = ip[2];
               vf v = (vf)isplat(i < u->nb && u->b[i] ? -1 : 0); EACH PUT(d, v);)
        UNARY(NEG, vneg(a))
        UNARY(ABS, vabs(a))
        BINARY(ADD, a + b)
        BINARY(SUB, a - b)
        BINARY(MUL, rule_mul(a, b))
        TERNARY(MAD, rule_mul(a, b) + c)
        TERNARY(MSUB, rule_mul(a, b) - c)
        OPCASE(DP2, float *d = R(ip[1]);
               const float *a0 = R(ip[2]), *a1 = R(ip[3]), *b0 = R(ip[4]), *b1 = R(ip[5]);
               EACH PUT(d, rule_mul(ldv(AT(a0)), ldv(AT(b0))) + rule_mul(ldv(AT(a1)), ldv(AT(b1))));)
        OPCASE(DP2ADD, float *d = R(ip[1]);
               const float *a0 = R(ip[2]), *a1 = R(ip[3]), *b0 = R(ip[4]), *b1 = R(ip[5]), *c = R(ip[6]);
               EACH PUT(d, (rule_mul(ldv(AT(a0)), ldv(AT(b0))) + rule_mul(ldv(AT(a1)), ldv(AT(b1))))
                            + ldv(AT(c)));)
        OPCASE(DP3, float *d = R(ip[1]);
               const float *a0 = R(ip[2]), *a1 = R(ip[3]), *a2 = R(ip[4]);
               const float *b0 = R(ip[5]), *b1 = R(ip[6]), *b2 = R(ip[7]);
               EACH PUT(d, (rule_mul(ldv(AT(a0)), ldv(AT(b0))) + rule_mul(ldv(AT(a1)), ldv(AT(b1))))
                            + rule_mul(ldv(AT(a2)), ldv(AT(b2))));)
        OPCASE(DP4, float *d = R(ip[1]);
               const float *a0 = R(ip[2]), *a1 = R(ip[3]), *a2 = R(ip[4]), *a3 = R(ip[5]);
               const float *b0 = R(ip[6]), *b1 = R(ip[7]), *b2 = R(ip[8]), *b3 = R(ip[9]);
               EACH PUT(d, ((rule_mul(ldv(AT(a0)), ldv(AT(b0))) + rule_mul(ldv(AT(a1)), ldv(AT(b1))))
                            + rule_mul(ldv(AT(a2)), ldv(AT(b2)))) + rule_mul(ldv(AT(a3)), ldv(AT(b3))));)
        BINARY(MIN, rule_min(a, b))
        BINARY(MAX, rule_max(a, b))
        BINARY(SLT, rule_slt(a, b))
        BINARY(SGE, rule_sge(a, b))
        UNARY(SGN, rule_sgn(a))
        TERNARY(CMP, rule_cmp(a, b, c))
        TERNARY(CND, rule_cnd(a, b, c))
        UNARY(SAT, rule_sat(a))
        TERNARY(LRP, rule_mul(a, b - c) + c)
        UNARY(FRC, rule_frc(a))
        UNARY(FLR, rule_floor(a))
        UNARY(RCP, rule_rcp(a))
        UNARY(RSQ, rule_rsq(a))
        UNARY(EXP, rule_exp2(a))
        UNARY(LOG, rule_log(a))
        BINARY(POW, rule_pow(a, b))
        OPCASE(NRM3, float *d0 = R(ip[1]), *d1 = R(ip[2]), *d2 = R(ip[3]);
               const float *px = R(ip[4]), *py = R(ip[5]), *pz = R(ip[6]);
               EACH {
                   vf x = ldv(AT(px)), y = ldv(AT(py)), z = ldv(AT(pz));
                   vf f = rule_nrm_factor(x, y, z);
                   PUT(d0, rule_mul(x, f));
                   PUT(d1, rule_mul(y, f));
                   PUT(d2, rule_mul(z, f));
               })
        OPCASE(NRMF, float *d = R(ip[1]);
               const float *px = R(ip[2]), *py = R(ip[3]), *pz = R(ip[4]);
               EACH PUT(d, rule_nrm_factor(ldv(AT(px)), ldv(AT(py)), ldv(AT(pz))));)
        OPCASE(CRS, float *d0 = R(ip[1]), *d1 = R(ip[2]), *d2 = R(ip[3]);
               const float *pa0 = R(ip[4]), *pa1 = R(ip[5]), *pa2 = R(ip[6]);
               const float *pb0 = R(ip[7]), *pb1 = R(ip[8]), *pb2 = R(ip[9]);
               EACH {
                   vf a0 = ldv(AT(pa0)), a1 = ldv(AT(pa1)), a2 = ldv(AT(pa2));
                   vf b0 = ldv(AT(pb0)), b1 = ldv(AT(pb1)), b2 = ldv(AT(pb2));
                   vf x = rule_mul(a1, b2) - rule_mul(a2, b1);
                   vf y = rule_mul(a2, b0) - rule_mul(a0, b2);
                   vf z = rule_mul(a0, b1) - rule_mul(a1, b0);
                   PUT(d0, x);
                   PUT(d1, y);
                   PUT(d2, z);
               })
        OPCASE(SINCOS, float *dc = R(ip[1]), *ds = R(ip[2]); const float *pa = R(ip[3]);
               EACH {
                   vf s, c;
                   rule_sincos(ldv(AT(pa)), &s, &c);
                   PUT(dc, c);
                   PUT(ds, s);
               })
        OPCASE(LIT, float *dy = R(ip[1]), *dz = R(ip[2]);
               const float *px = R(ip[3]), *py = R(ip[4]), *pw = R(ip[5]);
               EACH {
                   vf y, z;
                   rule_lit(ldv(AT(px)), ldv(AT(py)), ldv(AT(pw)), &y, &z);
                   PUT(dy, y);
                   PUT(dz, z);
               })
        UNARY(MOVA, (vf)rule_mova(a))
        UNARY(MOVAF, (vf)rule_mova_floor(a))
        BINARY(SETGT, (vf)(a > b))
        BINARY(SETGE, (vf)(a >= b))
        BINARY(SETLT, (vf)(a < b))
        BINARY(SETLE, (vf)(a <= b))
        BINARY(SETEQ, (vf)(a == b))
        BINARY(SETNE, (vf)(a != b))
        UNARY(MNOT, (vf)~(vi)a)
        BINARY(MAND, (vf)((vi)a & (vi)b))
        BINARY(MOR, (vf)((vi)a | (vi)b))
        TERNARY(SEL, vsel((vi)a, b, c))
        OPCASE(RLD, float *d = R(ip[1]); int64_t i = (int64_t)al + (int32_t)ip[4];
               const float *src = i >= 0 && i < ip[3] ? R(ip[2] + 4 * (uint32_t)i) : NULL;
               EACH PUT(d, src ? ldv(AT(src)) : vsplat(0.0f));)
        OPCASE(RST, int64_t i = (int64_t)al + (int32_t)ip[3];
               if (i >= 0 && i < ip[2]) {
                   float *d = R(ip[1] + 4 * (uint32_t)i);
                   const float *src = R(ip[4]);
                   EACH PUT(d, ldv(AT(src)));
               })

        case D3D9EMU_VM_KILL: {
            const float *pa = R(ip[1]);
            float neg[D3D9EMU_VM_LANES];
            for (int k = 0; k < NV; k++) stv(AT(neg), (vf)(ldv(AT(pa)) < vsplat(0.0f)));
            *kill |= exec & mask_bits(neg);
            pc += VM_LEN_KILL;
            break;
        }
        case D3D9EMU_VM_IF:
        case D3D9EMU_VM_IFN: {
            uint32_t m = mask_bits(R(ip[1]));
            if (ip[0] == D3D9EMU_VM_IFN) m = ~m;
            cstack[csp++] = cond;
            cond &= m;
            exec = cond & loopm;
            expand(exec, execv);
            pc = exec ? pc + VM_LEN_IF : ip[2];
            break;
        }
        case D3D9EMU_VM_ELSE:
            cond = cstack[csp - 1] & ~cond;
            exec = cond & loopm;
            expand(exec, execv);
            pc = exec ? pc + VM_LEN_ELSE : ip[1];
            break;
        case D3D9EMU_VM_ENDIF:
            cond = cstack[--csp];
            exec = cond & loopm;
            expand(exec, execv);
            pc += VM_LEN_ENDIF;
            break;
        case D3D9EMU_VM_LOOP:
        case D3D9EMU_VM_REP: {
            /* R21: counts and steps from an int constant, clamped to D3D9's legal ranges */
            int32_t cnt = 0, start = 0, step = 0;
            if (ip[1] < u->ni) {
                cnt = u->i[4 * ip[1]];
                start = u->i[4 * ip[1] + 1];
                step = u->i[4 * ip[1] + 2];
            }
            cnt = cnt < 0 ? 0 : cnt > 255 ? 255 : cnt;
            start = start < 0 ? 0 : start > 255 ? 255 : start;
            step = step < -128 ? -128 : step > 127 ? 127 : step;
            if (cnt == 0 || exec == 0) {
                pc = ip[2];
                break;
            }
            struct loop_frame *f = &lstack[lsp++];
            f->remaining = cnt;
            f->has_al = ip[0] == D3D9EMU_VM_LOOP;
            f->al = f->has_al ? start : al;
            f->step = f->has_al ? step : 0;
            f->loop_saved = loopm;
            f->cond_entry = cond;
            f->cond_depth = (uint32_t)csp;
            f->exit = ip[2];
            al = f->al;
            pc += VM_LEN_LOOP;
            break;
        }
        case D3D9EMU_VM_ENDLOOP: {
            struct loop_frame *f = &lstack[lsp - 1];
            f->remaining--;
            f->al += f->step;
            al = f->al;
            if (f->remaining > 0 && (loopm & cond)) {
                pc = ip[1];
                break;
            }
            loopm = f->loop_saved;
            lsp--;
            al = lsp ? lstack[lsp - 1].al : 0;
            exec = cond & loopm;
            expand(exec, execv);
            pc += VM_LEN_ENDLOOP;
            break;
        }
        case D3D9EMU_VM_BRK:
        case D3D9EMU_VM_BRKC: {
            uint32_t m = ip[0] == D3D9EMU_VM_BRKC ? mask_bits(R(ip[1])) : ~0u;
            struct loop_frame *f = &lstack[lsp - 1];
            loopm &= ~(exec & m);
            if (loopm & f->cond_entry) {
                exec = cond & loopm;
                pc += ip[0] == D3D9EMU_VM_BRKC ? VM_LEN_BRKC : VM_LEN_BRK;
            } else {
                /* every lane has left: leave the loop from inside its ifs */
                csp = (int)f->cond_depth;
                cond = f->cond_entry;
                loopm = f->loop_saved;
                pc = f->exit;
                lsp--;
                al = lsp ? lstack[lsp - 1].al : 0;
                exec = cond & loopm;
            }
            expand(exec, execv);
            break;
        }
        case D3D9EMU_VM_BUDGET: {
            /* the counts as vectors: the common case (no lane near the budget) is a few vector
             * operations; counts stop growing at MAX + 1 (saturated), so they never wrap */
            vi add = isplat((int32_t)ip[1]), lim = isplat(D3D9EMU_VM_MAX_EXECUTED), anyv = isplat(0);
            for (int k = 0; k < NV; k++) {
                vi c = executed[k] + (add & execv[k]);
                vi o = c > lim;
                executed[k] = (c & ~o) | ((lim + 1) & o);
                anyv |= o & execv[k];
            }
            uint32_t over = 0;
            int any = 0;
            for (int j = 0; j < VM_VW; j++) any |= anyv[j];
            if (any) {
                float ov[D3D9EMU_VM_LANES];
                for (int k = 0; k < NV; k++) {
                    vi o = (executed[k] > lim) & execv[k];
                    memcpy(&ov[k * VM_VW], &o, sizeof o);
                }
                over = mask_bits(ov) & exec;
            }
            if (over) {
                alive &= ~over;
                if (!alive) return;      /* every lane has stopped: what they wrote stays */
                /* the lanes stop: out of every mask, saved ones too, so no endif or loop exit
                 * brings them back; the loops they were in end when no lane is left */
                cond &= ~over;
                loopm &= ~over;
                for (int k = 0; k < csp; k++) cstack[k] &= ~over;
                for (int k = 0; k < lsp; k++) {
                    lstack[k].loop_saved &= ~over;
                    lstack[k].cond_entry &= ~over;
                }
                exec = cond & loopm;
                expand(exec, execv);
            }
            pc += VM_LEN_BUDGET;
            break;
        }
        case D3D9EMU_VM_JMP:
            pc = ip[1];
            break;
        case D3D9EMU_VM_JMZ:
            pc = mask_bits(R(ip[1])) & 1 ? pc + VM_LEN_JMZ : ip[2];
            break;
        default:
            return;   /* unreachable: the validator accepts only the cases above */
        }
    }
}
