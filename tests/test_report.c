/* test_report.c: the presentation library (report/) and its subcommands:
 *   - decimation against a brute-force count of what each bucket must keep, peaks included;
 *   - results files: kinds, units, empty cells, a text first column, exact error messages;
 *   - results files with the sidecar (sd_sidecar) and by simple run, read back, and a stale
 *     one ignored;
 *   - colours: the same key the same colour, keys of one plot apart;
 *   - every plot kind rendered to PNG and to SVG: the PNG decoded (libpng) to its size, not
 *     blank, the curves' colours in it; the SVG parsed (libxml2, no entities substituted, no
 *     network) and its curves counted with their points, bands and bars counted, against the
 *     data written here (PLplot hands a curve to cairo in pieces of at most 256 points, so the
 *     curves here are shorter, and closes a filled shape by repeating its first point);
 *   - simple run --plot, simple plot and simple report end to end: files, messages, statuses;
 *     outputs that are not regular files are refused.
 * The browser check of a report is test_browser.c. */
#include "testutil.h"

#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include "clirun.h"
#include "report.h"

#define PI 3.14159265358979323846

/* The palette's first colours, as the library documents them (x, y, z; p1, p2, ...). */
#define BLUE 0x1f77b4u
#define ORANGE 0xff7f0eu
#define GREEN 0x2ca02cu
#define RED 0xd62728u

/* ---- fixtures ---- */

static int setup(void **state)
{
    *state = cr_new("report");
    return *state ? 0 : -1;
}

static sd_results *read_ok(const char *path)
{
    sd_diags *d = sd_diags_new();
    sd_results *r = NULL;
    int rc = sd_results_read(path, d, &r);
    if (rc != SD_OK) {
        sd_diags_print(d, stderr);
        fail();
    }
    sd_diags_free(d);
    return r;
}

/* A smooth curve with no three points in a line (cairo merges such points). */
static double wiggle(int i, double phase) { return sin(0.37 * i + phase) + 0.011 * i * i / 100.0; }

/* history.csv: time and a[x], a[y], a[z] (n rows) with the sidecar pr_meta writes. */
static void write_history(const char *path, int n)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "time,a[x],a[y],a[z],b\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", 0.01 * i, wiggle(i, 0), 2 * wiggle(i, 1),
                wiggle(i, 2) - 3, exp(wiggle(i, 0.5)));
    fclose(f);
}

/* ---- decimation ---- */

static void test_decimate_small(void **state)
{
    (void)state;
    double y[40];
    long keep[40];
    for (int i = 0; i < 40; i++)
        y[i] = i;
    assert_int_equal(sd_decimate(y, 40, 10, keep), 40);
    for (int i = 0; i < 40; i++)
        assert_int_equal(keep[i], i);
    assert_int_equal(sd_decimate(y, 40, 10, NULL), 40);
}

/* Each bucket keeps its first, last, smallest and largest rows, each once, in order: counted
 * here by brute force; and the record's peaks are among them. */
static void test_decimate_keeps_peaks(void **state)
{
    (void)state;
    enum { N = 10007, B = 100 };
    static double y[N];
    static long keep[4 * B];
    for (int i = 0; i < N; i++)
        y[i] = sin(0.013 * i) + 0.3 * sin(1.7 * i);
    y[4321] = 50;  /* a spike, */
    y[8888] = -40; /* and a dip, each one sample wide */
    y[100] = NAN;  /* ignored */
    long n = sd_decimate(y, N, B, keep);
    long want = 0, at = 0;
    for (long b = 0; b < B; b++) {
        long lo = b * N / B, hi = (b + 1) * N / B;
        long imin = -1, imax = -1;
        for (long i = lo; i < hi; i++)
            if (!isnan(y[i])) {
                if (imin < 0 || y[i] < y[imin])
                    imin = i;
                if (imax < 0 || y[i] > y[imax])
                    imax = i;
            }
        long idx[4] = {lo, hi - 1, imin, imax};
        /* sort and count the distinct ones, then compare with what was kept */
        for (int a = 0; a < 4; a++)
            for (int c = a + 1; c < 4; c++)
                if (idx[c] < idx[a]) {
                    long t = idx[a];
                    idx[a] = idx[c];
                    idx[c] = t;
                }
        for (int a = 0; a < 4; a++)
            if (a == 0 || idx[a] != idx[a - 1]) {
                assert_true(at < n);
                assert_int_equal(keep[at], idx[a]);
                at++;
                want++;
            }
    }
    assert_int_equal(n, want);
    int spike = 0, dip = 0;
    for (long i = 0; i < n; i++) {
        spike |= keep[i] == 4321;
        dip |= keep[i] == 8888;
        if (i > 0)
            assert_true(keep[i] > keep[i - 1]);
    }
    assert_true(spike && dip);
}

/* Rows shared by several series: a row is kept when any series needs it. */
static void test_decimate_rows(void **state)
{
    (void)state;
    enum { N = 1000, B = 10 };
    static double a[N], b[N];
    for (int i = 0; i < N; i++) {
        a[i] = 0;
        b[i] = 0;
    }
    a[150] = 1;  /* bucket 1 */
    b[160] = -1; /* bucket 1 too */
    const double *ys[2] = {a, b};
    long keep[(2 + 4) * B];
    long n = sd_decimate_rows(ys, 2, N, B, keep);
    /* flat series: each bucket keeps its first and last row (the first is its min and max),
     * and bucket 1 also 150 (a's max, b's first min... ) and 160 */
    int has150 = 0, has160 = 0;
    for (long i = 0; i < n; i++) {
        has150 |= keep[i] == 150;
        has160 |= keep[i] == 160;
    }
    assert_true(has150 && has160);
    assert_int_equal(n, 2 * B + 2);
}

/* ---- results files ---- */

static void test_results_kinds_and_cells(void **state)
{
    cr_run *r = *state;
    const char *p = cr_path(r, "t.tsv", 0);
    cr_put(p, "# made by hand\ntime\t\"a, b\"\tc[x]\n0\t1\t\n# a note\n1\t2\t3\n");
    sd_results *res = read_ok(p);
    assert_int_equal(sd_results_kind_of(res), SD_RESULTS_HISTORY);
    assert_int_equal(sd_results_columns(res), 3);
    assert_int_equal(sd_results_rows(res), 2);
    assert_string_equal(sd_results_name(res, 1), "a, b");
    assert_true(isnan(sd_results_values(res, 2)[0]));
    assert_close(sd_results_values(res, 2)[1], 3, 0);
    assert_int_equal(sd_results_find(res, "C[X]"), 2);
    assert_null(sd_results_units(res, 2)); /* "[x]" is an element, not a unit */
    assert_null(sd_results_sidecar(res));
    sd_results_free(res);

    p = cr_path(r, "srs.csv", 0);
    cr_put(p, "frequency [Hz],accel maximax [g] z=0.05,accel positive [g] z=0.05\n1,2,3\n");
    res = read_ok(p);
    assert_int_equal(sd_results_kind_of(res), SD_RESULTS_SRS);
    assert_string_equal(sd_results_units(res, 0), "Hz");
    assert_string_equal(sd_results_units(res, 1), "g");
    sd_results_free(res);
    /* names that differ after their "[...]" are different columns */
    cr_put(p, "frequency [Hz],accel maximax [g] z=0.05,accel maximax [g] z=0.1\n1,2,3\n");
    res = read_ok(p);
    assert_int_equal(sd_results_find(res, "accel maximax [g] z=0.1"), 2);
    assert_int_equal(sd_results_find(res, "Accel_Maximax [g] z=0.05"), 1);
    sd_results_free(res);

    p = cr_path(r, "tr.csv", 0);
    cr_put(p, "# frequency resolution df = 1 Hz\nfrequency (Hz),transmissibility,input "
              "amplitude,output amplitude\n0,1,1,1\n");
    res = read_ok(p);
    assert_int_equal(sd_results_kind_of(res), SD_RESULTS_TRANSMISSIBILITY);
    sd_results_free(res);

    p = cr_path(r, "modes.csv", 0);
    cr_put(p, "kind,frequency (Hz),damped frequency (Hz),damping ratio,time constant (s),"
              "eigenvalue re,eigenvalue im,s[x],s[x] phase (deg)\n"
              "oscillatory,1,1,0.1,,-1,6,1,0\nzero,,,,,0,0,1,0\n");
    res = read_ok(p);
    assert_int_equal(sd_results_kind_of(res), SD_RESULTS_MODES);
    assert_string_equal(sd_results_label(res, 1), "zero");
    assert_null(sd_results_units(res, 7)); /* a stock's name, not a unit */
    assert_string_equal(sd_results_units(res, 4), "s");
    sd_results_free(res);

    p = cr_path(r, "stats.csv", 0);
    cr_put(p, "time,mean(v),p50(v)\n0,1,1\n");
    res = read_ok(p);
    assert_int_equal(sd_results_kind_of(res), SD_RESULTS_STATS);
    sd_results_free(res);
}

static void expect_read_error(const char *path, const char *text, const char *message)
{
    cr_put(path, text);
    sd_diags *d = sd_diags_new();
    sd_results *res = NULL;
    assert_int_equal(sd_results_read(path, d, &res), SD_EMODEL);
    assert_null(res);
    assert_int_equal(sd_diags_count(d), 1);
    char want[1024];
    snprintf(want, sizeof want, "%s%s", path, message);
    assert_string_equal(sd_diags_message(d, 0), want);
    sd_diags_free(d);
}

static void test_results_errors(void **state)
{
    cr_run *r = *state;
    const char *p = cr_path(r, "bad.csv", 0);
    /* the engine's table reader's words (sd_csv_read_flags) */
    expect_read_error(p, "time,a\n0,1\n1,x2\n",
                      ":3:3: error: column 'a': 'x2' is not a finite number");
    expect_read_error(p, "time,a\n0,1,2\n", ":2:1: error: 3 cells, but the header names 2 columns");
    expect_read_error(p, "\n# nothing\n", ": error: the file is empty: expected a header row of "
                                          "column names");
    expect_read_error(p, "time,a\n", ":1: error: no rows of values after the header");
    expect_read_error(p, "# a note\ntime\n0\n", ":2: error: one column only: nothing to plot "
                                               "against it");
}

/* ---- the sidecar ---- */

/* A results file with its sidecar (engine/sidecar.c, test_sidecar.c): its units, its run and
 * its constants; a stale sidecar ignored with a note, the file still read. */
static void test_meta_round_trip(void **state)
{
    cr_run *r = *state;
    const char *p = cr_path(r, "run.csv", 0);
    cr_put(p, "time,speed,pos\n0,1,0\n1,2,1\n2,3,4\n");
    sd_sidecar *m = sd_sidecar_new("models/cart.xmile", "Cart\twith a tab");
    assert_non_null(m);
    assert_int_equal(sd_sidecar_add_note(m, "method", "rk4"), SD_OK);
    assert_int_equal(sd_sidecar_add_note(m, "set", "mass=2"), SD_OK);
    const char *names[] = {"pos", "mass", "speed", "changing"};
    const char *units[] = {"m", "kg", "m/s", NULL};
    int cols[] = {2, 0};
    assert_int_equal(sd_sidecar_variables(m, 4, names, units, cols, 2, "time", "s"), SD_OK);
    double rows[3][4] = {{0, 2, 1, 5}, {1, 2, 2, 6}, {4, 2, 3, 5}};
    for (int i = 0; i < 3; i++)
        sd_sidecar_row(m, rows[i]);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_sidecar_write(m, p, d), SD_OK);
    sd_sidecar_free(m);
    char *meta = cr_slurp(cr_path(r, "run.csv.meta", 1));
    assert_non_null(meta);
    /* the constant that is not a column is kept; the one that changed is not */
    assert_non_null(strstr(meta, "\nvalue\tmass\t2\tkg\n"));
    assert_null(strstr(meta, "changing"));
    assert_non_null(strstr(meta, "\nname\tCart\\twith a tab\n"));
    free(meta);

    sd_results *res = read_ok(p);
    const sd_sidecar *run = sd_results_sidecar(res);
    assert_non_null(run);
    assert_string_equal(sd_sidecar_model(run), "models/cart.xmile");
    assert_string_equal(sd_sidecar_name(run), "Cart\twith a tab");
    int nnotes;
    const sd_sidecar_note *notes = sd_sidecar_notes(run, &nnotes);
    assert_int_equal(nnotes, 2);
    assert_string_equal(notes[1].key, "set");
    assert_string_equal(notes[1].value, "mass=2");
    assert_string_equal(sd_results_units(res, 0), "s");
    assert_string_equal(sd_results_units(res, 1), "m/s");
    double v;
    assert_int_equal(sd_results_constant(res, "Mass", &v), 0);
    assert_close(v, 2, 0);
    assert_int_equal(sd_results_constant(res, "speed", &v), -1); /* a column that moves */
    sd_results_free(res);

    /* one more row in the file than the sidecar counted: another run's sidecar, ignored */
    cr_put(p, "time,speed,pos\n0,1,0\n1,2,1\n2,3,4\n3,4,9\n");
    res = NULL;
    assert_int_equal(sd_results_read(p, d, &res), SD_OK);
    assert_null(sd_results_sidecar(res));
    assert_null(sd_results_units(res, 1));
    assert_int_equal(sd_diags_errors(d), 0);
    char want[1024];
    snprintf(want, sizeof want,
             "%s.meta:%d: note: does not describe %s (its row count is not the file's (a "
             "sidecar of an earlier run?)): ignored",
             p, 3, p);
    assert_string_equal(sd_diags_message(d, 0), want);
    sd_results_free(res);
    sd_diags_free(d);
}

/* Outputs are never written through a link or over a folder. */
static void test_outputs_refused(void **state)
{
    cr_run *r = *state;
    const char *p = cr_path(r, "h.csv", 0);
    write_history(p, 20);
    sd_results *res = read_ok(p);
    char target[600], link[600]; /* kept: cr_path's buffers are reused below */
    snprintf(target, sizeof target, "%s", cr_path(r, "target.png", 1));
    snprintf(link, sizeof link, "%s", cr_path(r, "link.png", 2));
    cr_put(target, "keep me");
    assert_int_equal(symlink(target, link), 0);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_plot(res, NULL, link, d), SD_EIO);
    char want[1024];
    snprintf(want, sizeof want,
             "%s: error: exists and is not a regular file (a symbolic link): not replaced", link);
    assert_string_equal(sd_diags_message(d, 0), want);
    char *kept = cr_slurp(target);
    assert_string_equal(kept, "keep me");
    free(kept);
    sd_diags_free(d);
    d = sd_diags_new();
    assert_int_equal(sd_plot(res, NULL, cr_path(r, "h.gif", 1), d), SD_EMODEL);
    snprintf(want, sizeof want,
             "%s: error: the plot's format comes from its extension: .png, .svg or .pdf",
             cr_path(r, "h.gif", 1));
    assert_string_equal(sd_diags_message(d, 0), want);
    sd_diags_free(d);
    sd_results_free(res);
    char *left = cr_list(r->dir);
    assert_string_equal(left, "h.csv\nlink.png\ntarget.png\n"); /* no temporary file left */
    free(left);

    /* simple run: a results file or sidecar that is a link is refused before the run */
    const char *csv = cr_path(r, "t.csv", 0), *meta = cr_path(r, "t.csv.meta", 3);
    assert_int_equal(symlink(target, meta), 0);
    CR_DO(r, SIMPLE_BINARY, NULL, "run", SIMPLE_SOURCE_DIR "/models/examples/teacup.xmile",
          "-o", csv);
    snprintf(want, sizeof want,
             "%s: error: exists and is not a regular file (a symbolic link): not replaced\n",
             meta);
    cr_expect(r, 2, want);
    kept = cr_slurp(target);
    assert_string_equal(kept, "keep me");
    free(kept);
    left = cr_list(r->dir);
    assert_string_equal(left, "h.csv\nlink.png\nt.csv.meta\ntarget.png\n");
    free(left);
}

/* ---- reading the pictures ---- */

typedef struct {
    int width, height;
    long nonwhite; /* pixels that are not the white background */
    unsigned char *rgb; /* width * height * 3 */
} png_pic;

static png_pic read_png(const char *path)
{
    png_pic p = {0, 0, 0, NULL};
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path)) {
        print_error("%s: not a PNG: %s\n", path, img.message);
        fail();
    }
    img.format = PNG_FORMAT_RGB;
    p.width = (int)img.width;
    p.height = (int)img.height;
    p.rgb = malloc(PNG_IMAGE_SIZE(img));
    assert_non_null(p.rgb);
    assert_true(png_image_finish_read(&img, NULL, p.rgb, 0, NULL));
    for (long i = 0; i < (long)p.width * p.height; i++) {
        const unsigned char *c = p.rgb + 3 * i;
        p.nonwhite += !(c[0] == 255 && c[1] == 255 && c[2] == 255);
    }
    return p;
}

/* Pixels within 10 of colour rgb in every channel. */
static long png_count(const png_pic *p, unsigned rgb)
{
    long n = 0;
    int want[3] = {(int)(rgb >> 16) & 255, (int)(rgb >> 8) & 255, (int)rgb & 255};
    for (long i = 0; i < (long)p->width * p->height; i++) {
        const unsigned char *c = p->rgb + 3 * i;
        n += abs(c[0] - want[0]) <= 10 && abs(c[1] - want[1]) <= 10 && abs(c[2] - want[2]) <= 10;
    }
    return n;
}

/* What an SVG from cairo holds: its stroked curves (more than 2 points, so that legend
 * samples and straight marks do not count) and its filled shapes, by colour. */
#define SVG_MAX 256
typedef struct {
    int ncurves;
    unsigned curve_rgb[SVG_MAX];
    int curve_points[SVG_MAX];
    int nfills;
    unsigned fill_rgb[SVG_MAX];
    int fill_points[SVG_MAX];
    int marks; /* 2-point strokes in the marks' colour */
} svg_info;

/* "rgb(12.156863%,46.666667%,70.588235%)" after key in style, as 0xRRGGBB; 0 when absent. */
static int svg_colour(const char *style, const char *key, unsigned *rgb)
{
    const char *p = strstr(style, key);
    double c[3];
    if (!p || sscanf(p + strlen(key), "rgb(%lf%%,%lf%%,%lf%%)", &c[0], &c[1], &c[2]) != 3)
        return 0;
    *rgb = 0;
    for (int k = 0; k < 3; k++)
        *rgb = (*rgb << 8) | (unsigned)lround(c[k] * 2.55);
    return 1;
}

static void svg_walk(xmlNode *n, svg_info *s, int in_defs)
{
    for (; n; n = n->next) {
        if (n->type != XML_ELEMENT_NODE)
            continue;
        int defs = in_defs || xmlStrcmp(n->name, (const xmlChar *)"defs") == 0;
        if (!defs && xmlStrcmp(n->name, (const xmlChar *)"path") == 0) {
            xmlChar *style = xmlGetProp(n, (const xmlChar *)"style");
            xmlChar *dd = xmlGetProp(n, (const xmlChar *)"d");
            int points = 0;
            for (const xmlChar *p = dd; p && *p; p++)
                points += (*p == 'M' || *p == 'L');
            unsigned rgb;
            const char *st = style ? (const char *)style : "";
            if (strstr(st, "fill:none") && svg_colour(st, "stroke:", &rgb)) {
                if (points > 2 && rgb != 0xd8d8d8 && s->ncurves < SVG_MAX) {
                    s->curve_rgb[s->ncurves] = rgb;
                    s->curve_points[s->ncurves++] = points;
                } else if (points == 2 && rgb == 0xc0392b) {
                    s->marks++;
                }
            } else if (svg_colour(st, "fill:", &rgb) && rgb != 0xffffff && rgb != 0x202020 &&
                       s->nfills < SVG_MAX) {
                s->fill_rgb[s->nfills] = rgb;
                s->fill_points[s->nfills++] = points;
            }
            xmlFree(style);
            xmlFree(dd);
        }
        svg_walk(n->children, s, defs);
    }
}

static svg_info read_svg(const char *path)
{
    svg_info s;
    memset(&s, 0, sizeof s);
    /* no XML_PARSE_NOENT (entities stay unsubstituted), no DTD loading, no network */
    xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR |
                                              XML_PARSE_NOWARNING | XML_PARSE_HUGE);
    if (!doc) {
        print_error("%s does not parse as XML\n", path);
        fail();
    }
    xmlNode *root = xmlDocGetRootElement(doc);
    assert_string_equal((const char *)root->name, "svg");
    svg_walk(root->children, &s, 0);
    xmlFreeDoc(doc);
    return s;
}

/* The curve of colour rgb: exactly one, with this many points. */
static void expect_curve(const svg_info *s, unsigned rgb, int points)
{
    int found = 0;
    for (int i = 0; i < s->ncurves; i++)
        if (s->curve_rgb[i] == rgb) {
            found++;
            if (s->curve_points[i] != points) {
                print_error("curve #%06x has %d points, expected %d\n", rgb, s->curve_points[i],
                            points);
                fail();
            }
        }
    if (found != 1) {
        print_error("%d curves of colour #%06x, expected 1 (%d curves in all)\n", found, rgb,
                    s->ncurves);
        fail();
    }
}

/* Renders r with o to NAME.png and NAME.svg; checks the PNG (size, not blank, each colour
 * of want[] in it) and returns what the SVG holds. */
static svg_info render_both(cr_run *run, const sd_results *r, const sd_plot_options *o,
                            const char *name, const unsigned *want, int nwant)
{
    char png[600], svg[600];
    snprintf(png, sizeof png, "%s/%s.png", run->dir, name);
    snprintf(svg, sizeof svg, "%s/%s.svg", run->dir, name);
    sd_diags *d = sd_diags_new();
    if (sd_plot(r, o, png, d) != SD_OK || sd_plot(r, o, svg, d) != SD_OK) {
        sd_diags_print(d, stderr);
        fail();
    }
    sd_diags_free(d);
    struct stat st;
    assert_int_equal(stat(png, &st), 0);
    assert_true(st.st_size > 10000); /* a drawn 1200 x 800 plot, not an empty page */
    png_pic p = read_png(png);
    assert_int_equal(p.width, o && o->width ? o->width : 1200);
    assert_int_equal(p.height, o && o->height ? o->height : 800);
    /* axes, text and curves cover more than 1 % of the page, and it is not all ink */
    assert_true(p.nonwhite > (long)p.width * p.height / 100);
    assert_true(p.nonwhite < (long)p.width * p.height / 2);
    for (int i = 0; i < nwant; i++)
        if (png_count(&p, want[i]) < 100) {
            print_error("%s: colour #%06x in %ld pixels only\n", png, want[i],
                        png_count(&p, want[i]));
            fail();
        }
    free(p.rgb);
    return read_svg(svg);
}

/* ---- plots of every kind ---- */

static void test_plot_history(void **state)
{
    cr_run *run = *state;
    const char *p = cr_path(run, "h.csv", 0);
    write_history(p, 200);
    sd_results *r = read_ok(p);
    sd_plot_options o;
    sd_plot_options_default(&o);
    o.vars = "a";
    const unsigned xyz[] = {BLUE, ORANGE, GREEN};
    svg_info s = render_both(run, r, &o, "overlay", xyz, 3);
    assert_int_equal(s.ncurves, 3);
    expect_curve(&s, BLUE, 200);
    expect_curve(&s, ORANGE, 200);
    expect_curve(&s, GREEN, 200);

    o.panels = 1; /* the same curves in three panels, the same colours */
    s = render_both(run, r, &o, "panels", xyz, 3);
    assert_int_equal(s.ncurves, 3);
    expect_curve(&s, BLUE, 200);
    expect_curve(&s, GREEN, 200);

    o.panels = 0; /* one variable against another */
    o.vars = "a[y]";
    o.x = "a[x]";
    o.width = 900;
    o.height = 600;
    const unsigned y[] = {ORANGE};
    s = render_both(run, r, &o, "xy", y, 1);
    assert_int_equal(s.ncurves, 1);
    expect_curve(&s, ORANGE, 200);

    /* log y: b is positive throughout, a[z] never is: it has no curve, b keeps every point */
    sd_plot_options_default(&o);
    o.vars = "b";
    o.log = SD_PLOT_LOG_Y;
    s = render_both(run, r, &o, "logy", NULL, 0);
    assert_int_equal(s.ncurves, 1);
    assert_int_equal(s.curve_points[0], 200);
    sd_results_free(r);
}

/* A long record is drawn with about one kept sample per pixel column, its peak kept. */
static void test_plot_decimated(void **state)
{
    cr_run *run = *state;
    const char *p = cr_path(run, "long.csv", 0);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "time,a[x]\n");
    for (int i = 0; i < 50000; i++)
        fprintf(f, "%d,%.9g\n", i, i == 31234 ? 100.0 : sin(0.05 * i) + 0.2 * sin(2.1 * i));
    fclose(f);
    sd_results *r = read_ok(p);
    sd_plot_options o;
    sd_plot_options_default(&o);
    svg_info s = render_both(run, r, &o, "long", NULL, 0);
    long total = 0;
    for (int i = 0; i < s.ncurves; i++)
        if (s.curve_rgb[i] == BLUE)
            total += s.curve_points[i];
    print_message("the 50000 rows are drawn with %ld points\n", total);
    /* the plot area is under 1200 px wide: at most 4 samples a column, a piece join each 256 */
    assert_true(total > 1000);
    assert_true(total < 4 * 1200 + 4 * 1200 / 255 + 1);
    sd_results_free(r);
}

static void test_plot_srs_and_transmissibility(void **state)
{
    cr_run *run = *state;
    const char *p = cr_path(run, "s.csv", 0);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "frequency [Hz],accel maximax [g] z=0.05,accel positive [g] z=0.05,accel primary "
               "maximax [g] z=0.05,accel maximax [g] z=0.1\n");
    for (int i = 0; i < 60; i++) {
        double fr = pow(2, i / 12.0);
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g\n", fr, fr * (1 + 0.1 * sin(i)), fr,
                fr * 0.9, fr * (0.7 + 0.05 * cos(i)));
    }
    fclose(f);
    sd_results *r = read_ok(p);
    /* the default: the two maximax spectra (not primary, positive), log-log */
    svg_info s = render_both(run, r, NULL, "srs", NULL, 0);
    assert_int_equal(s.ncurves, 2);
    assert_int_equal(s.curve_points[0], 60);
    assert_int_equal(s.curve_points[1], 60);
    sd_results_free(r);

    p = cr_path(run, "t.csv", 0);
    f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "# frequency resolution df = 0.5 Hz\nfrequency (Hz),transmissibility,input "
               "amplitude,output amplitude\n");
    for (int i = 0; i < 80; i++) {
        double fr = 0.5 * i, q = 1 / sqrt(pow(1 - pow(fr / 6, 2), 2) + pow(0.2 * fr / 6, 2));
        fprintf(f, "%.9g,%.9g,1,%.9g\n", fr, q, q);
    }
    fclose(f);
    r = read_ok(p);
    /* log-log: the bin at 0 Hz cannot be drawn, the 79 others are */
    s = render_both(run, r, NULL, "transmissibility", NULL, 0);
    assert_int_equal(s.ncurves, 1);
    assert_int_equal(s.curve_points[0], 79);
    sd_results_free(r);
}

/* The sensitivity band: two fills and the median per variable, the measured data over it. */
static void test_plot_stats(void **state)
{
    cr_run *run = *state;
    const char *p = cr_path(run, "stats.csv", 0);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    /* ../shared/spec/cli.md's stats.csv */
    fprintf(f, "time");
    const char *stat[] = {"mean", "sd", "min", "p2.5", "p25", "p50", "p75", "p97.5", "max"};
    for (int v = 0; v < 2; v++)
        for (int k = 0; k < 9; k++)
            fprintf(f, ",%s(%s)", stat[k], v ? "x[p2]" : "x[p1]");
    fprintf(f, "\n");
    const double spread[] = {0, 0.3, -3, -2, -0.7, 0, 0.7, 2, 3};
    for (int i = 0; i < 120; i++) {
        fprintf(f, "%g", 0.01 * i);
        for (int v = 0; v < 2; v++)
            for (int k = 0; k < 9; k++)
                fprintf(f, ",%.9g", wiggle(i, v) * 5 + (k == 1 ? 0.3 : spread[k] * (1 + 0.01 * i)));
        fprintf(f, "\n");
    }
    fclose(f);
    const char *dp = cr_path(run, "measured.csv", 1);
    f = fopen(dp, "w");
    assert_non_null(f);
    fprintf(f, "t,x[p1]\n");
    for (int i = 0; i < 90; i++)
        fprintf(f, "%g,%.9g\n", 0.013 * i, wiggle(i, 0.3) * 5);
    fclose(f);
    sd_results *r = read_ok(p), *data = read_ok(dp);
    sd_plot_options o;
    sd_plot_options_default(&o);
    o.data = data;
    o.data_column = "x[p1]";
    o.data_label = "base run";
    const unsigned med[] = {BLUE, ORANGE, 0x202020};
    svg_info s = render_both(run, r, &o, "stats", med, 3);
    /* per variable: the median (120 points), the measured data on p1's panel (90, in ink) */
    expect_curve(&s, BLUE, 120);
    expect_curve(&s, ORANGE, 120);
    int measured = 0;
    for (int i = 0; i < s.ncurves; i++)
        measured += s.curve_points[i] == 90;
    assert_int_equal(measured, 1);
    /* two bands a variable, each the outline of 2 x 120 points, closed by PLplot with its
     * first point again */
    int bands = 0;
    for (int i = 0; i < s.nfills; i++)
        bands += s.fill_points[i] == 241;
    assert_int_equal(bands, 4);
    sd_results_free(r);
    sd_results_free(data);
}

/* Mode shapes: a panel per oscillatory mode, a bar per stock that takes part. */
static void test_plot_modes(void **state)
{
    cr_run *run = *state;
    const char *p = cr_path(run, "modes.csv", 0);
    cr_put(p, "kind,frequency (Hz),damped frequency (Hz),damping ratio,time constant (s),"
              "eigenvalue re,eigenvalue im,q[p1],q[p2],q[p3],q[p4],q[p1] phase (deg),"
              "q[p2] phase (deg),q[p3] phase (deg),q[p4] phase (deg)\n"
              "oscillatory,1.5,1.49,0.1,,-0.9,9.3,1,0.5,0.01,0.2,0,180,0,10\n"
              "oscillatory,4,3.9,0.2,,-5,24,0.3,1,0.02,0.4,0,0,0,-170\n"
              "zero,,,,,0,0,1,0,0,0,0,0,0,0\n");
    sd_results *r = read_ok(p);
    /* q[p3] stays under 5 % in both modes: three bars a panel, colours p1, p2, p4 */
    const unsigned bars[] = {BLUE, ORANGE, RED};
    svg_info s = render_both(run, r, NULL, "modes", bars, 3);
    int nbars[3] = {0, 0, 0};
    for (int i = 0; i < s.nfills; i++)
        for (int k = 0; k < 3; k++)
            nbars[k] += s.fill_rgb[i] == bars[k] && s.fill_points[i] == 5; /* 4 corners, closed */
    for (int k = 0; k < 3; k++) /* a bar in each of the two panels, and its legend box */
        assert_int_equal(nbars[k], 3);
    sd_results_free(r);
}

/* ---- the subcommands ---- */

#define RUN(r, ...) CR_DO((r), SIMPLE_BINARY, NULL, __VA_ARGS__)

static void test_run_plot_and_report(void **state)
{
    cr_run *r = *state;
    r->cwd = SIMPLE_SOURCE_DIR;
    r->timeout = 60;
    const char *out = cr_path(r, "cab.csv", 0), *dir = cr_path(r, "plots", 1);
    RUN(r, "run", "models/simple/simple.xmile", "--stop", "0.3", "--vars",
        "cg acceleration,point acceleration,point relative displacement,excursion max,"
        "excursion min,mount deflection,mount force,bottoming count,topping count",
        "--set", "cabinet weight=360", "-o", out, "--plot", dir, "-q");
    cr_expect(r, 0, "");
    char want[4096];
    snprintf(want, sizeof want,
             "models/simple/simple.xmile: 301 rows of 233 variables, time 0 to 0.3 (rk2%s) -> "
             "%s\nplots in %s:\n"
             "  %s/cg-acceleration.png: cg acceleration, x, y and z\n"
             "  %s/corner-acceleration.png: point acceleration, a panel per direction\n"
             "  %s/relative-displacement.png: point relative displacement and the excursion "
             "envelope, a panel per direction\n"
             "  %s/mount-force-deflection.png: each active mount's CT force against its "
             "deflection and its strokes\n",
             strstr(r->out, "native code") ? ", native code" : "", out, dir, dir, dir, dir, dir);
    assert_string_equal(r->out, want);
    char *list = cr_list(dir);
    assert_string_equal(list, "cg-acceleration.png\ncorner-acceleration.png\n"
                              "mount-force-deflection.png\nrelative-displacement.png\n");
    free(list);
    /* the mounts' plot: six active mounts, each with its CT curve (in the colours of m1 ...) */
    snprintf(want, sizeof want, "%s/mount-force-deflection.png", dir);
    png_pic pic = read_png(want);
    assert_int_equal(pic.width, 1200);
    assert_true(png_count(&pic, BLUE) > 100 && png_count(&pic, 0x8c564b) > 100); /* m1, m6 */
    free(pic.rgb);
    char *meta = cr_slurp(cr_path(r, "cab.csv.meta", 2));
    assert_non_null(meta);
    assert_non_null(strstr(meta, "\ncolumn\tcg acceleration[z]\tg\n"));
    assert_non_null(strstr(meta, "\nnote\tset\tcabinet weight=360\n"));
    assert_non_null(strstr(meta, "\nvalue\tstroke compression[base]\t2.5\tin\n"));
    assert_non_null(strstr(meta, "\nvalue\tmount type[m5]\t2\t"));
    free(meta);

    const char *html = cr_path(r, "cab.html", 2);
    RUN(r, "report", out, "-o", html);
    cr_expect(r, 0, "");
    snprintf(want, sizeof want, "report of 1 run -> %s\n", html);
    assert_string_equal(r->out, want);
    char *page = cr_slurp(html);
    assert_non_null(page);
    /* the library inlined, nothing fetched: no src= or href= to anything but the page */
    assert_non_null(strstr(page, "Dygraph"));
    assert_null(strstr(page, "<script src"));
    assert_null(strstr(page, "<link"));
    assert_null(strstr(page, "<img"));
    assert_non_null(strstr(page, "<code>cabinet weight=360</code>"));
    /* 1 + 3 + 3 + 6 charts: CG, corners, relative displacements, mounts */
    int charts = 0;
    for (const char *q = page; (q = strstr(q, "<div class=\"chart\"")); q++)
        charts++;
    assert_int_equal(charts, 13);
    assert_non_null(strstr(page, "<h3>Excursion envelope</h3>"));
    assert_non_null(strstr(page, "No mount bottomed or topped out."));
    free(page);
    r->cwd = NULL;
}

static void test_plot_usage(void **state)
{
    cr_run *r = *state;
    const char *p = cr_path(r, "h.csv", 0);
    write_history(p, 10);
    const char *out = cr_path(r, "o.png", 1);
    RUN(r, "plot", p, "--vars", "nothing", "-o", out);
    char want[2048];
    snprintf(want, sizeof want, "%s:1: error: --vars: no column 'nothing' in the file\n", p);
    cr_expect(r, 2, want);
    RUN(r, "plot", p, "--log", "z", "-o", out);
    cr_expect(r, 2, "simple: error: plot: --log takes x, y, xy or none, not 'z'\n");
    RUN(r, "plot", p, "--frobnicate", "-o", out);
    cr_expect(r, 2,
              "simple: error: plot: unknown option '--frobnicate' (see simple plot --help)\n");
    RUN(r, "plot", p);
    cr_expect(r, 2, "simple: error: plot: -o OUT is required (see simple plot --help)\n");
    RUN(r, "plot", p, "--vars", "a[x],b", "-o", out);
    snprintf(want, sizeof want, "%s: history plot -> %s\n", p, out);
    cr_expect(r, 0, "");
    assert_string_equal(r->out, want);
    RUN(r, "plot", p, "--size", "100x100", "-o", out);
    cr_expect(r, 2, "simple: error: plot: --size takes WIDTHxHEIGHT in pixels, from 200x150 to "
                    "10000x10000, not '100x100'\n");
    RUN(r, "plot", p, "--column", "a[x]", "-o", out);
    cr_expect(r, 2, "simple: error: plot: --column goes with --data FILE\n");
    RUN(r, "plot", p, "--data-label", "base run", "-o", out);
    cr_expect(r, 2, "simple: error: plot: --data-label goes with --data FILE\n");
    RUN(r, "plot", p, p, "-o", out);
    snprintf(want, sizeof want, "simple: error: plot: more than one file given ('%s', '%s')\n",
             p, p);
    cr_expect(r, 2, want);
    RUN(r, "plot", p, "-o");
    cr_expect(r, 2, "simple: error: plot: option -o needs a value\n");
    RUN(r, "report", p, "-o", cr_path(r, "x.html", 1), "--buckets", "3");
    cr_expect(r, 2, "simple: error: report: --buckets takes a whole number from 10 to 100000, "
                    "not '3'\n");
    RUN(r, "report", p);
    cr_expect(r, 2, "simple: error: report: -o OUT.html is required (see simple report --help)\n");
    RUN(r, "report", "-o", cr_path(r, "x.html", 1));
    cr_expect(r, 2, "simple: error: report: no results file given (see simple report --help)\n");
    RUN(r, "report", p, "--frobnicate");
    cr_expect(r, 2,
              "simple: error: report: unknown option '--frobnicate' (see simple report --help)\n");
    RUN(r, "plot", "--help");
    cr_expect(r, 0, "");
    assert_true(strncmp(r->out, "usage: simple plot FILE", 23) == 0);
    RUN(r, "report", "--help");
    cr_expect(r, 0, "");
    assert_true(strncmp(r->out, "usage: simple report RESULTS...", 31) == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decimate_small),
        cmocka_unit_test(test_decimate_keeps_peaks),
        cmocka_unit_test(test_decimate_rows),
        cmocka_unit_test_setup_teardown(test_results_kinds_and_cells, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_results_errors, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_meta_round_trip, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_outputs_refused, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_plot_history, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_plot_decimated, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_plot_srs_and_transmissibility, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_plot_stats, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_plot_modes, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_run_plot_and_report, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_plot_usage, setup, cr_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
