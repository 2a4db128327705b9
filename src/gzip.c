/*
 * gzip.c - see gzip.h. Two inflaters:
 *
 *   whole buffer (libdeflate): the rest of the file read at once and
 *   inflated into the samples, member by member. The header
 *   gives the exact size, which is all libdeflate needs, and it inflates
 *   two to three times as fast as zlib. It only ever accepts a stream
 *   that is exactly right; anything else (and a file too large to read
 *   at once for what it should hold) is declined, and
 *
 *   the stream (zlib) inflates from the start again. It reads the file
 *   in chunks and says exactly what is wrong: a stream that ends early,
 *   runs long, is corrupt or has bytes after it. zlib counts in 32-bit
 *   unsigned ints, so input is handed to it GZIP_IN bytes at a time and
 *   output at most GZIP_OUT_MAX bytes a call, however large the volume.
 *
 * So the messages of a bad file are zlib's path's, whatever the inflater.
 */
#include "gzip.h"

#include <errno.h>
#include <libdeflate.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <zlib.h>

#define GZIP_IN ((size_t)1 << 16)
#define GZIP_SCRATCH ((size_t)1 << 16)
#define GZIP_OUT_MAX ((size_t)1 << 30)

typedef struct gz_job {
    sw_context *ctx;
    FILE *f;
    const char *path;
    z_stream zs;
    uint8_t *in, *scratch;
    int eof;
} gz_job;

static voidpf gz_alloc(voidpf opaque, uInt items, uInt size)
{
    return ctx_alloc_array(opaque, items, size);
}

static void gz_free(voidpf opaque, voidpf ptr)
{
    ctx_free(opaque, ptr);
}

static sw_status gz_begin(gz_job *j, sw_context *ctx, FILE *f, const char *path)
{
    int ret;
    memset(j, 0, sizeof(*j));
    j->ctx = ctx;
    j->f = f;
    j->path = path;
    j->in = ctx_alloc(ctx, GZIP_IN);
    j->scratch = ctx_alloc(ctx, GZIP_SCRATCH);
    if (j->in == NULL || j->scratch == NULL) {
        ctx_free(ctx, j->in);
        ctx_free(ctx, j->scratch);
        return ctx_fail_nomem(ctx, "gzip buffers", GZIP_IN + GZIP_SCRATCH);
    }
    j->zs.zalloc = gz_alloc;
    j->zs.zfree = gz_free;
    j->zs.opaque = ctx;
    /* 15: the largest window; +32: accept a gzip or a zlib header. */
    ret = inflateInit2(&j->zs, 15 + 32);
    if (ret != Z_OK) {
        ctx_free(ctx, j->in);
        ctx_free(ctx, j->scratch);
        return ret == Z_MEM_ERROR ? ctx_fail_nomem(ctx, "zlib state", 0)
                                  : ctx_fail(ctx, SW_ERR_IO, "%s: zlib: cannot start", path);
    }
    return SW_OK;
}

static void gz_end(gz_job *j)
{
    inflateEnd(&j->zs);
    ctx_free(j->ctx, j->in);
    ctx_free(j->ctx, j->scratch);
}

/* Make input available; 0 at the end of the file. */
static sw_status gz_fill(gz_job *j)
{
    size_t n;
    if (j->zs.avail_in > 0 || j->eof)
        return SW_OK;
    n = fread(j->in, 1, GZIP_IN, j->f);
    if (n < GZIP_IN) {
        if (ferror(j->f))
            return ctx_fail(j->ctx, SW_ERR_IO, "%s: read failed: %s", j->path, strerror(errno));
        j->eof = 1;
    }
    j->zs.next_in = j->in;
    j->zs.avail_in = (uInt)n;
    return SW_OK;
}

/*
 * Produce up to want bytes: into dst, or into the scratch buffer (thrown
 * away) when dst is NULL. *made says how many; *ended is set when the
 * stream and the file are both at their end. A new gzip member after the
 * end of one is inflated too (as gzip -d does).
 */
static sw_status gz_produce(gz_job *j, uint8_t *dst, uint64_t want, uint64_t *made, int *ended)
{
    sw_status st;
    int ret;

    *made = 0;
    *ended = 0;
    while (*made < want) {
        uint64_t left = want - *made;
        size_t room = dst != NULL ? (left < GZIP_OUT_MAX ? (size_t)left : GZIP_OUT_MAX)
                                  : (left < GZIP_SCRATCH ? (size_t)left : GZIP_SCRATCH);
        uInt before_out, before_in;

        st = gz_fill(j);
        if (st != SW_OK)
            return st;
        j->zs.next_out = dst != NULL ? dst + *made : j->scratch;
        j->zs.avail_out = (uInt)room;
        before_out = j->zs.avail_out;
        before_in = j->zs.avail_in;
        ret = inflate(&j->zs, Z_NO_FLUSH);
        *made += before_out - j->zs.avail_out;
        if (ret == Z_STREAM_END) {
            st = gz_fill(j);
            if (st != SW_OK)
                return st;
            if (j->zs.avail_in == 0) {
                *ended = 1;
                return SW_OK;
            }
            if (j->zs.avail_in >= 2 && j->zs.next_in[0] == 0x1f && j->zs.next_in[1] == 0x8b) {
                if (inflateReset(&j->zs) != Z_OK)
                    return ctx_fail(j->ctx, SW_ERR_IO, "%s: zlib: cannot reset", j->path);
                continue;
            }
            return ctx_fail(j->ctx, SW_ERR_FORMAT,
                            "%s: bytes follow the end of the compressed stream", j->path);
        }
        if (ret == Z_MEM_ERROR)
            return ctx_fail_nomem(j->ctx, "zlib", 0);
        if (ret == Z_NEED_DICT || ret == Z_DATA_ERROR || ret == Z_STREAM_ERROR)
            return ctx_fail(j->ctx, SW_ERR_FORMAT, "%s: corrupt compressed data: %s", j->path,
                            j->zs.msg != NULL ? j->zs.msg : "zlib error");
        /* Z_OK or Z_BUF_ERROR: stuck only if the input has run out. */
        if (j->zs.avail_out == before_out && j->zs.avail_in == before_in && j->eof &&
            j->zs.avail_in == 0)
            return SW_OK; /* the caller reports the shortfall */
    }
    return SW_OK;
}

static sw_status gz_short(gz_job *j, uint64_t done, uint64_t total)
{
    return ctx_fail(j->ctx, SW_ERR_FORMAT,
                    "%s: the compressed data ends early: %llu of the %llu bytes "
                    "the header describes (truncated file?)",
                    j->path, (unsigned long long)done, (unsigned long long)total);
}

sw_status gzip_read_exact_zlib(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                               uint8_t *dst, size_t bytes)
{
    return gzip_read_within(ctx, f, path, skip, dst, bytes, 0);
}

sw_status gzip_read_within(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                           uint8_t *dst, size_t bytes, uint64_t after)
{
    gz_job j;
    uint64_t made, total;
    int ended = 0;
    sw_status st;

    if (!checked_add_u64(skip, bytes, &total) || !checked_add_u64(total, after, &total))
        return ctx_fail(ctx, SW_ERR_LIMIT, "%s: byte skip plus samples overflow", path);
    st = gz_begin(&j, ctx, f, path);
    if (st != SW_OK)
        return st;
    st = gz_produce(&j, NULL, skip, &made, &ended);
    if (st == SW_OK && made < skip)
        st = gz_short(&j, made, total);
    if (st == SW_OK) {
        st = gz_produce(&j, dst, bytes, &made, &ended);
        if (st == SW_OK && made < bytes)
            st = gz_short(&j, skip + made, total);
    }
    if (st == SW_OK && after > 0 && ended)
        st = gz_short(&j, skip + bytes, total);
    /* Exactly there: the stream must hold nothing more. */
    if (st == SW_OK && after == 0 && !ended) {
        st = gz_produce(&j, NULL, 1, &made, &ended);
        if (st == SW_OK && made > 0)
            st = ctx_fail(ctx, SW_ERR_FORMAT,
                          "%s: the compressed data runs long: it holds more than "
                          "the %llu bytes the header describes",
                          path, (unsigned long long)total);
        else if (st == SW_OK && !ended)
            st = ctx_fail(ctx, SW_ERR_FORMAT,
                          "%s: the compressed stream is cut short after all %llu "
                          "bytes (its end and checksum are missing: truncated "
                          "file?)",
                          path, (unsigned long long)total);
    }
    gz_end(&j);
    return st;
}

/* The most compressed bytes a whole-buffer read takes for an output of
   bytes: deflate's stored blocks add 5 bytes to each 65535, and a gzip
   header with a name or comment a little; anything larger (a file of
   many members, or one padded) is left to the stream, which reads only
   as far as the samples go. */
static uint64_t whole_input_bound(size_t bytes)
{
    return (uint64_t)bytes + (uint64_t)bytes / 8192 + ((uint64_t)1 << 20);
}

/* The members of the gzip stream, or the one zlib stream, in in[0, n)
   inflated into exactly dst[0, bytes); 1 if all of in was exactly that,
   0 for anything else (the caller then asks the stream path why). */
static int whole_inflate(struct libdeflate_decompressor *d, const uint8_t *in, size_t n,
                         uint8_t *dst, size_t bytes)
{
    size_t pos = 0, made = 0, used, out;
    enum libdeflate_result r;

    if (n >= 2 && in[0] == 0x1f && in[1] == 0x8b) {
        /* a member follows a member, as gzip -d takes them */
        while (pos < n) {
            if (n - pos < 2 || in[pos] != 0x1f || in[pos + 1] != 0x8b)
                return 0;
            r = libdeflate_gzip_decompress_ex(d, in + pos, n - pos, dst + made, bytes - made,
                                              &used, &out);
            if (r != LIBDEFLATE_SUCCESS || used == 0)
                return 0;
            pos += used;
            made += out;
        }
        return made == bytes;
    }
    r = libdeflate_zlib_decompress_ex(d, in, n, dst, bytes, &used, &out);
    return r == LIBDEFLATE_SUCCESS && used == n && out == bytes;
}

/*
 * The whole-buffer inflater (see the top). With a byte skip inside the
 * stream (NIfTI's header, which .nii.gz compresses with the samples)
 * libdeflate inflates into one buffer of skip + bytes: then, when swap is
 * given, the samples are moved to that buffer's start and it replaces
 * *swap (freed), else they are copied into dst.
 */
static sw_status gz_whole(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                          uint8_t *dst, size_t bytes, void **swap, int *declined)
{
    struct libdeflate_decompressor *d = NULL;
    struct stat sb;
    const off_t at = ftello(f);
    uint64_t total;
    size_t n, got;
    uint8_t *in, *out = dst;
    int ok;

    *declined = 1;
    if (!checked_add_u64(skip, bytes, &total) || total > SIZE_MAX)
        return SW_OK;
    if (at < 0 || fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode) || sb.st_size < at)
        return SW_OK;
    if ((uint64_t)(sb.st_size - at) > whole_input_bound((size_t)total))
        return SW_OK;
    n = (size_t)(sb.st_size - at); /* <= the bound, which a size_t holds */
    /* short of memory for the whole input: the stream needs little */
    in = ctx_alloc(ctx, n ? n : 1);
    if (in == NULL)
        return SW_OK;
    if (skip > 0)
        out = ctx_alloc(ctx, (size_t)total);
    got = out != NULL ? fread(in, 1, n, f) : 0;
    /* libdeflate allocates its state itself (about 10 KB): an allocator
       of the caller's arrives only in its version 1.19, Debian 12 has
       1.14 */
    if (out != NULL && got == n)
        d = libdeflate_alloc_decompressor();
    ok = d != NULL && whole_inflate(d, in, n, out, (size_t)total);
    libdeflate_free_decompressor(d);
    ctx_free(ctx, in);
    if (out != dst) {
        if (ok && swap != NULL) {
            memmove(out, out + skip, bytes);
            ctx_free(ctx, *swap);
            *swap = out;
            out = NULL;
        } else if (ok) {
            memcpy(dst, out + skip, bytes);
        }
        ctx_free(ctx, out);
    }
    if (ok) {
        *declined = 0;
        return SW_OK;
    }
    clearerr(f);
    if (fseeko(f, at, SEEK_SET) != 0)
        return ctx_fail(ctx, SW_ERR_IO, "%s: cannot seek back to the compressed data: %s", path,
                        strerror(errno));
    return SW_OK;
}

sw_status gzip_read_exact_whole(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                                uint8_t *dst, size_t bytes, int *declined)
{
    return gz_whole(ctx, f, path, skip, dst, bytes, NULL, declined);
}

sw_status gzip_read_exact(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                          uint8_t *dst, size_t bytes)
{
    int declined = 1;
    sw_status st = gz_whole(ctx, f, path, skip, dst, bytes, NULL, &declined);
    if (st != SW_OK || !declined)
        return st;
    return gzip_read_exact_zlib(ctx, f, path, skip, dst, bytes);
}

sw_status gzip_read_samples(sw_context *ctx, FILE *f, const char *path, uint64_t skip,
                            void **samples, size_t bytes)
{
    int declined = 1;
    sw_status st = gz_whole(ctx, f, path, skip, *samples, bytes, samples, &declined);
    if (st != SW_OK || !declined)
        return st;
    return gzip_read_exact_zlib(ctx, f, path, skip, *samples, bytes);
}

sw_status gzip_read_prefix(sw_context *ctx, FILE *f, const char *path, uint8_t *dst, size_t max,
                           size_t *got)
{
    gz_job j;
    uint64_t made = 0;
    int ended;
    sw_status st = gz_begin(&j, ctx, f, path);
    if (st != SW_OK)
        return st;
    st = gz_produce(&j, dst, max, &made, &ended);
    gz_end(&j);
    if (st == SW_OK)
        *got = (size_t)made;
    return st;
}

/* ---- a stream kept open ------------------------------------------------ */

struct gzip_stream {
    sw_context *ctx;
    FILE *f;
    char *path;
    uint64_t start;
    uint64_t pos;  /* bytes inflated so far                       */
    int open, end; /* the job is live; its stream and file ended  */
    gz_job job;
};

sw_status gzip_stream_open(sw_context *ctx, FILE *f, const char *path, uint64_t start,
                           gzip_stream **out)
{
    const size_t n = strlen(path) + 1;
    gzip_stream *s = ctx_alloc(ctx, sizeof(*s));
    char *copy = ctx_alloc(ctx, n);
    if (s == NULL || copy == NULL) {
        ctx_free(ctx, s);
        ctx_free(ctx, copy);
        fclose(f);
        return ctx_fail_nomem(ctx, "a gzip stream", sizeof(*s) + n);
    }
    memset(s, 0, sizeof(*s));
    memcpy(copy, path, n);
    s->ctx = ctx;
    s->f = f;
    s->path = copy;
    s->start = start;
    *out = s;
    return SW_OK;
}

static void stream_stop(gzip_stream *s)
{
    if (s->open)
        gz_end(&s->job);
    s->open = 0;
}

/* From the stream's first byte again. */
static sw_status stream_restart(gzip_stream *s)
{
    sw_status st;
    stream_stop(s);
    if (fseeko(s->f, (off_t)s->start, SEEK_SET) != 0)
        return ctx_fail(s->ctx, SW_ERR_IO, "%s: cannot seek to its compressed data: %s",
                        s->path, strerror(errno));
    st = gz_begin(&s->job, s->ctx, s->f, s->path);
    if (st != SW_OK)
        return st;
    s->open = 1;
    s->pos = 0;
    s->end = 0;
    return SW_OK;
}

sw_status gzip_stream_read(gzip_stream *s, uint64_t skip, uint8_t *dst, size_t bytes,
                           uint64_t after)
{
    uint64_t made, total;
    sw_status st = SW_OK;

    if (!checked_add_u64(skip, bytes, &total) || !checked_add_u64(total, after, &total))
        return ctx_fail(s->ctx, SW_ERR_LIMIT, "%s: byte skip plus samples overflow", s->path);
    if (!s->open || skip < s->pos)
        st = stream_restart(s);
    if (st == SW_OK) {
        st = gz_produce(&s->job, NULL, skip - s->pos, &made, &s->end);
        s->pos += made;
        if (st == SW_OK && s->pos < skip)
            st = gz_short(&s->job, s->pos, total);
    }
    if (st == SW_OK) {
        st = gz_produce(&s->job, dst, bytes, &made, &s->end);
        s->pos += made;
        if (st == SW_OK && made < bytes)
            st = gz_short(&s->job, s->pos, total);
    }
    if (st == SW_OK && after > 0 && s->end)
        st = gz_short(&s->job, s->pos, total);
    /* the last volume: the stream must hold nothing more */
    if (st == SW_OK && after == 0 && !s->end) {
        st = gz_produce(&s->job, NULL, 1, &made, &s->end);
        if (st == SW_OK && made > 0)
            st = ctx_fail(s->ctx, SW_ERR_FORMAT,
                          "%s: the compressed data runs long: it holds more than "
                          "the %llu bytes the header describes",
                          s->path, (unsigned long long)total);
        else if (st == SW_OK && !s->end)
            st = ctx_fail(s->ctx, SW_ERR_FORMAT,
                          "%s: the compressed stream is cut short after all %llu "
                          "bytes (its end and checksum are missing: truncated "
                          "file?)",
                          s->path, (unsigned long long)total);
        s->pos += made;
    }
    if (st != SW_OK)
        stream_stop(s);
    return st;
}

void gzip_stream_close(gzip_stream *s)
{
    if (s == NULL)
        return;
    stream_stop(s);
    fclose(s->f);
    ctx_free(s->ctx, s->path);
    ctx_free(s->ctx, s);
}
