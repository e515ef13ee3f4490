/* bono.c - the Branch-On-Need Octree over the blocks (Wilhelms & Van Gelder).
 *
 * A node spans 2^l2[a] blocks per axis from org; it splits every axis with
 * l2 > 0 at its middle, and a child exists only if its origin lies inside the
 * block grid, so non-power-of-two grids allocate no empty subtrees.  The
 * blocks are the leaves and have no node of their own: a node whose children
 * are blocks computes their ids from org and the octant.  Nodes are stored
 * breadth first, so the children of a node are consecutive.                 */
#include "isocast_internal.h"

#include <stdlib.h>

const uint8_t isocast__popcount8_table[256] = {
#define ISOCAST__P2(n) n, n + 1, n + 1, n + 2
#define ISOCAST__P4(n) ISOCAST__P2(n), ISOCAST__P2(n + 1), ISOCAST__P2(n + 1), ISOCAST__P2(n + 2)
#define ISOCAST__P6(n) ISOCAST__P4(n), ISOCAST__P4(n + 1), ISOCAST__P4(n + 1), ISOCAST__P4(n + 2)
    ISOCAST__P6(0), ISOCAST__P6(1), ISOCAST__P6(1), ISOCAST__P6(2)
#undef ISOCAST__P2
#undef ISOCAST__P4
#undef ISOCAST__P6
};

static uint8_t ceil_log2(uint32_t n)
{
    uint8_t l = 0;
    while ((1u << l) < n) l++;
    return l;
}

/* The child octants of node n that exist, as a bit mask. */
static uint8_t child_mask(const isocast_index *x, const isocast__bono_node *n)
{
    uint8_t mask = 0;
    int oct, a;
    for (oct = 0; oct < 8; oct++) {
        int ok = 1;
        for (a = 0; a < 3 && ok; a++) {
            int bit = (oct >> a) & 1;
            if (bit && n->l2[a] == 0) ok = 0;
            else if (bit && (uint32_t)n->org[a] + (1u << (n->l2[a] - 1)) >= x->nb[a]) ok = 0;
        }
        if (ok) mask |= (uint8_t)(1u << oct);
    }
    return mask;
}

static isocast__bono_node child_of(const isocast__bono_node *n, int oct)
{
    isocast__bono_node c;
    int a;
    c.first = 0;
    c.mask = 0;
    c.range.lo = 0xffffu; c.range.hi = 0;
    for (a = 0; a < 3; a++) {
        c.l2[a] = n->l2[a] ? (uint8_t)(n->l2[a] - 1) : 0;
        c.org[a] = (uint16_t)(n->org[a] + (((oct >> a) & 1) ? (1u << c.l2[a]) : 0u));
    }
    return c;
}

static int children_are_blocks(const isocast__bono_node *n)
{
    return n->l2[0] <= 1 && n->l2[1] <= 1 && n->l2[2] <= 1;
}

static void range_add(isocast__range *r, isocast__range o)
{
    if (o.lo > o.hi) return;
    if (r->lo > r->hi) { *r = o; return; }
    if (o.lo < r->lo) r->lo = o.lo;
    if (o.hi > r->hi) r->hi = o.hi;
}

/* Number of interior nodes, counted before allocating. */
static uint64_t count_nodes(const isocast_index *x, const isocast__bono_node *n)
{
    uint64_t total = 1;
    uint8_t mask = child_mask(x, n);
    int oct;
    if (children_are_blocks(n)) return 1;
    for (oct = 0; oct < 8; oct++)
        if (mask & (1u << oct)) {
            isocast__bono_node c = child_of(n, oct);
            total += count_nodes(x, &c);
        }
    return total;
}

isocast_status isocast__bono_build(isocast_index *x)
{
    isocast__bono_node root;
    uint64_t count;
    uint32_t head, tail, i;
    int a;
    root.first = 0;
    root.mask = 0;
    root.range.lo = 0xffffu; root.range.hi = 0;
    for (a = 0; a < 3; a++) {
        root.org[a] = 0;
        root.l2[a] = ceil_log2(x->nb[a] ? x->nb[a] : 1);
    }
    /* A single block still gets an interior root, so every traversal starts at a node. */
    if (root.l2[0] == 0 && root.l2[1] == 0 && root.l2[2] == 0) root.l2[0] = 1;
    count = x->num_blocks ? count_nodes(x, &root) : 1;
    if (count > UINT32_MAX / 2)
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "BONO tree of %llu nodes", (unsigned long long)count);
    x->nodes = (isocast__bono_node *)calloc((size_t)count, sizeof *x->nodes);
    if (!x->nodes) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "BONO tree");
    x->nodes[0] = root;
    x->num_nodes = 1;
    x->depth = 1;
    if (!x->num_blocks) return ISOCAST_OK;
    /* Breadth first: the children of node i are appended consecutively. */
    for (head = 0, tail = 1; head < tail; head++) {
        isocast__bono_node *n = &x->nodes[head];
        int oct;
        n->mask = child_mask(x, n);
        if (children_are_blocks(n)) { n->first = ISOCAST__BLOCK_CHILDREN; continue; }
        n->first = tail;
        for (oct = 0; oct < 8; oct++)
            if (n->mask & (1u << oct)) x->nodes[tail++] = child_of(n, oct);
    }
    x->num_nodes = tail;
    /* Ranges bottom up: children come after their parents in breadth-first order. */
    for (i = x->num_nodes; i-- > 0;) {
        isocast__bono_node *n = &x->nodes[i];
        int oct;
        n->range.lo = 0xffffu; n->range.hi = 0;
        for (oct = 0; oct < 8; oct++) {
            uint32_t b[3], child;
            uint64_t id;
            if (!(n->mask & (1u << oct))) continue;
            range_add(&n->range, isocast__bono_child(x, n, oct, b, &id, &child) ? x->block_range[id]
                                                                                 : x->nodes[child].range);
        }
    }
    /* Depth: levels of interior nodes plus the block level. */
    {
        uint32_t depth = 1;
        const isocast__bono_node *n = &x->nodes[0];
        while (n->first != ISOCAST__BLOCK_CHILDREN) { n = &x->nodes[n->first]; depth++; }
        x->depth = depth + 1;
    }
    return ISOCAST_OK;
}
