/* status.c - status names, the thread-local error message, small shared helpers. */
#include "isocast_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* A fixed-size thread-local buffer needs no allocation and no key destructor,
 * so the library stays safe to dlclose. */
static ISOCAST_THREAD_LOCAL char isocast__msg[256];

isocast_status isocast__fail(isocast_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(isocast__msg, sizeof isocast__msg, fmt, ap);
    va_end(ap);
    return st;
}

const char *isocast_last_error_message(void) { return isocast__msg; }

const char *isocast_status_name(isocast_status status)
{
    switch (status) {
    case ISOCAST_OK:                    return "ISOCAST_OK";
    case ISOCAST_ERR_INVALID_ARGUMENT:  return "ISOCAST_ERR_INVALID_ARGUMENT";
    case ISOCAST_ERR_OUT_OF_MEMORY:     return "ISOCAST_ERR_OUT_OF_MEMORY";
    case ISOCAST_ERR_INVALID_OPERATION: return "ISOCAST_ERR_INVALID_OPERATION";
    case ISOCAST_ERR_UNSUPPORTED:       return "ISOCAST_ERR_UNSUPPORTED";
    case ISOCAST_ERR_IO:                return "ISOCAST_ERR_IO";
    case ISOCAST_ERR_CANCELLED:         return "ISOCAST_ERR_CANCELLED";
    case ISOCAST_ERR_TIMEOUT:           return "ISOCAST_ERR_TIMEOUT";
    case ISOCAST_ERR_ABI_MISMATCH:      return "ISOCAST_ERR_ABI_MISMATCH";
    case ISOCAST_ERR_FORMAT:            return "ISOCAST_ERR_FORMAT";
    case ISOCAST_ERR_INTERNAL:          return "ISOCAST_ERR_INTERNAL";
    }
    return "ISOCAST_ERR_UNKNOWN";
}

uint32_t isocast_version_number(void) { return ISOCAST_VERSION_NUMBER; }
const char *isocast_version_string(void) { return ISOCAST_VERSION_STRING; }

size_t isocast_scalar_size(isocast_scalar_type type)
{
    switch (type) {
    case ISOCAST_SCALAR_U8:  return 1;
    case ISOCAST_SCALAR_U16: return 2;
    case ISOCAST_SCALAR_I16: return 2;
    case ISOCAST_SCALAR_F32: return 4;
    case ISOCAST_SCALAR_F64: return 8;
    }
    return 0;
}

isocast_status isocast__read_versioned(void *dst, size_t dst_size, const void *src,
                                       size_t min_size, const char *what)
{
    size_t size;
    if (!src)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s is NULL", what);
    memcpy(&size, src, sizeof size);
    if (size < min_size || size > 65536)
        return isocast__fail(ISOCAST_ERR_ABI_MISMATCH,
                             "%s->size is %zu: initialise it with its _INIT macro", what, size);
    memset(dst, 0, dst_size);
    memcpy(dst, src, size < dst_size ? size : dst_size);
    if (size > dst_size) {                      /* the caller is newer than us */
        const unsigned char *p = (const unsigned char *)src + dst_size;
        const unsigned char *end = (const unsigned char *)src + size;
        for (; p < end; p++)
            if (*p)
                return isocast__fail(ISOCAST_ERR_ABI_MISMATCH,
                                     "%s uses fields newer than this library", what);
    }
    memcpy(dst, &dst_size, sizeof dst_size);
    return ISOCAST_OK;
}

isocast_status isocast__write_versioned(void *dst, const void *src, size_t src_size,
                                        size_t min_size, const char *what)
{
    size_t size;
    if (!dst)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s is NULL", what);
    memcpy(&size, dst, sizeof size);
    if (size < min_size || size > 65536)
        return isocast__fail(ISOCAST_ERR_ABI_MISMATCH,
                             "%s->size is %zu: initialise it with its _INIT macro", what, size);
    memcpy((unsigned char *)dst + sizeof size, (const unsigned char *)src + sizeof size,
           (size < src_size ? size : src_size) - sizeof size);
    if (size > src_size)
        memset((unsigned char *)dst + src_size, 0, size - src_size);
    return ISOCAST_OK;
}

double isocast__now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

uint32_t isocast__online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1) return 1;
    if (n > 256) return 256;
    return (uint32_t)n;
}
