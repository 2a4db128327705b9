/*
 * fuzz_gzip.c - the gzip reader (gzip.c) on any stream, from a file in
 * memory. The first byte chooses the call (gzip_read_exact,
 * gzip_read_within, a series of gzip_stream_read, gzip_read_prefix) and
 * whether the rest is taken as compressed bytes as they are (corrupt
 * streams, truncation, junk) or as plain bytes the target compresses
 * first, so that the reads that succeed can be checked against them:
 *
 *   byte 0     bits 0-1 the call; bit 2 compress the payload; bit 3 a
 *              second gzip member; bit 4 a junk byte after the stream
 *   bytes 1-8  four 16-bit little-endian numbers: sizes and skips
 *   the rest   the payload
 */
#include <stdio.h>
#include <zlib.h>

#include "fuzz.h"
#include "gzip.h"

#define PLAIN_MAX 4096u

static unsigned u16(const uint8_t *p)
{
    return (unsigned)p[0] | (unsigned)p[1] << 8;
}

/* A gzip member of src appended to dst (room for len + 64 bytes each). */
static size_t deflate_member(const uint8_t *src, size_t len, uint8_t *dst, size_t room)
{
    z_stream zs;
    size_t made;
    memset(&zs, 0, sizeof(zs));
    /* 15 + 16: a gzip header and trailer, as .nii.gz and NRRD write */
    if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        abort();
    zs.next_in = (Bytef *)src;
    zs.avail_in = (uInt)len;
    zs.next_out = dst;
    zs.avail_out = (uInt)room;
    if (deflate(&zs, Z_FINISH) != Z_STREAM_END)
        abort();
    made = room - zs.avail_out;
    deflateEnd(&zs);
    return made;
}

/* The expected bytes of a read that succeeded: plain[skip .. skip + n). */
static void check_read(const uint8_t *plain, size_t plain_len, size_t skip, const uint8_t *got,
                       size_t n)
{
    if (plain == NULL)
        return;
    FUZZ_ASSERT(skip + n <= plain_len);
    FUZZ_ASSERT(n == 0 || memcmp(plain + skip, got, n) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t file[2 * (PLAIN_MAX + 64) + 1], dst[1u << 16];
    const uint8_t *plain = NULL, *payload = data + 9;
    size_t plain_len = 0, file_len, got;
    unsigned mode, a, b, c, d;
    sw_context *ctx = fuzz_context();
    sw_status st;
    FILE *f;

    if (size < 9)
        return 0;
    mode = data[0];
    a = u16(data + 1);
    b = u16(data + 3);
    c = u16(data + 5);
    d = u16(data + 7);
    if (mode & 4) {
        plain = payload;
        plain_len = size - 9 < PLAIN_MAX ? size - 9 : PLAIN_MAX;
        file_len = deflate_member(plain, plain_len, file, PLAIN_MAX + 64);
        if (mode & 8) {
            /* a member of nothing: the same bytes, a second stream */
            file_len += deflate_member(plain, 0, file + file_len, PLAIN_MAX + 64);
        }
        if (mode & 16)
            file[file_len++] = 0;
    } else {
        file_len = size - 9 < sizeof(file) ? size - 9 : sizeof(file);
        memcpy(file, payload, file_len);
    }
    if (file_len == 0)
        return 0; /* fmemopen takes no empty buffer */
    f = fmemopen(file, file_len, "rb");
    if (f == NULL)
        abort();

    switch (mode & 3) {
    case 0: /* exactly a bytes after skipping b */
        st = gzip_read_exact(ctx, f, "fuzz.gz", b, dst, a);
        if (st == SW_OK)
            check_read(plain, plain_len, b, dst, a);
        /* with no junk after it, a stream read whole must be accepted */
        if (plain != NULL && !(mode & 16) && (size_t)a + b == plain_len)
            FUZZ_ASSERT(st == SW_OK);
        fclose(f);
        break;
    case 1: /* one volume of a series: c more bytes after it */
        st = gzip_read_within(ctx, f, "fuzz.gz", b, dst, a, c);
        if (st == SW_OK)
            check_read(plain, plain_len, b, dst, a);
        if (plain != NULL && (size_t)a + b + c <= plain_len && c > 0)
            FUZZ_ASSERT(st == SW_OK);
        fclose(f);
        break;
    case 2: { /* the volumes of a series read in an order of the input's */
        gzip_stream *s;
        const unsigned skips[4] = {b, c, d, a};
        const unsigned n = a % 512 + 1;
        int k;
        if (gzip_stream_open(ctx, f, "fuzz.gz", 0, &s) != SW_OK)
            break; /* it closed f */
        for (k = 0; k < 4; k++) {
            /* after: the bytes the input says follow; with a plain
               payload, exactly those left, so that the last read is
               checked for the stream's end too */
            const uint64_t after = plain != NULL && skips[k] + n <= plain_len
                                       ? plain_len - skips[k] - n
                                       : (uint64_t)(d & 0xff);
            st = gzip_stream_read(s, skips[k], dst, n, after);
            if (st == SW_OK)
                check_read(plain, plain_len, skips[k], dst, n);
            else if (plain != NULL && !(mode & 16) && skips[k] + n <= plain_len)
                abort(); /* a read inside the plain bytes must succeed */
        }
        gzip_stream_close(s);
        break;
    }
    default: /* a header's first bytes */
        st = gzip_read_prefix(ctx, f, "fuzz.gz", dst, a, &got);
        if (st == SW_OK) {
            FUZZ_ASSERT(got <= a);
            check_read(plain, plain_len, 0, dst, got);
            if (plain != NULL)
                FUZZ_ASSERT(got == (a < plain_len ? a : plain_len));
        }
        fclose(f);
        break;
    }
    return 0;
}
