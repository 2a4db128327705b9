/*
 * fuzz_args.c - the shearwarp program's command line (parse_args and
 * every setter of the option table, tools/shearwarp_args.c and
 * shearwarp_options.c) on any words, without rendering: the input split
 * at NUL and newline bytes into at most MAX_WORDS words after argv[0];
 * a first word "info" parses as "shearwarp info" does. A command line
 * accepted must leave options a render can start from.
 */
#include "fuzz.h"
#include "shearwarp_cli.h"

#define MAX_WORDS 64
#define MAX_TEXT 4096

static void check_options(const options *o, int info)
{
    FUZZ_ASSERT(o->demo || o->input != NULL);
    FUZZ_ASSERT(!(o->demo && o->input != NULL));
    if (info)
        return;
    FUZZ_ASSERT(o->output != NULL);
    FUZZ_ASSERT(o->width >= 1 && o->width <= SW_MAX_IMAGE);
    FUZZ_ASSERT(o->height >= 1 && o->height <= SW_MAX_IMAGE);
    FUZZ_ASSERT(o->frames >= 1 && o->frames <= MAX_FRAMES);
    FUZZ_ASSERT(o->view.zoom > 0 && o->view.zoom - o->view.zoom == 0);
    FUZZ_ASSERT(o->render.supersample >= 1 && o->render.supersample <= SW_MAX_SUPERSAMPLE);
    FUZZ_ASSERT(o->render.slice_samples <= SW_MAX_SLICE_SAMPLES);
    FUZZ_ASSERT(o->render.nclips <= SW_MAX_CLIPS);
    FUZZ_ASSERT(o->render.axis_blend >= 0 && o->render.axis_blend <= SW_MAX_AXIS_BLEND);
    if (!o->time_series)
        FUZZ_ASSERT(o->first <= o->last && o->last < o->frames);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char text[MAX_TEXT + 1];
    char *argv[MAX_WORDS + 2];
    int argc = 1, info = 0, rc;
    size_t n = size < MAX_TEXT ? size : MAX_TEXT, i;
    options o;

    memcpy(text, data, n);
    text[n] = '\0';
    argv[0] = "shearwarp";
    /* words start after each separator; an empty word is a word too */
    argv[argc++] = text;
    for (i = 0; i < n && argc <= MAX_WORDS; i++) {
        if (text[i] == '\n' || text[i] == '\0') {
            text[i] = '\0';
            argv[argc++] = text + i + 1;
        }
    }
    argv[argc] = NULL;
    if (argc > 1 && strcmp(argv[1], "info") == 0) {
        info = 1;
        rc = parse_args(argc - 1, argv + 1, &o, 1);
    } else {
        rc = parse_args(argc, argv, &o, 0);
    }
    if (rc < 0)
        check_options(&o, info);
    else
        FUZZ_ASSERT(rc == 0 || rc == EXIT_USAGE);
    free(o.omit);
    return 0;
}
