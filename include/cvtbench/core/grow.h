/*
 * One way to grow an array (git's ALLOC_GROW): every layer may include
 * this, the core too, as it does no I/O. The capacity grows to
 * max(need, (alloc + 16) / 2 * 3), so n appends cost O(n) copies, and a
 * byte count that would overflow size_t is refused instead of wrapping
 * into a short block.
 *
 * Errors are values: nonzero means nothing changed (the block, its
 * contents and *alloc are as they were, so the caller still owns and
 * frees the old block), and the caller reports it as it reports an
 * allocation failure.
 */
#ifndef CVTBENCH_GROW_H
#define CVTBENCH_GROW_H

#include <stddef.h>

/* The capacity an array of alloc elements of size bytes grows to so that it
 * holds need; alloc when it already does; 0 when need * size overflows
 * size_t or size is 0. The result never exceeds SIZE_MAX / size. */
size_t cvt_grow_capacity(size_t alloc, size_t need, size_t size);

/* Makes the block at *pp (any object pointer's address; NULL: none yet) of
 * *alloc elements of size bytes hold at least need elements, keeping its
 * contents. 0 on success (need <= *alloc: nothing to do), ENOMEM when
 * realloc fails, EOVERFLOW when the byte count overflows size_t, EINVAL
 * for size 0. */
int cvt_grow(void *pp, size_t *alloc, size_t need, size_t size);

/* cvt_grow to exactly need elements (no headroom): for a block sized once
 * to a known count, or a capacity the caller bounds itself. */
int cvt_grow_exact(void *pp, size_t *alloc, size_t need, size_t size);

/* cvt_grow for an array p of pointer type: CVT_GROW(&s->v, &s->cap, s->n + 1)
 * (the element size is the pointed-to type's, so it cannot be mistyped). */
#define CVT_GROW(pp, alloc, need) cvt_grow((pp), (alloc), (need), sizeof **(pp))
#define CVT_GROW_EXACT(pp, alloc, need) cvt_grow_exact((pp), (alloc), (need), sizeof **(pp))

#endif
