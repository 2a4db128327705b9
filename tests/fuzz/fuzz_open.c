/*
 * fuzz_open.c - whole-file opening: sw_volume_open and a series read
 * volume by volume (sw_series_open, sw_series_read) on files written
 * from the input into a scratch folder, so that format detection, the
 * .hdr/.img lookup, the data-file check, gzip and the loaders all run.
 *
 *   byte 0      the layout (modulo 9, below)
 *   bytes 1-2   for the layouts of two files: the first file's length
 *               (16-bit little endian); the second is the rest
 *   the rest    the file, or the two files
 *
 * Layouts: 0 f.nrrd; 1 f.nhdr + d.raw; 2 f.mha; 3 f.mhd + d.raw; 4 f.nii;
 * 5 f.nii.gz (the target gzips the bytes, so that NIfTI's parser sees
 * them); 6 f.hdr + f.img; 7 f.nrrd whose second part the target gzips
 * (an attached gzip NRRD); 8 a raw file named by the first part (its
 * Open SciVis name, such as v_2x2x2_uint8.raw). Every accepted volume is
 * checked against its description; what is read stays small.
 */
#include <stdio.h>
#include <unistd.h>
#include <zlib.h>

#include "fuzz.h"

#define MAX_VOXELS (1u << 18)
#define MAX_VOLUMES 8u

static char dir[] = "/tmp/fuzz_open.XXXXXX";

static void put(const char *name, const uint8_t *p, size_t n, int gzip)
{
    char path[128];
    snprintf(path, sizeof(path), "%s/%s", dir, name);
    if (gzip) {
        gzFile g = gzopen(path, "wb");
        if (g == NULL || (n > 0 && gzwrite(g, p, (unsigned)n) != (int)n) || gzclose(g) != Z_OK)
            abort();
    } else {
        FILE *f = fopen(path, "wb");
        if (f == NULL || fwrite(p, 1, n, f) != n || fclose(f) != 0)
            abort();
    }
}

/* Appended to f.nrrd: the header as given, then its data gzipped. */
static void put_gzip_nrrd(const uint8_t *head, size_t hn, const uint8_t *body, size_t bn)
{
    char path[128];
    FILE *f;
    gzFile g;
    snprintf(path, sizeof(path), "%s/f.nrrd", dir);
    f = fopen(path, "wb");
    if (f == NULL || fwrite(head, 1, hn, f) != hn || fclose(f) != 0)
        abort();
    g = gzopen(path, "ab");
    if (g == NULL || (bn > 0 && gzwrite(g, body, (unsigned)bn) != (int)bn) ||
        gzclose(g) != Z_OK)
        abort();
}

static void drop(const char *name)
{
    char path[128];
    snprintf(path, sizeof(path), "%s/%s", dir, name);
    unlink(path);
}

static void drop_dir(void)
{
    rmdir(dir);
}

static void check_volume(const sw_volume *vol, const sw_file_info *info)
{
    sw_volume_desc d;
    double lo, hi;
    int i;
    sw_volume_get_desc(vol, &d);
    for (i = 0; i < 3; i++) {
        FUZZ_ASSERT(d.dims[i] >= 1 && d.dims[i] <= SW_MAX_DIM);
        FUZZ_ASSERT(d.dims[i] == info->dims[i]);
        FUZZ_ASSERT(info->spacing[i] > 0 && info->spacing[i] - info->spacing[i] == 0);
    }
    FUZZ_ASSERT((uint64_t)d.dims[0] * d.dims[1] * d.dims[2] <= MAX_VOXELS);
    sw_volume_range(vol, &lo, &hi);
    FUZZ_ASSERT(lo <= hi && lo - lo == 0 && hi - hi == 0);
    /* the corners, which a wrong stride or offset reads past */
    lo = sw_volume_sample(vol, d.dims[0] - 1, d.dims[1] - 1, d.dims[2] - 1);
    FUZZ_ASSERT(lo - lo == 0);
    FUZZ_ASSERT(info->volumes >= 1);
    FUZZ_ASSERT(memchr(info->data_file, '\0', sizeof(info->data_file)) != NULL);
}

/* SW_FUZZ_VERBOSE=1: what each call said, for checking that the seeds
   reach past the header */
static void note(const char *what, const char *name, sw_status st)
{
    static int verbose = -1;
    if (verbose < 0)
        verbose = getenv("SW_FUZZ_VERBOSE") != NULL;
    if (verbose)
        fprintf(stderr, "%s %s: %s\n", what, name,
                st == SW_OK ? "ok" : sw_context_error(fuzz_context()));
}

static void open_all(const char *name)
{
    char path[128];
    sw_open_options o;
    sw_file_info info;
    sw_volume *vol;
    sw_series *s;
    sw_status st;
    sw_context *ctx = fuzz_context();

    snprintf(path, sizeof(path), "%s/%s", dir, name);
    sw_open_options_init(&o);
    o.max_voxels = MAX_VOXELS;
    o.max_memory = 64u << 20;
    st = sw_volume_open(ctx, path, &o, &vol, &info);
    note("open", name, st);
    if (st == SW_OK) {
        check_volume(vol, &info);
        sw_volume_destroy(vol);
    }
    st = sw_series_open(ctx, path, &o, &s, &info);
    note("series", name, st);
    if (st == SW_OK) {
        const uint32_t n = sw_series_count(s);
        uint32_t k;
        FUZZ_ASSERT(n == info.volumes && n >= 1);
        /* in order, then the first again (a gzipped stream starts over),
           then one past the last, which must be refused */
        for (k = 0; k <= (n < MAX_VOLUMES ? n : MAX_VOLUMES); k++) {
            const uint32_t which = k < MAX_VOLUMES && k < n ? k : 0;
            st = sw_series_read(s, which, &vol);
            note("read", name, st);
            if (st == SW_OK) {
                check_volume(vol, &info);
                sw_volume_destroy(vol);
            }
        }
        FUZZ_ASSERT(sw_series_read(s, n, &vol) != SW_OK);
        sw_series_destroy(s);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const names[9][2] = {
        {"f.nrrd", NULL},   {"f.nhdr", "d.raw"}, {"f.mha", NULL},
        {"f.mhd", "d.raw"}, {"f.nii", NULL},     {"f.nii.gz", NULL},
        {"f.hdr", "f.img"}, {"f.nrrd", NULL},    {NULL, NULL}};
    static int made;
    const uint8_t *p = data + 3, *q;
    size_t n, m, k;
    unsigned layout;
    char raw[64];

    if (!made) {
        if (mkdtemp(dir) == NULL)
            abort();
        atexit(drop_dir);
        made = 1;
    }
    if (size < 3)
        return 0;
    layout = data[0] % 9;
    n = (size_t)data[1] | (size_t)data[2] << 8;
    if (n > size - 3)
        n = size - 3;
    q = p + n;
    m = size - 3 - n;

    switch (layout) {
    case 1:
    case 3:
    case 6:
        put(names[layout][0], p, n, 0);
        put(names[layout][1], q, m, 0);
        break;
    case 5:
        put(names[layout][0], data + 1, size - 1, 1);
        break;
    case 7:
        put_gzip_nrrd(p, n, q, m);
        break;
    case 8:
        /* the name: the first part's letters that may be in a file name */
        for (k = 0; k < n && k < sizeof(raw) - 1; k++)
            raw[k] = p[k] == '/' || p[k] == '\0' ? '_' : (char)p[k];
        raw[k] = '\0';
        if (k == 0 || strcmp(raw, ".") == 0 || strcmp(raw, "..") == 0)
            return 0;
        put(raw, q, m, 0);
        open_all(raw);
        drop(raw);
        return 0;
    default:
        put(names[layout][0], data + 1, size - 1, 0);
        break;
    }
    open_all(names[layout][0]);
    for (k = 0; k < 2; k++)
        if (names[layout][k] != NULL)
            drop(names[layout][k]);
    return 0;
}
