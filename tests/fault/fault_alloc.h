/* fault_alloc.h - force-included (-include) into a copy of the library's
 * sources built for the failure-injection test only.  Every allocation and
 * every thread start in the library (and the creation of libpng and zlib
 * state) goes through a counting hook that can be
 * told to fail the N-th call (tests/fault/fault_alloc.c).  The system headers
 * come first so that their own declarations are not renamed.               */
#ifndef ISOCAST_FAULT_ALLOC_H
#define ISOCAST_FAULT_ALLOC_H

#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>
#include <png.h>
#include <zlib.h>

void *isocast_fault_malloc(size_t n, const char *file, int line, const char *func);
void *isocast_fault_calloc(size_t count, size_t n, const char *file, int line, const char *func);
void *isocast_fault_realloc(void *p, size_t n, const char *file, int line, const char *func);
char *isocast_fault_strdup(const char *s, const char *file, int line, const char *func);
void  isocast_fault_free(void *p);
int   isocast_fault_pthread_create(pthread_t *t, const pthread_attr_t *attr, void *(*fn)(void *),
                                   void *arg, const char *file, int line, const char *func);
/* libpng and zlib: the calls that create their state.  The libpng write
 * struct is made with allocation hooks, so libpng's own allocations for it
 * are counted (and failed) as well, under the pseudo-site "libpng". */
png_structp isocast_fault_png_create_write_struct(png_const_charp ver, png_voidp err, png_error_ptr efn,
                                                  png_error_ptr wfn, const char *file, int line,
                                                  const char *func);
gzFile isocast_fault_gzdopen(int fd, const char *mode, const char *file, int line, const char *func);

#define malloc(n)          isocast_fault_malloc((n), __FILE__, __LINE__, __func__)
#define calloc(c, n)       isocast_fault_calloc((c), (n), __FILE__, __LINE__, __func__)
#define realloc(p, n)      isocast_fault_realloc((p), (n), __FILE__, __LINE__, __func__)
#define strdup(s)          isocast_fault_strdup((s), __FILE__, __LINE__, __func__)
#define free(p)            isocast_fault_free(p)
#define pthread_create(t, a, f, x) isocast_fault_pthread_create((t), (a), (f), (x), __FILE__, __LINE__, __func__)
#define png_create_write_struct(v, e, ef, wf) \
    isocast_fault_png_create_write_struct((v), (e), (ef), (wf), __FILE__, __LINE__, __func__)
#define gzdopen(fd, mode)  isocast_fault_gzdopen((fd), (mode), __FILE__, __LINE__, __func__)

#endif
