/* fuzz_common.h - what the libFuzzer harnesses share: a reader that turns
 * the fuzzer's bytes into values (with a bias towards the values that break
 * numeric code: 0, -0, NaN, infinities, denormals, huge and negative ones),
 * a scratch directory for the loaders' files, and the checks every harness
 * makes on the library's answers.  A failed check prints what it saw and
 * aborts, which libFuzzer reports as a crash with the input saved.        */
#ifndef ISOCAST_FUZZ_COMMON_H
#define ISOCAST_FUZZ_COMMON_H

#include <isocast/isocast.h>
#include <stddef.h>
#include <stdint.h>

/* ---- decoding the input ---------------------------------------------------- */
typedef struct fz {
    const uint8_t *p;
    size_t         n;       /* bytes left; reads past the end give zeros */
} fz;

void     fz_init(fz *f, const uint8_t *data, size_t size);
uint8_t  fz_u8(fz *f);
uint16_t fz_u16(fz *f);
uint32_t fz_u32(fz *f);
uint64_t fz_u64(fz *f);
/* One byte picks an interesting value or, above the table, raw bits follow. */
double   fz_double(fz *f);
float    fz_float(fz *f);
int32_t  fz_int(fz *f);
/* A count or size: mostly small (0..32), sometimes any 32-bit value. */
uint32_t fz_dim(fz *f);

/* A versioned struct whose size field claims `claimed` bytes: the struct is
 * copied into a static buffer that really holds that many (a caller never
 * lies about its struct's size), zero past the struct unless dirty, where one
 * byte of the tail is set.  Valid until the next call. */
void *fz_versioned(const void *s, size_t real, size_t claimed, int dirty);

/* Prints to stderr when ISOCAST_FUZZ_VERBOSE is set (to follow an input). */
void fz_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* ---- files ----------------------------------------------------------------- */
/* A per-process scratch directory (removed at exit) and a file in it. */
const char *fz_dir(void);
/* Writes n bytes to fz_dir()/name and returns the full path (static buffer
 * per name slot 0..3). */
const char *fz_write(int slot, const char *name, const void *data, size_t n);

/* ---- checks ---------------------------------------------------------------- */
void fz_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));
/* OK, or a negative, known status with a non-empty message.  With
 * ISOCAST_FUZZ_VERBOSE set in the environment every status is printed. */
void fz_check_status(isocast_status st, const char *what);
/* A status from a call that returned a handle through out: NULL unless OK. */
void fz_check_out(isocast_status st, const void *out, const char *what);
/* get_info agrees with itself: finite positive spacing, finite origin,
 * value range ordered (or NaN when no sample is finite). */
void fz_check_volume(const isocast_volume *v, isocast_volume_info *info);
/* Index build, a renderer, tiny frames in both modes (default orbit and a
 * fixed camera), reading the colour back: every status checked. */
void fz_exercise_volume(isocast_volume *v, fz *f);

#endif
