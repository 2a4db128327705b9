/*
 * test_cli.c - the shearwarp program, run as a user would: exit statuses,
 * messages, and that a failure leaves no output behind.
 * The binary is $SW_BUILD/shearwarp (SW_BUILD defaults to "build").
 */
#define _XOPEN_SOURCE 700 /* mknod, S_IFCHR: device nodes in the scratch folder */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"

typedef struct result {
    int status;
    char *out, *err;
} result;

/* Run shearwarp with up to 31 arguments, NULL-terminated. */
static result sw(const char *first, ...)
{
    char *argv[32];
    const char *a;
    result r;
    va_list ap;
    int n = 0;
    static char bin[4096];

    snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
    argv[n++] = bin;
    va_start(ap, first);
    for (a = first; a != NULL && n < 31; a = va_arg(ap, const char *))
        argv[n++] = (char *)a;
    va_end(ap);
    argv[n] = NULL;
    r.status = tu_run(argv, &r.out, &r.err);
    assert_non_null(r.out);
    assert_non_null(r.err);
    return r;
}

static void done(result *r)
{
    free(r->out);
    free(r->err);
}

/* An error is one line starting "shearwarp: " that contains want. */
static void assert_error(const result *r, int status, const char *want)
{
    if (r->status != status || strncmp(r->err, "shearwarp: ", 11) != 0 ||
        strstr(r->err, want) == NULL || strchr(r->err, '\n') != strrchr(r->err, '\n'))
        fail_msg("status %d (want %d), stderr \"%s\" (want \"%s\")", r->status, status, r->err,
                 want);
}

static int setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return 0;
}

static int teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

static void test_help_and_version(void **state)
{
    static const char *opts[] = {"--dims",
                                 "--type",
                                 "--endian",
                                 "--header-bytes",
                                 "--spacing",
                                 "--max-voxels",
                                 "--demo",
                                 "--tf",
                                 "--min-opacity",
                                 "--max-opacity",
                                 "--composite",
                                 "--azimuth",
                                 "--elevation",
                                 "--roll",
                                 "--zoom",
                                 "--size",
                                 "--shading",
                                 "--light",
                                 "--material",
                                 "--background",
                                 "--frames",
                                 "--step",
                                 "--threads",
                                 "-o",
                                 "--stats",
                                 "--help",
                                 "--version",
                                 "--turntable",
                                 "--axis",
                                 "--frame-range",
                                 "--quiet",
                                 "--bit-depth",
                                 "--depth",
                                 "--depth-threshold",
                                 "--stats-per-frame",
                                 "--window",
                                 "--level",
                                 "--allow-any-data-path",
                                 "--normals",
                                 "--axis-blend",
                                 "shearwarp info"};
    result r;
    size_t i;
    (void)state;

    r = sw("--help", NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "Usage: shearwarp"));
    for (i = 0; i < sizeof(opts) / sizeof(opts[0]); i++)
        if (strstr(r.out, opts[i]) == NULL)
            fail_msg("--help does not mention %s", opts[i]);
    assert_string_equal(r.err, "");
    done(&r);

    r = sw("--version", NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "shearwarp 0.1.0\n");
    done(&r);
}

/* The man page's OPTIONS and the README's usage block are what the option
   table makes of them (shearwarp_docs --check names what is stale and
   the command that remakes it). */
static void test_docs_match_the_options(void **state)
{
    const char *src = getenv("SW_SOURCE");
    char man[4096], readme[4096], bin[4096];
    char *argv[5], *out, *err;
    int status;
    (void)state;

    src = src && *src ? src : ".";
    snprintf(man, sizeof(man), "%s/man/shearwarp.1", src);
    snprintf(readme, sizeof(readme), "%s/README.md", src);
    snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp_docs"));
    argv[0] = bin;
    argv[1] = "--check";
    argv[2] = man;
    argv[3] = readme;
    argv[4] = NULL;
    status = tu_run(argv, &out, &err);
    if (status != 0)
        fail_msg("status %d: %s", status, err != NULL ? err : "");
    free(out);
    free(err);
}

static void test_usage_errors(void **state)
{
    const char *dir = *state;
    char raw[1024], out[1024];
    result r;

    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "v.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "out.png"));
    assert_int_equal(tu_write_file(raw, "12345678", 8), 0);

    r = sw(raw, "--dims", "128x128", "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw(raw, "--dims", "2x2x2x", "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw(raw, "--dims", "2x-2x2", "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--type", "uint12", "-o", out, NULL);
    assert_error(&r, 64, "--type 'uint12'");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--zoom", "0", "-o", out, NULL);
    assert_error(&r, 64, "--zoom");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--composite", "color-ruler", "--quality", "best", "-o", out,
           NULL);
    assert_error(&r, 64, "--composite color-ruler");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--zoom", "1.5x", "-o", out, NULL);
    assert_error(&r, 64, "--zoom");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--header-bytes", "-1", "-o", out, NULL);
    assert_error(&r, 64, "--header-bytes");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--size", "0x10", "-o", out, NULL);
    assert_error(&r, 64, "--size");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--quality", "finest", "-o", out, NULL);
    assert_error(&r, 64, "--quality 'finest'");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--supersample", "5", "-o", out, NULL);
    assert_error(&r, 64, "--supersample '5'");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--slice-samples", "1.5", "-o", out, NULL);
    assert_error(&r, 64, "--slice-samples '1.5'");
    assert_non_null(strstr(r.err, "or auto"));
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--background", "0,0,2", "-o", out, NULL);
    assert_error(&r, 64, "--background");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--light", "0,0,0", "-o", out, NULL);
    assert_error(&r, 64, "--light");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--bogus", "1", "-o", out, NULL);
    assert_error(&r, 64, "unknown option '--bogus'");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", NULL);
    assert_error(&r, 64, "-o");
    done(&r);
    /* no --dims and a name that gives none: the library says so */
    r = sw(raw, "-o", out, NULL);
    assert_error(&r, 65, "--dims");
    done(&r);
    r = sw("--demo", raw, "-o", out, NULL);
    assert_error(&r, 64, "not both");
    done(&r);
    r = sw("--demo", "--azimuth", "nan", "-o", out, NULL);
    assert_error(&r, 64, "--azimuth");
    done(&r);
    assert_false(tu_exists(out));
    assert_int_equal(tu_count_entries(dir), 1);
}

/* An unknown option names the nearest known one when it is close enough
   to be a typo of it, and none when it is not. */
static void test_unknown_option_suggestion(void **state)
{
    result r;
    (void)state;

    r = sw("--demo", "--azimth", "30", "-o", "x.png", NULL);
    assert_error(&r, 64, "unknown option '--azimth'; did you mean '--azimuth'?");
    done(&r);
    r = sw("--demo", "--stats-per-fame", "-o", "x.png", NULL);
    assert_error(&r, 64, "did you mean '--stats-per-frame'?");
    done(&r);
    r = sw("--demo", "-zoom", "2", "-o", "x.png", NULL);
    assert_error(&r, 64, "did you mean '--zoom'?");
    done(&r);
    r = sw("--demo", "--bogus", "-o", "x.png", NULL);
    assert_error(&r, 64, "unknown option '--bogus'");
    assert_null(strstr(r.err, "did you mean"));
    done(&r);
    /* a flag given a value is not a typo: no suggestion of itself */
    r = sw("--demo=1", "-o", "x.png", NULL);
    assert_error(&r, 64, "unknown option '--demo'");
    assert_null(strstr(r.err, "did you mean"));
    done(&r);
}

static void test_data_errors(void **state)
{
    const char *dir = *state;
    char raw[1024], out[1024], tf[1024];
    uint8_t vox[64];
    result r;
    int i;

    for (i = 0; i < 64; i++)
        vox[i] = (uint8_t)(i * 4);
    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "v.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "out.png"));
    snprintf(tf, sizeof(tf), "%s", tu_path(dir, "bad.tf"));
    assert_int_equal(tu_write_file(raw, vox, sizeof(vox)), 0);

    /* dims disagree with the file size */
    r = sw(raw, "--dims", "4x4x5", "-o", out, NULL);
    assert_error(&r, 65, raw);
    assert_non_null(strstr(r.err, "64"));
    assert_non_null(strstr(r.err, "80"));
    done(&r);
    /* too large */
    r = sw(raw, "--dims", "4x4x4", "--max-voxels", "63", "-o", out, NULL);
    assert_error(&r, 65, "limit");
    done(&r);
    /* a malformed transfer function */
    assert_int_equal(tu_write_file(tf, "opacity 0 0\n# fine\nopacity 10 7\n", 31), 0);
    r = sw(raw, "--dims", "4x4x4", "--tf", tf, "-o", out, NULL);
    assert_error(&r, 65, "bad.tf:3: ");
    done(&r);
    /* missing input, missing tf */
    r = sw(tu_path(dir, "none.raw"), "--dims", "4x4x4", "-o", out, NULL);
    assert_error(&r, 66, "none.raw");
    done(&r);
    r = sw(raw, "--dims", "4x4x4", "--tf", tu_path(dir, "none.tf"), "-o", out, NULL);
    assert_error(&r, 66, "none.tf");
    done(&r);
    /* an output that cannot be created */
    r = sw(raw, "--dims", "4x4x4", "-o", tu_path(dir, "no/dir/out.png"), NULL);
    assert_error(&r, 73, "no/dir/out.png");
    done(&r);
    /* a stats file that cannot be created stops before any image */
    r = sw(raw, "--dims", "4x4x4", "-o", out, "--stats", tu_path(dir, "no/dir/s.json"), NULL);
    assert_error(&r, 73, "s.json");
    done(&r);
    assert_false(tu_exists(out));
    assert_int_equal(tu_count_entries(dir), 2); /* v.raw and bad.tf */

    /* and the same volume renders with sane arguments */
    r = sw(raw, "--dims", "4x4x4", "--size", "32x16", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_true(tu_exists(out));
    done(&r);
}

/* The pixels of a PNG as 8-bit RGBA (malloc'ed), *n their bytes. */
static uint8_t *png_pixels(const char *path, size_t *n)
{
    png_image img;
    uint8_t *px;
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        fail_msg("%s: %s", path, img.message);
    img.format = PNG_FORMAT_RGBA;
    *n = PNG_IMAGE_SIZE(img);
    px = malloc(*n);
    assert_non_null(px);
    if (!png_image_finish_read(&img, NULL, px, 0, NULL))
        fail_msg("%s: %s", path, img.message);
    return px;
}

/* Whether two PNGs of one size hold the same pixels. */
static int same_pixels(const char *a, const char *b)
{
    size_t na, nb;
    uint8_t *pa = png_pixels(a, &na), *pb = png_pixels(b, &nb);
    int same;
    assert_int_equal(na, nb);
    same = memcmp(pa, pb, na) == 0;
    free(pa);
    free(pb);
    return same;
}

static void check_png_size(const char *path, uint32_t w, uint32_t h)
{
    png_image img;
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        fail_msg("%s is not a PNG: %s", path, img.message);
    assert_int_equal(img.width, w);
    assert_int_equal(img.height, h);
    png_image_free(&img);
}

static void test_demo_and_stats(void **state)
{
    static const char *keys[] = {
        "\"classify_ms\":",        "\"encode_ms\":", "\"render_ms\":[",
        "\"render_ms_median\":",   "\"voxels\":",    "\"nontransparent_voxels\":",
        "\"rle_bytes\":",          "\"threads\":",   "\"frames\":1,",
        "\"composite\":\"float\"", "\"width\":96,",  "\"height\":64,",
        "\"ruler_length\":",       "\"isa\":\""};
    const char *dir = *state;
    char out[1024], stats[1024];
    char *json;
    result r;
    size_t i;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "demo.png"));
    r = sw("--demo", "--size", "96x64", "--composite", "float", "-o", out, "--stats", "-",
           NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 96, 64);
    /* one JSON object, on one line */
    assert_true(r.out[0] == '{');
    assert_non_null(strstr(r.out, "}\n"));
    assert_true(strchr(r.out, '\n') == r.out + strlen(r.out) - 1);
    for (i = 0; i < sizeof(keys) / sizeof(keys[0]); i++)
        if (strstr(r.out, keys[i]) == NULL)
            fail_msg("stats lack %s: %s", keys[i], r.out);
    done(&r);

    /* the quality modes render too */
    r = sw("--demo", "--size", "48x40", "--quality", "high", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 48, 40);
    done(&r);
    r = sw("--demo", "--size", "48x40", "--slice-samples", "3", "--threads", "2", "-o", out,
           NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 48, 40);
    done(&r);
    r = sw("--demo", "--size", "48x40", "--quality", "best", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 48, 40);
    done(&r);
    r = sw("--demo", "--size", "48x40", "--supersample", "3", "--slice-samples", "2",
           "--threads", "2", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 48, 40);
    done(&r);

    /* the bilinear warp renders, and not the cubic default's picture */
    {
        char bilinear[1024];
        snprintf(bilinear, sizeof(bilinear), "%s", tu_path(dir, "bilinear.png"));
        r = sw("--demo", "--size", "48x40", "-o", out, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        r = sw("--demo", "--size", "48x40", "--warp-filter", "bilinear", "-o", bilinear, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        check_png_size(bilinear, 48, 40);
        assert_false(same_pixels(out, bilinear));
        /* so does Catmull-Rom, a picture of its own */
        {
            char sharp[1024];
            snprintf(sharp, sizeof(sharp), "%s", tu_path(dir, "catmull-rom.png"));
            r = sw("--demo", "--size", "48x40", "--warp-filter", "catmull-rom", "-o", sharp,
                   NULL);
            assert_int_equal(r.status, 0);
            done(&r);
            check_png_size(sharp, 48, 40);
            assert_false(same_pixels(out, sharp));
            assert_false(same_pixels(bilinear, sharp));
            assert_int_equal(remove(sharp), 0);
        }
        assert_int_equal(remove(bilinear), 0);
        r = sw("--demo", "--warp-filter", "lanczos", "-o", bilinear, NULL);
        assert_error(&r, 64, "--warp-filter 'lanczos'");
        done(&r);
        /* the baseline loops: the default's picture, to the byte */
        r = sw("--demo", "--size", "48x40", "--isa", "baseline", "-o", bilinear, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_true(same_pixels(out, bilinear));
        assert_int_equal(remove(bilinear), 0);
        r = sw("--demo", "--isa", "sse9", "-o", bilinear, NULL);
        assert_error(&r, 64, "--isa 'sse9'");
        done(&r);
        /* sharp normals shade otherwise; central ones are the default */
        r = sw("--demo", "--size", "48x40", "--normals", "sharp", "-o", bilinear, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_false(same_pixels(out, bilinear));
        r = sw("--demo", "--size", "48x40", "--normals", "central", "-o", bilinear, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_true(same_pixels(out, bilinear));
        r = sw("--demo", "--normals", "sobel", "-o", bilinear, NULL);
        assert_error(&r, 64, "--normals 'sobel'");
        done(&r);
        /* the blend across the axis switch: the default's picture away
           from it, another within DEG of it */
        r = sw("--demo", "--size", "48x40", "--axis-blend", "2", "-o", bilinear, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_true(same_pixels(out, bilinear));
        {
            char plain[1024];
            snprintf(plain, sizeof(plain), "%s", tu_path(dir, "plain44.png"));
            r = sw("--demo", "--size", "48x40", "--azimuth", "44", "-o", plain, NULL);
            assert_int_equal(r.status, 0);
            done(&r);
            r = sw("--demo", "--size", "48x40", "--azimuth", "44", "--axis-blend", "2", "-o",
                   bilinear, NULL);
            assert_int_equal(r.status, 0);
            done(&r);
            assert_false(same_pixels(plain, bilinear));
            assert_int_equal(remove(plain), 0);
        }
        r = sw("--demo", "--axis-blend", "12", "-o", bilinear, NULL);
        assert_error(&r, 64, "--axis-blend '12'");
        done(&r);
        r = sw("--demo", "--axis-blend", "-1", "-o", bilinear, NULL);
        assert_error(&r, 64, "--axis-blend '-1'");
        done(&r);
        assert_int_equal(remove(bilinear), 0);
    }

    /* near 45 degrees the default (--quality normal, --slice-samples auto)
       takes a sample between slices, and --quality fast does not */
    {
        char other[1024];
        snprintf(other, sizeof(other), "%s", tu_path(dir, "other.png"));
        r = sw("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0", "-o", out,
               NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        r = sw("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0", "--quality",
               "normal", "-o", other, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_true(same_pixels(out, other));
        r = sw("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0",
               "--slice-samples", "auto", "-o", other, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_true(same_pixels(out, other));
        r = sw("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0", "--quality",
               "fast", "-o", other, NULL);
        assert_int_equal(r.status, 0);
        done(&r);
        assert_false(same_pixels(out, other));
        assert_int_equal(remove(other), 0);
    }

    /* a turntable and a stats file */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "f_%03d.png"));
    snprintf(stats, sizeof(stats), "%s", tu_path(dir, "s.json"));
    r = sw("--demo", "--size", "40x30", "--frames", "3", "--step", "10", "-o", out, "--stats",
           stats, "--threads", "1", NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    check_png_size(tu_path(dir, "f_000.png"), 40, 30);
    check_png_size(tu_path(dir, "f_002.png"), 40, 30);
    assert_false(tu_exists(tu_path(dir, "f_003.png")));
    json = tu_read_file(stats, NULL);
    assert_non_null(json);
    assert_non_null(strstr(json, "\"frames\":3,"));
    assert_non_null(strstr(json, "\"composite\":\"ruler\""));
    /* three numbers in render_ms */
    {
        const char *a = strstr(json, "\"render_ms\":[");
        int commas = 0;
        assert_non_null(a);
        for (a += 13; *a && *a != ']'; a++)
            commas += *a == ',';
        assert_int_equal(commas, 2);
    }
    free(json);
    assert_int_equal(tu_count_entries(dir), 5); /* demo.png, 3 frames, s.json */
}

static void test_frame_patterns(void **state)
{
    static const char *bad[] = {"f_%s.png",  "f_%d_%d.png", "f.png",
                                "f_%ld.png", "f_%.3d.png",  "f_%n.png",
                                "f_%%.png",  "f_%x.png",    "f_%"};
    const char *dir = *state;
    char out[1024];
    result r;
    size_t i;

    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        snprintf(out, sizeof(out), "%s", tu_path(dir, bad[i]));
        r = sw("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
        if (r.status != 64 || strstr(r.err, "pattern") == NULL)
            fail_msg("pattern %s: status %d, stderr %s", bad[i], r.status, r.err);
        done(&r);
    }
    assert_int_equal(tu_count_entries(dir), 0);

    /* flags, width and %% are fine */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "100%%_%-3i.png"));
    r = sw("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    assert_true(tu_exists(tu_path(dir, "100%_0  .png")));
    assert_true(tu_exists(tu_path(dir, "100%_1  .png")));
}

/* ---- outputs and animations (issue 5) --------------------------------- */

static char *read_bytes(const char *path, size_t *len)
{
    char *b = tu_read_file(path, len);
    if (b == NULL)
        fail_msg("cannot read %s", path);
    return b;
}

static int contains(const char *data, size_t len, const char *want)
{
    size_t n = strlen(want), i;
    for (i = 0; i + n <= len; i++)
        if (memcmp(data + i, want, n) == 0)
            return 1;
    return 0;
}

static void test_outputs(void **state)
{
    const char *dir = *state;
    char exr[1024], png[1024];
    char *b;
    size_t len;
    result r;

    /* EXR by the extension, with depth and the metadata in its header */
    snprintf(exr, sizeof(exr), "%s", tu_path(dir, "d.EXR"));
    r = sw("--demo", "--size", "32x24", "--depth", "--depth-threshold", "0.3", "-o", exr, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    done(&r);
    b = read_bytes(exr, &len);
    assert_true(len > 4 && memcmp(b, "\x76\x2f\x31\x01", 4) == 0);
    assert_true(contains(b, len, "software"));
    assert_true(contains(b, len, "shearwarp 0.1.0"));
    assert_true(contains(b, len, "commandLine"));
    assert_true(contains(b, len, "--depth-threshold 0.3"));
    free(b);

    /* PNG: 8-bit RGB by default, 16-bit, straight alpha (IHDR bytes 24, 25) */
    snprintf(png, sizeof(png), "%s", tu_path(dir, "p.png"));
    r = sw("--demo", "--size", "32x24", "-o", png, NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    b = read_bytes(png, &len);
    assert_true(len > 26 && b[24] == 8 && b[25] == 2);
    assert_true(contains(b, len, "sRGB"));
    assert_true(contains(b, len, "Command line"));
    free(b);
    r = sw("--demo", "--size", "32x24", "--bit-depth", "16", "--background", "transparent",
           "-o", png, NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    b = read_bytes(png, &len);
    assert_true(len > 26 && b[24] == 16 && b[25] == 6);
    assert_false(contains(b, len, "sRGB"));
    free(b);
    check_png_size(png, 32, 24);

    /* -o - writes the PNG to standard output and nothing else */
    r = sw("--demo", "--size", "32x24", "-o", "-", NULL);
    assert_int_equal(r.status, 0);
    assert_memory_equal(r.out, "\x89PNG\r\n\x1a\n", 8);
    assert_string_equal(r.err, "");
    done(&r);
    assert_int_equal(tu_count_entries(dir), 2);
}

static void test_output_errors(void **state)
{
    const char *dir = *state;
    char png[1024], exr[1024], plain[1024], under[2048], pat[2048];
    result r;

    snprintf(png, sizeof(png), "%s", tu_path(dir, "o.png"));
    snprintf(exr, sizeof(exr), "%s", tu_path(dir, "o.exr"));
    r = sw("--demo", "-o", tu_path(dir, "o.tif"), NULL);
    assert_error(&r, 64, ".png or .exr");
    done(&r);
    r = sw("--demo", "--depth", "-o", png, NULL);
    assert_error(&r, 64, "--depth");
    done(&r);
    r = sw("--demo", "--bit-depth", "16", "-o", exr, NULL);
    assert_error(&r, 64, "--bit-depth");
    done(&r);
    r = sw("--demo", "--bit-depth", "12", "-o", png, NULL);
    assert_error(&r, 64, "--bit-depth");
    done(&r);
    r = sw("--demo", "--depth-threshold", "0.5", "-o", exr, NULL);
    assert_error(&r, 64, "--depth-threshold");
    done(&r);
    r = sw("--demo", "--depth", "--depth-threshold", "1", "-o", exr, NULL);
    assert_error(&r, 64, "--depth-threshold");
    done(&r);
    r = sw("--demo", "--axis", "w", "-o", png, NULL);
    assert_error(&r, 64, "--axis");
    done(&r);
    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "f_%d.png"));
    r = sw("--demo", "--turntable", "4", "--frames", "4", "-o", pat, NULL);
    assert_error(&r, 64, "--turntable");
    done(&r);
    r = sw("--demo", "--turntable", "4", "--frame-range", "2:4", "-o", pat, NULL);
    assert_error(&r, 64, "0..3");
    done(&r);
    r = sw("--demo", "--turntable", "4", "--frame-range", "3:2", "-o", pat, NULL);
    assert_error(&r, 64, "--frame-range");
    done(&r);
    r = sw("--demo", "--turntable", "4", "--frame-range", ":", "-o", pat, NULL);
    assert_error(&r, 64, "--frame-range");
    done(&r);
    r = sw("--demo", "-o", "-", "--stats", "-", NULL);
    assert_error(&r, 64, "standard output");
    done(&r);
    assert_int_equal(tu_count_entries(dir), 0);

    /* outputs that cannot be created: 73, and nothing left anywhere
       (as root chmod would not stop the write: a missing folder, and a
       path under a regular file) */
    snprintf(plain, sizeof(plain), "%s", tu_path(dir, "plain"));
    assert_int_equal(tu_write_file(plain, "x", 1), 0);
    snprintf(under, sizeof(under), "%s/o.exr", plain);
    r = sw("--demo", "--size", "16x16", "--depth", "-o", under, NULL);
    assert_error(&r, 73, "o.exr");
    done(&r);
    snprintf(under, sizeof(under), "%s/f_%%d.png", plain);
    r = sw("--demo", "--size", "16x16", "--turntable", "3", "-o", under, NULL);
    assert_error(&r, 73, "f_0.png");
    done(&r);
    r = sw("--demo", "--size", "16x16", "-o", tu_path(dir, "none/o.png"), NULL);
    assert_error(&r, 73, "none/o.png");
    done(&r);
    assert_int_equal(tu_count_entries(dir), 1); /* plain */

    /* a turntable whose third frame cannot be made, while the fourth is
       rendering as the third is written: 73 naming it, the frames before
       it whole, none after, no temporary and no statistics left */
    {
        char sub[1024], stats[1024], blocked[1100];
        snprintf(sub, sizeof(sub), "%s", tu_path(dir, "turn"));
        assert_int_equal(mkdir(sub, 0755), 0);
        snprintf(blocked, sizeof(blocked), "%s/t_2.png", sub);
        assert_int_equal(mkdir(blocked, 0755), 0); /* a folder where it goes */
        snprintf(pat, sizeof(pat), "%s/t_%%d.png", sub);
        snprintf(stats, sizeof(stats), "%s", tu_path(dir, "turn.json"));
        r = sw("--demo", "--size", "24x16", "--turntable", "5", "-o", pat, "--stats", stats,
               "--stats-per-frame", "--quiet", NULL);
        assert_error(&r, 73, "t_2.png");
        done(&r);
        snprintf(blocked, sizeof(blocked), "%s/t_0.png", sub);
        check_png_size(blocked, 24, 16);
        snprintf(blocked, sizeof(blocked), "%s/t_1.png", sub);
        check_png_size(blocked, 24, 16);
        assert_int_equal(tu_count_entries(sub), 3); /* t_0, t_1, the folder t_2 */
        assert_false(tu_exists(stats));
    }
}

/* Outputs named by a device node or a FIFO are written as they are,
   never replaced by a file: renamed over, a /dev/null would become a
   plain file and break every program that writes there. The nodes are
   made in the scratch folder (a character device with /dev/null's
   numbers), never the real one. */
static int is_char_device(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISCHR(sb.st_mode);
}

static void test_device_and_fifo_outputs(void **state)
{
    const char *dir = *state;
    char null_png[1024], null_json[1024], fifo[1024], png[1024];
    result r;
    pid_t reader;
    int status;

    snprintf(null_png, sizeof(null_png), "%s", tu_path(dir, "null.png"));
    snprintf(null_json, sizeof(null_json), "%s", tu_path(dir, "null.json"));
    if (mknod(null_png, S_IFCHR | 0666, makedev(1, 3)) != 0 ||
        mknod(null_json, S_IFCHR | 0666, makedev(1, 3)) != 0)
        skip(); /* not root: no device nodes, and no harm possible either */

    r = sw("--demo", "--size", "24x16", "-o", null_png, "--stats", null_json, NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    r = sw("--demo", "--size", "24x16", "--depth", "-o", tu_path(dir, "d.exr"), "--stats",
           null_json, "--stats-per-frame", NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    assert_true(is_char_device(null_png));
    assert_true(is_char_device(null_json));
    assert_int_equal(tu_count_entries(dir), 3); /* the two nodes and d.exr */

    /* a FIFO gets the statistics through it, whole */
    snprintf(fifo, sizeof(fifo), "%s", tu_path(dir, "stats.fifo"));
    snprintf(png, sizeof(png), "%s", tu_path(dir, "o.png"));
    assert_int_equal(mkfifo(fifo, 0600), 0);
    reader = fork();
    assert_true(reader >= 0);
    if (reader == 0) {
        char buf[8192];
        size_t n = 0;
        ssize_t got;
        FILE *f = fopen(fifo, "r");
        if (f == NULL)
            _exit(2);
        while ((got = (ssize_t)fread(buf + n, 1, sizeof(buf) - 1 - n, f)) > 0)
            n += (size_t)got;
        buf[n] = '\0';
        _exit(n > 0 && buf[0] == '{' && strstr(buf, "\"render_ms\"") != NULL ? 0 : 3);
    }
    r = sw("--demo", "--size", "24x16", "-o", png, "--stats", fifo, NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    assert_int_equal(waitpid(reader, &status, 0), reader);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    {
        struct stat sb;
        assert_int_equal(stat(fifo, &sb), 0);
        assert_true(S_ISFIFO(sb.st_mode));
    }
    check_png_size(png, 24, 16);
    assert_int_equal(tu_count_entries(dir), 5);

    /* a folder is refused by name, before anything is rendered */
    r = sw("--demo", "--size", "24x16", "-o", png, "--stats", dir, NULL);
    assert_error(&r, 73, "Is a directory");
    done(&r);
}

/* SIGTERM at moments spread over a turntable: the process ends by it (or
   has finished), and leaves only whole frames, never a temporary: the
   CLI holds the signal off while a file is written, and the library's
   threads never take it. */
static void test_terminated_leaves_no_temporary(void **state)
{
    const char *dir = *state;
    int run;
    for (run = 0; run < 6; run++) {
        char sub[1024], pat[1100], name[1200];
        struct timespec delay = {0, 30000000L + 40000000L * run}; /* 30..230 ms */
        DIR *d;
        struct dirent *e;
        int status;
        pid_t pid;
        snprintf(sub, sizeof(sub), "%s/run%d", dir, run);
        assert_int_equal(mkdir(sub, 0755), 0);
        snprintf(pat, sizeof(pat), "%s/f_%%02d.png", sub);
        pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            static char bin[4096];
            char *argv[] = {bin,  "--demo",  "--size", "256x256", "--turntable",
                            "40", "--quiet", "-o",     pat,       NULL};
            snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
            execv(bin, argv);
            _exit(127);
        }
        nanosleep(&delay, NULL);
        kill(pid, SIGTERM);
        assert_int_equal(waitpid(pid, &status, 0), pid);
        assert_true((WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) ||
                    (WIFEXITED(status) && WEXITSTATUS(status) == 0));
        d = opendir(sub);
        assert_non_null(d);
        while ((e = readdir(d)) != NULL) {
            unsigned k;
            char tail;
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            if (sscanf(e->d_name, "f_%2u.pn%c", &k, &tail) != 2 || tail != 'g' ||
                strlen(e->d_name) != 8)
                fail_msg("run %d left %s", run, e->d_name);
            snprintf(name, sizeof(name), "%s/%s", sub, e->d_name);
            check_png_size(name, 256, 256);
        }
        closedir(d);
    }
}

/* Frames split into ranges are the same files, byte for byte, as the whole
   sequence: each frame's view depends on its number alone, and the
   metadata leaves --frame-range out. */
static void test_frame_range(void **state)
{
    static const char *pieces[] = {"0:1", "2:2", "3:"};
    const char *dir = *state;
    char pat[1024], whole[6][1024], name[1024];
    size_t i;
    result r;

    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "t_%02d.png"));
    r = sw("--demo", "--size", "24x20", "--turntable", "6", "--axis", "x", "-o", pat, "--quiet",
           NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    for (i = 0; i < 6; i++) {
        char from[1024];
        snprintf(from, sizeof(from), "%s/t_%02u.png", dir, (unsigned)i);
        snprintf(whole[i], sizeof(whole[i]), "%s/whole_%u", dir, (unsigned)i);
        assert_int_equal(rename(from, whole[i]), 0);
    }
    for (i = 0; i < sizeof(pieces) / sizeof(pieces[0]); i++) {
        r = sw("--demo", "--size", "24x20", "--turntable", "6", "--axis", "x", "-o", pat,
               "--frame-range", pieces[i], "--threads", i == 1 ? "1" : "3", NULL);
        assert_int_equal(r.status, 0);
        done(&r);
    }
    assert_int_equal(tu_count_entries(dir), 12);
    for (i = 0; i < 6; i++) {
        size_t la, lb;
        char *a, *b;
        snprintf(name, sizeof(name), "%s/t_%02u.png", dir, (unsigned)i);
        a = read_bytes(whole[i], &la);
        b = read_bytes(name, &lb);
        if (la != lb || memcmp(a, b, la) != 0)
            fail_msg("frame %u differs between the whole and the pieces", (unsigned)i);
        free(a);
        free(b);
    }
    /* and the axis matters: frame 1 about y is another picture */
    r = sw("--demo", "--size", "24x20", "--turntable", "6", "-o", pat, "--frame-range", "1:1",
           NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    {
        size_t la, lb;
        char *a = read_bytes(whole[1], &la), *b;
        snprintf(name, sizeof(name), "%s/t_01.png", dir);
        b = read_bytes(name, &lb);
        assert_true(la != lb || memcmp(a, b, la) != 0);
        free(a);
        free(b);
    }
}

static void test_animation_messages(void **state)
{
    const char *dir = *state;
    char pat[1024];
    const char *line;
    int lines = 0;
    result r;

    /* not a terminal: no progress line, but the ffmpeg command, and a
       warning for the odd width */
    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "v_%03d.png"));
    r = sw("--demo", "--size", "25x20", "--turntable", "3", "-o", pat, NULL);
    assert_int_equal(r.status, 0);
    assert_null(strchr(r.err, '\r'));
    assert_non_null(strstr(r.err, "ffmpeg -framerate 24 -start_number 0 -i "));
    assert_non_null(strstr(r.err, "v_%03d.png -frames:v 3 "));
    assert_non_null(strstr(r.err, "pad=ceil(iw/2)*2:ceil(ih/2)*2"));
    assert_non_null(strstr(r.err, "/v.mp4\n"));
    assert_non_null(strstr(r.err, "warning: the size 25x20 is odd"));
    done(&r);

    /* --quiet: nothing at all; per-frame stats as JSON lines */
    r = sw("--demo", "--size", "26x20", "--turntable", "3", "--frame-range", "1:", "-o", pat,
           "--quiet", "--stats", "-", "--stats-per-frame", NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    for (line = r.out; *line; line = strchr(line, '\n') + 1) {
        char want[32];
        snprintf(want, sizeof(want), "{\"frame\":%d,\"file\":", lines + 1);
        if (strncmp(line, want, strlen(want)) != 0 || strchr(line, '\n') == NULL)
            fail_msg("stats line %d: %s", lines, line);
        assert_non_null(strstr(line, "\"render_ms\":"));
        lines++;
    }
    assert_int_equal(lines, 2);
    done(&r);
}

/* Header formats as INPUT, "info", --window/--level. */
static void test_input_formats(void **state)
{
    static const char hdr[] = "NRRD0004\ntype: short\ndimension: 3\n"
                              "sizes: 8 8 8\nspacings: 1 1 2\nencoding: raw\n"
                              "endian: big\n\n";
    const char *dir = *state;
    char nrrd[1024], out[1024], named[1024];
    uint8_t file[sizeof(hdr) - 1 + 8 * 8 * 8 * 2];
    size_t i, h = sizeof(hdr) - 1;
    result r;

    memcpy(file, hdr, h);
    for (i = 0; i < 512; i++) { /* -1000 .. 1555, big endian */
        int v = (int)(i * 5) - 1000;
        file[h + 2 * i] = (uint8_t)((unsigned)v >> 8);
        file[h + 2 * i + 1] = (uint8_t)v;
    }
    snprintf(nrrd, sizeof(nrrd), "%s", tu_path(dir, "ct.nrrd"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "ct.png"));
    assert_int_equal(tu_write_file(nrrd, file, sizeof(file)), 0);

    r = sw("info", nrrd, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    assert_non_null(strstr(r.out, "format:    NRRD\n"));
    assert_non_null(strstr(r.out, "dims:      8 x 8 x 8 (512 voxels)"));
    assert_non_null(strstr(r.out, "type:      int16, big endian"));
    assert_non_null(strstr(r.out, "spacing:   1 x 1 x 2"));
    assert_non_null(strstr(r.out, "range:     -1000 .. 1555"));
    assert_non_null(strstr(r.out, "histogram: 32 bins"));
    assert_non_null(strstr(r.out, "#"));
    done(&r);

    r = sw(nrrd, "--window", "400", "--level", "40", "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 32, 32);
    done(&r);
    /* the header gives the dims: --dims is a mistake */
    r = sw(nrrd, "--dims", "8x8x8", "-o", out, NULL);
    assert_error(&r, 65, "NRRD");
    done(&r);
    r = sw(nrrd, "--window", "400", "-o", out, NULL);
    assert_error(&r, 64, "--level");
    done(&r);
    r = sw(nrrd, "--window", "-4", "--level", "0", "-o", out, NULL);
    assert_error(&r, 64, "--window");
    done(&r);
    r = sw(nrrd, "--window", "4", "--level", "0", "--tf", "x.tf", "-o", out, NULL);
    assert_error(&r, 64, "not both");
    done(&r);
    r = sw("info", tu_path(dir, "none.nrrd"), NULL);
    assert_error(&r, 66, "none.nrrd");
    done(&r);
    r = sw("info", "--demo", NULL);
    assert_error(&r, 64, "info");
    done(&r);

    /* the raw naming convention, without --dims */
    snprintf(named, sizeof(named), "%s", tu_path(dir, "ct_8x8x8_int16.raw"));
    assert_int_equal(tu_write_file(named, file + h, 1024), 0);
    r = sw("info", "--endian", "big", named, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "range:     -1000 .. 1555"));
    done(&r);
}

/* A real MRI (Colin27, Debian's mricron-data), if it is installed. */
static void test_real_mri(void **state)
{
    static const char colin[] = "/usr/share/mricron/templates/ch2better.nii.gz";
    const char *dir = *state;
    char out[1024];
    const char *san = getenv("SW_SANITIZE");
    result r;

    if (!tu_exists(colin) || (san != NULL && *san != '\0'))
        skip(); /* slow under sanitizers: 35 million voxels */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "colin.png"));
    r = sw("info", colin, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "dims:      301 x 370 x 316"));
    assert_non_null(strstr(r.out, "NIfTI-1, gzip"));
    done(&r);
    r = sw(colin, "--window", "60", "--level", "70", "--elevation", "90", "--size", "64x64",
           "-o", out, NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 64, 64);
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_input_formats, setup, teardown),
        cmocka_unit_test_setup_teardown(test_real_mri, setup, teardown),
        cmocka_unit_test(test_help_and_version),
        cmocka_unit_test(test_docs_match_the_options),
        cmocka_unit_test_setup_teardown(test_usage_errors, setup, teardown),
        cmocka_unit_test(test_unknown_option_suggestion),
        cmocka_unit_test_setup_teardown(test_data_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_demo_and_stats, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_patterns, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outputs, setup, teardown),
        cmocka_unit_test_setup_teardown(test_output_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_device_and_fifo_outputs, setup, teardown),
        cmocka_unit_test_setup_teardown(test_terminated_leaves_no_temporary, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_range, setup, teardown),
        cmocka_unit_test_setup_teardown(test_animation_messages, setup, teardown),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
