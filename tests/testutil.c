/* testutil.c - helpers shared by the cmocka tests. */
#include "testutil.h"
#include <stdio.h>
#include <stdlib.h>

static isocast_volume *make_volume(uint32_t nx, uint32_t ny, uint32_t nz, tu_field_fn f, void *ud,
                                   int f64)
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    size_t n = (size_t)nx * ny * nz, i = 0;
    size_t elem = f64 ? sizeof(double) : sizeof(float);
    void *data = malloc(n * elem);
    uint32_t x, y, z;
    assert_non_null(data);
    for (z = 0; z < nz; z++)
        for (y = 0; y < ny; y++)
            for (x = 0; x < nx; x++, i++) {
                double val = f(x, y, z, ud);
                if (f64) ((double *)data)[i] = val;
                else ((float *)data)[i] = (float)val;
            }
    d.dims[0] = nx; d.dims[1] = ny; d.dims[2] = nz;
    d.type = f64 ? ISOCAST_SCALAR_F64 : ISOCAST_SCALAR_F32;
    d.data = data;
    d.data_size = n * elem;
    assert_ok(isocast_volume_create(&v, &d));
    free(data);
    return v;
}

isocast_volume *tu_volume_f32(uint32_t nx, uint32_t ny, uint32_t nz, tu_field_fn f, void *ud)
{
    return make_volume(nx, ny, nz, f, ud, 0);
}

isocast_volume *tu_volume_f64(uint32_t nx, uint32_t ny, uint32_t nz, tu_field_fn f, void *ud)
{
    return make_volume(nx, ny, nz, f, ud, 1);
}

void tu_write_file(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    if (n) assert_int_equal(fwrite(data, 1, n, fp), n);
    fclose(fp);
}

uint64_t tu_rand(uint64_t *s)
{
    uint64_t x = *s ? *s : 0x9e3779b97f4a7c15ull;
    x ^= x << 13; x ^= x >> 7; x ^= x << 17;
    return *s = x;
}

double tu_uniform(uint64_t *s) { return (double)(tu_rand(s) >> 11) * (1.0 / 9007199254740992.0); }
