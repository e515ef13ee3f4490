/* index.c - the index handle: builds blocks and the BONO tree, reports sizes. */
#include "isocast_internal.h"

#include <stdlib.h>
#include <string.h>

#define ISOCAST__INDEX_DESC_V1_SIZE offsetof(isocast_index_desc, reserved)  /* the first layout: reserved words are optional; frozen */

static void index_free(isocast_index *x)
{
    if (!x) return;
    free(x->block_range);
    free(x->block_nibbles);
    free(x->nodes);
    isocast_volume_release(x->volume);
    free(x);
}

isocast_status isocast_index_build(isocast_index **out, isocast_volume *volume,
                                   const isocast_index_desc *desc)
{
    isocast_index_desc d;
    isocast_index *x;
    isocast_status st;
    double t_start = isocast__now_ms();
    int a;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!volume) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "volume is NULL");
    memset(&d, 0, sizeof d);
    if (desc) {
        st = isocast__read_versioned(&d, sizeof d, desc, ISOCAST__INDEX_DESC_V1_SIZE, "index desc");
        if (st != ISOCAST_OK) return st;
        for (a = 0; a < 4; a++)
            if (d.reserved[a])
                return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->reserved[%d] must be zero", a);
    }
    if (d.block_size == 0) d.block_size = 4;
    if (d.block_size != 4 && d.block_size != 8)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "block_size %u: use 4 or 8", d.block_size);
    if (d.num_threads > 256)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "num_threads %u > 256", d.num_threads);
    x = (isocast_index *)calloc(1, sizeof *x);
    if (!x) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "index");
    isocast__ref_init(&x->rc);
    x->volume = isocast_volume_retain(volume);
    x->samples = &volume->samples;
    x->block = d.block_size;
    x->block_log2 = d.block_size == 4 ? 2u : 3u;
    x->num_blocks = 1;
    for (a = 0; a < 3; a++) {
        x->cells[a] = volume->dims[a] - 1u;
        x->nb[a] = (x->cells[a] + x->block - 1u) / x->block;
        x->num_blocks *= x->nb[a];
    }
    st = isocast__blocks_build(x, d.num_threads);
    if (st == ISOCAST_OK) st = isocast__bono_build(x);
    if (st != ISOCAST_OK) { index_free(x); return st; }
    x->index_bytes = (uint64_t)x->num_blocks * (sizeof(isocast__range) + x->nodes_per_block) +
                     (uint64_t)x->num_nodes * sizeof(isocast__bono_node) + sizeof *x;
    x->build_ms = isocast__now_ms() - t_start;
    *out = x;
    return ISOCAST_OK;
}

isocast_index *isocast_index_retain(isocast_index *x)
{
    if (x) isocast__ref_inc(&x->rc);
    return x;
}

void isocast_index_release(isocast_index *x)
{
    if (x && isocast__ref_dec(&x->rc)) index_free(x);
}

isocast_status isocast_index_get_info(const isocast_index *x, isocast_index_info *out)
{
    isocast_index_info info;
    isocast_volume_info vi = ISOCAST_VOLUME_INFO_INIT;
    if (!x) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "index is NULL");
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    info.block_size = x->block;
    memcpy(info.blocks, x->nb, sizeof info.blocks);
    info.num_blocks = x->num_blocks;
    info.num_bono_nodes = x->num_nodes;
    info.bono_depth = x->depth;
    info.index_bytes = x->index_bytes;
    isocast_volume_get_info(x->volume, &vi);
    info.sample_bytes = vi.sample_bytes;
    info.build_ms = x->build_ms;
    return isocast__write_versioned(out, &info, sizeof info, offsetof(isocast_index_info, num_blocks),
                                    "index info");
}
