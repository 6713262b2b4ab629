/* SPDX-License-Identifier: MIT */
/* The block accumulators and their tree (accum.h). */
#include "accum.h"

#include <string.h>

static size_t welfords(const fd_accum_shape *s)
{
    return s->rows * s->quantities + s->quantities + s->barriers;
}

static size_t counts(const fd_accum_shape *s)
{
    return s->quantities * s->bins + s->quantities + s->barriers * s->rows;
}

size_t fd__accum_bytes(const fd_accum_shape *s)
{
    return welfords(s) * sizeof(fd_welford) + counts(s) * sizeof(uint64_t);
}

void fd__accum_attach(fd_accum *a, const fd_accum_shape *s, void *mem)
{
    fd_welford *w = mem;
    a->row = w;
    a->win = w + s->rows * s->quantities;
    a->dot = a->win + s->quantities;
    uint64_t *c = (uint64_t *)(a->dot + s->barriers);
    a->count = c;
    a->outside = c + s->quantities * s->bins;
    a->passage = a->outside + s->quantities;
    fd__accum_clear(a, s);
}

void fd__accum_clear(fd_accum *a, const fd_accum_shape *s)
{
    a->samples = 0.0;
    memset(a->row, 0, fd__accum_bytes(s)); /* the arrays are one block from row */
}

void fd__accum_merge(fd_accum *into, const fd_accum *part, const fd_accum_shape *s)
{
    into->samples += part->samples;
    const size_t W = welfords(s), C = counts(s);
    for (size_t k = 0; k < W; ++k)
        fd__welford_merge(&into->row[k], &part->row[k]);
    for (size_t k = 0; k < C; ++k)
        into->count[k] += part->count[k];
}

void fd__accum_copy(fd_accum *dst, const fd_accum *src, const fd_accum_shape *s)
{
    dst->samples = src->samples;
    memcpy(dst->row, src->row, fd__accum_bytes(s));
}

void fd__accum_tree_init(fd_accum_tree *t, const fd_accum_shape *s, const fd_alloc_fns *alloc)
{
    t->shape = *s;
    t->alloc = alloc;
    t->depth = 0;
}

void fd__accum_tree_free(fd_accum_tree *t)
{
    for (size_t k = 0; k < t->depth; ++k)
        fd__free(t->alloc, t->node[k].mem);
    t->depth = 0;
}

uint64_t fd__accum_tree_end(const fd_accum_tree *t)
{
    if (t->depth == 0)
        return 0;
    const fd_accum_node *top = &t->node[t->depth - 1];
    return (top->index + 1) << top->level;
}

fd_status fd__accum_tree_push(fd_accum_tree *t, unsigned level, uint64_t index,
                              const fd_accum *acc)
{
    if (level >= 64 || (t->depth > 0 && index << level != fd__accum_tree_end(t)) ||
        t->depth == FD_ACCUM_DEPTH)
        return FD_ESTATE;
    fd_accum_node *nd = &t->node[t->depth];
    nd->mem = fd__alloc_array(t->alloc, 1, fd__accum_bytes(&t->shape));
    if (!nd->mem)
        return FD_ENOMEM;
    nd->level = level;
    nd->index = index;
    fd__accum_attach(&nd->acc, &t->shape, nd->mem);
    fd__accum_copy(&nd->acc, acc, &t->shape);
    ++t->depth;
    /* Siblings (l, 2i) and (l, 2i + 1) make their parent (l + 1, i). */
    while (t->depth >= 2) {
        fd_accum_node *a = &t->node[t->depth - 2], *b = &t->node[t->depth - 1];
        if (a->level != b->level || a->index % 2 != 0 || b->index != a->index + 1)
            break;
        fd__accum_merge(&a->acc, &b->acc, &t->shape);
        ++a->level;
        a->index /= 2;
        fd__free(t->alloc, b->mem);
        --t->depth;
    }
    return FD_OK;
}

void fd__accum_tree_fold(fd_accum_tree *t, fd_accum *out)
{
    fd__accum_clear(out, &t->shape);
    if (t->depth == 0)
        return;
    /* node[k] <- node[k] (+) node[k + 1], from the right: each right
     * operand is the whole tree to its right (whose other nodes hold no
     * block); Chan's formula takes the left operand first. */
    for (size_t k = t->depth - 1; k-- > 0;)
        fd__accum_merge(&t->node[k].acc, &t->node[k + 1].acc, &t->shape);
    fd__accum_copy(out, &t->node[0].acc, &t->shape);
}
