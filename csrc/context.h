/* context.h - the rasterizer context behind struct d3d9emu_context, split by role:
 *
 *   dev        the device state and its per-draw snapshots (derive.h): read-only during a draw;
 *   raster[]   the raster state of each thread, [0] the calling thread's, [1] the worker's
 *              (internal.h): the rows it owns in the current draw, its span functions, its
 *              counters;
 *   sched      the thread policy's own state: pool, queue, learned shares, the shared draw.
 *
 * Entry points (draw.c, surface.c, context.c) and the scheduler see this; the stage files do
 * not include it.
 */
#ifndef D3D9EMU_CONTEXT_H
#define D3D9EMU_CONTEXT_H
#include "derive.h"
#include "schedule.h"

struct context {
    struct device dev;
    struct d3d9emu_stats stats;   /* the counters Python reads: the threads' are added in */
    struct d3d9emu_error error;
    struct scratch vs;            /* the caller's vertex scratch: the current draw's vertices */
    struct raster raster[2];
    struct scheduler sched;
};

/* context.c: the threads' VM register files, before the first draw with a shader */
int reserve_vm_registers(struct context *ctx);

#endif
