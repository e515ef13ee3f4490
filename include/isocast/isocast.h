/*
 * isocast.h - public API of libisocast, an isosurface ray tracer for 3D scalar volumes.
 *
 * Stability: every declaration here is stable ABI within one soname.
 * Conventions: functions that can fail return isocast_status (0 = ISOCAST_OK, < 0 =
 * failure; treat any negative value you do not know as failure); results are
 * written through `out` parameters, which are set to NULL (or zero) on failure.
 * The detail of the last failure on the calling thread is in
 * isocast_last_error_message().
 *
 * Threading contract
 *  - Volumes and indices are immutable after creation; any number of threads
 *    may use them, and any number of renderers may share one index.
 *  - retain/release of every handle are thread-safe.
 *  - Renderer functions may be called from any thread; calls on one renderer
 *    are serialised internally.  One frame per renderer is in flight at a time;
 *    render() while one is running fails with ISOCAST_ERR_INVALID_OPERATION.
 *  - A renderer owns a persistent pool of pthreads (created on its first frame,
 *    resized when ISOCAST_PARAM_NUM_THREADS changes, joined on the last release).
 *    No global thread pool, no signal handlers, no process-wide state.
 *  - Frame callbacks run on a library thread, one at a time per renderer, and
 *    never while the library holds an internal lock.
 *
 * Coordinates: sample (i,j,k) of a volume sits at world point
 * origin + (i,j,k) * spacing.  The isosurface is the boundary of the closed
 * solid f >= isovalue of the trilinear interpolant of the samples.
 *
 * Names: functions isocast_<object>_<verb>, types isocast_<noun>, macros and
 * enumerators ISOCAST_<TYPE>_<NAME>.  Enumerators whose prefix is not their
 * type's name, kept as released: ISOCAST_OK and ISOCAST_ERR_* (isocast_status),
 * ISOCAST_SCALAR_* (isocast_scalar_type), ISOCAST_GEN_* (isocast_generator),
 * ISOCAST_MODE_* (isocast_render_mode), ISOCAST_NORMAL_* (isocast_normal_method),
 * ISOCAST_INTERSECT_* (isocast_intersect_method), ISOCAST_FRAME_*
 * (isocast_frame_event).
 *
 * Tiers: everything here is stable ABI.  The parameters' "tuning tier" (the
 * hybrid method's knobs, the intersection method and steps) is stable too,
 * but most applications never set it, and its defaults follow measurements.
 * Each function says the release that added it ("Since 0.1").
 */
#ifndef ISOCAST_H
#define ISOCAST_H

#include <stddef.h>
#include <stdint.h>
#include <isocast/isocast_version.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ==== Export macro: hidden by default, exported only through ISOCAST_API ==== */
#if defined(ISOCAST_STATIC)
#  define ISOCAST_API
#elif defined(_WIN32) || defined(__CYGWIN__)
#  if defined(ISOCAST_BUILDING_LIBRARY)
#    define ISOCAST_API __declspec(dllexport)
#  else
#    define ISOCAST_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) && __GNUC__ >= 4
#  define ISOCAST_API __attribute__((visibility("default")))
#else
#  define ISOCAST_API
#endif

/* ==== Status codes: the numbers are ABI and are never reused ============== */
typedef enum isocast_status {
    ISOCAST_OK                    =  0,
    ISOCAST_ERR_INVALID_ARGUMENT  = -1,  /* NULL pointer, out-of-range value    */
    ISOCAST_ERR_OUT_OF_MEMORY     = -2,
    ISOCAST_ERR_INVALID_OPERATION = -3,  /* wrong state, e.g. frame in flight   */
    ISOCAST_ERR_UNSUPPORTED       = -4,  /* unknown parameter, type, encoding   */
    ISOCAST_ERR_IO                = -5,  /* cannot open, read or write a file   */
    ISOCAST_ERR_CANCELLED         = -6,  /* the frame was cancelled             */
    ISOCAST_ERR_TIMEOUT           = -7,  /* isocast_renderer_wait timed out     */
    ISOCAST_ERR_ABI_MISMATCH      = -8,  /* bad size field in a versioned struct */
    ISOCAST_ERR_FORMAT            = -9,  /* malformed or inconsistent file      */
    ISOCAST_ERR_INTERNAL          = -99
} isocast_status;

/* Static string such as "ISOCAST_ERR_IO"; never NULL, never freed.  Since 0.1. */
ISOCAST_API const char *isocast_status_name(isocast_status status);
/* Detail of the last failure on the calling thread, "" if none.  Valid until
 * the next failing isocast_* call on the same thread.  Never freed by the
 * caller.  Since 0.1.                                                       */
ISOCAST_API const char *isocast_last_error_message(void);

/* Runtime version; compare with ISOCAST_VERSION_NUMBER from the header.  Since 0.1. */
ISOCAST_API uint32_t    isocast_version_number(void);
ISOCAST_API const char *isocast_version_string(void);

/* ==== Handles: opaque and reference counted ================================
 * create/build return a handle with one reference owned by the caller.
 * retain adds one and returns its argument; release drops one (NULL: no-op).
 * A child keeps its parent alive: index -> volume, renderer -> index, and a
 * frame in flight -> renderer.  retain/release are thread-safe.             */
typedef struct isocast_volume   isocast_volume;
typedef struct isocast_index    isocast_index;
typedef struct isocast_renderer isocast_renderer;

/* ==== Plain value types: frozen forever =================================== */
typedef struct isocast_vec3f { float x, y, z; } isocast_vec3f;

typedef enum isocast_scalar_type {
    ISOCAST_SCALAR_U8  = 1,
    ISOCAST_SCALAR_U16 = 2,
    ISOCAST_SCALAR_I16 = 3,
    ISOCAST_SCALAR_F32 = 4,
    ISOCAST_SCALAR_F64 = 5
} isocast_scalar_type;

/* Bytes per sample of a scalar type; 0 for an unknown type.  Since 0.1. */
ISOCAST_API size_t isocast_scalar_size(isocast_scalar_type type);

/* Versioned structs: initialise with their _INIT macro, which sets .size (in
 * C++, >= C++11, the macro is a value-initialising lambda).  The library reads
 * the first .size bytes of a caller's struct and treats missing trailing
 * fields as zero; the reserved words are optional, so a struct that ends
 * before them (the layout of the first version) is accepted as well.        */

/* True if a library-provided struct is new enough to contain `field`.       */
#define ISOCAST_HAS_FIELD(ptr, type, field) \
    ((ptr)->size >= offsetof(type, field) + sizeof(((type *)0)->field))

/* ==== Volume ===============================================================
 * Immutable after creation; may be used from any number of threads.
 * Samples are x-fastest: sample (x,y,z) is element x + dims[0]*(y + dims[1]*z).
 * Non-finite samples (NaN, Inf) are allowed: every cell touching one is empty. */
typedef void (*isocast_release_fn)(void *user_data, const void *data);

/* Versioned descriptor.  Zero means "default" for every field.  Initialise
 * with ISOCAST_VOLUME_DESC_INIT (sets .size).  Fields are only ever appended.  */
typedef struct isocast_volume_desc {
    size_t              size;        /* sizeof(isocast_volume_desc) as the caller knows it */
    uint32_t            dims[3];     /* samples along x, y, z; each >= 1         */
    isocast_scalar_type type;
    isocast_vec3f       spacing;     /* world units per voxel; 0 => 1            */
    isocast_vec3f       origin;      /* world position of sample (0,0,0)         */
    const void         *data;        /* native-endian samples, x fastest         */
    size_t              data_size;   /* bytes readable at data                   */
    /* Borrow instead of copy: when release_fn is set the library keeps `data`
     * (reads it in place, it must stay unchanged) and calls
     * release_fn(release_user_data, data) exactly once, on any thread, after
     * the last reference to the volume is gone.  Otherwise the data is copied
     * during isocast_volume_create, into the library's bricked layout.       */
    isocast_release_fn  release_fn;
    void               *release_user_data;
    uint64_t            reserved[4]; /* must be zero                             */
} isocast_volume_desc;

#ifdef __cplusplus
#  define ISOCAST_VOLUME_DESC_INIT ([] { isocast_volume_desc init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_VOLUME_DESC_INIT { .size = sizeof(isocast_volume_desc) }
#endif

/* Errors: INVALID_ARGUMENT (NULL, dims, data_size, a spacing that is not
 * positive and finite, an origin or far corner origin + (dims-1) * spacing
 * that is not finite), UNSUPPORTED (type),
 * ABI_MISMATCH (size field), OUT_OF_MEMORY.  On failure release_fn is not
 * called: the caller still owns data.  Since 0.1.                          */
ISOCAST_API isocast_status  isocast_volume_create(isocast_volume **out, const isocast_volume_desc *desc);
/* Since 0.1. */
ISOCAST_API isocast_volume *isocast_volume_retain(isocast_volume *volume);
ISOCAST_API void            isocast_volume_release(isocast_volume *volume);

typedef enum isocast_endian {
    ISOCAST_ENDIAN_NATIVE = 0,
    ISOCAST_ENDIAN_LITTLE = 1,
    ISOCAST_ENDIAN_BIG    = 2
} isocast_endian;

/* A headerless file of samples, x fastest.  The file must hold at least
 * header_offset + dims product * sample size bytes (else ISOCAST_ERR_FORMAT).  */
typedef struct isocast_raw_desc {
    size_t              size;        /* sizeof(isocast_raw_desc)                 */
    const char         *path;
    uint32_t            dims[3];
    isocast_scalar_type type;
    isocast_endian      endian;
    uint64_t            header_offset; /* bytes skipped at the start of the file */
    isocast_vec3f       spacing;     /* 0 => 1                                   */
    isocast_vec3f       origin;
    uint64_t            reserved[4]; /* must be zero                             */
} isocast_raw_desc;

#ifdef __cplusplus
#  define ISOCAST_RAW_DESC_INIT ([] { isocast_raw_desc init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_RAW_DESC_INIT { .size = sizeof(isocast_raw_desc) }
#endif

/* Errors: IO (cannot open/read, not a regular file), FORMAT (file too short),
 * INVALID_ARGUMENT, UNSUPPORTED, OUT_OF_MEMORY.  Since 0.1.                  */
ISOCAST_API isocast_status isocast_volume_load_raw(isocast_volume **out, const isocast_raw_desc *desc);

/* NRRD: attached (.nrrd) or detached header (.nhdr + data file), 3
 * dimensions, types uchar/ushort/short/float/double (and their aliases),
 * encodings raw and gzip, either endianness, spacings or space directions
 * (geometry as described for isocast_volume_load below).  A detached data
 * file may be any path (absolute, or relative to the header's directory);
 * isocast_volume_load with ISOCAST_LOAD_CONFINE_DATA_FILES restricts it.
 * Errors: IO (cannot open or read, not a regular file), FORMAT (bad header,
 * sizes over the limits, size mismatch, truncated data), UNSUPPORTED
 * (encoding, type, dimension), OUT_OF_MEMORY.  Since 0.1.                   */
ISOCAST_API isocast_status isocast_volume_load_nrrd(isocast_volume **out, const char *path);

/* ---- Volume files of any supported format (since 0.2) ----------------------
 * isocast_volume_load reads NRRD, NIfTI-1 and MetaImage files, telling them
 * apart by their content (magic bytes; the extension only breaks a tie):
 *  - NRRD: as isocast_volume_load_nrrd.
 *  - NIfTI-1 (.nii, .nii.gz, .hdr + .img; either byte order): datatypes u8,
 *    i16, u16, f32, f64 as they are; i8 is read as i16 and i32/u32 as f64
 *    (exact).  dim[0] is 3, or 4..7 with every extra dim 1.  scl_slope !=
 *    0 (other than slope 1 with inter 0) is applied: the volume holds
 *    slope * v + inter as f64 for i32/u32/f64 files, f32 otherwise.
 *    Geometry from the sform (sform_code > 0), else the qform (qform_code >
 *    0), else pixdim alone (origin 0).
 *  - MetaImage (.mha, .mhd + data file): NDims 3, one channel, MET_UCHAR,
 *    MET_USHORT, MET_SHORT, MET_FLOAT, MET_DOUBLE as they are, MET_CHAR as
 *    i16, MET_INT/MET_UINT as f64; CompressedData (zlib or gzip); either
 *    byte order; ElementDataFile LOCAL or a file relative to the header.
 * Geometry: an axis-aligned file keeps its world coordinates exactly: an axis
 * that runs along -world is reversed on reading (spacing stays positive, the
 * origin moves to the other end; ISOCAST_VOLUME_AXES_FLIPPED).  A rotated,
 * sheared or permuted grid keeps its samples in file order with the axis
 * lengths as spacing and the file's origin (ISOCAST_VOLUME_ORIENTATION_DROPPED).
 * Coordinates stay in the file's own space and units (NIfTI: RAS+, usually
 * mm; MetaImage: as written, LPS for ITK).                                    */
typedef enum isocast_file_format {
    ISOCAST_FORMAT_AUTO      = 0,  /* load: tell from the file; info: not read from a file */
    ISOCAST_FORMAT_NRRD      = 1,
    ISOCAST_FORMAT_NIFTI     = 2,  /* NIfTI-1                                   */
    ISOCAST_FORMAT_METAIMAGE = 3,
    ISOCAST_FORMAT_RAW       = 4   /* info only: isocast_volume_load_raw         */
} isocast_file_format;

typedef enum isocast_load_flag {
    /* Data files named by a header (NRRD "data file", MetaImage
     * ElementDataFile) must lie inside the header's directory: no absolute
     * names, no ".." components, and no symbolic link leading out of it
     * (checked on the resolved path).  Refusals are ISOCAST_ERR_IO.          */
    ISOCAST_LOAD_CONFINE_DATA_FILES = 1 << 0
} isocast_load_flag;

typedef struct isocast_load_desc {
    size_t              size;        /* sizeof(isocast_load_desc)                */
    isocast_file_format format;      /* 0: tell from the file                    */
    uint32_t            flags;       /* isocast_load_flag bits; others must be 0 */
    uint64_t            reserved[4]; /* must be zero                             */
} isocast_load_desc;

#ifdef __cplusplus
#  define ISOCAST_LOAD_DESC_INIT ([] { isocast_load_desc init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_LOAD_DESC_INIT { .size = sizeof(isocast_load_desc) }
#endif

/* Bits of isocast_volume_info.flags: what loading did to fit the file into a
 * volume.                                                                    */
typedef enum isocast_volume_flag {
    ISOCAST_VOLUME_ORIENTATION_DROPPED = 1 << 0, /* rotation/shear/permutation dropped */
    ISOCAST_VOLUME_AXES_FLIPPED        = 1 << 1, /* an axis reversed to keep spacing > 0 */
    ISOCAST_VOLUME_VALUES_SCALED       = 1 << 2, /* NIfTI scl_slope/scl_inter applied   */
    ISOCAST_VOLUME_TYPE_CONVERTED      = 1 << 3  /* file type != volume type (i8, i32,
                                                    u32, or scaled values)             */
} isocast_volume_flag;

/* desc may be NULL (tell the format, no flags).  Every file, header or data,
 * must be a regular file (a FIFO or device is ISOCAST_ERR_IO, never read).
 * Errors: IO, FORMAT (malformed or truncated file), UNSUPPORTED (a format,
 * type, encoding or dimension isocast cannot hold, or a file no format
 * recognises), INVALID_ARGUMENT (NULL, unknown format or flag, RAW),
 * ABI_MISMATCH, OUT_OF_MEMORY.  Since 0.2.                                   */
ISOCAST_API isocast_status isocast_volume_load(isocast_volume **out, const char *path,
                                               const isocast_load_desc *desc);

/* Built-in procedural volumes, deterministic for a given desc. */
typedef enum isocast_generator {
    ISOCAST_GEN_MARSCHNER_LOBB  = 1, /* fM = 6, alpha = 0.25 on [-1,1]^3; iso 0.5   */
    ISOCAST_GEN_SPHERE          = 2, /* R - |p - c| in voxels; iso 0                */
    ISOCAST_GEN_TORUS           = 3, /* r - distance to the core circle; iso 0      */
    ISOCAST_GEN_NESTED_SPHERES  = 4, /* 1 - |p - c| / R: each isovalue a sphere     */
    ISOCAST_GEN_TURBULENCE      = 5, /* mixing layer: noise-displaced plane, 8-bit  */
    ISOCAST_GEN_HEAD_PHANTOM    = 6  /* CT-like head, u16 values 0..~2100: skin 500,
                                        bone 1500 (since 0.2)                       */
} isocast_generator;

typedef struct isocast_generator_desc {
    size_t              size;        /* sizeof(isocast_generator_desc)           */
    isocast_generator   generator;
    uint32_t            dims[3];     /* samples per axis; 0 => 64               */
    isocast_scalar_type type;        /* 0 => the generator's natural type:
                                        F32, U8 for TURBULENCE, U16 for
                                        HEAD_PHANTOM.  Integer
                                        types scale the natural range.          */
    uint64_t            seed;        /* used by TURBULENCE and HEAD_PHANTOM      */
    double              params[4];   /* generator-specific, 0 => default (see
                                        the README's generator table)           */
    uint32_t            num_threads; /* 0 => all CPUs                           */
    uint32_t            reserved32;
    uint64_t            reserved[3]; /* must be zero                             */
} isocast_generator_desc;

#ifdef __cplusplus
#  define ISOCAST_GENERATOR_DESC_INIT ([] { isocast_generator_desc init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_GENERATOR_DESC_INIT { .size = sizeof(isocast_generator_desc) }
#endif

/* Errors: INVALID_ARGUMENT, UNSUPPORTED, OUT_OF_MEMORY.  Since 0.1. */
ISOCAST_API isocast_status isocast_volume_generate(isocast_volume **out, const isocast_generator_desc *desc);

typedef struct isocast_volume_info {
    size_t              size;        /* set by the caller: sizeof(isocast_volume_info) */
    uint32_t            dims[3];
    isocast_scalar_type type;
    isocast_vec3f       spacing;
    isocast_vec3f       origin;
    double              value_min;   /* over finite samples; NaN if none          */
    double              value_max;
    double              suggested_isovalue; /* generators; NaN otherwise          */
    uint64_t            sample_bytes;       /* memory held for the samples        */
    uint32_t            borrowed;           /* 1 if read in place from the caller */
    uint32_t            nonfinite_count;    /* NaN/Inf samples (saturating)       */
    /* since 0.2 (check with ISOCAST_HAS_FIELD): */
    uint32_t            flags;              /* isocast_volume_flag bits           */
    isocast_file_format format;             /* the file it was read from; 0: none */
} isocast_volume_info;

#ifdef __cplusplus
#  define ISOCAST_VOLUME_INFO_INIT ([] { isocast_volume_info init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_VOLUME_INFO_INIT { .size = sizeof(isocast_volume_info) }
#endif

/* Fills the first out->size bytes of *out.  Errors: INVALID_ARGUMENT,
 * ABI_MISMATCH.  Since 0.1.                                                 */
ISOCAST_API isocast_status isocast_volume_get_info(const isocast_volume *volume, isocast_volume_info *out);
/* One sample as a double.  Errors: INVALID_ARGUMENT (NULL, out of range).  Since 0.1. */
ISOCAST_API isocast_status isocast_volume_get_value(const isocast_volume *volume, uint32_t x,
                                                    uint32_t y, uint32_t z, double *out);

/* ==== Index =================================================================
 * The acceleration structure of the paper: the cells cut into blocks of
 * block_size^3, a min/max octree per block down to 2x2x2 cells, and a BONO
 * tree over the blocks.  Immutable once built; serves every isovalue.       */
typedef struct isocast_index_desc {
    size_t   size;          /* sizeof(isocast_index_desc)                        */
    uint32_t block_size;    /* cells per block edge: 4 or 8; 0 => 4              */
    uint32_t num_threads;   /* 0 => all CPUs                                     */
    uint64_t reserved[4];   /* must be zero                                      */
} isocast_index_desc;

#ifdef __cplusplus
#  define ISOCAST_INDEX_DESC_INIT ([] { isocast_index_desc init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_INDEX_DESC_INIT { .size = sizeof(isocast_index_desc) }
#endif

/* desc may be NULL (defaults).  Errors: INVALID_ARGUMENT, ABI_MISMATCH,
 * OUT_OF_MEMORY.  The index retains the volume.  Since 0.1.                 */
ISOCAST_API isocast_status isocast_index_build(isocast_index **out, isocast_volume *volume,
                                               const isocast_index_desc *desc);
/* Since 0.1. */
ISOCAST_API isocast_index *isocast_index_retain(isocast_index *index);
ISOCAST_API void           isocast_index_release(isocast_index *index);

typedef struct isocast_index_info {
    size_t   size;            /* set by the caller                                */
    uint32_t block_size;
    uint32_t blocks[3];       /* blocks per axis                                  */
    uint64_t num_blocks;
    uint64_t num_bono_nodes;  /* interior BONO nodes (the blocks are its leaves)  */
    uint32_t bono_depth;
    uint32_t reserved32;
    uint64_t index_bytes;     /* the index's own memory, samples excluded         */
    uint64_t sample_bytes;    /* the volume's sample memory                       */
    double   build_ms;        /* wall time of isocast_index_build                 */
} isocast_index_info;

#ifdef __cplusplus
#  define ISOCAST_INDEX_INFO_INIT ([] { isocast_index_info init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_INDEX_INFO_INIT { .size = sizeof(isocast_index_info) }
#endif

/* Fills the first out->size bytes of *out.  Errors: INVALID_ARGUMENT,
 * ABI_MISMATCH.  Since 0.1.                                                 */
ISOCAST_API isocast_status isocast_index_get_info(const isocast_index *index, isocast_index_info *out);

/* ==== Ray queries ===========================================================
 * Where caller-given rays meet an isosurface, with no renderer: for picking,
 * measurement, and other renderers (path tracers, game engines), the way
 * they call a BVH library.  The rays go through the index's standard
 * traversal, so a query returns exactly the hit a renderer frame finds for
 * the same world ray (DEPTH is its t as a float, CELL its cell).  Stateless
 * and thread-safe: any number of threads may query one index at once.     */
typedef struct isocast_query_desc {
    size_t   size;          /* sizeof(isocast_query_desc)                         */
    double   isovalue;
    int32_t  accuracy;      /* isocast_accuracy; 0 => BALANCED                    */
    int32_t  precision;     /* isocast_precision; 0 => FLOAT                      */
    int32_t  normal_method; /* isocast_normal_method; 0 => CENTRAL                */
    uint32_t flags;         /* ISOCAST_QUERY_* bits                                */
    uint64_t reserved[4];   /* must be zero                                       */
} isocast_query_desc;

#ifdef __cplusplus
#  define ISOCAST_QUERY_DESC_INIT ([] { isocast_query_desc init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_QUERY_DESC_INIT { .size = sizeof(isocast_query_desc) }
#endif

typedef enum isocast_query_flag {
    ISOCAST_QUERY_ANY_HIT    = 1 << 0,  /* occlusion: whether some crossing lies in
                                           [tnear, tfar]; t is a crossing, not
                                           refined, and no normal is computed    */
    ISOCAST_QUERY_NO_NORMALS = 1 << 1   /* skip the normals (cheaper)            */
} isocast_query_flag;

/* A world ray o + t d for t in [tnear, tfar]; d need not be unit length (t
 * is then in units of |d|).  Plain value type: frozen.                     */
typedef struct isocast_ray {
    double org[3], dir[3];
    double tnear, tfar;
} isocast_ray;

/* What a ray met.  Plain value type: frozen.                               */
typedef struct isocast_ray_hit {
    double   t;             /* the first crossing; INFINITY: none               */
    double   error;         /* bound on |t - the crossing's true t| from the
                               solver's bracket (tight at EXACT; FAST may have
                               missed an earlier pair of crossings in a cell)  */
    uint64_t cell;          /* linear index x + cx*(y + cy*z) of the hit cell
                               (cx = dims[0]-1, ...); UINT64_MAX: none          */
    float    normal[3];     /* unit world normal facing against dir; 0: none    */
    uint32_t reserved32;
} isocast_ray_hit;

/* Traces count rays against desc's isovalue.  Errors: INVALID_ARGUMENT
 * (NULL with count > 0, a bad level, precision or normal method, a
 * non-finite isovalue), ABI_MISMATCH.  A ray with non-finite or zero
 * direction, or an empty [tnear, tfar], simply has no hit.  Since 0.2.      */
ISOCAST_API isocast_status isocast_index_intersect(const isocast_index *index, const isocast_query_desc *desc,
                                                   const isocast_ray *rays, isocast_ray_hit *hits, size_t count);

/* ==== Renderer ==============================================================
 * Thread safety: all renderer functions may be called from any thread; they
 * are serialised internally.  At most one frame per renderer is in flight.
 * The getters take non-const handles: they lock the renderer, and a const
 * added to a released function's parameter is a change abidiff reports.    */

/* Errors: INVALID_ARGUMENT, OUT_OF_MEMORY.  The renderer retains the index.
 * Since 0.1.                                                                */
ISOCAST_API isocast_status    isocast_renderer_create(isocast_renderer **out, isocast_index *index);
/* Since 0.1. */
ISOCAST_API isocast_renderer *isocast_renderer_retain(isocast_renderer *r);
/* Drops one reference.  A frame in flight holds a reference of its own, so
 * the last caller reference may go at any time, even from the frame
 * callback: release does not cancel the frame (cancel first for that); the
 * frame runs to its end, its DONE event is delivered, and the renderer is
 * freed after the DONE callback returns.  Like every renderer function,
 * wait() needs a reference of the caller's own for the whole call: a thread
 * that waits while another thread or the callback may drop the last other
 * reference retains before waiting and releases after.  Since 0.1.         */
ISOCAST_API void              isocast_renderer_release(isocast_renderer *r);

/* ==== Parameters ============================================================
 * Enum-keyed and typed; new ones are only ever appended.  The first group is
 * what applications set; the tuning tier below it holds the research knobs
 * of the paper's method (safe to leave at their defaults, which may change
 * between releases as measurements do; their ids and ranges stay).        */
typedef enum isocast_param {
    ISOCAST_PARAM_ISOVALUE          = 1,  /* float or double; default: the volume's
                                             suggested isovalue, else the middle of
                                             its range                             */
    ISOCAST_PARAM_IMAGE_WIDTH       = 2,  /* int, pixels, 1..16384, default 512     */
    ISOCAST_PARAM_IMAGE_HEIGHT      = 3,  /* int, pixels, 1..16384, default 512     */
    ISOCAST_PARAM_NUM_THREADS       = 4,  /* int, 0 = online CPUs (default), <= 256 */
    ISOCAST_PARAM_RENDER_MODE       = 5,  /* int, isocast_render_mode; default HYBRID
                                             (faster in every measured scene, the
                                             same hits as STANDARD)                */
    ISOCAST_PARAM_CHANNELS          = 6,  /* int, bitmask of isocast_channel_bit;
                                             default COLOR | DEPTH                 */

    ISOCAST_PARAM_CAMERA_EYE        = 16, /* vec3, world                           */
    ISOCAST_PARAM_CAMERA_TARGET     = 17, /* vec3, world                           */
    ISOCAST_PARAM_CAMERA_UP         = 18, /* vec3, world                           */
    ISOCAST_PARAM_CAMERA_FOVY       = 19, /* float, degrees, (0, 180), default 30  */
    ISOCAST_PARAM_CAMERA_PROJECTION = 20, /* int, isocast_projection               */
    ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT = 21, /* float, world units the image height
                                               spans in orthographic mode (> 0)    */

    ISOCAST_PARAM_NORMAL_METHOD     = 40, /* int, isocast_normal_method            */
    ISOCAST_PARAM_SURFACE_COLOR     = 41, /* vec3, linear 0..1, default (0.9,0.85,0.75) */
    ISOCAST_PARAM_BACKGROUND_COLOR  = 42, /* vec3, 0..1, default (0,0,0), alpha 0   */
    ISOCAST_PARAM_AMBIENT           = 43, /* float, 0..1, default 0.1              */
    ISOCAST_PARAM_ACCURACY          = 44, /* int, isocast_accuracy: sets METHOD and
                                             STEPS; default BALANCED               */
    ISOCAST_PARAM_PRECISION         = 47, /* int, isocast_precision, default DOUBLE */

    /* Effects: each is off unless set (see isocast_renderer_get_plan).       */
    ISOCAST_PARAM_SPECULAR          = 48, /* float, Blinn-Phong strength, 0 = off   */
    ISOCAST_PARAM_SHININESS         = 49, /* float, exponent, default 32           */
    ISOCAST_PARAM_AO_SAMPLES        = 50, /* int, 0 = off, else 1..256 rays per hit */
    ISOCAST_PARAM_AO_RADIUS         = 51, /* float, world length of AO rays (> 0)  */
    ISOCAST_PARAM_AO_SEED           = 52, /* int, seed of the stratified AO rays   */
    ISOCAST_PARAM_MAX_LAYERS        = 53, /* int, 1..16: translucent layers composited
                                             front to back, default 4              */
    ISOCAST_PARAM_CLIP_BOX          = 54, /* int, 1 = clip to CLIP_BOX_MIN..MAX      */
    ISOCAST_PARAM_CLIP_BOX_MIN      = 55, /* vec3, world                           */
    ISOCAST_PARAM_CLIP_BOX_MAX      = 56, /* vec3, world                           */
    ISOCAST_PARAM_CLIP_CAP          = 57, /* int, 1 (default) = show the cut face of
                                             the solid where a clip cuts it        */
    ISOCAST_PARAM_FOG_START         = 58, /* float, world distance where depth cueing
                                             starts; off unless FOG_END > FOG_START */
    ISOCAST_PARAM_FOG_END           = 59, /* float, world distance of full fog      */
    ISOCAST_PARAM_FOG_COLOR         = 60, /* vec3, 0..1                             */
    ISOCAST_PARAM_BACKGROUND_BOTTOM = 61, /* vec3: with BACKGROUND_GRADIENT 1 the
                                             background runs from BACKGROUND_COLOR at
                                             the top to this at the bottom         */
    ISOCAST_PARAM_BACKGROUND_GRADIENT = 62, /* int, 0 (default) or 1: an opaque
                                              gradient (alpha 255) behind the surfaces */

    /* ---- tuning tier: the method's knobs (docs/performance.md) ---------- */
    ISOCAST_PARAM_TILE_SIZE         = 7,  /* int, 8 or 16; 0 = the mode's default
                                             (16 standard, 8 hybrid)               */
    ISOCAST_PARAM_HYBRID_K          = 8,  /* int, 1..1024: blocks per packet list,
                                             default 16                            */
    ISOCAST_PARAM_HYBRID_PACKET     = 9,  /* int, 1, 2 or 4: packet edge in pixels,
                                             default 2                             */
    ISOCAST_PARAM_HYBRID_ADAPTIVE   = 10, /* int, 0 off, 1 auto (default): list
                                             half-size blocks in close views       */
    ISOCAST_PARAM_TILE_CURVE        = 11, /* int, isocast_curve: order of the hybrid
                                             Phase II tiles, default Z-order        */
    ISOCAST_PARAM_SCHEDULE          = 12, /* int, isocast_schedule: how the hybrid
                                             Phase II work is shared by threads     */
    ISOCAST_PARAM_INTERSECT_METHOD  = 45, /* int, isocast_intersect_method (ACCURACY
                                             names the useful pairs)              */
    ISOCAST_PARAM_INTERSECT_STEPS   = 46  /* int, 0..64: refinement steps; 0 = until
                                             the bracket is a few ulps wide        */
} isocast_param;

typedef enum isocast_render_mode {
    ISOCAST_MODE_STANDARD = 1,  /* one ray per pixel through the BONO and block octrees */
    ISOCAST_MODE_HYBRID   = 2   /* Wang & JaJa: Phase I packet lists, Phase II casting */
} isocast_render_mode;

typedef enum isocast_projection {
    ISOCAST_PROJECTION_PERSPECTIVE  = 1,
    ISOCAST_PROJECTION_ORTHOGRAPHIC = 2
} isocast_projection;

typedef enum isocast_normal_method {
    ISOCAST_NORMAL_CENTRAL   = 1, /* central differences of the interpolant, h = 1/2 */
    ISOCAST_NORMAL_FORWARD   = 2, /* forward differences of the interpolant, h = 1 (the paper) */
    ISOCAST_NORMAL_ANALYTIC  = 3, /* gradient of the trilinear interpolant in the hit cell */
    ISOCAST_NORMAL_INTERP_CD = 4  /* central differences at the cell's vertices, interpolated */
} isocast_normal_method;

/* Named accuracy levels (see docs/accuracy.md for what each costs and misses):
 * FAST = Neubauer with 1 step (misses two crossings in one cell),
 * BALANCED = Marmitt extrema isolation + 2 regula falsi steps,
 * EXACT = isolation iterated until the bracket is a few ulps wide.           */
typedef enum isocast_accuracy {
    ISOCAST_ACCURACY_FAST     = 1,
    ISOCAST_ACCURACY_BALANCED = 2,
    ISOCAST_ACCURACY_EXACT    = 3
} isocast_accuracy;

/* The solve runs in float after the isovalue is subtracted from the corners
 * in double (FLOAT), or entirely in double (DOUBLE, the default since 0.2;
 * FLOAT was the default of 0.1).                                             */
typedef enum isocast_precision {
    ISOCAST_PRECISION_FLOAT  = 1,
    ISOCAST_PRECISION_DOUBLE = 2
} isocast_precision;

/* Values of the tuning tier's parameters. */
typedef enum isocast_schedule {
    ISOCAST_SCHEDULE_GROUPS  = 0, /* the paper: weighted W/2, W/4, ... groups (default) */
    ISOCAST_SCHEDULE_STATIC  = 1, /* baseline: p equal contiguous bands of rows        */
    ISOCAST_SCHEDULE_DYNAMIC = 2  /* baseline: one tile at a time, dynamically         */
} isocast_schedule;

typedef enum isocast_curve {
    ISOCAST_CURVE_MORTON  = 0,
    ISOCAST_CURVE_HILBERT = 1
} isocast_curve;

typedef enum isocast_intersect_method {
    ISOCAST_INTERSECT_LINEAR   = 1, /* secant between the cell's entry and exit values */
    ISOCAST_INTERSECT_NEUBAUER = 2, /* repeated linear interpolation, STEPS times        */
    ISOCAST_INTERSECT_MARMITT  = 3  /* extrema isolation, then STEPS regula falsi steps  */
} isocast_intersect_method;

/* Unknown parameter or wrong type: ISOCAST_ERR_UNSUPPORTED.  Out of range:
 * ISOCAST_ERR_INVALID_ARGUMENT.  Values are staged; isocast_renderer_render()
 * takes a snapshot, so changing them during a frame affects only the next.
 * Changing any parameter never rebuilds the index.  Since 0.1.             */
ISOCAST_API isocast_status isocast_renderer_set_int(isocast_renderer *r, isocast_param p, int32_t value);
ISOCAST_API isocast_status isocast_renderer_set_float(isocast_renderer *r, isocast_param p, float value);
ISOCAST_API isocast_status isocast_renderer_set_double(isocast_renderer *r, isocast_param p, double value);
ISOCAST_API isocast_status isocast_renderer_set_vec3(isocast_renderer *r, isocast_param p, isocast_vec3f value);
ISOCAST_API isocast_status isocast_renderer_get_int(isocast_renderer *r, isocast_param p, int32_t *out);
ISOCAST_API isocast_status isocast_renderer_get_float(isocast_renderer *r, isocast_param p, float *out);
ISOCAST_API isocast_status isocast_renderer_get_double(isocast_renderer *r, isocast_param p, double *out);
ISOCAST_API isocast_status isocast_renderer_get_vec3(isocast_renderer *r, isocast_param p, isocast_vec3f *out);
/* The vec3 parameters in double precision: the renderer keeps doubles, and a
 * camera near a volume placed far from the world origin needs them (a float
 * eye at 1e6 moves in steps of 1/16).  value and out hold 3 doubles.
 * Errors as the float versions.
 * Since 0.2.                                                                */
ISOCAST_API isocast_status isocast_renderer_set_vec3d(isocast_renderer *r, isocast_param p, const double *value);
ISOCAST_API isocast_status isocast_renderer_get_vec3d(isocast_renderer *r, isocast_param p, double *out);

/* The type of a parameter's value and its documented range, for bindings and
 * user interfaces.  type is the setter to call (FLOAT: set_float or
 * set_double).  For an int enumeration min and max are its first and last
 * value; for a bitmask (CHANNELS) max is the mask of every known bit; a
 * bound may be exclusive (FOVY is in (0, 180)) or infinite.  min and max
 * may be NULL.  Errors: INVALID_ARGUMENT (type is NULL), UNSUPPORTED
 * (unknown parameter).  Since 0.2.                                          */
typedef enum isocast_param_type {
    ISOCAST_PARAM_TYPE_INT   = 1,
    ISOCAST_PARAM_TYPE_FLOAT = 2,
    ISOCAST_PARAM_TYPE_VEC3  = 3
} isocast_param_type;

ISOCAST_API isocast_status isocast_param_info(isocast_param param, isocast_param_type *type, double *min,
                                              double *max);

/* The paper's test views: the eye on a sphere around the volume centre at
 * zenith phi and azimuth theta (degrees; z is the zenith axis), looking at the
 * centre, perspective with a 30 degree field of view.  zoom 1 frames the whole
 * volume (Far); zoom 4 is the paper's Close view (16:1 in area).  Sets
 * CAMERA_EYE, TARGET, UP, FOVY and PROJECTION.  Errors: INVALID_ARGUMENT.
 * Since 0.1.                                                                */
ISOCAST_API isocast_status isocast_renderer_set_orbit(isocast_renderer *r, float phi_deg,
                                                      float theta_deg, float zoom);

/* ==== Scene: lights, isosurfaces, clip planes ================================
 * Arrays are passed with their element size (sizeof as the caller knows it),
 * so their structs can grow like the descriptors.  Values are staged like
 * parameters.  The default scene is one isosurface (ISOVALUE, SURFACE_COLOR)
 * lit by one headlight without shadows.                                      */
typedef enum isocast_light_type {
    ISOCAST_LIGHT_HEADLIGHT   = 1,   /* from the eye, along each ray            */
    ISOCAST_LIGHT_DIRECTIONAL = 2,   /* vector: the direction the light travels */
    ISOCAST_LIGHT_POINT       = 3    /* vector: the light's world position      */
} isocast_light_type;

typedef struct isocast_light {
    isocast_light_type type;
    isocast_vec3f      vector;
    isocast_vec3f      color;        /* linear RGB intensity, e.g. (1,1,1)      */
    uint32_t           cast_shadows; /* 1: hard shadows through the index       */
} isocast_light;

typedef struct isocast_isosurface {
    double             value;
    isocast_vec3f      color;        /* 0..1                                    */
    float              opacity;      /* (0, 1]: below 1 the surfaces behind show through */
} isocast_isosurface;

/* 1..8 lights (count 0 restores the headlight).  Errors: INVALID_ARGUMENT.
 * Since 0.1.                                                                */
ISOCAST_API isocast_status isocast_renderer_set_lights(isocast_renderer *r, const isocast_light *lights,
                                                       uint32_t count, size_t element_size);
/* 1..8 isosurfaces drawn together (count 0: back to ISOVALUE alone).  The
 * first hit along a ray is the first crossing of any of them.  Errors:
 * INVALID_ARGUMENT.  Since 0.1.                                             */
ISOCAST_API isocast_status isocast_renderer_set_isosurfaces(isocast_renderer *r,
                                                            const isocast_isosurface *surfaces,
                                                            uint32_t count, size_t element_size);
/* 0..6 world planes, 4 floats each (nx, ny, nz, d): points with
 * n.p + d >= 0 are kept.  Errors: INVALID_ARGUMENT.  Since 0.1.               */
ISOCAST_API isocast_status isocast_renderer_set_clip_planes(isocast_renderer *r, const float *planes,
                                                            uint32_t count);

/* What a frame with the staged settings will run: a frame plan chosen once
 * per frame from what the scene asks for.                                    */
typedef enum isocast_stage {
    ISOCAST_STAGE_TRACE     = 1 << 0,  /* primary rays                           */
    ISOCAST_STAGE_MULTI_ISO = 1 << 1,  /* the several-isovalue traversal          */
    ISOCAST_STAGE_LAYERS    = 1 << 2,  /* translucent layers composited           */
    ISOCAST_STAGE_CLIP      = 1 << 3,  /* clip planes or box                      */
    ISOCAST_STAGE_CAP       = 1 << 4,  /* capped cut faces                        */
    ISOCAST_STAGE_NORMALS   = 1 << 5,  /* normals at hits                         */
    ISOCAST_STAGE_SHADE     = 1 << 6,  /* colour shading                          */
    ISOCAST_STAGE_LIGHTS    = 1 << 7,  /* lights other than the one headlight     */
    ISOCAST_STAGE_SPECULAR  = 1 << 8,
    ISOCAST_STAGE_SHADOWS   = 1 << 9,  /* shadow rays                             */
    ISOCAST_STAGE_AO        = 1 << 10, /* ambient-occlusion rays                  */
    ISOCAST_STAGE_FOG       = 1 << 11,
    ISOCAST_STAGE_GRADIENT  = 1 << 12  /* background gradient                     */
} isocast_stage;

typedef struct isocast_frame_plan {
    size_t   size;                 /* set by the caller                        */
    uint32_t stages;               /* bitmask of isocast_stage                 */
    uint32_t num_isosurfaces;
    uint32_t num_lights;
    uint32_t num_shadow_lights;
    uint32_t ao_samples;
    uint32_t num_clip_planes;
    uint32_t max_layers;
    uint32_t secondary_rays_per_hit; /* shadow + AO rays per shaded hit (at most) */
} isocast_frame_plan;

#ifdef __cplusplus
#  define ISOCAST_FRAME_PLAN_INIT ([] { isocast_frame_plan init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_FRAME_PLAN_INIT { .size = sizeof(isocast_frame_plan) }
#endif

/* The plan of a frame rendered with the staged settings now; out->size set
 * by the caller.  Errors: INVALID_ARGUMENT, ABI_MISMATCH.  Since 0.1.       */
ISOCAST_API isocast_status isocast_renderer_get_plan(isocast_renderer *r, isocast_frame_plan *out);

/* ==== Statistics ============================================================ */
/* Per-frame statistics (the paper's tables).  Times in milliseconds.        */
typedef struct isocast_frame_stats {
    size_t   size;               /* set by the caller of get_stats            */
    uint64_t frame_id;
    uint32_t width, height;
    uint32_t num_threads;
    uint32_t render_mode;
    uint64_t rays_cast;          /* rays that entered traversal              */
    uint64_t traversal_steps;    /* BONO and octree nodes, and cells, entered */
    uint64_t cells_tested;       /* cells whose corners were fetched         */
    uint64_t hits;
    uint64_t misses;             /* rays cast that found no surface          */
    uint64_t bono_nodes_visited; /* Phase I (hybrid mode)                    */
    uint64_t blocks_projected;   /* Phase I                                  */
    uint64_t lists_empty, lists_partial, lists_full;
    uint64_t miss_after_partial; /* rays that found nothing in a short list  */
    uint64_t miss_after_full;    /* ... after a full list and the resume     */
    uint64_t resumed;            /* rays that resumed the BONO traversal     */
    double   time_phase1_ms;     /* hybrid Phase I (0 in standard mode)      */
    double   time_schedule_ms;   /* tile weights and grouping                */
    double   time_phase2_ms;     /* ray casting and shading                  */
    double   time_total_ms;      /* render() to the DONE event               */
    uint64_t evaluations;        /* interpolant evaluations in cell solves   */
    uint32_t hybrid_k;           /* the list bound the frame used: HYBRID_K, or
                                    less where the lists would pass 4 GiB (the
                                    image is exact for any k); 0 in standard
                                    mode.  Since 0.2.                        */
    uint32_t reserved32;
    uint64_t nodes_listed;       /* Phase I: BONO nodes listed whole instead
                                    of their blocks (HYBRID_ADAPTIVE, nodes
                                    smaller than 2x2 packets).  Since 0.2.   */
} isocast_frame_stats;

typedef struct isocast_thread_stats {
    size_t   size;               /* set by the caller                        */
    uint64_t rays_cast;
    uint64_t traversal_steps;
    uint64_t cells_tested;
    uint64_t hits;
    uint64_t blocks_projected;
    uint64_t tasks;              /* tiles or tile groups taken               */
    double   time_phase1_ms;
    double   time_phase2_ms;
} isocast_thread_stats;

#ifdef __cplusplus
#  define ISOCAST_FRAME_STATS_INIT ([] { isocast_frame_stats init_ = {}; init_.size = sizeof init_; return init_; }())
#  define ISOCAST_THREAD_STATS_INIT ([] { isocast_thread_stats init_ = {}; init_.size = sizeof init_; return init_; }())
#else
#  define ISOCAST_FRAME_STATS_INIT  { .size = sizeof(isocast_frame_stats) }
#  define ISOCAST_THREAD_STATS_INIT { .size = sizeof(isocast_thread_stats) }
#endif

/* The statistics of the last finished frame, and of one of its threads
 * (thread < num_threads); out->size set by the caller.  Errors:
 * INVALID_ARGUMENT, INVALID_OPERATION (no finished frame, or one in
 * flight), ABI_MISMATCH.  Since 0.1.                                        */
ISOCAST_API isocast_status isocast_renderer_get_stats(isocast_renderer *r, isocast_frame_stats *out);
ISOCAST_API isocast_status isocast_renderer_get_thread_stats(isocast_renderer *r, uint32_t thread,
                                                             isocast_thread_stats *out);

/* ==== Frames ================================================================ */
typedef enum isocast_frame_event {
    ISOCAST_FRAME_PROGRESS = 1,        /* more tiles finished                   */
    ISOCAST_FRAME_DONE     = 2         /* last call for this frame; see .status */
} isocast_frame_event;

typedef struct isocast_frame_info {
    size_t              size;       /* sizeof as known by the library; grows     */
    uint64_t            frame_id;
    isocast_frame_event event;
    isocast_status      status;     /* meaningful for ISOCAST_FRAME_DONE         */
    float               progress;   /* 0..1                                      */
    uint32_t            tiles_done, tiles_total;
    uint32_t            width, height;
    /* DONE only (NULL otherwise, or when the channel was not asked for):
     * the framebuffer, valid during the call only.                            */
    const uint8_t             *rgba8;   /* width*height*4, row 0 at the top     */
    const float               *depth;   /* width*height, +inf where no hit       */
    const isocast_frame_stats *stats;
} isocast_frame_info;

/* Return 0 to continue, non-zero to cancel the frame (best effort). */
typedef int (*isocast_frame_fn)(const isocast_frame_info *info, void *user_data);

/* Starts a frame and returns at once.  On ISOCAST_OK, fn (may be NULL)
 * receives PROGRESS events and then exactly one DONE event, possibly before
 * this call returns; a frame that completes reports progress 1 at least once
 * before DONE (a cancelled one may report none).  On an error return fn is
 * never called.  isocast_renderer_wait returns only after the DONE callback
 * has returned and the frame has dropped its own reference to the renderer.
 * Inside fn you may call isocast_renderer_cancel, the getters and the read
 * functions; isocast_renderer_wait from fn fails with INVALID_OPERATION.
 * Errors: INVALID_ARGUMENT (also a degenerate camera), INVALID_OPERATION
 * (a frame is in flight), OUT_OF_MEMORY.  Since 0.1.                         */
ISOCAST_API isocast_status isocast_renderer_render(isocast_renderer *r, isocast_frame_fn fn,
                                                   void *user_data, uint64_t *frame_id_out);
/* Blocks until frame_id is done (timeout_ms < 0: forever) and returns its
 * status: OK, CANCELLED, or the failure (with its detail in the message);
 * TIMEOUT if it is still running.  The statuses of the last 64 frames are
 * kept.  The caller must hold a reference to r until wait returns (see
 * isocast_renderer_release).  Since 0.1.                                     */
ISOCAST_API isocast_status isocast_renderer_wait(isocast_renderer *r, uint64_t frame_id,
                                                 int32_t timeout_ms);
/* Requests cancellation of frame_id if it is in flight; OK otherwise too.
 * It takes effect within one tile per thread (Phase I: within 1024 BONO
 * nodes per thread).  Since 0.1.                                            */
ISOCAST_API isocast_status isocast_renderer_cancel(isocast_renderer *r, uint64_t frame_id);
/* render + wait: the blocking helper.  Since 0.1. */
ISOCAST_API isocast_status isocast_renderer_render_sync(isocast_renderer *r, isocast_frame_fn fn,
                                                        void *user_data);

/* ==== Output: copied into caller memory with an explicit size ================ */
typedef enum isocast_channel {
    ISOCAST_CHANNEL_COLOR  = 1,  /* RGBA8, 4 bytes per pixel                    */
    ISOCAST_CHANNEL_DEPTH  = 2,  /* float: ray distance in world units, +inf: none */
    ISOCAST_CHANNEL_NORMAL = 3,  /* 3 floats: unit world normal facing the eye, 0: none */
    ISOCAST_CHANNEL_CELL   = 4,  /* uint32: linear index x+cx*(y+cy*z) of the hit
                                    cell (cx = dims[0]-1, ...), UINT32_MAX: none */
    ISOCAST_CHANNEL_POSITION = 5, /* 3 floats: world position of the hit, 0: none */
    ISOCAST_CHANNEL_SURFACE_ID = 6, /* int32: index of the isosurface hit first, -1: none */
    ISOCAST_CHANNEL_HIT_MASK = 7, /* uint8: 1 where a surface was hit, else 0      */
    ISOCAST_CHANNEL_POSITION64 = 9 /* 3 doubles: world position of the hit, 0: none.
                                     POSITION's floats hold about 7 digits: a volume
                                     far from the world origin (origin 1e6, spacing
                                     1e-6) needs these.  Since 0.2.             */
} isocast_channel;

#define ISOCAST_CHANNEL_BIT(c) (1 << (c))

/* Bytes per pixel of a channel; 0 for an unknown channel.  Since 0.1. */
ISOCAST_API size_t isocast_channel_pixel_size(isocast_channel channel);
/* Copies the last finished frame's channel, row 0 at the top, tightly packed.
 * Errors: INVALID_ARGUMENT (NULL, dst_size < width*height*pixel size),
 * INVALID_OPERATION (no finished frame, frame in flight, channel not
 * rendered), UNSUPPORTED (unknown channel).  Since 0.1.                       */
ISOCAST_API isocast_status isocast_renderer_read_channel(isocast_renderer *r, isocast_channel channel,
                                                         void *dst, size_t dst_size);
/* Colour as an 8-bit RGBA PNG.  Errors: INVALID_ARGUMENT, INVALID_OPERATION,
 * IO, OUT_OF_MEMORY.  Since 0.1.                                             */
ISOCAST_API isocast_status isocast_renderer_write_png(isocast_renderer *r, const char *path);
/* Depth as a 16-bit grey PNG: near..far hits mapped to 65535..1, no hit 0.
 * Errors as isocast_renderer_write_png.  Since 0.1.                          */
ISOCAST_API isocast_status isocast_renderer_write_depth_png(isocast_renderer *r, const char *path);

#ifdef __cplusplus
}
#endif
#endif /* ISOCAST_H */
