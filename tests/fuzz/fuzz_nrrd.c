/* fuzz_nrrd.c - isocast_volume_load_nrrd on fuzzed files.
 *
 * The input is written as the header file h.nrrd, so an attached header
 * reads its data from the same bytes.  The bytes after the first blank line
 * are also written as two detached data files in the same directory: "d"
 * (as they are) and "z" (gzip-compressed by this harness, so that a header
 * saying "encoding: gzip" / "data file: z" reaches the sample decoding with
 * valid gzip around fuzzed content).  Seeds in corpus/nrrd show both forms.
 *
 * Inputs are skipped (not loaded) when they would reach outside the scratch
 * directory through device or proc paths (a read from a terminal blocks), or
 * when a gzip header declares more than 2^27 samples: the loader allocates
 * the declared volume before it decompresses, and libFuzzer treats an
 * allocation above its malloc limit as a crash.  A successful load must give
 * a consistent volume, which is then indexed and rendered.                  */
#include "fuzz_common.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#define MAX_GZIP_SAMPLES (1ull << 27)

static const uint8_t *find_blank_line(const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i + 1 < n; i++)
        if (p[i] == '\n' && (p[i + 1] == '\n' || (p[i + 1] == '\r' && i + 2 < n && p[i + 2] == '\n')))
            return p + i + (p[i + 1] == '\n' ? 2 : 3);
    return NULL;
}

static int contains(const uint8_t *p, size_t n, const char *s)
{
    size_t k = strlen(s), i;
    for (i = 0; i + k <= n; i++)
        if (!memcmp(p + i, s, k)) return 1;
    return 0;
}

/* The largest product of the numbers on any "sizes:" line (saturating). */
static unsigned long long declared_samples(const uint8_t *p, size_t n)
{
    unsigned long long best = 0;
    size_t i = 0;
    while (i < n) {
        size_t end = i;
        while (end < n && p[end] != '\n') end++;
        if (end - i > 6 && !memcmp(p + i, "sizes:", 6)) {
            unsigned long long prod = 1, v = 0;
            int digits = 0;
            size_t j;
            for (j = i + 6; j <= end; j++) {
                int c = j < end ? p[j] : ' ';
                if (c >= '0' && c <= '9') {
                    v = v > 1844674407370955ull ? ~0ull : v * 10u + (unsigned)(c - '0');
                    digits = 1;
                } else if (digits) {
                    prod = v && prod > ~0ull / v ? ~0ull : prod * v;
                    v = 0;
                    digits = 0;
                }
            }
            if (prod > best) best = prod;
        }
        i = end + 1;
    }
    return best;
}

static void write_gzip(const uint8_t *p, size_t n)
{
    z_stream zs;
    size_t cap = n + n / 100 + 64;
    unsigned char *out = (unsigned char *)malloc(cap);
    if (!out) abort();
    memset(&zs, 0, sizeof zs);
    if (deflateInit2(&zs, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) abort();
    zs.next_in = (unsigned char *)(uintptr_t)p;
    zs.avail_in = (uInt)n;
    zs.next_out = out;
    zs.avail_out = (uInt)cap;
    if (deflate(&zs, Z_FINISH) != Z_STREAM_END) abort();
    fz_write(2, "z", out, zs.total_out);
    deflateEnd(&zs);
    free(out);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const uint8_t *tail = find_blank_line(data, size);
    size_t head = tail ? (size_t)(tail - data) : size, rest = tail ? size - head : 0;
    isocast_volume *v = NULL;
    isocast_volume_info info;
    isocast_status st;
    const char *path;
    fz f;
    if (contains(data, head, "dev/") || contains(data, head, "proc/") || contains(data, head, "sys/"))
        return -1;
    if (contains(data, head, "gz") && declared_samples(data, head) > MAX_GZIP_SAMPLES)
        return -1;                         /* gzip data is allocated at its declared size first */
    path = fz_write(0, "h.nrrd", data, size);
    fz_write(1, "d", tail, rest);
    write_gzip(tail ? tail : data, rest);
    st = isocast_volume_load_nrrd(&v, path);
    fz_check_out(st, v, "load_nrrd");
    if (st == ISOCAST_OK) {
        fz_check_volume(v, &info);
        fz_init(&f, data, size);
        fz_exercise_volume(v, &f);
    }
    isocast_volume_release(v);
    return 0;
}
