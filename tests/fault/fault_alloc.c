/* fault_alloc.c - counting allocation and thread-start hooks for the
 * failure-injection test.  The library copy built with -include
 * fault_alloc.h calls these instead of malloc & co.  Renderer and builder
 * threads allocate concurrently, so every counter is atomic and the site
 * table is under a mutex.  This file itself is compiled without the hooks. */
#include "fault_control.h"

#include <errno.h>
#include <png.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

void *isocast_fault_malloc(size_t n, const char *file, int line, const char *func);
void *isocast_fault_calloc(size_t count, size_t n, const char *file, int line, const char *func);
void *isocast_fault_realloc(void *p, size_t n, const char *file, int line, const char *func);
char *isocast_fault_strdup(const char *s, const char *file, int line, const char *func);
void  isocast_fault_free(void *p);
int   isocast_fault_pthread_create(pthread_t *t, const pthread_attr_t *attr, void *(*fn)(void *),
                                   void *arg, const char *file, int line, const char *func);
png_structp isocast_fault_png_create_write_struct(png_const_charp ver, png_voidp err, png_error_ptr efn,
                                                  png_error_ptr wfn, const char *file, int line,
                                                  const char *func);
gzFile isocast_fault_gzdopen(int fd, const char *mode, const char *file, int line, const char *func);

#define MAX_SITES 512

typedef struct site {
    const char *file, *func, *kind;
    int         line;
    uint64_t    calls;
    char        name[160];
} site;

static pthread_mutex_t site_lock = PTHREAD_MUTEX_INITIALIZER;
static site     sites[MAX_SITES];
static int      num_sites;
static uint64_t fail_at;          /* atomic */
static uint64_t calls;            /* atomic */
static int64_t  live;             /* atomic */
static int      injected = -1;    /* atomic */

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* The site's index; file and func are string literals, so their addresses
 * identify them. */
static int site_of(const char *file, int line, const char *func, const char *kind)
{
    int i;
    pthread_mutex_lock(&site_lock);
    for (i = 0; i < num_sites; i++)
        if (sites[i].line == line && sites[i].file == file && sites[i].kind == kind) break;
    if (i == num_sites) {
        if (num_sites == MAX_SITES) {
            fprintf(stderr, "fault_alloc: more than %d call sites\n", MAX_SITES);
            abort();
        }
        sites[i].file = file;
        sites[i].func = func;
        sites[i].kind = kind;
        sites[i].line = line;
        snprintf(sites[i].name, sizeof sites[i].name, "%s:%d %s %s", base_name(file), line, func, kind);
        num_sites++;
    }
    sites[i].calls++;
    pthread_mutex_unlock(&site_lock);
    return i;
}

/* Counts one call; 1 if this one must fail. */
static int should_fail(const char *file, int line, const char *func, const char *kind)
{
    int s = site_of(file, line, func, kind);
    uint64_t k = __atomic_add_fetch(&calls, 1, __ATOMIC_SEQ_CST);
    if (k != __atomic_load_n(&fail_at, __ATOMIC_SEQ_CST)) return 0;
    __atomic_store_n(&injected, s, __ATOMIC_SEQ_CST);
    return 1;
}

static void *counted(void *p)
{
    if (p) __atomic_add_fetch(&live, 1, __ATOMIC_SEQ_CST);
    return p;
}

void *isocast_fault_malloc(size_t n, const char *file, int line, const char *func)
{
    if (should_fail(file, line, func, "malloc")) { errno = ENOMEM; return NULL; }
    return counted(malloc(n ? n : 1));
}

void *isocast_fault_calloc(size_t count, size_t n, const char *file, int line, const char *func)
{
    if (should_fail(file, line, func, "calloc")) { errno = ENOMEM; return NULL; }
    return counted(calloc(count ? count : 1, n ? n : 1));
}

void *isocast_fault_realloc(void *p, size_t n, const char *file, int line, const char *func)
{
    void *q;
    if (should_fail(file, line, func, "realloc")) { errno = ENOMEM; return NULL; }
    q = realloc(p, n ? n : 1);        /* never realloc(p, 0), which may free p */
    return p ? q : counted(q);
}

char *isocast_fault_strdup(const char *s, const char *file, int line, const char *func)
{
    if (should_fail(file, line, func, "strdup")) { errno = ENOMEM; return NULL; }
    return (char *)counted(strdup(s));
}

void isocast_fault_free(void *p)
{
    if (p) __atomic_sub_fetch(&live, 1, __ATOMIC_SEQ_CST);
    free(p);
}

int isocast_fault_pthread_create(pthread_t *t, const pthread_attr_t *attr, void *(*fn)(void *),
                                 void *arg, const char *file, int line, const char *func)
{
    if (should_fail(file, line, func, "pthread_create")) return EAGAIN;
    return pthread_create(t, attr, fn, arg);
}

/* libpng's allocations for a write struct made by the hook below. */
static png_voidp png_alloc_hook(png_structp png, png_alloc_size_t n)
{
    static const char file[] = "libpng", func[] = "(inside libpng)";
    (void)png;
    if (should_fail(file, 0, func, "png_malloc")) return NULL;
    return counted(malloc(n ? n : 1));
}

static void png_free_hook(png_structp png, png_voidp p)
{
    (void)png;
    isocast_fault_free(p);
}

png_structp isocast_fault_png_create_write_struct(png_const_charp ver, png_voidp err, png_error_ptr efn,
                                                  png_error_ptr wfn, const char *file, int line,
                                                  const char *func)
{
    if (should_fail(file, line, func, "png_create_write_struct")) return NULL;
    return png_create_write_struct_2(ver, err, efn, wfn, NULL, png_alloc_hook, png_free_hook);
}

gzFile isocast_fault_gzdopen(int fd, const char *mode, const char *file, int line, const char *func)
{
    if (should_fail(file, line, func, "gzdopen")) return NULL;
    return gzdopen(fd, mode);
}

void fault_arm(uint64_t n)
{
    __atomic_store_n(&fail_at, 0, __ATOMIC_SEQ_CST);
    __atomic_store_n(&calls, 0, __ATOMIC_SEQ_CST);
    __atomic_store_n(&injected, -1, __ATOMIC_SEQ_CST);
    __atomic_store_n(&fail_at, n, __ATOMIC_SEQ_CST);
}

uint64_t fault_calls(void) { return __atomic_load_n(&calls, __ATOMIC_SEQ_CST); }
int64_t fault_live(void) { return __atomic_load_n(&live, __ATOMIC_SEQ_CST); }
int fault_injected_site(void) { return __atomic_load_n(&injected, __ATOMIC_SEQ_CST); }

int fault_num_sites(void)
{
    int n;
    pthread_mutex_lock(&site_lock);
    n = num_sites;
    pthread_mutex_unlock(&site_lock);
    return n;
}

const char *fault_site_name(int s) { return s >= 0 && s < fault_num_sites() ? sites[s].name : "?"; }

uint64_t fault_site_calls(int s)
{
    uint64_t n = 0;
    pthread_mutex_lock(&site_lock);
    if (s >= 0 && s < num_sites) n = sites[s].calls;
    pthread_mutex_unlock(&site_lock);
    return n;
}
