/* testutil.h - helpers shared by the cmocka tests. */
#ifndef ISOCAST_TESTUTIL_H
#define ISOCAST_TESTUTIL_H
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <isocast/isocast.h>

/* Fails the test with the library's message when st != ISOCAST_OK. */
#define assert_ok(expr) do { isocast_status st_ = (expr); \
    if (st_ != ISOCAST_OK) fail_msg("%s -> %s: %s", #expr, isocast_status_name(st_), \
                                     isocast_last_error_message()); } while (0)

/* A volume of float samples from a callback f(x, y, z) on integer coordinates. */
typedef double (*tu_field_fn)(double x, double y, double z, void *ud);
isocast_volume *tu_volume_f32(uint32_t nx, uint32_t ny, uint32_t nz, tu_field_fn f, void *ud);
isocast_volume *tu_volume_f64(uint32_t nx, uint32_t ny, uint32_t nz, tu_field_fn f, void *ud);
/* Writes n bytes to a fresh temporary file in the working directory. */
void tu_write_file(const char *path, const void *data, size_t n);
/* Deterministic random numbers (xorshift). */
uint64_t tu_rand(uint64_t *state);
double tu_uniform(uint64_t *state);   /* [0, 1) */
#endif
