/* plot.c - see plot.h.  Self-contained apart from libpng: axes, ticks, an
 * embedded 5x7 font, anti-aliased polylines (distance coverage), markers (4x4
 * supersampled), a legend placed where it covers the fewest data, PNG output. */
#include "plot.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ==== Font: 5x7 glyphs for ASCII 32..126, one byte per row, bit 4 = left == */
#define GLYPH_W 5
#define GLYPH_H 7
#define GLYPH_ADV 6                       /* advance per character (in font pixels) */

static const uint8_t font5x7[95][GLYPH_H] = {
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}, /* space */
    {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04}, /* '!' */
    {0x0a, 0x0a, 0x0a, 0x00, 0x00, 0x00, 0x00}, /* '"' */
    {0x0a, 0x0a, 0x1f, 0x0a, 0x1f, 0x0a, 0x0a}, /* '#' */
    {0x04, 0x0f, 0x14, 0x0e, 0x05, 0x1e, 0x04}, /* '$' */
    {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}, /* '%' */
    {0x0c, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0d}, /* '&' */
    {0x04, 0x04, 0x04, 0x00, 0x00, 0x00, 0x00}, /* ''' */
    {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}, /* '(' */
    {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}, /* ')' */
    {0x00, 0x04, 0x15, 0x0e, 0x15, 0x04, 0x00}, /* '*' */
    {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}, /* '+' */
    {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}, /* ',' */
    {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}, /* '-' */
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}, /* '.' */
    {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}, /* '/' */
    {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}, /* '0' */
    {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}, /* '1' */
    {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}, /* '2' */
    {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}, /* '3' */
    {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}, /* '4' */
    {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}, /* '5' */
    {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}, /* '6' */
    {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}, /* '7' */
    {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}, /* '8' */
    {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}, /* '9' */
    {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}, /* ':' */
    {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x04, 0x08}, /* ';' */
    {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}, /* '<' */
    {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}, /* '=' */
    {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}, /* '>' */
    {0x0e, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}, /* '?' */
    {0x0e, 0x11, 0x01, 0x0d, 0x15, 0x15, 0x0e}, /* '@' */
    {0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}, /* 'A' */
    {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}, /* 'B' */
    {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}, /* 'C' */
    {0x1c, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1c}, /* 'D' */
    {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}, /* 'E' */
    {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}, /* 'F' */
    {0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}, /* 'G' */
    {0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}, /* 'H' */
    {0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}, /* 'I' */
    {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c}, /* 'J' */
    {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}, /* 'K' */
    {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}, /* 'L' */
    {0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}, /* 'M' */
    {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}, /* 'N' */
    {0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}, /* 'O' */
    {0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}, /* 'P' */
    {0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}, /* 'Q' */
    {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}, /* 'R' */
    {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}, /* 'S' */
    {0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}, /* 'T' */
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}, /* 'U' */
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}, /* 'V' */
    {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}, /* 'W' */
    {0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}, /* 'X' */
    {0x11, 0x11, 0x11, 0x0a, 0x04, 0x04, 0x04}, /* 'Y' */
    {0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f}, /* 'Z' */
    {0x0e, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0e}, /* '[' */
    {0x00, 0x10, 0x08, 0x04, 0x02, 0x01, 0x00}, /* backslash */
    {0x0e, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0e}, /* ']' */
    {0x04, 0x0a, 0x11, 0x00, 0x00, 0x00, 0x00}, /* '^' */
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f}, /* '_' */
    {0x08, 0x04, 0x02, 0x00, 0x00, 0x00, 0x00}, /* '`' */
    {0x00, 0x00, 0x0e, 0x01, 0x0f, 0x11, 0x0f}, /* 'a' */
    {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1e}, /* 'b' */
    {0x00, 0x00, 0x0e, 0x10, 0x10, 0x11, 0x0e}, /* 'c' */
    {0x01, 0x01, 0x0d, 0x13, 0x11, 0x11, 0x0f}, /* 'd' */
    {0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e}, /* 'e' */
    {0x06, 0x09, 0x08, 0x1c, 0x08, 0x08, 0x08}, /* 'f' */
    {0x00, 0x0f, 0x11, 0x11, 0x0f, 0x01, 0x0e}, /* 'g' */
    {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}, /* 'h' */
    {0x04, 0x00, 0x0c, 0x04, 0x04, 0x04, 0x0e}, /* 'i' */
    {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0c}, /* 'j' */
    {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}, /* 'k' */
    {0x0c, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}, /* 'l' */
    {0x00, 0x00, 0x1a, 0x15, 0x15, 0x11, 0x11}, /* 'm' */
    {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}, /* 'n' */
    {0x00, 0x00, 0x0e, 0x11, 0x11, 0x11, 0x0e}, /* 'o' */
    {0x00, 0x00, 0x1e, 0x11, 0x1e, 0x10, 0x10}, /* 'p' */
    {0x00, 0x00, 0x0d, 0x13, 0x0f, 0x01, 0x01}, /* 'q' */
    {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}, /* 'r' */
    {0x00, 0x00, 0x0e, 0x10, 0x0e, 0x01, 0x1e}, /* 's' */
    {0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06}, /* 't' */
    {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0d}, /* 'u' */
    {0x00, 0x00, 0x11, 0x11, 0x11, 0x0a, 0x04}, /* 'v' */
    {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0a}, /* 'w' */
    {0x00, 0x00, 0x11, 0x0a, 0x04, 0x0a, 0x11}, /* 'x' */
    {0x00, 0x00, 0x11, 0x11, 0x0f, 0x01, 0x0e}, /* 'y' */
    {0x00, 0x00, 0x1f, 0x02, 0x04, 0x08, 0x1f}, /* 'z' */
    {0x02, 0x04, 0x04, 0x08, 0x04, 0x04, 0x02}, /* '{' */
    {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}, /* '|' */
    {0x08, 0x04, 0x04, 0x02, 0x04, 0x04, 0x08}, /* '}' */
    {0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00}, /* '~' */
};

/* ==== Types ================================================================== */
typedef struct series {
    char    *name;
    uint32_t rgb;
    int      style, marker;
    size_t   n;
    double  *xs, *ys;
} series;

typedef struct label {
    double x, y;
    char  *text;
} label;

#define MAX_TICKS 64
typedef struct axis {
    int    log;
    double user_lo, user_hi;              /* NaN = from the data */
    double lo, hi;                        /* chosen range, data units */
    double tlo, thi;                      /* transformed (log10 when log) */
    int    nticks;
    double tick[MAX_TICKS];               /* data units */
    int    major[MAX_TICKS];              /* labelled and gridded */
    char   text[MAX_TICKS][32];
} axis;

struct plot {
    int      w, h, s;                     /* size, font scale */
    char    *title, *xlabel, *ylabel;
    axis     ax, ay;
    series  *ser;  size_t nser, cser;
    label   *lab;  size_t nlab, clab;
    uint8_t *rgba;
    float   *cov;
    int      x0, y0, x1, y1;              /* plot area, inclusive pixel bounds */
};

/* ==== Small helpers ========================================================== */
static char *dup_str(const char *s)
{
    size_t n;
    char *d;
    if (!s) return NULL;
    n = strlen(s) + 1;
    d = (char *)malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

uint32_t plot_color(int i)
{
    static const uint32_t palette[10] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd,
                                         0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f};
    if (i < 0) i = -i;
    return palette[i % 10];
}

static void blend(plot *p, int x, int y, uint32_t rgb, double a)
{
    uint8_t *px;
    int c;
    if (x < 0 || y < 0 || x >= p->w || y >= p->h || a <= 0.0) return;
    if (a > 1.0) a = 1.0;
    px = p->rgba + ((size_t)y * (size_t)p->w + (size_t)x) * 4u;
    for (c = 0; c < 3; c++) {
        double src = (double)((rgb >> (16 - 8 * c)) & 0xffu);
        px[c] = (uint8_t)(px[c] + (src - px[c]) * a + 0.5);
    }
    px[3] = 255;
}

static void fill_rect(plot *p, int x0, int y0, int x1, int y1, uint32_t rgb, double a)
{
    int x, y;
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++) blend(p, x, y, rgb, a);
}

static void rect_outline(plot *p, int x0, int y0, int x1, int y1, uint32_t rgb)
{
    fill_rect(p, x0, y0, x1, y0, rgb, 1.0);
    fill_rect(p, x0, y1, x1, y1, rgb, 1.0);
    fill_rect(p, x0, y0, x0, y1, rgb, 1.0);
    fill_rect(p, x1, y0, x1, y1, rgb, 1.0);
}

/* ==== Text ===================================================================== */
static int text_width(const char *t, int s) { size_t n = t ? strlen(t) : 0; return n ? (int)n * GLYPH_ADV * s - s : 0; }
static int text_height(int s) { return GLYPH_H * s; }

static const uint8_t *glyph(unsigned char c) { return font5x7[(c >= 32 && c <= 126 ? c : '?') - 32]; }

/* Horizontal text, top-left corner at (x, y). */
static void draw_text(plot *p, int x, int y, int s, uint32_t rgb, const char *t)
{
    int gx, gy, i, j;
    for (; t && *t; t++, x += GLYPH_ADV * s) {
        const uint8_t *g = glyph((unsigned char)*t);
        for (gy = 0; gy < GLYPH_H; gy++)
            for (gx = 0; gx < GLYPH_W; gx++)
                if (g[gy] & (0x10u >> gx))
                    for (j = 0; j < s; j++)
                        for (i = 0; i < s; i++) blend(p, x + gx * s + i, y + gy * s + j, rgb, 1.0);
    }
}

/* Text rotated 90 degrees counter-clockwise (reads bottom to top); (x, y) is
 * the top-left of its box, text_height(s) wide and text_width() tall. */
static void draw_text_up(plot *p, int x, int y, int s, uint32_t rgb, const char *t)
{
    int len = text_width(t, s), u0 = 0, gx, gy, i, j;
    for (; t && *t; t++, u0 += GLYPH_ADV * s) {
        const uint8_t *g = glyph((unsigned char)*t);
        for (gy = 0; gy < GLYPH_H; gy++)
            for (gx = 0; gx < GLYPH_W; gx++)
                if (g[gy] & (0x10u >> gx))
                    for (j = 0; j < s; j++)
                        for (i = 0; i < s; i++) {
                            int u = u0 + gx * s + i, v = gy * s + j;
                            blend(p, x + v, y + (len - 1 - u), rgb, 1.0);
                        }
    }
}

/* Text with a one-pixel white halo, for labels drawn over data. */
static void draw_text_halo(plot *p, int x, int y, int s, uint32_t rgb, const char *t)
{
    int dx, dy;
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++)
            if (dx || dy) draw_text(p, x + dx, y + dy, s, 0xffffff, t);
    draw_text(p, x, y, s, rgb, t);
}

/* ==== Axes ===================================================================== */
static double tr(const axis *a, double v) { return a->log ? log10(v) : v; }

static int usable(const axis *a, double v) { return isfinite(v) && (!a->log || v > 0.0); }

static double nice_step(double raw)
{
    double e = pow(10.0, floor(log10(raw))), f = raw / e;
    return (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * e;
}

static void fmt_linear(char *buf, size_t n, double v, double step)
{
    double mag = fmax(fabs(v), step);
    if (fabs(v) < step * 1e-6) v = 0.0;
    if (mag >= 1e6 || step < 1e-4) {
        char tmp[32], *e;
        int d = (int)ceil(log10(mag) - log10(step) - 1e-9);
        snprintf(tmp, sizeof tmp, "%.*e", d < 0 ? 0 : d > 6 ? 6 : d, v);
        e = strchr(tmp, 'e');
        if (e) {                           /* 1.5e+06 -> 1.5e6, 2e-05 -> 2e-5 */
            int ex = atoi(e + 1);
            sprintf(e, "e%d", ex);
        }
        snprintf(buf, n, "%s", tmp);
    } else {
        int d = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
        snprintf(buf, n, "%.*f", d, v);
    }
}

/* Log tick label: plain decimals while every label of the axis fits them
 * (plain = 1), else mantissa-exponent ("1e-6", "5e7"). */
static void fmt_log(char *buf, size_t n, double v, int plain)
{
    int e = (int)floor(log10(v) + 1e-9);
    double m = v / pow(10.0, e);
    if (plain) snprintf(buf, n, "%.*f", e < 0 ? -e : 0, v);
    else if (fabs(m - 1.0) < 1e-6) snprintf(buf, n, "1e%d", e);
    else snprintf(buf, n, "%.0fe%d", m, e);
}

static void add_tick(axis *a, double v, int major)
{
    if (a->nticks >= MAX_TICKS) return;
    a->tick[a->nticks] = v;
    a->major[a->nticks] = major;
    a->text[a->nticks][0] = '\0';
    a->nticks++;
}

/* Chooses the range and ticks from data min/max (NaN if none) and the axis
 * length in pixels; target_px is the wanted spacing of labelled ticks. */
static void axis_layout(axis *a, double dmin, double dmax, int pixels, int target_px)
{
    int auto_lo = isnan(a->user_lo), auto_hi = isnan(a->user_hi);
    double lo = auto_lo ? dmin : a->user_lo, hi = auto_hi ? dmax : a->user_hi;
    int i;
    a->nticks = 0;
    if (a->log) {
        int e0, e1, span, every, e;
        if (!(lo > 0.0) || !isfinite(lo)) lo = (hi > 0.0 && isfinite(hi)) ? hi / 10.0 : 1.0;
        if (!(hi > 0.0) || !isfinite(hi)) hi = lo * 10.0;
        if (hi < lo) { double t = lo; lo = hi; hi = t; }
        if (auto_lo) lo = pow(10.0, floor(log10(lo) + 1e-9));
        if (auto_hi) hi = pow(10.0, ceil(log10(hi) - 1e-9));
        if (hi <= lo) { if (auto_hi) hi = lo * 10.0; else lo = hi / 10.0; }
        e0 = (int)floor(log10(lo) + 1e-9);
        e1 = (int)ceil(log10(hi) - 1e-9);
        span = e1 - e0;
        every = 1;
        {
            int fit = pixels / (target_px > 0 ? target_px : 1);
            if (fit < 2) fit = 2;
            while (span / every > fit) every++;
        }
        for (e = e0; e <= e1; e++) {
            double d = pow(10.0, e);
            int m;
            for (m = 1; m <= 9; m++) {
                double v = m * d;
                int major;
                if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
                if (m == 1) major = ((e - e0) % every) == 0;
                else if (span > 6) continue;
                else major = span <= 1 ? (m == 2 || m == 5) : 0;
                add_tick(a, v, major);
            }
        }
        for (i = 0; i < a->nticks; i++)
            if (a->major[i]) fmt_log(a->text[i], sizeof a->text[i], a->tick[i], e0 >= -4 && e1 <= 5);
    } else {
        int n = pixels / (target_px > 0 ? target_px : 1);
        double step, v, first;
        if (!isfinite(lo) && !isfinite(hi)) { lo = 0.0; hi = 1.0; }
        else if (!isfinite(lo)) lo = hi - 1.0;
        else if (!isfinite(hi)) hi = lo + 1.0;
        if (hi < lo) { double t = lo; lo = hi; hi = t; }
        if (hi == lo) {
            double d = lo != 0.0 ? fabs(lo) * 0.1 : 1.0;
            if (auto_lo) lo -= d;
            if (auto_hi) hi += d;
            if (hi == lo) hi = lo + d;
        }
        if (n < 2) n = 2;
        if (n > 12) n = 12;
        step = nice_step((hi - lo) / n);
        if (auto_lo) lo = floor(lo / step + 1e-9) * step;
        if (auto_hi) hi = ceil(hi / step - 1e-9) * step;
        first = ceil(lo / step - 1e-9) * step;
        for (v = first, i = 0; v <= hi + step * 1e-6 && i < MAX_TICKS; i++, v = first + i * step) add_tick(a, v, 1);
        for (i = 0; i < a->nticks; i++) fmt_linear(a->text[i], sizeof a->text[i], a->tick[i], step);
    }
    a->lo = lo;
    a->hi = hi;
    a->tlo = tr(a, lo);
    a->thi = tr(a, hi);
    if (!(a->thi > a->tlo)) a->thi = a->tlo + 1.0;
}

static double map_x(const plot *p, double x) { return p->x0 + (tr(&p->ax, x) - p->ax.tlo) / (p->ax.thi - p->ax.tlo) * (p->x1 - p->x0); }
static double map_y(const plot *p, double y) { return p->y1 - (tr(&p->ay, y) - p->ay.tlo) / (p->ay.thi - p->ay.tlo) * (p->y1 - p->y0); }

/* ==== Primitives in the plot area ================================================ */
static void cov_clear(plot *p)
{
    int y;
    for (y = p->y0; y <= p->y1; y++) memset(p->cov + (size_t)y * p->w + p->x0, 0, (size_t)(p->x1 - p->x0 + 1) * sizeof *p->cov);
}

static void cov_flush(plot *p, uint32_t rgb)
{
    int x, y;
    for (y = p->y0; y <= p->y1; y++)
        for (x = p->x0; x <= p->x1; x++) {
            float *c = p->cov + (size_t)y * p->w + x;
            if (*c > 0.0f) blend(p, x, y, rgb, *c);
        }
}

/* Adds a segment of half-width hw to the coverage buffer (max, so joins do not darken). */
static void cov_segment(plot *p, double ax, double ay, double bx, double by, double hw)
{
    double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy, r = hw + 1.0;
    int x, y, xa = (int)floor(fmin(ax, bx) - r), xb = (int)ceil(fmax(ax, bx) + r);
    int ya = (int)floor(fmin(ay, by) - r), yb = (int)ceil(fmax(ay, by) + r);
    if (xa < p->x0) xa = p->x0;
    if (ya < p->y0) ya = p->y0;
    if (xb > p->x1) xb = p->x1;
    if (yb > p->y1) yb = p->y1;
    for (y = ya; y <= yb; y++)
        for (x = xa; x <= xb; x++) {
            double t = len2 > 0.0 ? ((x - ax) * dx + (y - ay) * dy) / len2 : 0.0, ex, ey, d, c;
            float *cv = p->cov + (size_t)y * p->w + x;
            t = clampd(t, 0.0, 1.0);
            ex = x - (ax + t * dx);
            ey = y - (ay + t * dy);
            d = sqrt(ex * ex + ey * ey);
            c = clampd(hw + 0.5 - d, 0.0, 1.0);
            if ((float)c > *cv) *cv = (float)c;
        }
}

/* Marker shapes: 0 circle, 1 square, 2 triangle up, 3 diamond, 4 triangle down, 5 cross. */
static int in_marker(int shape, double dx, double dy, double r)
{
    switch (shape % 6) {
    case 0: return dx * dx + dy * dy <= r * r;
    case 1: return fabs(dx) <= 0.82 * r && fabs(dy) <= 0.82 * r;
    case 2: dy = -dy; /* fall through */
    case 4: return dy >= -0.75 * r && dy <= r && fabs(dx) <= (r - dy) * 0.62;
    case 3: return fabs(dx) + fabs(dy) <= 1.2 * r;
    default: {
        double a = fabs(dx - dy), b = fabs(dx + dy);
        return fabs(dx) <= r && fabs(dy) <= r && (a <= 0.45 * r || b <= 0.45 * r);
    }
    }
}

/* clip: draw only markers centred inside the plot area (then whole, even at the frame). */
static void draw_marker(plot *p, double cx, double cy, int shape, double r, uint32_t rgb, int clip)
{
    int x, y, i, j, xa = (int)floor(cx - r - 1), xb = (int)ceil(cx + r + 1);
    int ya = (int)floor(cy - r - 1), yb = (int)ceil(cy + r + 1);
    if (clip && (cx < p->x0 - 0.5 || cx > p->x1 + 0.5 || cy < p->y0 - 0.5 || cy > p->y1 + 0.5)) return;
    for (y = ya; y <= yb; y++)
        for (x = xa; x <= xb; x++) {
            int hit = 0;
            for (j = 0; j < 4; j++)
                for (i = 0; i < 4; i++)
                    hit += in_marker(shape, x + (i + 0.5) / 4.0 - 0.5 - cx, y + (j + 0.5) / 4.0 - 0.5 - cy, r);
            if (hit) blend(p, x, y, rgb, hit / 16.0);
        }
}

static void draw_ring(plot *p, double cx, double cy, double r, double hw, uint32_t rgb)
{
    int x, y, xa = (int)floor(cx - r - hw - 1), xb = (int)ceil(cx + r + hw + 1);
    int ya = (int)floor(cy - r - hw - 1), yb = (int)ceil(cy + r + hw + 1);
    for (y = ya; y <= yb; y++)
        for (x = xa; x <= xb; x++) {
            double d = fabs(sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy)) - r);
            blend(p, x, y, rgb, clampd(hw + 0.5 - d, 0.0, 1.0));
        }
}

/* ==== Public API ================================================================= */
plot *plot_new(int width, int height, const char *title, const char *xlabel, const char *ylabel, int logy)
{
    plot *p;
    if (width < 160 || height < 120 || width > 16384 || height > 16384) return NULL;
    p = (plot *)calloc(1, sizeof *p);
    if (!p) return NULL;
    p->w = width;
    p->h = height;
    p->s = (width < height ? width : height) >= 360 ? 2 : 1;
    p->title = dup_str(title);
    p->xlabel = dup_str(xlabel);
    p->ylabel = dup_str(ylabel);
    p->ay.log = logy != 0;
    p->ax.user_lo = p->ax.user_hi = p->ay.user_lo = p->ay.user_hi = NAN;
    p->rgba = (uint8_t *)malloc((size_t)width * (size_t)height * 4u);
    p->cov = (float *)malloc((size_t)width * (size_t)height * sizeof *p->cov);
    if (!p->rgba || !p->cov || (title && !p->title) || (xlabel && !p->xlabel) || (ylabel && !p->ylabel)) {
        plot_free(p);
        return NULL;
    }
    return p;
}

void plot_free(plot *p)
{
    size_t i;
    if (!p) return;
    for (i = 0; i < p->nser; i++) {
        free(p->ser[i].name);
        free(p->ser[i].xs);
        free(p->ser[i].ys);
    }
    for (i = 0; i < p->nlab; i++) free(p->lab[i].text);
    free(p->ser);
    free(p->lab);
    free(p->title);
    free(p->xlabel);
    free(p->ylabel);
    free(p->rgba);
    free(p->cov);
    free(p);
}

void plot_set_logx(plot *p, int logx) { if (p) p->ax.log = logx != 0; }
void plot_set_xrange(plot *p, double lo, double hi) { if (p) { p->ax.user_lo = lo; p->ax.user_hi = hi; } }
void plot_set_yrange(plot *p, double lo, double hi) { if (p) { p->ay.user_lo = lo; p->ay.user_hi = hi; } }
int plot_width(const plot *p) { return p ? p->w : 0; }
int plot_height(const plot *p) { return p ? p->h : 0; }

int plot_series(plot *p, const char *name, uint32_t rgb, size_t n, const double *xs, const double *ys, int style)
{
    series *s;
    if (!p || (n && (!xs || !ys)) || !(style & PLOT_LINES_MARKERS)) return -1;
    if (p->nser == p->cser) {
        size_t c = p->cser ? 2 * p->cser : 8;
        series *ns = (series *)realloc(p->ser, c * sizeof *ns);
        if (!ns) return -1;
        p->ser = ns;
        p->cser = c;
    }
    s = &p->ser[p->nser];
    memset(s, 0, sizeof *s);
    s->name = dup_str(name);
    s->rgb = rgb & 0xffffffu;
    s->style = style;
    s->marker = (int)p->nser;
    s->n = n;
    s->xs = (double *)malloc((n ? n : 1) * sizeof *s->xs);
    s->ys = (double *)malloc((n ? n : 1) * sizeof *s->ys);
    if ((name && !s->name) || !s->xs || !s->ys) {
        free(s->name);
        free(s->xs);
        free(s->ys);
        return -1;
    }
    if (n) {
        memcpy(s->xs, xs, n * sizeof *xs);
        memcpy(s->ys, ys, n * sizeof *ys);
    }
    p->nser++;
    return 0;
}

int plot_label_point(plot *p, double x, double y, const char *text)
{
    label *l;
    if (!p || !text) return -1;
    if (p->nlab == p->clab) {
        size_t c = p->clab ? 2 * p->clab : 8;
        label *nl = (label *)realloc(p->lab, c * sizeof *nl);
        if (!nl) return -1;
        p->lab = nl;
        p->clab = c;
    }
    l = &p->lab[p->nlab];
    l->x = x;
    l->y = y;
    l->text = dup_str(text);
    if (!l->text) return -1;
    p->nlab++;
    return 0;
}

/* Data extent over all series and labels (x and y usable on their own axis). */
static void data_extent(const plot *p, double *xmin, double *xmax, double *ymin, double *ymax)
{
    size_t i, j;
    *xmin = *ymin = INFINITY;
    *xmax = *ymax = -INFINITY;
    for (i = 0; i < p->nser; i++)
        for (j = 0; j < p->ser[i].n; j++) {
            double x = p->ser[i].xs[j], y = p->ser[i].ys[j];
            if (!usable(&p->ax, x) || !usable(&p->ay, y)) continue;
            *xmin = fmin(*xmin, x); *xmax = fmax(*xmax, x);
            *ymin = fmin(*ymin, y); *ymax = fmax(*ymax, y);
        }
    for (i = 0; i < p->nlab; i++) {
        double x = p->lab[i].x, y = p->lab[i].y;
        if (!usable(&p->ax, x) || !usable(&p->ay, y)) continue;
        *xmin = fmin(*xmin, x); *xmax = fmax(*xmax, x);
        *ymin = fmin(*ymin, y); *ymax = fmax(*ymax, y);
    }
    if (*xmin > *xmax) *xmin = *xmax = NAN;
    if (*ymin > *ymax) *ymin = *ymax = NAN;
}

static double marker_radius(const plot *p) { return 1.5 + 1.5 * p->s; }

/* How many data points (and points along the polylines) fall in a rectangle. */
static int crowding(const plot *p, int rx0, int ry0, int rx1, int ry1)
{
    size_t i, j;
    int n = 0, k;
    for (i = 0; i < p->nser; i++) {
        const series *s = &p->ser[i];
        double px = NAN, py = NAN;
        for (j = 0; j < s->n; j++) {
            double x, y;
            if (!usable(&p->ax, s->xs[j]) || !usable(&p->ay, s->ys[j])) { px = NAN; continue; }
            x = map_x(p, s->xs[j]);
            y = map_y(p, s->ys[j]);
            if (x >= rx0 && x <= rx1 && y >= ry0 && y <= ry1) n += 4;
            if ((s->style & PLOT_LINES) && !isnan(px))
                for (k = 1; k < 8; k++) {
                    double qx = px + (x - px) * k / 8.0, qy = py + (y - py) * k / 8.0;
                    if (qx >= rx0 && qx <= rx1 && qy >= ry0 && qy <= ry1) n++;
                }
            px = x;
            py = y;
        }
    }
    for (i = 0; i < p->nlab; i++) {
        double x = map_x(p, p->lab[i].x), y = map_y(p, p->lab[i].y);
        if (x >= rx0 - 40 && x <= rx1 && y >= ry0 && y <= ry1 + 20) n += 8;
    }
    return n;
}

static void draw_legend(plot *p)
{
    int s = p->s, pad = 4 * s, sample = 14 * s, rowh = 10 * s, named = 0, maxw = 0, bw, bh, c;
    int bx = 0, by = 0, bestn = -1, inset = 6 * s, row;
    size_t i;
    double r = marker_radius(p);
    if ((double)rowh < 2 * r + 4) rowh = (int)(2 * r + 4);
    for (i = 0; i < p->nser; i++)
        if (p->ser[i].name && p->ser[i].name[0]) {
            int w = text_width(p->ser[i].name, s);
            named++;
            if (w > maxw) maxw = w;
        }
    if (!named) return;
    bw = pad + sample + pad + maxw + pad;
    bh = pad + named * rowh + pad - (rowh - text_height(s)) / 2;
    /* Candidates: the corners first (they win ties), then the edge middles, the centre. */
    for (c = 0; c < 9; c++) {
        static const int col[9] = {2, 0, 2, 0, 1, 1, 2, 0, 1}, rowp[9] = {0, 0, 2, 2, 0, 2, 1, 1, 1};
        int cx = col[c] == 0 ? p->x0 + inset : col[c] == 2 ? p->x1 - inset - bw : (p->x0 + p->x1 - bw) / 2;
        int cy = rowp[c] == 0 ? p->y0 + inset : rowp[c] == 2 ? p->y1 - inset - bh : (p->y0 + p->y1 - bh) / 2;
        int n = crowding(p, cx - (int)r, cy - (int)r, cx + bw + (int)r, cy + bh + (int)r);
        if (bestn < 0 || n < bestn) { bestn = n; bx = cx; by = cy; }
    }
    fill_rect(p, bx, by, bx + bw, by + bh, 0xffffff, 0.88);
    rect_outline(p, bx, by, bx + bw, by + bh, 0x999999);
    for (i = 0, row = 0; i < p->nser; i++) {
        const series *se = &p->ser[i];
        int ty;
        double my;
        if (!se->name || !se->name[0]) continue;
        ty = by + pad + row * rowh;
        my = ty + (text_height(s) - 1) / 2.0;
        if (se->style & PLOT_LINES) {
            double hw = 0.5 + 0.5 * s;
            int y;
            for (y = (int)floor(my - hw - 1); y <= (int)ceil(my + hw + 1); y++) {
                double a = clampd(hw + 0.5 - fabs(y - my), 0.0, 1.0);
                int x;
                for (x = bx + pad; x <= bx + pad + sample; x++) blend(p, x, y, se->rgb, a);
            }
        }
        if (se->style & PLOT_MARKERS) {
            draw_marker(p, bx + pad + sample / 2.0, my, se->marker, r + 1.5, 0xffffff, 0);
            draw_marker(p, bx + pad + sample / 2.0, my, se->marker, r, se->rgb, 0);
        }
        draw_text(p, bx + pad + sample + pad, ty, s, 0x202020, se->name);
        row++;
    }
}

const uint8_t *plot_render(plot *p)
{
    int s, ts, tick, gap, pad, top, bottom, left, right, i, maxyw = 0;
    double xmin, xmax, ymin, ymax, r;
    size_t k, j;
    if (!p) return NULL;
    s = p->s;
    pad = 6 * s;
    ts = s + 1;                                       /* title scale, smaller if it would not fit */
    while (ts > 1 && p->title && text_width(p->title, ts) > p->w - 2 * pad) ts--;
    tick = 3 * s;
    gap = 3 * s;
    memset(p->rgba, 255, (size_t)p->w * (size_t)p->h * 4u);
    data_extent(p, &xmin, &xmax, &ymin, &ymax);

    /* Vertical layout first (it fixes the y ticks, which fix the left margin). */
    top = pad + (p->title ? text_height(ts) + 2 * gap : 0);
    bottom = tick + gap + text_height(s) + (p->xlabel ? 2 * gap + text_height(s) : 0) + pad;
    p->y0 = top;
    p->y1 = p->h - 1 - bottom;
    axis_layout(&p->ay, ymin, ymax, p->y1 - p->y0, 34 * s);
    for (i = 0; i < p->ay.nticks; i++)
        if (p->ay.major[i] && text_width(p->ay.text[i], s) > maxyw) maxyw = text_width(p->ay.text[i], s);
    left = pad + (p->ylabel ? text_height(s) + 2 * gap : 0) + maxyw + gap + tick;
    right = pad + 3 * GLYPH_ADV * s;
    p->x0 = left;
    p->x1 = p->w - 1 - right;
    if (p->x1 - p->x0 < 40 || p->y1 - p->y0 < 40) return NULL;
    axis_layout(&p->ax, xmin, xmax, p->x1 - p->x0, 48 * s);

    /* Grid. */
    for (i = 0; i < p->ay.nticks; i++) {
        int y = (int)lround(map_y(p, p->ay.tick[i]));
        fill_rect(p, p->x0, y, p->x1, y, p->ay.major[i] ? 0xdddddd : 0xeeeeee, 1.0);
    }
    for (i = 0; i < p->ax.nticks; i++) {
        int x = (int)lround(map_x(p, p->ax.tick[i]));
        fill_rect(p, x, p->y0, x, p->y1, p->ax.major[i] ? 0xdddddd : 0xeeeeee, 1.0);
    }

    /* Series: lines first (all series), then markers on top. */
    r = marker_radius(p);
    for (k = 0; k < p->nser; k++) {
        const series *se = &p->ser[k];
        double px = NAN, py = NAN;
        if (!(se->style & PLOT_LINES)) continue;
        cov_clear(p);
        for (j = 0; j < se->n; j++) {
            double x, y;
            if (!usable(&p->ax, se->xs[j]) || !usable(&p->ay, se->ys[j])) { px = NAN; continue; }
            x = map_x(p, se->xs[j]);
            y = map_y(p, se->ys[j]);
            if (!isnan(px)) cov_segment(p, px, py, x, y, 0.5 + 0.5 * s);
            else if (!(se->style & PLOT_MARKERS)) cov_segment(p, x, y, x, y, 0.5 + 0.5 * s);
            px = x;
            py = y;
        }
        cov_flush(p, se->rgb);
    }
    for (k = 0; k < p->nser; k++) {
        const series *se = &p->ser[k];
        if (!(se->style & PLOT_MARKERS)) continue;
        for (j = 0; j < se->n; j++) {
            double x, y;
            if (!usable(&p->ax, se->xs[j]) || !usable(&p->ay, se->ys[j])) continue;
            x = map_x(p, se->xs[j]);
            y = map_y(p, se->ys[j]);
            draw_marker(p, x, y, se->marker, r + 1.2, 0xffffff, 1);
            draw_marker(p, x, y, se->marker, r, se->rgb, 1);
        }
    }

    /* Frame, ticks, tick labels. */
    rect_outline(p, p->x0, p->y0, p->x1, p->y1, 0x333333);
    for (i = 0; i < p->ay.nticks; i++) {
        int y = (int)lround(map_y(p, p->ay.tick[i])), len = p->ay.major[i] ? tick : tick / 2 + 1;
        fill_rect(p, p->x0 - len, y, p->x0 - 1, y, 0x333333, 1.0);
        if (p->ay.major[i])
            draw_text(p, p->x0 - tick - gap - text_width(p->ay.text[i], s), y - text_height(s) / 2, s, 0x202020,
                      p->ay.text[i]);
    }
    for (i = 0; i < p->ax.nticks; i++) {
        int x = (int)lround(map_x(p, p->ax.tick[i])), len = p->ax.major[i] ? tick : tick / 2 + 1;
        fill_rect(p, x, p->y1 + 1, x, p->y1 + len, 0x333333, 1.0);
        if (p->ax.major[i])
            draw_text(p, x - text_width(p->ax.text[i], s) / 2, p->y1 + tick + gap, s, 0x202020, p->ax.text[i]);
    }

    /* Labelled points. */
    for (k = 0; k < p->nlab; k++) {
        const label *l = &p->lab[k];
        double x, y;
        int tw = text_width(l->text, s), tx, ty;
        if (!usable(&p->ax, l->x) || !usable(&p->ay, l->y)) continue;
        x = map_x(p, l->x);
        y = map_y(p, l->y);
        draw_ring(p, x, y, r + 3.0, 0.5 + 0.25 * s, 0x202020);
        tx = (int)lround(x + r + 4);
        ty = (int)lround(y - r - 3 - text_height(s));
        if (tx + tw > p->x1 - 2) tx = (int)lround(x - r - 4) - tw;
        if (ty < p->y0 + 2) ty = (int)lround(y + r + 4);
        draw_text_halo(p, tx, ty, s, 0x202020, l->text);
    }

    draw_legend(p);

    /* Title and axis labels. */
    if (p->title)
        draw_text(p, (p->x0 + p->x1) / 2 - text_width(p->title, ts) / 2, pad, ts, 0x000000, p->title);
    if (p->xlabel)
        draw_text(p, (p->x0 + p->x1) / 2 - text_width(p->xlabel, s) / 2, p->h - 1 - pad - text_height(s), s,
                  0x202020, p->xlabel);
    if (p->ylabel)
        draw_text_up(p, pad, (p->y0 + p->y1) / 2 - text_width(p->ylabel, s) / 2, s, 0x202020, p->ylabel);
    return p->rgba;
}

/* ==== PNG ========================================================================= */
static int write_rows(const char *path, int w, int h, png_bytep *rows)
{
    FILE *fp = fopen(path, "wb");
    png_structp png;
    png_infop info;
    if (!fp) {
        fprintf(stderr, "plot: cannot open %s for writing\n", path);
        return -1;
    }
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        fclose(fp);
        fprintf(stderr, "plot: libpng: out of memory\n");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(fp);
        fprintf(stderr, "plot: libpng failed writing %s\n", path);
        return -1;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    if (fclose(fp) != 0) {
        fprintf(stderr, "plot: error writing %s\n", path);
        return -1;
    }
    return 0;
}

int plot_write_png(plot *p, const char *path)
{
    return plot_write_png_stack(&p, 1, path);
}

int plot_write_png_stack(plot *const *plots, int n, const char *path)
{
    int i, w = 0, h = 0, y = 0, rc;
    uint8_t *img;
    png_bytep *rows;
    if (!plots || n < 1 || !path) return -1;
    for (i = 0; i < n; i++) {
        if (!plots[i]) return -1;
        if (plots[i]->w > w) w = plots[i]->w;
        h += plots[i]->h;
    }
    img = (uint8_t *)malloc((size_t)w * (size_t)h * 4u);
    rows = (png_bytep *)malloc((size_t)h * sizeof *rows);
    if (!img || !rows) {
        free(img);
        free(rows);
        fprintf(stderr, "plot: out of memory\n");
        return -1;
    }
    memset(img, 255, (size_t)w * (size_t)h * 4u);
    for (i = 0; i < n; i++) {
        const uint8_t *px = plot_render(plots[i]);
        int r;
        if (!px) {
            free(img);
            free(rows);
            fprintf(stderr, "plot: plot %d is too small for its labels\n", i);
            return -1;
        }
        for (r = 0; r < plots[i]->h; r++)
            memcpy(img + ((size_t)(y + r) * (size_t)w) * 4u, px + (size_t)r * (size_t)plots[i]->w * 4u,
                   (size_t)plots[i]->w * 4u);
        y += plots[i]->h;
    }
    for (i = 0; i < h; i++) rows[i] = img + (size_t)i * (size_t)w * 4u;
    rc = write_rows(path, w, h, rows);
    free(rows);
    free(img);
    return rc;
}
