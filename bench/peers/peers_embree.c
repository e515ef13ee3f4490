/* peers_embree.c - isocast-peers-embree: the mesh route's renderer for the
 * peers benchmark (bench/peers/peers_bench.py).  It loads a triangle mesh
 * (flying edges, written by the driver), builds an Embree 3 BVH and traces
 * one primary ray per pixel with rtcIntersect8 over 4x2-pixel packets,
 * multithreaded over 16x16 tiles with its own pthreads, and shades each hit
 * with the diffuse headlight of isocast's base frame (interpolated vertex
 * normals, ambient + (1 - ambient) * |n.d| times the surface colour).  The
 * camera is isocast's perspective camera: pixel centres at (px+0.5, py+0.5),
 * row 0 at the top, rays from the eye.
 *
 *   isocast-peers-embree --version
 *       one JSON line: the Embree version and device properties
 *   isocast-peers-embree --mesh FILE --width W --height H --threads T
 *                        --eye X,Y,Z --target X,Y,Z --up X,Y,Z --fovy DEG
 *                        [--ambient A] [--color R,G,B] [--quality low|medium|high]
 *       loads and builds, prints {"event": "ready", ...}, then serves one
 *       command per line on stdin, each answered by one JSON line on stdout:
 *         frame        trace one frame: wall and CPU ms, hits
 *         depth PATH   write the last frame's depth (float32, +inf: none)
 *         color PATH   write the last frame's colour (RGBA8)
 *         quit         (or end of input) exit
 *   A command server, so that the driver can interleave these frames with
 *   isocast's in another process.
 *
 * Mesh file (native endian): "ISOMESH1", uint64 vertices, uint64 triangles,
 * uint64 has_normals, float32 xyz[vertices], float32 normals[vertices] if
 * has_normals, uint32 indices[3 * triangles].
 * Exit status: 0 success, 1 failure (message on stderr), 2 bad usage.       */
#include <embree3/rtcore.h>

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PROG "isocast-peers-embree"
#define TILE 16
#define MAX_THREADS 256

typedef struct options {
    const char *mesh, *quality;
    int width, height, threads, version;
    double eye[3], target[3], up[3], fovy, ambient, color[3];
} options;

typedef struct camera {
    double eye[3], fwd[3], right[3], up[3], half_w, half_h;
} camera;

typedef struct mesh {
    uint64_t nv, nt;
    float *normals;           /* nv * 3, NULL: shade with the geometric normal */
    const uint32_t *index;    /* Embree's index buffer, nt * 3 */
} mesh;

typedef struct tracer {
    RTCScene scene;
    const mesh *m;
    camera cam;
    int width, height, tiles_x, tiles;
    float ambient, color[3];
    uint8_t *rgba;
    float *depth;
    pthread_mutex_t lock;
    int next_tile;
} tracer;

typedef struct worker {
    tracer *t;
    uint64_t hits;
    pthread_t tid;
} worker;

/* ------------------------------------------------------------------ time --- */

static double now_ms(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void die(const char *fmt, const char *arg)
{
    fprintf(stderr, PROG ": ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n");
    exit(1);
}

/* --------------------------------------------------------------- options --- */

static int usage_error(const char *msg, const char *arg)
{
    fprintf(stderr, PROG ": %s '%s'\n(see the header of bench/peers/peers_embree.c)\n", msg, arg);
    return -1;
}

static int parse_vec3(const char *a, double v[3])
{
    char *end;
    int i;
    const char *p = a;
    for (i = 0; i < 3; i++) {
        v[i] = strtod(p, &end);
        if (end == p || !isfinite(v[i])) return -1;
        if (i < 2 && *end != ',') return -1;
        p = end + (i < 2);
    }
    return *end == '\0' ? 0 : -1;
}

static int parse_num(const char *a, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(a, &end);
    if (end == a || *end != '\0' || !(v >= lo && v <= hi)) return -1;
    *out = v;
    return 0;
}

static int parse_option(options *o, const char *name, const char *a)
{
    double v;
    if (!strcmp(name, "--mesh")) { o->mesh = a; return 0; }
    if (!strcmp(name, "--quality")) { o->quality = a; return 0; }
    if (!strcmp(name, "--eye")) return parse_vec3(a, o->eye) ? usage_error("--eye: not X,Y,Z:", a) : 0;
    if (!strcmp(name, "--target")) return parse_vec3(a, o->target) ? usage_error("--target: not X,Y,Z:", a) : 0;
    if (!strcmp(name, "--up")) return parse_vec3(a, o->up) ? usage_error("--up: not X,Y,Z:", a) : 0;
    if (!strcmp(name, "--color")) return parse_vec3(a, o->color) ? usage_error("--color: not R,G,B:", a) : 0;
    if (!strcmp(name, "--fovy"))
        return parse_num(a, 1e-3, 179.999, &o->fovy) ? usage_error("--fovy: not an angle in (0,180):", a) : 0;
    if (!strcmp(name, "--ambient"))
        return parse_num(a, 0.0, 1.0, &o->ambient) ? usage_error("--ambient: not in 0..1:", a) : 0;
    if (!strcmp(name, "--width") || !strcmp(name, "--height") || !strcmp(name, "--threads")) {
        int hi = !strcmp(name, "--threads") ? MAX_THREADS : 16384;
        if (parse_num(a, 1, hi, &v) || v != floor(v)) return usage_error("not a count in range:", a);
        if (name[2] == 'w') o->width = (int)v;
        else if (name[2] == 'h') o->height = (int)v;
        else o->threads = (int)v;
        return 0;
    }
    return usage_error("unknown option", name);
}

static int parse_args(options *o, int argc, char **argv)
{
    int i;
    memset(o, 0, sizeof *o);
    o->width = o->height = 512;
    o->threads = 1;
    o->fovy = 30.0;
    o->ambient = 0.1;
    o->color[0] = 0.9; o->color[1] = 0.85; o->color[2] = 0.75;   /* isocast's SURFACE_COLOR */
    o->up[2] = 1.0;
    o->quality = "medium";
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--version")) { o->version = 1; continue; }
        if (i + 1 >= argc) return usage_error("missing value after", argv[i]);
        if (parse_option(o, argv[i], argv[i + 1]) != 0) return -1;
        i++;
    }
    if (!o->version && !o->mesh) return usage_error("give --mesh FILE or --version", "");
    if (strcmp(o->quality, "low") && strcmp(o->quality, "medium") && strcmp(o->quality, "high"))
        return usage_error("--quality: not low, medium or high:", o->quality);
    return 0;
}

/* ---------------------------------------------------------------- camera --- */

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (!(n > 0.0) || !isfinite(n)) return 0;
    v[0] /= n; v[1] /= n; v[2] /= n;
    return 1;
}

/* The same basis and image plane as isocast's perspective camera. */
static int camera_setup(camera *c, const options *o)
{
    double f[3], u[3];
    int a;
    for (a = 0; a < 3; a++) {
        f[a] = o->target[a] - o->eye[a];
        u[a] = o->up[a];
        c->eye[a] = o->eye[a];
    }
    if (!normalize3(f)) return -1;
    cross3(f, u, c->right);
    if (!normalize3(c->right)) return -1;
    cross3(c->right, f, c->up);
    for (a = 0; a < 3; a++) c->fwd[a] = f[a];
    c->half_h = tan(0.5 * o->fovy * 3.14159265358979323846 / 180.0);
    c->half_w = c->half_h * (double)o->width / (double)o->height;
    return 0;
}

static void camera_dir(const camera *c, int w, int h, int px, int py, double dir[3])
{
    double sx = (2.0 * (px + 0.5) / (double)w - 1.0) * c->half_w;
    double sy = (1.0 - 2.0 * (py + 0.5) / (double)h) * c->half_h;
    int a;
    for (a = 0; a < 3; a++) dir[a] = c->fwd[a] + sx * c->right[a] + sy * c->up[a];
    normalize3(dir);
}

/* ------------------------------------------------------------------ mesh --- */

static void read_exact(FILE *f, void *dst, size_t bytes, const char *path)
{
    if (bytes && fread(dst, 1, bytes, f) != bytes) die("%s: truncated mesh file", path);
}

/* Reads the file straight into Embree's own (padded) buffers. */
static RTCGeometry load_mesh(RTCDevice dev, const char *path, mesh *m)
{
    char magic[8];
    uint64_t head[3];
    RTCGeometry g;
    void *pos;
    uint32_t *idx;
    uint64_t i;
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open the mesh file %s", path);
    read_exact(f, magic, 8, path);
    read_exact(f, head, sizeof head, path);
    if (memcmp(magic, "ISOMESH1", 8) != 0) die("%s: not an ISOMESH1 file", path);
    if (head[0] > UINT32_MAX || head[1] > UINT32_MAX / 3 || head[2] > 1) die("%s: bad mesh header", path);
    m->nv = head[0];
    m->nt = head[1];
    g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    pos = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, m->nv ? m->nv : 1);
    idx = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m->nt ? m->nt : 1);
    if (!pos || !idx) die("%s: Embree cannot allocate the buffers", path);
    if (m->nv == 0) memset(pos, 0, 12);
    read_exact(f, pos, (size_t)m->nv * 12, path);
    m->normals = NULL;
    if (head[2]) {
        m->normals = malloc((size_t)(m->nv ? m->nv : 1) * 12);
        if (!m->normals) die("%s: out of memory for the normals", path);
        read_exact(f, m->normals, (size_t)m->nv * 12, path);
    }
    read_exact(f, idx, (size_t)m->nt * 12, path);
    fclose(f);
    for (i = 0; i < m->nt * 3; i++)
        if (idx[i] >= m->nv) die("%s: a triangle index is out of range", path);
    if (m->nt == 0) { idx[0] = idx[1] = idx[2] = 0; }   /* no triangles: keep Embree's buffer valid */
    m->index = idx;
    return g;
}

static enum RTCBuildQuality quality_of(const char *q)
{
    if (!strcmp(q, "low")) return RTC_BUILD_QUALITY_LOW;
    if (!strcmp(q, "high")) return RTC_BUILD_QUALITY_HIGH;
    return RTC_BUILD_QUALITY_MEDIUM;
}

/* ----------------------------------------------------------------- trace --- */

static void shade(const tracer *t, const struct RTCRayHit8 *rh, int lane, const double dir[3], int px, int py,
                  uint64_t *hits)
{
    size_t p = (size_t)py * (size_t)t->width + (size_t)px;
    uint8_t *c = t->rgba + 4 * p;
    double n[3], len, lambert, k;
    int i;
    if (rh->hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) {
        c[0] = c[1] = c[2] = c[3] = 0;
        t->depth[p] = INFINITY;
        return;
    }
    (*hits)++;
    if (t->m->normals) {
        const uint32_t *tri = t->m->index + 3 * (size_t)rh->hit.primID[lane];
        const float *n0 = t->m->normals + 3 * (size_t)tri[0];
        const float *n1 = t->m->normals + 3 * (size_t)tri[1];
        const float *n2 = t->m->normals + 3 * (size_t)tri[2];
        double u = rh->hit.u[lane], v = rh->hit.v[lane], w = 1.0 - u - v;
        for (i = 0; i < 3; i++) n[i] = w * n0[i] + u * n1[i] + v * n2[i];
    } else {
        n[0] = rh->hit.Ng_x[lane]; n[1] = rh->hit.Ng_y[lane]; n[2] = rh->hit.Ng_z[lane];
    }
    len = sqrt(dot3(n, n));
    lambert = len > 0.0 ? fabs(dot3(n, dir)) / len : 1.0;   /* the normal faces the eye */
    k = t->ambient + (1.0 - t->ambient) * lambert;
    for (i = 0; i < 3; i++) {
        double v = t->color[i] * k;
        v = v <= 0.0 ? 0.0 : (v >= 1.0 ? 1.0 : v);
        c[i] = (uint8_t)(v * 255.0 + 0.5);
    }
    c[3] = 255;
    t->depth[p] = rh->ray.tfar[lane];
}

/* One 4x2 packet whose top-left pixel is (x0, y0). */
static void trace_packet(const tracer *t, struct RTCIntersectContext *ctx, int x0, int y0, uint64_t *hits)
{
    RTC_ALIGN(32) int valid[8];
    struct RTCRayHit8 rh;
    double dirs[8][3];
    int i, a;
    for (i = 0; i < 8; i++) {
        int px = x0 + (i & 3), py = y0 + (i >> 2);
        valid[i] = px < t->width && py < t->height ? -1 : 0;
        camera_dir(&t->cam, t->width, t->height, px, py, dirs[i]);
        rh.ray.org_x[i] = (float)t->cam.eye[0];
        rh.ray.org_y[i] = (float)t->cam.eye[1];
        rh.ray.org_z[i] = (float)t->cam.eye[2];
        rh.ray.dir_x[i] = (float)dirs[i][0];
        rh.ray.dir_y[i] = (float)dirs[i][1];
        rh.ray.dir_z[i] = (float)dirs[i][2];
        rh.ray.tnear[i] = 0.0f;
        rh.ray.tfar[i] = INFINITY;
        rh.ray.time[i] = 0.0f;
        rh.ray.mask[i] = 0xFFFFFFFFu;
        rh.ray.id[i] = (unsigned)i;
        rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        for (a = 0; a < RTC_MAX_INSTANCE_LEVEL_COUNT; a++) rh.hit.instID[a][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, t->scene, ctx, &rh);
    for (i = 0; i < 8; i++)
        if (valid[i]) shade(t, &rh, i, dirs[i], x0 + (i & 3), y0 + (i >> 2), hits);
}

static int take_tile(tracer *t)
{
    int tile;
    pthread_mutex_lock(&t->lock);
    tile = t->next_tile < t->tiles ? t->next_tile++ : -1;
    pthread_mutex_unlock(&t->lock);
    return tile;
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    tracer *t = w->t;
    struct RTCIntersectContext ctx;
    int tile;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;   /* primary rays of a tile are coherent */
    while ((tile = take_tile(t)) >= 0) {
        int tx = (tile % t->tiles_x) * TILE, ty = (tile / t->tiles_x) * TILE, x, y;
        for (y = ty; y < ty + TILE && y < t->height; y += 2)
            for (x = tx; x < tx + TILE && x < t->width; x += 4) trace_packet(t, &ctx, x, y, &w->hits);
    }
    return NULL;
}

/* One frame on `threads` fresh pthreads; returns the number of hits. */
static uint64_t trace_frame(tracer *t, int threads)
{
    worker w[MAX_THREADS];
    uint64_t hits = 0;
    int i;
    t->next_tile = 0;
    for (i = 0; i < threads; i++) {
        w[i].t = t;
        w[i].hits = 0;
        if (pthread_create(&w[i].tid, NULL, worker_main, &w[i]) != 0) die("cannot start a thread%s", "");
    }
    for (i = 0; i < threads; i++) {
        pthread_join(w[i].tid, NULL);
        hits += w[i].hits;
    }
    return hits;
}

/* -------------------------------------------------------------- commands --- */

static void write_file(const char *path, const void *data, size_t bytes)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, bytes, f) != bytes || fclose(f) != 0) die("cannot write %s", path);
}

static void serve(tracer *t, int threads)
{
    char line[4096];
    int frames = 0;
    size_t pixels = (size_t)t->width * (size_t)t->height;
    while (fgets(line, sizeof line, stdin)) {
        size_t n = strlen(line);
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = '\0';
        if (!strcmp(line, "frame")) {
            double w0 = now_ms(CLOCK_MONOTONIC), c0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
            uint64_t hits = trace_frame(t, threads);
            double c1 = now_ms(CLOCK_PROCESS_CPUTIME_ID), w1 = now_ms(CLOCK_MONOTONIC);
            frames++;
            printf("{\"event\": \"frame\", \"wall_ms\": %.4f, \"cpu_ms\": %.4f, \"hits\": %llu}\n",
                   w1 - w0, c1 - c0, (unsigned long long)hits);
        } else if (!strncmp(line, "depth ", 6) || !strncmp(line, "color ", 6)) {
            if (!frames) die("%s before any frame", line);
            if (line[0] == 'd') write_file(line + 6, t->depth, pixels * sizeof(float));
            else write_file(line + 6, t->rgba, pixels * 4);
            printf("{\"event\": \"written\", \"path\": \"%s\"}\n", line + 6);
        } else if (!strcmp(line, "quit")) {
            break;
        } else {
            die("unknown command '%s'", line);
        }
        fflush(stdout);
    }
}

static void print_version(void)
{
    RTCDevice dev = rtcNewDevice("threads=1");
    if (!dev) die("rtcNewDevice failed%s", "");
    printf("{\"embree_version\": \"%s\", \"runtime_version\": %ld, \"native_ray8\": %ld, "
           "\"tasking_system\": %ld}\n",
           RTC_VERSION_STRING, (long)rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_VERSION),
           (long)rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED),
           (long)rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_TASKING_SYSTEM));
    rtcReleaseDevice(dev);
}

static void on_embree_error(void *user, enum RTCError code, const char *msg)
{
    (void)user;
    fprintf(stderr, PROG ": Embree error %d: %s\n", (int)code, msg ? msg : "");
    exit(1);
}

int main(int argc, char **argv)
{
    options o;
    tracer t;
    mesh m;
    RTCDevice dev;
    RTCGeometry g;
    char config[64];
    double l0, b0, bc0, b1, bc1;
    size_t pixels;
    if (parse_args(&o, argc, argv) != 0) return 2;
    if (o.version) { print_version(); return 0; }
    memset(&t, 0, sizeof t);
    if (camera_setup(&t.cam, &o) != 0) return usage_error("degenerate camera: eye = target or up parallel", "");
    snprintf(config, sizeof config, "threads=%d", o.threads);   /* Embree's own build threads */
    dev = rtcNewDevice(config);
    if (!dev) die("rtcNewDevice(\"%s\") failed", config);
    rtcSetDeviceErrorFunction(dev, on_embree_error, NULL);

    l0 = now_ms(CLOCK_MONOTONIC);
    g = load_mesh(dev, o.mesh, &m);
    b0 = now_ms(CLOCK_MONOTONIC);
    bc0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
    t.scene = rtcNewScene(dev);
    rtcSetSceneBuildQuality(t.scene, quality_of(o.quality));
    rtcCommitGeometry(g);
    rtcAttachGeometry(t.scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(t.scene);
    bc1 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
    b1 = now_ms(CLOCK_MONOTONIC);

    pixels = (size_t)o.width * (size_t)o.height;
    t.m = &m;
    t.width = o.width;
    t.height = o.height;
    t.tiles_x = (o.width + TILE - 1) / TILE;
    t.tiles = t.tiles_x * ((o.height + TILE - 1) / TILE);
    t.ambient = (float)o.ambient;
    t.color[0] = (float)o.color[0]; t.color[1] = (float)o.color[1]; t.color[2] = (float)o.color[2];
    t.rgba = malloc(pixels * 4);
    t.depth = malloc(pixels * sizeof(float));
    if (!t.rgba || !t.depth) die("out of memory for a %s framebuffer", "");
    pthread_mutex_init(&t.lock, NULL);
    printf("{\"event\": \"ready\", \"vertices\": %llu, \"triangles\": %llu, \"normals\": %d, "
           "\"load_ms\": %.4f, \"build_wall_ms\": %.4f, \"build_cpu_ms\": %.4f, \"quality\": \"%s\", "
           "\"threads\": %d, \"embree_version\": \"%s\"}\n",
           (unsigned long long)m.nv, (unsigned long long)m.nt, m.normals != NULL, b0 - l0, b1 - b0,
           bc1 - bc0, o.quality, o.threads, RTC_VERSION_STRING);
    fflush(stdout);
    serve(&t, o.threads);

    pthread_mutex_destroy(&t.lock);
    free(t.rgba);
    free(t.depth);
    free(m.normals);
    rtcReleaseScene(t.scene);
    rtcReleaseDevice(dev);
    return 0;
}
