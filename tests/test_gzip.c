/*
 * test_gzip.c - the two inflaters of src/gzip.c on the same files: the
 * whole-buffer one (libdeflate) must give zlib's stream's bytes for
 * every good stream (gzip and zlib wrappers, levels, stored blocks, a
 * gzip header with a name, several members, a stream after a header in
 * the file, a byte skip), must decline every bad one and leave the file
 * where it was, and gzip_read_exact must then report what the stream
 * reports, status and message. Colin27, when installed, both ways.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "gzip.h"
#include "testutil.h"

#define COLIN "/usr/share/mricron/templates/ch2better.nii.gz"
/* Colin27's NIfTI header and its padding, inside the stream */
#define COLIN_SKIP 352u
#define COLIN_BYTES ((size_t)301 * 370 * 316)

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

/* A stream of data: wrapper 31 gzip, 15 zlib; level; with a gzip
   header's name when named. malloc'ed. */
static uint8_t *pack(const uint8_t *data, size_t len, int wbits, int level, int named,
                     size_t *out_len)
{
    z_stream zs;
    gz_header head;
    const size_t cap = len + len / 100 + 1024;
    uint8_t *out = malloc(cap);
    assert_non_null(out);
    memset(&zs, 0, sizeof(zs));
    assert_int_equal(deflateInit2(&zs, level, Z_DEFLATED, wbits, 8, Z_DEFAULT_STRATEGY), Z_OK);
    if (named) {
        memset(&head, 0, sizeof(head));
        head.name = (Bytef *)"volume.raw";
        head.comment = (Bytef *)"made by test_gzip";
        assert_int_equal(deflateSetHeader(&zs, &head), Z_OK);
    }
    zs.next_in = (Bytef *)(uintptr_t)data;
    zs.avail_in = (uInt)len;
    zs.next_out = out;
    zs.avail_out = (uInt)cap;
    assert_int_equal(deflate(&zs, Z_FINISH), Z_STREAM_END);
    *out_len = cap - zs.avail_out;
    deflateEnd(&zs);
    return out;
}

/* len bytes: runs and repeats (kind 0), or noise that deflate stores
   (kind 1). */
static uint8_t *make_data(size_t len, int kind)
{
    uint8_t *d = malloc(len ? len : 1);
    uint32_t s = 99991;
    size_t i;
    assert_non_null(d);
    for (i = 0; i < len; i++) {
        s = s * 1664525u + 1013904223u;
        d[i] = kind ? (uint8_t)(s >> 24) : (uint8_t)((i / 300) % 7 == 0 ? 0 : (i * 7) / 1000);
    }
    return d;
}

/* A file of a text head (the stream starts after it) and the stream. */
static FILE *open_file(const char *dir, const char *head, const uint8_t *z, size_t zlen)
{
    const char *path = tu_path(dir, "s.gz");
    const size_t n = strlen(head);
    uint8_t *buf = malloc(n + zlen + 1);
    FILE *f;
    assert_non_null(buf);
    memcpy(buf, head, n);
    memcpy(buf + n, z, zlen);
    assert_int_equal(tu_write_file(path, buf, n + zlen), 0);
    free(buf);
    f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(fseek(f, (long)n, SEEK_SET), 0);
    return f;
}

/* Both ways, and gzip_read_exact and gzip_read_samples, give want's
   bytes from skip on. */
static void check_good(const char *dir, const char *head, const uint8_t *z, size_t zlen,
                       const uint8_t *want, size_t skip, size_t bytes)
{
    sw_context *ctx;
    uint8_t *a = malloc(bytes), *b = malloc(bytes), *c = malloc(bytes);
    void *samples;
    int declined = -1;
    FILE *f;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_true(a != NULL && b != NULL && c != NULL);

    f = open_file(dir, head, z, zlen);
    assert_int_equal(gzip_read_exact_zlib(ctx, f, "s.gz", skip, a, bytes), SW_OK);
    fclose(f);
    assert_memory_equal(a, want + skip, bytes);

    memset(b, 0xee, bytes);
    f = open_file(dir, head, z, zlen);
    assert_int_equal(gzip_read_exact_whole(ctx, f, "s.gz", skip, b, bytes, &declined), SW_OK);
    fclose(f);
    assert_int_equal(declined, 0);
    assert_memory_equal(a, b, bytes);

    memset(c, 0xee, bytes);
    f = open_file(dir, head, z, zlen);
    assert_int_equal(gzip_read_exact(ctx, f, "s.gz", skip, c, bytes), SW_OK);
    fclose(f);
    assert_memory_equal(a, c, bytes);

    samples = ctx_alloc(ctx, bytes);
    assert_non_null(samples);
    f = open_file(dir, head, z, zlen);
    assert_int_equal(gzip_read_samples(ctx, f, "s.gz", skip, &samples, bytes), SW_OK);
    fclose(f);
    assert_memory_equal(a, samples, bytes);
    ctx_free(ctx, samples);

    free(a);
    free(b);
    free(c);
    sw_context_destroy(ctx);
}

static void test_good_streams(void **state)
{
    const char *dir = *state;
    static const size_t sizes[] = {1, 1000, 70000, 300000};
    static const int wbits[] = {31, 15};
    static const int levels[] = {0, 1, 6, 9};
    size_t s, w, l;
    int kind, named;
    for (s = 0; s < sizeof(sizes) / sizeof(sizes[0]); s++)
        for (kind = 0; kind < 2; kind++) {
            uint8_t *data = make_data(sizes[s], kind);
            for (w = 0; w < 2; w++)
                for (l = 0; l < sizeof(levels) / sizeof(levels[0]); l++)
                    for (named = 0; named < (wbits[w] == 31 ? 2 : 1); named++) {
                        size_t zlen, skip = sizes[s] > 400 ? 352 : 0;
                        uint8_t *z = pack(data, sizes[s], wbits[w], levels[l], named, &zlen);
                        check_good(dir, "", z, zlen, data, 0, sizes[s]);
                        check_good(dir, "NRRD0004\n\n", z, zlen, data, skip, sizes[s] - skip);
                        free(z);
                    }
            free(data);
        }
}

/* Three gzip members, one of them empty: gzip -d's concatenation. */
static void test_members(void **state)
{
    const char *dir = *state;
    const size_t len = 200000, cut = 77777;
    uint8_t *data = make_data(len, 0), *m1, *m2, *m3, *all;
    size_t l1, l2, l3;
    m1 = pack(data, cut, 31, 6, 0, &l1);
    m2 = pack(data + cut, 0, 31, 6, 1, &l2);
    m3 = pack(data + cut, len - cut, 31, 1, 0, &l3);
    all = malloc(l1 + l2 + l3);
    assert_non_null(all);
    memcpy(all, m1, l1);
    memcpy(all + l1, m2, l2);
    memcpy(all + l1 + l2, m3, l3);
    check_good(dir, "", all, l1 + l2 + l3, data, 0, len);
    check_good(dir, "", all, l1 + l2 + l3, data, 1000, len - 1000);
    free(m1);
    free(m2);
    free(m3);
    free(all);
    free(data);
}

/* A bad stream (or the wrong size asked): the whole-buffer inflater
   declines and leaves f where it was, and gzip_read_exact reports what
   the stream does. */
static void check_bad(const char *dir, const uint8_t *z, size_t zlen, size_t skip, size_t bytes)
{
    sw_context *ctx;
    uint8_t *dst = malloc(bytes ? bytes : 1);
    char want[SW_ERROR_DETAIL];
    sw_status want_st, st;
    int declined = -1;
    long at;
    FILE *f;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_non_null(dst);

    f = open_file(dir, "head\n", z, zlen);
    want_st = gzip_read_exact_zlib(ctx, f, "s.gz", skip, dst, bytes);
    fclose(f);
    assert_int_not_equal(want_st, SW_OK);
    snprintf(want, sizeof(want), "%s", sw_context_error(ctx));

    f = open_file(dir, "head\n", z, zlen);
    at = ftell(f);
    assert_int_equal(gzip_read_exact_whole(ctx, f, "s.gz", skip, dst, bytes, &declined), SW_OK);
    assert_int_equal(declined, 1);
    assert_int_equal(ftell(f), at);
    fclose(f);

    f = open_file(dir, "head\n", z, zlen);
    st = gzip_read_exact(ctx, f, "s.gz", skip, dst, bytes);
    fclose(f);
    assert_int_equal(st, want_st);
    assert_string_equal(sw_context_error(ctx), want);
    free(dst);
    sw_context_destroy(ctx);
}

static void test_bad_streams(void **state)
{
    const char *dir = *state;
    const size_t len = 100000;
    uint8_t *data = make_data(len, 0), *z, *bad;
    size_t zlen, w;
    for (w = 0; w < 2; w++) {
        z = pack(data, len, w ? 15 : 31, 6, 0, &zlen);
        bad = malloc(zlen + 16);
        assert_non_null(bad);
        /* cut short: in the trailer, in the data, right after the header */
        check_bad(dir, z, zlen - 1, 0, len);
        check_bad(dir, z, zlen - 4, 0, len);
        check_bad(dir, z, zlen / 2, 0, len);
        check_bad(dir, z, 12, 0, len);
        /* the wrong size asked: the stream runs long, or ends early */
        check_bad(dir, z, zlen, 0, len - 1);
        check_bad(dir, z, zlen, 0, len + 1);
        check_bad(dir, z, zlen, 10, len);
        /* bytes after the stream */
        memcpy(bad, z, zlen);
        bad[zlen] = 0;
        check_bad(dir, bad, zlen + 1, 0, len);
        /* more bytes after it than a whole read takes: the stream alone
           reads them, and reports them */
        {
            const size_t pad = ((size_t)1 << 20) + len / 8;
            uint8_t *big = calloc(zlen + pad, 1);
            assert_non_null(big);
            memcpy(big, z, zlen);
            check_bad(dir, big, zlen + pad, 0, len);
            free(big);
        }
        /* a corrupt byte, and a corrupt checksum */
        memcpy(bad, z, zlen);
        bad[zlen / 3] ^= 0x55;
        check_bad(dir, bad, zlen, 0, len);
        memcpy(bad, z, zlen);
        bad[zlen - (w ? 1 : 5)] ^= 0x01;
        check_bad(dir, bad, zlen, 0, len);
        free(bad);
        free(z);
    }
    free(data);
}

/* Without memory for the whole input (or its buffer of skip + bytes) the
   stream inflates instead, with the same bytes: the allocation failed
   one by one. */
static void test_no_memory_for_whole(void **state)
{
    const char *dir = *state;
    const size_t len = 300000, skip = 352;
    uint8_t *data = make_data(len, 0), *z;
    tu_counter counter;
    sw_allocator a = tu_counting_allocator(&counter);
    size_t zlen;
    long at;
    z = pack(data, len, 31, 6, 0, &zlen);
    for (at = 1; at <= 2; at++) {
        sw_context *ctx;
        void *samples;
        FILE *f;
        counter.fail_at = 0;
        assert_int_equal(sw_context_create(&a, &ctx), SW_OK);
        samples = ctx_alloc(ctx, len - skip);
        assert_non_null(samples);
        f = open_file(dir, "", z, zlen);
        counter.calls = 0;
        counter.fail_at = at;
        assert_int_equal(gzip_read_samples(ctx, f, "s.gz", skip, &samples, len - skip), SW_OK);
        counter.fail_at = 0;
        fclose(f);
        assert_memory_equal(samples, data + skip, len - skip);
        ctx_free(ctx, samples);
        sw_context_destroy(ctx);
        assert_int_equal(counter.allocs, counter.releases);
    }
    free(z);
    free(data);
}

/* The real file: both inflaters, the NIfTI header skipped. */
static void test_colin27(void **state)
{
    sw_context *ctx;
    uint8_t *a, *b;
    int declined = -1;
    FILE *f = fopen(COLIN, "rb");
    (void)state;
    if (f == NULL) {
        printf("    (skipped: %s not installed)\n", COLIN);
        return;
    }
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    a = malloc(COLIN_BYTES);
    b = malloc(COLIN_BYTES);
    assert_true(a != NULL && b != NULL);
    assert_int_equal(gzip_read_exact_zlib(ctx, f, COLIN, COLIN_SKIP, a, COLIN_BYTES), SW_OK);
    rewind(f);
    assert_int_equal(
        gzip_read_exact_whole(ctx, f, COLIN, COLIN_SKIP, b, COLIN_BYTES, &declined), SW_OK);
    assert_int_equal(declined, 0);
    assert_memory_equal(a, b, COLIN_BYTES);
    fclose(f);
    free(a);
    free(b);
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_streams), cmocka_unit_test(test_members),
        cmocka_unit_test(test_bad_streams),  cmocka_unit_test(test_no_memory_for_whole),
        cmocka_unit_test(test_colin27),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
