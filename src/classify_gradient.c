/*
 * classify_gradient.c - the gradient estimators: central differences of a
 * dense field (label volumes) and the eighth-order sharp differences of
 * SW_NORMALS_SHARP, with the pass that remakes the visible voxels' normals
 * from them.
 */
#include "classify_gradient.h"

#include "parallel.h"
#include "volume.h"

/* Central differences in index space, one-sided at the faces. */
void classify_gradient_central(const classified *c, uint32_t x, uint32_t y, uint32_t z,
                               double g[3])
{
    const size_t nx = c->dims[0], ny = c->dims[1];
    const size_t stride[3] = {1, nx, nx * ny};
    const uint32_t pos[3] = {x, y, z};
    const float *v = (c->scratch.shape != NULL ? c->scratch.shape : c->scratch.values) +
                     (size_t)z * stride[2] + (size_t)y * nx + x;
    int a;

    for (a = 0; a < 3; a++) {
        uint32_t n = c->dims[a];
        if (n < 2)
            g[a] = 0.0;
        else if (pos[a] == 0)
            g[a] = (double)v[stride[a]] - v[0];
        else if (pos[a] == n - 1)
            g[a] = (double)v[0] - v[-(ptrdiff_t)stride[a]];
        else
            g[a] = 0.5 * ((double)v[stride[a]] - v[-(ptrdiff_t)stride[a]]);
    }
}

/*
 * The gradient of voxel pos in index space by central differences of the
 * highest order up to 8 that the volume holds around it along each axis
 * (SW_NORMALS_SHARP): order 2m, m = min(4, voxels to the nearer face),
 * one-sided at a face as classify_gradient_central. The weights of the
 * differences 1..m voxels apart make the estimate exact on polynomials of
 * degree 2m; here they are times 840, their common denominator, which leaves the gradient's
 * direction (all a normal keeps) as it was and makes them integers, so that
 * on integer samples every product and sum is an exact integer (below
 * 2^53): the gradient does not depend on the order of the operations, and
 * 8- and 16-bit samples are subtracted as integers, one conversion a
 * difference instead of two.
 */
static const double sharp_weights[4][4] = {
    {420},               /* order 2: 1/2                      */
    {560, -70},          /* order 4: 2/3, -1/12               */
    {630, -126, 14},     /* order 6: 3/4, -3/20, 1/60         */
    {672, -168, 32, -3}, /* order 8: 4/5, -1/5, 4/105, -1/280 */
};
#define SHARP_SCALE 840.0

/* Sample hi less sample lo; 8- and 16-bit ones subtracted as integers. */
SW_INLINE double sample_difference(const void *v, size_t hi, size_t lo, sw_scalar_type t)
{
    if (t == SW_UINT8 || t == SW_INT8 || t == SW_UINT16 || t == SW_INT16)
        return classify_sample_int(v, hi, t) - classify_sample_int(v, lo, t);
    return volume_sample_as(v, hi, t) - volume_sample_as(v, lo, t);
}

SW_INLINE void sharp_gradient_of(const void *v, sw_scalar_type t, const uint32_t dims[3],
                                 const uint32_t pos[3], double g[3])
{
    const size_t stride[3] = {1, dims[0], (size_t)dims[0] * dims[1]};
    const size_t i = (size_t)pos[2] * stride[2] + (size_t)pos[1] * stride[1] + pos[0];
    int a;

    for (a = 0; a < 3; a++) {
        const uint32_t n = dims[a], p = pos[a], room = p < n - 1 - p ? p : n - 1 - p;
        const size_t s = stride[a];
#define SW_DIFF(j) sample_difference(v, i + (j)*s, i - (j)*s, t)
        if (n < 2) {
            g[a] = 0.0;
        } else if (room >= 4) {
            /* most voxels: the full order, unrolled */
            g[a] = sharp_weights[3][0] * SW_DIFF(1) + sharp_weights[3][1] * SW_DIFF(2) +
                   sharp_weights[3][2] * SW_DIFF(3) + sharp_weights[3][3] * SW_DIFF(4);
        } else if (room == 0) {
            g[a] = SHARP_SCALE * (p == 0 ? sample_difference(v, i + s, i, t)
                                         : sample_difference(v, i, i - s, t));
        } else {
            double sum = 0.0;
            uint32_t j;
            for (j = 1; j <= room; j++)
                sum += sharp_weights[room - 1][j - 1] * SW_DIFF(j);
            g[a] = sum;
        }
#undef SW_DIFF
    }
}

/* sharp_gradient_of for the volume's type. */
void classify_gradient_sharp(const sw_volume *vol, const uint32_t pos[3], double g[3])
{
    const void *v = vol->samples;
    const uint32_t *dims = vol->desc.dims;
    switch (vol->desc.type) {
    case SW_UINT8:
        sharp_gradient_of(v, SW_UINT8, dims, pos, g);
        break;
    case SW_INT8:
        sharp_gradient_of(v, SW_INT8, dims, pos, g);
        break;
    case SW_UINT16:
        sharp_gradient_of(v, SW_UINT16, dims, pos, g);
        break;
    case SW_INT16:
        sharp_gradient_of(v, SW_INT16, dims, pos, g);
        break;
    case SW_UINT32:
        sharp_gradient_of(v, SW_UINT32, dims, pos, g);
        break;
    case SW_INT32:
        sharp_gradient_of(v, SW_INT32, dims, pos, g);
        break;
    case SW_FLOAT32:
        sharp_gradient_of(v, SW_FLOAT32, dims, pos, g);
        break;
    case SW_FLOAT64:
        sharp_gradient_of(v, SW_FLOAT64, dims, pos, g);
        break;
    }
}

/* Sharp normals: each visible voxel's normal remade from sharp_gradient_of,
   slices shared out (a slice's records start at first[z], its visible
   voxels in the order of its bits). */
typedef struct sharpen_job {
    const classified *c;
    const size_t *first;
    void *records;
    parallel_counter next;
} sharpen_job;

/* Slice z's visible voxels, samples of type t (a constant in each
   expansion, so that sharp_gradient_of reads without a switch). */
SW_INLINE void sharpen_slice(sharpen_job *job, uint32_t z, sw_scalar_type t)
{
    const classified *c = job->c;
    const void *samples = c->pass.vol->samples;
    const uint32_t ny = c->dims[1];
    size_t r = job->first[z];
    uint32_t y;
    for (y = 0; y < ny; y++) {
        const uint64_t *row = c->scratch.bits + ((size_t)z * ny + y) * c->scratch.row_words;
        size_t w;
        for (w = 0; w < c->scratch.row_words; w++) {
            uint64_t bits = row[w];
            while (bits != 0) {
                const uint32_t pos[3] = {(uint32_t)(w * 64) + (uint32_t)__builtin_ctzll(bits),
                                         y, z};
                voxel_record rec;
                double g[3];
                bits &= bits - 1;
                voxel_load(job->records, r, c->format, &rec);
                sharp_gradient_of(samples, t, c->dims, pos, g);
                rec.normal = classify_gradient_normal(c, g);
                voxel_store(job->records, r, c->format, &rec);
                r++;
            }
        }
    }
}

static void sharpen_worker(void *arg, unsigned thread)
{
    sharpen_job *job = arg;
    const uint32_t nz = job->c->dims[2];
    uint32_t z0, z;
    (void)thread;
    while ((z0 = parallel_next(&job->next, CLASSIFY_BLOCK)) < nz)
        for (z = z0; z < z0 + CLASSIFY_BLOCK && z < nz; z++) {
            switch (job->c->pass.vol->desc.type) {
            case SW_UINT8:
                sharpen_slice(job, z, SW_UINT8);
                break;
            case SW_INT8:
                sharpen_slice(job, z, SW_INT8);
                break;
            case SW_UINT16:
                sharpen_slice(job, z, SW_UINT16);
                break;
            case SW_INT16:
                sharpen_slice(job, z, SW_INT16);
                break;
            case SW_UINT32:
                sharpen_slice(job, z, SW_UINT32);
                break;
            case SW_INT32:
                sharpen_slice(job, z, SW_INT32);
                break;
            case SW_FLOAT32:
                sharpen_slice(job, z, SW_FLOAT32);
                break;
            case SW_FLOAT64:
                sharpen_slice(job, z, SW_FLOAT64);
                break;
            }
        }
}

void classify_gradient_sharpen(parallel_pool *pool, const classified *c, const size_t *first,
                               void *records)
{
    sharpen_job sj;
    sj.c = c;
    sj.first = first;
    sj.records = records;
    sj.next.next = 0;
    if (pool != NULL)
        parallel_pool_run(pool, sharpen_worker, &sj);
    else
        sharpen_worker(&sj, 0);
}
