/* iotest.h - helpers shared by the loader tests (iotest.c). */
#ifndef ISOCAST_IOTEST_H
#define ISOCAST_IOTEST_H
#include "testutil.h"

#include <stddef.h>
#include <stdint.h>

#define NUM_TYPES 5
extern const isocast_scalar_type all_types[NUM_TYPES];

/* Deterministic values spanning each volume type's range; exactly representable. */
double sample_value(isocast_scalar_type t, uint32_t i);
/* Writes v as one sample of type t in the given byte order. */
void encode(unsigned char *dst, isocast_scalar_type t, double v, int big);
int host_big_endian(void);
/* dims product samples of type t in file order; *n gets the byte count. */
unsigned char *make_samples(isocast_scalar_type t, int big, const uint32_t dims[3], size_t *n);
/* Checks the info and every sample of a volume made from make_samples(). */
void check_volume(isocast_volume *v, isocast_scalar_type t, const uint32_t dims[3],
                  const double spacing[3], const double origin[3]);

/* File sample types, including those a volume cannot hold as they are. */
enum { FT_U8, FT_I8, FT_U16, FT_I16, FT_I32, FT_U32, FT_F32, FT_F64, FT_COUNT };
size_t ft_size(int ft);
double ft_value(int ft, uint32_t i);   /* deterministic, exact in the file type */
void ft_encode(unsigned char *dst, int ft, double v, int big);
unsigned char *ft_samples(int ft, int big, const uint32_t dims[3], size_t *n);

/* Files and streams. */
void write_parts(const char *path, const void *a, size_t na, const void *b, size_t nb);
uint32_t crc32_of(const unsigned char *p, size_t n);
void put_le32(unsigned char *p, uint32_t v);
void put_be32(unsigned char *p, uint32_t v);
unsigned char *gzip_stored(const unsigned char *data, size_t n, size_t *out_n);
unsigned char *zlib_stored(const unsigned char *data, size_t n, size_t *out_n);

/* Failures: a poisoned *out that a failing call must set to NULL, a known
 * message that a failure must replace, and the check of both. */
isocast_volume *poison(void);
void reset_message(void);
void check_failure(isocast_status got, isocast_status want, const isocast_volume *v, const char *substr);

isocast_volume_info info_of(const isocast_volume *v);
#endif
