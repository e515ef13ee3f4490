/* plot.h - a tiny self-contained line/scatter plot renderer for the benchmarks.
 *
 * Draws into an RGBA8 buffer (row 0 at the top): a framed plot area with grid
 * lines, ticks and numeric tick labels on linear or log10 axes, any number of
 * series (polylines and/or markers, one marker shape per series), labelled
 * points, a legend placed in the emptiest corner, a title and axis labels,
 * all in an embedded 5x7 bitmap font (ASCII 32..126).  PNG output via libpng.
 *
 *     plot *p = plot_new(900, 560, "Frame time vs k", "k", "ms", 0);
 *     plot_series(p, "total", plot_color(0), n, ks, ms, PLOT_LINES_MARKERS);
 *     plot_label_point(p, ks[best], ms[best], "best");
 *     plot_write_png(p, "k.png");
 *     plot_free(p);
 *
 * Data are copied when added; nothing is drawn until plot_render() or a
 * write.  Non-finite y values (and y <= 0 on a log axis) are skipped and
 * break the polyline.  Errors: NULL / -1 (out of memory, bad argument, I/O). */
#ifndef ISOCAST_BENCH_PLOT_H
#define ISOCAST_BENCH_PLOT_H

#include <stddef.h>
#include <stdint.h>

typedef struct plot plot;

/* Series styles (bit mask). */
#define PLOT_LINES         1
#define PLOT_MARKERS       2
#define PLOT_LINES_MARKERS 3

/* A distinct colour (0xRRGGBB) from a built-in palette of 10; i wraps. */
uint32_t plot_color(int i);

/* width, height: pixels (>= 160 x 120).  title/xlabel/ylabel may be NULL.
 * logy: 1 for a log10 y axis. */
plot *plot_new(int width, int height, const char *title, const char *xlabel, const char *ylabel, int logy);
void  plot_free(plot *p);

/* Axis options.  A NaN bound means "from the data" (the default), so
 * plot_set_yrange(p, 0, NAN) puts 0 at the bottom and fits the top. */
void plot_set_logx(plot *p, int logx);
void plot_set_xrange(plot *p, double lo, double hi);
void plot_set_yrange(plot *p, double lo, double hi);

/* Adds a series of n points; rgb is 0xRRGGBB; name (may be NULL: no legend
 * entry) is copied.  Returns 0, or -1. */
int plot_series(plot *p, const char *name, uint32_t rgb, size_t n, const double *xs, const double *ys,
                int style);
/* Writes text next to the data point (x, y) and rings the point.  Returns 0, or -1. */
int plot_label_point(plot *p, double x, double y, const char *text);

/* Draws everything; returns the width*height*4 RGBA8 buffer, owned by p and
 * valid until the next call on p (NULL on failure). */
const uint8_t *plot_render(plot *p);
int plot_width(const plot *p);
int plot_height(const plot *p);

/* 8-bit RGBA PNG.  Returns 0, or -1 (the reason on stderr). */
int plot_write_png(plot *p, const char *path);
/* Several plots stacked top to bottom in one PNG (narrower ones padded white). */
int plot_write_png_stack(plot *const *plots, int n, const char *path);

#endif /* ISOCAST_BENCH_PLOT_H */
