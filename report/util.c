/* util.c: the small things every file of the presentation library needs: names and lists
 * of names, colours and axis labels. Nothing here draws or knows a file format. */
#include <ctype.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* ---- names ---- */

/* What follows a name's closing ']' in canonical form ("" for none): the engine's canonical
 * form stops at the ']', and "accel maximax [g] z=0.05" and "... z=0.1" must stay apart. */
static void pr_tail(const char *name, char *out, size_t size)
{
    const char *close = strrchr(name, ']');
    out[0] = '\0';
    if (close && close[1] && !strchr(close, '['))
        sd_canonical_name(close + 1, out, size);
}

int pr_same_name(const char *a, const char *b)
{
    char ca[PR_NAME], cb[PR_NAME];
    sd_canonical_name(a, ca, sizeof ca);
    sd_canonical_name(b, cb, sizeof cb);
    if (strcmp(ca, cb) != 0)
        return 0;
    pr_tail(a, ca, sizeof ca);
    pr_tail(b, cb, sizeof cb);
    return strcmp(ca, cb) == 0;
}

int pr_split_element(const char *name, char *base, size_t bsize, char *subs, size_t ssize)
{
    const char *open = strchr(name, '[');
    size_t n = open ? (size_t)(open - name) : strlen(name);
    while (n > 0 && isspace((unsigned char)name[n - 1]))
        n--;
    if (n >= bsize)
        return -1;
    memcpy(base, name, n);
    base[n] = '\0';
    subs[0] = '\0';
    if (open) {
        const char *close = strrchr(open, ']');
        size_t k = close ? (size_t)(close - open - 1) : strlen(open + 1);
        if (k >= ssize)
            return -1;
        memcpy(subs, open + 1, k);
        subs[k] = '\0';
    }
    return 0;
}

int pr_match_columns(const sd_results *r, const char *name, int *cols, int cap)
{
    int nc = sd_results_columns(r);
    char want[PR_NAME], have[PR_NAME], base[PR_NAME], subs[PR_NAME];
    sd_canonical_name(name, want, sizeof want);
    for (int c = 1; c < nc; c++)
        if (pr_same_name(sd_results_name(r, c), name)) {
            if (cap > 0)
                cols[0] = c;
            return 1;
        }
    int n = 0;
    for (int c = 1; c < nc; c++) {
        if (pr_split_element(sd_results_name(r, c), base, sizeof base, subs, sizeof subs) !=
                0 ||
            !subs[0])
            continue;
        sd_canonical_name(base, have, sizeof have);
        if (strcmp(want, have) == 0) {
            if (n < cap)
                cols[n] = c;
            n++;
        }
    }
    return n;
}

/* ---- colours ---- */

/* Ten colours that stay apart on screen and paper, the first three for x, y and z. */
static const unsigned pr_palette[] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                      0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
#define PR_NPALETTE ((int)(sizeof pr_palette / sizeof pr_palette[0]))

/* The palette place of one element name: a name with a number (p3, m12, 7) takes that
 * number's place, so that points and mounts keep their colours in order; x, y and z (and
 * roll, shear, ct, the template's axes) the first three; -1 for any other. */
static int pr_element_slot(const char *c, size_t n)
{
    static const char *const axes[][3] = {{"x", "y", "z"}, {"roll", "shear", "ct"}};
    for (int a = 0; a < 2; a++)
        for (int k = 0; k < 3; k++)
            if (strlen(axes[a][k]) == n && strncmp(c, axes[a][k], n) == 0)
                return k;
    size_t digits = 0;
    while (digits < n && isdigit((unsigned char)c[n - 1 - digits]))
        digits++;
    if (digits > 0 && digits < 6 && (digits == n || isalpha((unsigned char)c[n - 1 - digits]))) {
        long v = strtol(c + n - digits, NULL, 10);
        if (v > 0)
            return (int)((v - 1) % PR_NPALETTE);
    }
    return -1;
}

/* A key's own place in the palette. A key is a legend text: subscripts ("p1,x", "y") or a
 * name ("q[p1]", "Teacup Temperature"). The first subscript with a place decides (so p1 is
 * the same colour in its x, y and z panels); a key without one is hashed. */
static int pr_colour_slot(const char *key)
{
    char c[PR_NAME];
    sd_canonical_name(key, c, sizeof c);
    const char *subs = strchr(c, '[');
    const char *p = subs ? subs + 1 : c;
    for (;;) {
        size_t n = strcspn(p, ",]");
        int s = pr_element_slot(p, n);
        if (s >= 0)
            return s;
        if (p[n] != ',')
            break;
        p += n + 1;
    }
    uint32_t h = 2166136261u; /* FNV-1a */
    for (const char *q = c; *q; q++)
        h = (h ^ (unsigned char)*q) * 16777619u;
    return (int)(h % PR_NPALETTE);
}

void pr_colours(const char *const *keys, int n, unsigned *rgb)
{
    int used[PR_NPALETTE] = {0};
    for (int i = 0; i < n; i++) {
        int s = pr_colour_slot(keys[i]);
        for (int k = 0; k < PR_NPALETTE && used[s] && n <= PR_NPALETTE; k++)
            s = (s + 1) % PR_NPALETTE;
        used[s] = 1;
        rgb[i] = pr_palette[s];
    }
}

unsigned pr_tint(unsigned rgb, double f)
{
    unsigned out = 0;
    for (int shift = 16; shift >= 0; shift -= 8) {
        double c = (rgb >> shift) & 0xff;
        unsigned v = (unsigned)(c + (255 - c) * f + 0.5);
        out |= (v > 255 ? 255 : v) << shift;
    }
    return out;
}

void pr_axis_label(const sd_results *r, int col, char *buf, size_t size)
{
    const char *name = sd_results_name(r, col);
    const char *units = sd_results_units(r, col);
    /* a name that already carries its unit ("frequency [Hz]") is written as it is */
    size_t n = strlen(name), k = units ? strlen(units) : 0;
    int carried = units && n > k + 1 && strncmp(name + n - 1 - k, units, k) == 0 &&
                  (name[n - 1] == ']' || name[n - 1] == ')');
    if (!units || carried)
        snprintf(buf, size, "%s", name);
    else
        snprintf(buf, size, "%s (%s)", name, units);
}
