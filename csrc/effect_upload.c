/* ID3DXEffect's CommitChanges / BeginPass: the float constants of the parameters marked in
 * `dirty` copied into the device's register files in one call (a Python copy per parameter
 * cost about 0.2 us, a transposed matrix 0.4-0.7 us). The table is built in Python from the
 * effect's storage and the device's constant files, with every extent checked there. */
#include <string.h>

#include "d3d9emu.h"

void d3d9emu_fx_upload(const struct d3d9emu_fx_copy *ops, uint32_t n, uint64_t dirty)
{
    for (uint32_t k = 0; k < n; k++) {
        const struct d3d9emu_fx_copy *op = &ops[k];
        if (!(op->bit & dirty))
            continue;
        if (op->inner == 4 && op->comp_step == 1 && op->reg_step == 4) {
            memcpy(op->dst, op->src, 16u * op->regs);       /* rows of a float4 / float4xN: as laid out */
            continue;
        }
        for (uint32_t j = 0; j < op->regs; j++)
            for (uint32_t i = 0; i < 4; i++)
                op->dst[4 * j + i] = i < op->inner ? op->src[j * op->reg_step + i * op->comp_step] : 0.0f;
    }
}
