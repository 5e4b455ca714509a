/* shader_vm.c - the shader VM's instruction table, validator and test entry point.
 *
 * d3d9emu_vm_new checks a program once - every opcode, every register index against the
 * register file, the nesting of if/else/loop blocks and every jump target - and keeps its own
 * copy, so the interpreters (shader_vm_exec.h) read only what was validated: no program, however
 * malformed, makes them read or write outside the register file or the constants.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "shader_vm_internal.h"

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#define VM_INFO(op, name, sig) [D3D9EMU_VM_##op] = {name, sig},
static const struct d3d9emu_vm_opinfo opinfo[] = {VM_OPS(VM_INFO)};
#define VM_ONE(op, name, sig) +1
_Static_assert(0 VM_OPS(VM_ONE) == D3D9EMU_VM_OP_COUNT, "VM_OPS lists every opcode");
_Static_assert(sizeof opinfo / sizeof opinfo[0] == D3D9EMU_VM_OP_COUNT, "one table entry per opcode");

const struct d3d9emu_vm_opinfo *d3d9emu_vm_opinfo(uint32_t op)
{
    return op < D3D9EMU_VM_OP_COUNT ? &opinfo[op] : NULL;
}

uint32_t d3d9emu_vm_width(uint32_t options)
{
    return options & D3D9EMU_VM_RUN_PORTABLE ? d3d9emu_vm_width_portable : d3d9emu_vm_width_native;
}

/* R1: denormal results flushed by the FPU, denormal operands read as zero. */
uint32_t vm_fp_enter(void)
{
#if defined(__x86_64__) || defined(__i386__)
    uint32_t saved = _mm_getcsr();
    _mm_setcsr(saved | 0x8040);          /* FTZ | DAZ */
    return saved;
#elif defined(__aarch64__)
    uint64_t fpcr;
    __asm__ volatile("mrs %0, fpcr" : "=r"(fpcr));
    __asm__ volatile("msr fpcr, %0" : : "r"(fpcr | (1u << 24)));   /* FZ */
    return (uint32_t)fpcr;
#else
    return 0;
#endif
}

void vm_fp_leave(uint32_t saved)
{
#if defined(__x86_64__) || defined(__i386__)
    _mm_setcsr(saved);
#elif defined(__aarch64__)
    __asm__ volatile("msr fpcr, %0" : : "r"((uint64_t)saved));
#else
    (void)saved;
#endif
}

/* ---- validation ---- */

enum { BLK_IF, BLK_LOOP, BLK_REP };
struct block {
    int kind;
    uint32_t pos;              /* the opening instruction */
    uint32_t else_pos;         /* ELSE, or 0 */
    uint32_t region;           /* region of the instructions inside (a new one after ELSE) */
};

struct checker {
    const uint32_t *code;
    uint32_t nwords, nregs, body;
    struct d3d9emu_vm_error *err;
    uint8_t *start;            /* 1 at each instruction's first word */
    uint32_t *region;          /* per instruction: the block region it belongs to */
};

static int fail(struct checker *c, uint32_t pc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(struct checker *c, uint32_t pc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    c->err->offset = pc;
    vsnprintf(c->err->message, sizeof c->err->message, fmt, ap);
    va_end(ap);
    return 0;
}

static int is_prologue_op(uint32_t op)
{
    switch (op) {
    case D3D9EMU_VM_IF: case D3D9EMU_VM_IFN: case D3D9EMU_VM_ELSE: case D3D9EMU_VM_ENDIF:
    case D3D9EMU_VM_LOOP: case D3D9EMU_VM_REP: case D3D9EMU_VM_ENDLOOP:
    case D3D9EMU_VM_BRK: case D3D9EMU_VM_BRKC: case D3D9EMU_VM_KILL:
    case D3D9EMU_VM_LDCL: case D3D9EMU_VM_RLD: case D3D9EMU_VM_RST: case D3D9EMU_VM_BUDGET:
        return 0;
    default:
        return 1;
    }
}

/* One instruction's encoding and operands. */
static int check_instruction(struct checker *c, uint32_t pc, uint32_t *len)
{
    uint32_t word = c->code[pc], op = word & 0xff;
    if ((word & ~(uint32_t)(0xff | D3D9EMU_VM_MASKED)) || op >= D3D9EMU_VM_OP_COUNT)
        return fail(c, pc, "unknown opcode word 0x%x", word);
    const char *name = opinfo[op].name, *sig = opinfo[op].operands;
    const char *part = pc < c->body ? "prologue" : "program";
    *len = 1 + (uint32_t)strlen(sig);
    uint32_t part_end = pc < c->body ? c->body : c->nwords;
    if (*len > part_end - pc) return fail(c, pc, "%s: operands run past the end of the %s", name, part);
    if (word & D3D9EMU_VM_MASKED) {
        if (!(sig[0] == 'd' || op == D3D9EMU_VM_RST)) return fail(c, pc, "%s cannot be masked", name);
        if (pc < c->body) return fail(c, pc, "%s: a masked instruction in the prologue", name);
    }
    if (pc < c->body && !is_prologue_op(op)) return fail(c, pc, "%s is not allowed in the prologue", name);
    for (uint32_t j = 0; sig[j]; j++) {
        uint32_t v = c->code[pc + 1 + j];
        if ((sig[j] == 'd' || sig[j] == 's') && v >= c->nregs)
            return fail(c, pc, "%s: register %u is outside the register file (%u registers)", name, v,
                        c->nregs);
    }
    const uint32_t *ip = c->code + pc;
    switch (op) {
    case D3D9EMU_VM_LDCL:
    case D3D9EMU_VM_LDCR: {
        uint32_t comp = ip[op == D3D9EMU_VM_LDCL ? 3 : 4];
        if (comp > 3) return fail(c, pc, "%s: component %u is not 0-3", name, comp);
        break;
    }
    case D3D9EMU_VM_RLD:
    case D3D9EMU_VM_RST: {
        uint32_t base = op == D3D9EMU_VM_RLD ? ip[2] : ip[1], count = op == D3D9EMU_VM_RLD ? ip[3] : ip[2];
        if (count == 0) return fail(c, pc, "%s: an empty register array", name);
        uint64_t last = (uint64_t)base + 4 * ((uint64_t)count - 1);
        if (last >= c->nregs)
            return fail(c, pc, "%s: the register array ends at register %llu, outside the register file",
                        name, (unsigned long long)last);
        break;
    }
    default:
        break;
    }
    return 1;
}

static const char *op_name(const struct checker *c, uint32_t pc)
{
    return opinfo[c->code[pc] & 0xff].name;
}

/* Nesting, block targets and regions of one part, [p0, p1). A region is the run of
 * instructions a jump may stay within: a block's inside, a new one after ELSE; a closing
 * instruction belongs to the region it closes. */
static int check_structure(struct checker *c, uint32_t p0, uint32_t p1, uint32_t *next_region)
{
    struct block stack[D3D9EMU_VM_MAX_IF_DEPTH + D3D9EMU_VM_MAX_LOOP_DEPTH];
    int sp = 0, ifs = 0, loops = 0, al_loops = 0;
    uint32_t outer = (*next_region)++, last = p0;
    const char *part = p0 < c->body ? "prologue" : "program";
    for (uint32_t pc = p0; pc < p1;) {
        const uint32_t *ip = c->code + pc;
        uint32_t op = ip[0] & 0xff, len = 1 + (uint32_t)strlen(opinfo[op].operands);
        const char *name = opinfo[op].name;
        c->region[pc] = sp ? stack[sp - 1].region : outer;
        last = pc;
        switch (op) {
        case D3D9EMU_VM_IF:
        case D3D9EMU_VM_IFN:
        case D3D9EMU_VM_LOOP:
        case D3D9EMU_VM_REP: {
            int is_if = op == D3D9EMU_VM_IF || op == D3D9EMU_VM_IFN;
            if (is_if ? ifs >= D3D9EMU_VM_MAX_IF_DEPTH : loops >= D3D9EMU_VM_MAX_LOOP_DEPTH)
                return fail(c, pc, "%s nested deeper than %d", name,
                            is_if ? D3D9EMU_VM_MAX_IF_DEPTH : D3D9EMU_VM_MAX_LOOP_DEPTH);
            struct block *b = &stack[sp++];
            b->kind = is_if ? BLK_IF : op == D3D9EMU_VM_LOOP ? BLK_LOOP : BLK_REP;
            b->pos = pc;
            b->else_pos = 0;
            b->region = (*next_region)++;
            if (is_if) ifs++;
            else loops++;
            if (op == D3D9EMU_VM_LOOP) al_loops++;
            break;
        }
        case D3D9EMU_VM_ELSE: {
            if (!sp || stack[sp - 1].kind != BLK_IF || stack[sp - 1].else_pos)
                return fail(c, pc, "else without an open if");
            struct block *b = &stack[sp - 1];
            if (c->code[b->pos + 2] != pc)
                return fail(c, b->pos, "%s: target %u is not its else (word %u)", op_name(c, b->pos),
                            c->code[b->pos + 2], pc);
            b->else_pos = pc;
            b->region = (*next_region)++;
            break;
        }
        case D3D9EMU_VM_ENDIF: {
            if (!sp || stack[sp - 1].kind != BLK_IF) return fail(c, pc, "endif without an open if");
            struct block *b = &stack[sp - 1];
            uint32_t from = b->else_pos ? b->else_pos : b->pos;
            uint32_t target = c->code[b->else_pos ? from + 1 : from + 2];
            if (target != pc)
                return fail(c, from, "%s: target %u is not its endif (word %u)", op_name(c, from), target, pc);
            sp--;
            ifs--;
            break;
        }
        case D3D9EMU_VM_ENDLOOP: {
            if (!sp || stack[sp - 1].kind == BLK_IF) return fail(c, pc, "endloop without an open loop or rep");
            struct block *b = &stack[sp - 1];
            if (ip[1] != b->pos + VM_LEN_LOOP)
                return fail(c, pc, "endloop: target %u is not its loop's body (word %u)", ip[1], b->pos + VM_LEN_LOOP);
            if (c->code[b->pos + 2] != pc + len)
                return fail(c, b->pos, "%s: target %u is not after its endloop (word %u)", op_name(c, b->pos),
                            c->code[b->pos + 2], pc + len);
            if (b->kind == BLK_LOOP) al_loops--;
            sp--;
            loops--;
            break;
        }
        case D3D9EMU_VM_BRK:
        case D3D9EMU_VM_BRKC:
            if (!loops) return fail(c, pc, "%s outside a loop", name);
            break;
        case D3D9EMU_VM_LDCL:
        case D3D9EMU_VM_RLD:
        case D3D9EMU_VM_RST:
            if (!al_loops) return fail(c, pc, "%s reads aL outside a loop", name);
            break;
        case D3D9EMU_VM_END:
            if (pc + len != p1) return fail(c, pc, "end before the end of the %s", part);
            if (sp) return fail(c, stack[sp - 1].pos, "%s: block not closed before end", op_name(c, stack[sp - 1].pos));
            break;
        default:
            break;
        }
        pc += len;
    }
    if ((c->code[last] & 0xff) != D3D9EMU_VM_END) return fail(c, last, "the %s does not end with end", part);
    return 1;
}

static int check_jumps(struct checker *c, uint32_t p0, uint32_t p1)
{
    for (uint32_t pc = p0; pc < p1;) {
        uint32_t op = c->code[pc] & 0xff;
        if (op == D3D9EMU_VM_JMP || op == D3D9EMU_VM_JMZ) {
            uint32_t t = c->code[pc + (op == D3D9EMU_VM_JMP ? 1 : 2)];
            if (t <= pc || t >= p1 || !c->start[t])
                return fail(c, pc, "%s: target %u is not a later instruction of the same part", opinfo[op].name, t);
            if (c->region[t] != c->region[pc])
                return fail(c, pc, "%s: target %u jumps into or out of a block", opinfo[op].name, t);
        }
        pc += 1 + (uint32_t)strlen(opinfo[op].operands);
    }
    return 1;
}

struct d3d9emu_vm *d3d9emu_vm_new(const uint32_t *code, uint32_t nwords, uint32_t nregs, uint32_t body,
                                  struct d3d9emu_vm_error *err)
{
    struct d3d9emu_vm_error dummy;
    if (!err) err = &dummy;
    memset(err, 0, sizeof *err);
    struct checker c = {code, nwords, nregs, body, err, NULL, NULL};
    if (!code || nwords == 0 || nwords > D3D9EMU_VM_MAX_WORDS) {
        fail(&c, 0, "a program has 1 to %d words, not %u", D3D9EMU_VM_MAX_WORDS, nwords);
        return NULL;
    }
    if (nregs == 0 || nregs > D3D9EMU_VM_MAX_REGS) {
        fail(&c, 0, "a program has 1 to %d registers, not %u", D3D9EMU_VM_MAX_REGS, nregs);
        return NULL;
    }
    if (body >= nwords) {
        fail(&c, 0, "the body starts at word %u, past the program's %u words", body, nwords);
        return NULL;
    }
    c.start = calloc(nwords, 1);
    c.region = calloc(nwords, sizeof *c.region);
    struct d3d9emu_vm *vm = calloc(1, sizeof *vm);
    uint32_t *copy = malloc((size_t)nwords * sizeof *copy);
    int ok = c.start && c.region && vm && copy;
    if (!ok) {
        err->offset = (uint32_t)-1;
        snprintf(err->message, sizeof err->message, "out of memory");
    }
    /* instructions never cross the prologue's end, so the walk reaches body exactly */
    for (uint32_t pc = 0, len = 0; ok && pc < nwords; pc += len) {
        c.start[pc] = 1;
        ok = check_instruction(&c, pc, &len);
    }
    uint32_t next_region = 1;
    if (ok && body) ok = check_structure(&c, 0, body, &next_region) && check_jumps(&c, 0, body);
    if (ok) ok = check_structure(&c, body, nwords, &next_region) && check_jumps(&c, body, nwords);
    free(c.start);
    free(c.region);
    if (!ok) {
        free(vm);
        free(copy);
        return NULL;
    }
    memcpy(copy, code, (size_t)nwords * sizeof *copy);
    vm->code = copy;
    vm->nwords = nwords;
    vm->nregs = nregs;
    vm->body = body;
    return vm;
}

void d3d9emu_vm_free(struct d3d9emu_vm *vm)
{
    if (!vm) return;
    free(vm->code);
    free(vm);
}

/* ---- the test and benchmark entry point ---- */

int d3d9emu_vm_run(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, const float *inputs,
                   uint32_t nin, const uint32_t *in_regs, float *outputs, uint32_t nout,
                   const uint32_t *out_regs, uint32_t n, uint8_t *kill, uint32_t options)
{
    for (uint32_t j = 0; j < nin; j++)
        if (in_regs[j] >= vm->nregs) return -1;
    for (uint32_t j = 0; j < nout; j++)
        if (out_regs[j] >= vm->nregs) return -1;
    const size_t reg_floats = D3D9EMU_VM_LANES;
    float *regs = aligned_alloc(64, (size_t)vm->nregs * reg_floats * sizeof(float));
    if (!regs) return -1;
    memset(regs, 0, (size_t)vm->nregs * reg_floats * sizeof(float));
    vm_exec_fn exec = options & D3D9EMU_VM_RUN_PORTABLE ? d3d9emu_vm_exec_portable : d3d9emu_vm_exec_native;
    uint32_t saved = vm_fp_enter();
    uint32_t killed = 0;
    if (vm->body) exec(vm, u, regs, 0, (1u << D3D9EMU_VM_LANES) - 1, &killed);
    for (uint32_t l0 = 0; l0 < n; l0 += D3D9EMU_VM_LANES) {
        uint32_t cnt = n - l0 < D3D9EMU_VM_LANES ? n - l0 : D3D9EMU_VM_LANES;
        for (uint32_t j = 0; j < nin; j++) {
            float *r = regs + (size_t)in_regs[j] * reg_floats;
            const float *src = inputs + (size_t)j * n + l0;
            uint32_t b[D3D9EMU_VM_LANES] = {0};
            if (cnt == D3D9EMU_VM_LANES) memcpy(b, src, sizeof b);   /* fixed size: vector moves */
            else memcpy(b, src, cnt * sizeof(float));
            for (uint32_t l = 0; l < D3D9EMU_VM_LANES; l++)          /* R1, branch-free */
                b[l] &= 0x80000000u | (0u - (uint32_t)((b[l] & 0x7f800000u) != 0));
            memcpy(r, b, sizeof b);
        }
        killed = 0;
        exec(vm, u, regs, vm->body, (1u << cnt) - 1, &killed);
        for (uint32_t j = 0; j < nout; j++) {
            float *dst = outputs + (size_t)j * n + l0;
            const float *r = regs + (size_t)out_regs[j] * reg_floats;
            if (cnt == D3D9EMU_VM_LANES) memcpy(dst, r, D3D9EMU_VM_LANES * sizeof(float));
            else memcpy(dst, r, cnt * sizeof(float));
        }
        if (kill)
            for (uint32_t l = 0; l < cnt; l++) kill[l0 + l] = (killed >> l) & 1;
    }
    vm_fp_leave(saved);
    free(regs);
    return 0;
}

void d3d9emu_vm_bench(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, uint32_t nblocks,
                      uint32_t options)
{
    float *regs = aligned_alloc(64, (size_t)vm->nregs * D3D9EMU_VM_LANES * sizeof(float));
    if (!regs) return;
    /* lanes of every register get distinct, harmless values: 0.25 + lane / 64 */
    for (size_t r = 0; r < vm->nregs; r++)
        for (int l = 0; l < D3D9EMU_VM_LANES; l++) regs[r * D3D9EMU_VM_LANES + l] = 0.25f + (float)l / 64.0f;
    vm_exec_fn exec = options & D3D9EMU_VM_RUN_PORTABLE ? d3d9emu_vm_exec_portable : d3d9emu_vm_exec_native;
    uint32_t saved = vm_fp_enter(), killed = 0;
    if (vm->body) exec(vm, u, regs, 0, (1u << D3D9EMU_VM_LANES) - 1, &killed);
    for (uint32_t k = 0; k < nblocks; k++) exec(vm, u, regs, vm->body, (1u << D3D9EMU_VM_LANES) - 1, &killed);
    vm_fp_leave(saved);
    free(regs);
}
