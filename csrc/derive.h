/* derive.h - the device state and the per-draw snapshots derived from it.
 *
 * Python writes struct d3d9emu_state field by field; at each draw derive_state turns it into
 * the draw's struct draw_state (internal.h), recomputing only the parts whose inputs changed
 * since the last draw (compared against a copy of the state they were made from). A snapshot a
 * job still holds is never changed: the next draw derives into a free copy instead, so the
 * caller may change any state while queued or deferred draws are drawn.
 */
#ifndef D3D9EMU_DERIVE_H
#define D3D9EMU_DERIVE_H
#include "internal.h"

/* Snapshots a device keeps: the current one and those jobs hold (at most the queue's slots and
 * one deferred draw at a time). */
#define DRAW_STATES 8

/* A snapshot's own copies of a shader stage's constants and prologue values (grown on demand;
 * a held snapshot's are never touched). */
struct stage_store {
    float *f;
    int32_t *i;
    uint32_t *b;
    float *pro;
    size_t nf, ni, nb, npro;      /* capacities, in values */
};

/* The device state: read-only during a draw (the stages read their snapshot). */
struct device {
    struct d3d9emu_state state;           /* what Python writes */
    struct d3d9emu_state last;            /* what the current snapshot was derived from */
    const struct d3d9emu_vdecl *last_decl;
    int cached, lighting_fresh;
    struct draw_state *cur;               /* the current snapshot (one of slot[]) */
    struct draw_state *slot[DRAW_STATES]; /* allocated on first use */
    struct stage_store store[DRAW_STATES][2];   /* per snapshot: the vertex and pixel shader's */
    float *vm_scratch;                    /* the register file prologues run in */
};

/* Whether the shaders and linkage Python described are safe to run with this declaration:
 * every register, element and varying index inside its array (derive_shaders trusts them). */
int check_shaders(const struct d3d9emu_state *s, const struct d3d9emu_vdecl *decl);

/* The draw's snapshot, derived from dev->state and the declaration; NULL when every snapshot
 * is held or out of memory (wait for the jobs, then try again). */
struct draw_state *derive_state(struct device *dev, const struct d3d9emu_vdecl *decl);
void device_free(struct device *dev);

/* A job that outlives its call holds the snapshot it reads; release when it is done (from any
 * thread). */
static inline void hold_draw_state(struct draw_state *d)
{
    atomic_fetch_add_explicit(&d->holds, 1, memory_order_relaxed);
}

static inline void release_draw_state(struct draw_state *d)
{
    atomic_fetch_sub_explicit(&d->holds, 1, memory_order_release);
}

#endif
