/*
 * classify_arena.c - the streaming pass's arenas of records, a chunk list
 * per thread, and the gathering of the slices' records into the one
 * array, in memory order, that the z encoding takes over.
 */
#include "classify_arena.h"

#include <string.h>

#include "parallel.h"

size_t classify_arena_chunk_bytes(size_t slice_bytes, size_t volume_bytes)
{
    size_t chunk = volume_bytes < CLASSIFY_CHUNK ? volume_bytes : CLASSIFY_CHUNK;
    if (chunk < slice_bytes)
        chunk = slice_bytes;
    return (chunk + 15) & ~(size_t)15;
}

uint8_t *classify_arena_room(sw_context *ctx, classify_arena *a, size_t chunk_bytes,
                             size_t slice_bytes)
{
    if (a->chunk == NULL || a->capacity - a->used < slice_bytes) {
        uint8_t *chunk = ctx_alloc(ctx, SW_CACHE_LINE + chunk_bytes);
        if (chunk == NULL)
            return NULL;
        memcpy(chunk, &a->chunk, sizeof(a->chunk));
        a->chunk = chunk;
        a->used = 0;
        a->capacity = chunk_bytes;
    }
    return a->chunk + SW_CACHE_LINE + a->used;
}

void classify_arena_free(sw_context *ctx, classify_arena *a)
{
    while (a->chunk != NULL) {
        uint8_t *previous;
        memcpy(&previous, a->chunk, sizeof(previous));
        ctx_free(ctx, a->chunk);
        a->chunk = previous;
    }
}

/* The slices' records gathered into one array, slices shared out. */
typedef struct gather_job {
    const classify_slice_records *slices;
    const size_t *first; /* per slice: its first record's index     */
    void *records;
    size_t bytes; /* a record's                              */
    uint32_t nz;
    parallel_counter next;
} gather_job;

static void gather_worker(void *arg, unsigned thread)
{
    gather_job *g = arg;
    uint32_t z0, z;
    (void)thread;
    while ((z0 = parallel_next(&g->next, CLASSIFY_BLOCK)) < g->nz)
        for (z = z0; z < z0 + CLASSIFY_BLOCK && z < g->nz; z++)
            if (g->slices[z].count > 0)
                memcpy((uint8_t *)g->records + g->first[z] * g->bytes, g->slices[z].records,
                       g->slices[z].count * g->bytes);
}

void classify_arena_gather(parallel_pool *pool, const classify_slice_records *slices,
                           const size_t *first, uint32_t nz, size_t bytes, void *records)
{
    gather_job g;
    g.slices = slices;
    g.first = first;
    g.records = records;
    g.bytes = bytes;
    g.nz = nz;
    g.next.next = 0;
    if (pool != NULL)
        parallel_pool_run(pool, gather_worker, &g);
    else
        gather_worker(&g, 0);
}
