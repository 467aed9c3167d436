#include "cvtbench/core/grow.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

size_t cvt_grow_capacity(size_t alloc, size_t need, size_t size)
{
	if (!size)
		return 0;
	size_t most = SIZE_MAX / size;
	if (need > most)
		return 0;
	if (need <= alloc)
		return alloc;
	/* (alloc + 16) / 2 * 3, or the largest count where that would pass it */
	size_t cap = most;
	if (most > 16 && alloc < most - 16 && (alloc + 16) / 2 <= most / 3)
		cap = (alloc + 16) / 2 * 3;
	return cap < need ? need : cap;
}

static int resize(void *pp, size_t *alloc, size_t cap, size_t size)
{
	/* pp is the address of some T *: read and write it as bytes, as object
	 * pointers share void *'s representation on every POSIX system */
	void *p;
	memcpy(&p, pp, sizeof p);
	void *q = realloc(p, cap * size);
	if (!q)
		return ENOMEM;
	memcpy(pp, &q, sizeof q);
	*alloc = cap;
	return 0;
}

int cvt_grow(void *pp, size_t *alloc, size_t need, size_t size)
{
	if (need <= *alloc)
		return 0;
	if (!size)
		return EINVAL;
	size_t cap = cvt_grow_capacity(*alloc, need, size);
	return cap ? resize(pp, alloc, cap, size) : EOVERFLOW;
}

int cvt_grow_exact(void *pp, size_t *alloc, size_t need, size_t size)
{
	if (need <= *alloc)
		return 0;
	if (!size)
		return EINVAL;
	return need <= SIZE_MAX / size ? resize(pp, alloc, need, size) : EOVERFLOW;
}
