/*
 * shearwarp_alloc.c - the program's allocator, given to the library
 * through its seam (sw_context_create) and used for the frames.
 */
#define _DEFAULT_SOURCE /* MADV_HUGEPAGE */
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>

#include "shearwarp_cli.h"

/*
 * The CLI's allocator, through the library's seam (sw_context_create):
 * the CLI makes one renderer and renders with it until it exits, so its
 * large buffers (the volume, the encodings, the frame) are written once,
 * soon after they are made, and not made again. With 4 KB pages the first
 * touch of each page is a fault, far dearer than in huge pages, so from
 * CLI_HUGE_AT_LEAST it asks for transparent huge pages, the size rounded
 * up to whole ones (less than 2 MB more a buffer, resident once touched).
 * The library's default allocator does so only from 2 MB and without
 * rounding: a program that makes renderers again and again has glibc keep
 * its freed smaller blocks for the next, where huge ones go back to the
 * kernel and come back zeroed, which makes each preparation dearer.
 */
#define CLI_HUGE_PAGE ((size_t)2 << 20)
#define CLI_HUGE_AT_LEAST ((size_t)512 << 10)

void *cli_alloc(void *user, size_t size)
{
    (void)user;
#ifdef MADV_HUGEPAGE
    if (size >= CLI_HUGE_AT_LEAST && size <= SIZE_MAX - CLI_HUGE_PAGE) {
        const size_t whole = (size + CLI_HUGE_PAGE - 1) & ~(CLI_HUGE_PAGE - 1);
        void *p = NULL;
        if (posix_memalign(&p, CLI_HUGE_PAGE, whole) != 0)
            return NULL;
        /* advice only: a kernel without it leaves 4 KB pages */
        (void)madvise(p, whole, MADV_HUGEPAGE);
        return p;
    }
#endif
    return malloc(size ? size : 1);
}

static void cli_release(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

const sw_allocator cli_allocator = {cli_alloc, cli_release, NULL};
