/* report.c: simple report: one HTML file that opens offline in any browser. For each run:
 * the model, the settings and the input the sidecar records, a table of peaks with their
 * times, for the SIMPLE template the excursion envelope (the paper's Table 4) and the
 * bottoming and topping counts, then interactive charts (dygraphs, inlined: zoom, values on
 * hover, series on and off) of the default plots' groups. A chart's rows are decimated with
 * sd_decimate_rows to about one per pixel column, keeping every bucket's extremes, so no peak
 * is lost. The page's script records what it drew and any error in the page itself, where a
 * test can read them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "internal.h"

#ifndef PR_DYGRAPHS_DIR
#define PR_DYGRAPHS_DIR "/usr/share/javascript/dygraphs"
#endif

void sd_report_options_default(sd_report_options *o)
{
    memset(o, 0, sizeof *o);
}

/* ---- writing text ---- */

static void rp_html(FILE *f, const char *s)
{
    for (; s && *s; s++)
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
}

/* A JSON string: quotes and backslashes escaped, control characters as \u, and '<' as \u003c
 * so that no text can close the script element it sits in. */
static void rp_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20 || c == '<')
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

static void rp_json_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.7g", v);
    else
        fputs("null", f);
}

/* A number for a table: 4 significant digits, as an analyst reads them. */
static void rp_num(FILE *f, double v)
{
    if (isnan(v))
        fputs("&ndash;", f);
    else
        fprintf(f, "%.4g", v);
}

/* ---- the inlined chart library ---- */

/* The chart library's text, read whole (sd_read_file); NULL with the reason and a note on
 * where the library comes from. */
static char *rp_library(const char *path, sd_diags *d)
{
    char *text;
    size_t len;
    if (sd_read_file(path, &text, &len, d) == SD_OK)
        return text;
    sd_diags_note(d, path, 0, 0, "the chart library of a report: install libjs-dygraphs "
                                 "(tools/setup does), or name another with SIMPLE_DYGRAPHS_JS");
    return NULL;
}

/* Writes the script or style text, without its source-map comment (a browser would look for
 * the map beside the page) and with any "</script" written "<\/script", which means the same
 * in a script's strings and regular expressions and cannot end the element early. (Any other
 * "</" must stay: "/</g" is a regular expression.) */
static void rp_inline(FILE *f, const char *text, int script)
{
    for (const char *p = text; *p; p++) {
        if (strncmp(p, "//# sourceMappingURL=", 21) == 0 ||
            strncmp(p, "/*# sourceMappingURL=", 21) == 0) {
            while (*p && *p != '\n')
                p++;
            if (!*p)
                break;
        }
        if (script && p[0] == '<' && p[1] == '/' && strncasecmp(p + 2, "script", 6) == 0) {
            fputs("<\\/", f);
            p++;
            continue;
        }
        fputc(*p, f);
    }
}

/* ---- tables ---- */

typedef struct {
    double hi, lo, last; /* largest, smallest, last value */
    double thi, tlo;     /* their times */
} rp_peak;

static rp_peak rp_peaks(const sd_results *r, int c)
{
    const double *t = sd_results_values(r, 0), *v = sd_results_values(r, c);
    rp_peak p = {-INFINITY, INFINITY, NAN, NAN, NAN};
    for (long i = 0; i < sd_results_rows(r); i++) {
        if (isnan(v[i]))
            continue;
        if (v[i] > p.hi) {
            p.hi = v[i];
            p.thi = t[i];
        }
        if (v[i] < p.lo) {
            p.lo = v[i];
            p.tlo = t[i];
        }
        p.last = v[i];
    }
    if (isnan(p.last))
        p.hi = p.lo = NAN;
    return p;
}

/* The peaks of each variable, an array's elements together: where its largest and smallest
 * values are, and when; the columns that never move are counted, not listed. */
static void rp_peak_table(FILE *f, const sd_results *r)
{
    int nc = sd_results_columns(r), still = 0;
    unsigned char *done = calloc((size_t)nc, 1);
    if (!done)
        return;
    char base[PR_NAME], subs[PR_NAME], b2[PR_NAME], s2[PR_NAME];
    char tu[64] = "";
    const char *u0 = sd_results_units(r, 0);
    if (u0)
        snprintf(tu, sizeof tu, " (%s)", u0);
    fputs("<table class=\"peaks\"><thead><tr><th>variable</th><th>units</th><th>largest</th>"
          "<th>where</th><th>at", f);
    rp_html(f, tu);
    fputs("</th><th>smallest</th><th>where</th><th>at", f);
    rp_html(f, tu);
    fputs("</th></tr></thead><tbody>\n", f);
    for (int c = 1; c < nc; c++) {
        if (done[c])
            continue;
        pr_split_element(sd_results_name(r, c), base, sizeof base, subs, sizeof subs);
        rp_peak best = {-INFINITY, INFINITY, NAN, NAN, NAN};
        int chi = -1, clo = -1, moves = 0;
        for (int k = c; k < nc; k++) {
            if (done[k])
                continue;
            pr_split_element(sd_results_name(r, k), b2, sizeof b2, s2, sizeof s2);
            if (k != c && (!subs[0] || !s2[0] || !pr_same_name(b2, base)))
                continue;
            done[k] = 1;
            rp_peak p = rp_peaks(r, k);
            moves |= p.hi > p.lo;
            if (p.hi > best.hi) {
                best.hi = p.hi;
                best.thi = p.thi;
                chi = k;
            }
            if (p.lo < best.lo) {
                best.lo = p.lo;
                best.tlo = p.tlo;
                clo = k;
            }
        }
        if (!moves || chi < 0) {
            still++;
            continue;
        }
        const char *units = sd_results_units(r, c);
        char where_hi[PR_NAME], where_lo[PR_NAME];
        pr_split_element(sd_results_name(r, chi), b2, sizeof b2, where_hi, sizeof where_hi);
        pr_split_element(sd_results_name(r, clo), b2, sizeof b2, where_lo, sizeof where_lo);
        fputs("<tr><td>", f);
        rp_html(f, subs[0] ? base : sd_results_name(r, c));
        fputs("</td><td>", f);
        rp_html(f, units ? units : "");
        fputs("</td><td class=\"n\">", f);
        rp_num(f, best.hi);
        fputs("</td><td>", f);
        rp_html(f, where_hi);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, best.thi);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, best.lo);
        fputs("</td><td>", f);
        rp_html(f, where_lo);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, best.tlo);
        fputs("</td></tr>\n", f);
    }
    fputs("</tbody></table>\n", f);
    if (still)
        fprintf(f, "<p class=\"note\">%d more variable%s kept one value all run.</p>\n", still,
                still == 1 ? "" : "s");
    free(done);
}

/* The template's excursion envelope, read in the last row as its guide says, else the
 * extremes of the points' saved rows. 1 when written. */
static int rp_envelope(FILE *f, const sd_results *r)
{
    static const char *const dirs[] = {"x", "y", "z"};
    double lo[3], hi[3];
    int any = 0, saved = 0;
    for (int d = 0; d < 3; d++) {
        char name[64];
        snprintf(name, sizeof name, "excursion max[%s]", dirs[d]);
        int ch = sd_results_find(r, name);
        snprintf(name, sizeof name, "excursion min[%s]", dirs[d]);
        int cl = sd_results_find(r, name);
        long last = sd_results_rows(r) - 1;
        lo[d] = hi[d] = NAN;
        if (ch > 0 && cl > 0) {
            hi[d] = sd_results_values(r, ch)[last];
            lo[d] = sd_results_values(r, cl)[last];
            any = 1;
            continue;
        }
        for (int p = 1; p <= 22; p++) {
            snprintf(name, sizeof name, "point relative displacement[p%d,%s]", p, dirs[d]);
            int c = sd_results_find(r, name);
            if (c <= 0)
                continue;
            rp_peak pk = rp_peaks(r, c);
            hi[d] = isnan(hi[d]) ? pk.hi : fmax(hi[d], pk.hi);
            lo[d] = isnan(lo[d]) ? pk.lo : fmin(lo[d], pk.lo);
            any = saved = 1;
        }
    }
    if (!any)
        return 0;
    fputs("<h3>Excursion envelope</h3>\n<p>The relative displacement of the points, foundation "
          "minus point, static deflection included (the paper's Table 4)", f);
    fputs(saved ? "; from the saved rows, as the run did not write <code>excursion max</code> "
                  "and <code>excursion min</code>.</p>\n"
                : ": <code>excursion max</code> and <code>excursion min</code> in the last "
                  "row.</p>\n",
          f);
    fputs("<table class=\"envelope\"><thead><tr><th>direction</th><th>min (in)</th>"
          "<th>max (in)</th></tr></thead><tbody>\n",
          f);
    for (int d = 0; d < 3; d++) {
        fprintf(f, "<tr><td>%c</td><td class=\"n\">", 'X' + d);
        rp_num(f, lo[d]);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, hi[d]);
        fputs("</td></tr>\n", f);
    }
    fputs("</tbody></table>\n", f);
    return 1;
}

/* Bottoming and topping counts of the template's mounts that are there. */
static void rp_bottoming(FILE *f, const sd_results *r)
{
    static const char *const types[] = {"base", "sway", "type3", "type4"};
    int rows = 0, bottomed = 0;
    long last = sd_results_rows(r) - 1;
    for (int m = 1; m <= 22; m++) {
        char name[96];
        double active, type, sc = NAN, st = NAN;
        snprintf(name, sizeof name, "bottoming count[m%d]", m);
        int cb = sd_results_find(r, name);
        snprintf(name, sizeof name, "topping count[m%d]", m);
        int ct = sd_results_find(r, name);
        snprintf(name, sizeof name, "mount active[m%d]", m);
        if (cb <= 0 || ct <= 0 || (sd_results_constant(r, name, &active) == 0 && active == 0))
            continue;
        snprintf(name, sizeof name, "mount deflection[m%d,ct]", m);
        int cd = sd_results_find(r, name);
        snprintf(name, sizeof name, "mount type[m%d]", m);
        const char *t = "";
        if (sd_results_constant(r, name, &type) == 0 && type >= 1 && type <= 4) {
            t = types[(int)type - 1];
            snprintf(name, sizeof name, "stroke compression[%s]", t);
            sd_results_constant(r, name, &sc);
            snprintf(name, sizeof name, "stroke tension[%s]", t);
            sd_results_constant(r, name, &st);
        }
        if (rows++ == 0)
            fputs("<h3>Bottoming and topping</h3>\n<table class=\"mounts\"><thead><tr>"
                  "<th>mount</th><th>type</th><th>CT deflection min (in)</th><th>max (in)</th>"
                  "<th>tension stroke (in)</th><th>compression stroke (in)</th>"
                  "<th>topped</th><th>bottomed</th></tr></thead><tbody>\n",
                  f);
        double b = sd_results_values(r, cb)[last], tp = sd_results_values(r, ct)[last];
        rp_peak pk = cd > 0 ? rp_peaks(r, cd) : (rp_peak){NAN, NAN, NAN, NAN, NAN};
        bottomed += b > 0 || tp > 0;
        fprintf(f, "<tr%s><td>m%d</td><td>", b > 0 || tp > 0 ? " class=\"bad\"" : "", m);
        rp_html(f, t);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, pk.lo);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, pk.hi);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, st);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, sc);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, tp);
        fputs("</td><td class=\"n\">", f);
        rp_num(f, b);
        fputs("</td></tr>\n", f);
    }
    if (rows)
        fprintf(f, "</tbody></table>\n<p class=\"%s\">%s</p>\n", bottomed ? "bad" : "note",
                bottomed ? "At least one mount went past its stroke: treat the selection as "
                           "failed."
                         : "No mount bottomed or topped out.");
}

/* The model, the settings and the input, from the sidecar. */
static void rp_facts(FILE *f, const sd_results *r)
{
    const sd_sidecar *run = sd_results_sidecar(r);
    fprintf(f, "<table class=\"facts\"><tbody>\n<tr><th>results</th><td><code>");
    rp_html(f, sd_results_path(r));
    fprintf(f, "</code>: %ld rows, %d columns</td></tr>\n", sd_results_rows(r),
            sd_results_columns(r) - 1);
    if (!run) {
        fputs("</tbody></table>\n<p class=\"note\">No sidecar (FILE.meta) beside the results: "
              "the model, its settings and the units are not known.</p>\n",
              f);
        return;
    }
    int nnotes;
    const sd_sidecar_note *notes = sd_sidecar_notes(run, &nnotes);
    fputs("<tr><th>model</th><td>", f);
    if (sd_sidecar_name(run)) {
        rp_html(f, sd_sidecar_name(run));
        fputs("<br>", f);
    }
    fputs("<code>", f);
    rp_html(f, sd_sidecar_model(run));
    fputs("</code></td></tr>\n<tr><th>run</th><td>", f);
    static const char *const spec[] = {"method", "start", "stop", "dt", "saveper", "seed"};
    int first = 1;
    for (size_t k = 0; k < sizeof spec / sizeof spec[0]; k++)
        for (int i = 0; i < nnotes; i++)
            if (strcmp(notes[i].key, spec[k]) == 0) {
                fprintf(f, "%s%s ", first ? "" : ", ", spec[k]);
                rp_html(f, notes[i].value);
                first = 0;
            }
    fputs("</td></tr>\n", f);
    static const struct {
        const char *key, *title, *none;
    } lists[] = {{"set", "changed parameters", "none: the model's values"},
                 {"mount", "mounts from the library", NULL},
                 {"gf", "input and other graphical functions from files",
                  "none: the model's own (for the template, its shipped input)"}};
    for (size_t k = 0; k < sizeof lists / sizeof lists[0]; k++) {
        int count = 0;
        for (int i = 0; i < nnotes; i++)
            if (strcmp(notes[i].key, lists[k].key) == 0) {
                fprintf(f, "%s", count++ ? "<br>" : "<tr><th>");
                if (count == 1) {
                    rp_html(f, lists[k].title);
                    fputs("</th><td>", f);
                }
                fputs("<code>", f);
                rp_html(f, notes[i].value);
                fputs("</code>", f);
            }
        if (count)
            fputs("</td></tr>\n", f);
        else if (lists[k].none) {
            fputs("<tr><th>", f);
            rp_html(f, lists[k].title);
            fputs("</th><td>", f);
            rp_html(f, lists[k].none);
            fputs("</td></tr>\n", f);
        }
    }
    fputs("</tbody></table>\n", f);
}

/* ---- charts ---- */

/* One chart per panel of each group: its rows, decimated, as JSON for the page's script. The
 * marks (envelope, strokes) become flat dashed series. A panel of one curve against another
 * (force against deflection) becomes the x variable against time, with its marks, since a
 * chart's x must increase. */
static int rp_charts(FILE *f, FILE *js, const sd_results *r, int index, int buckets,
                     int *nchart, sd_diags *d)
{
    pr_group *g;
    int ng;
    int rc = pr_default_groups(r, &g, &ng, d);
    if (rc != SD_OK)
        return rc;
    long n = sd_results_rows(r);
    long *keep = malloc((size_t)((2 + 2 * PR_MAX_LINES) * buckets + n) * sizeof *keep);
    if (!keep) {
        free(g);
        return SD_ENOMEM;
    }
    const double *t = sd_results_values(r, 0);
    char xlabel[FG_TEXT];
    pr_axis_label(r, 0, xlabel, sizeof xlabel);
    fputs("<h3>Charts</h3>\n<p class=\"note\">Drag to zoom (shift-drag to pan), double-click to "
          "zoom out; the values under the pointer show above each chart; the boxes turn "
          "series on and off.</p>\n",
          f);
    for (int gi = 0; gi < ng; gi++) {
        fputs("<h4>", f);
        rp_html(f, g[gi].title);
        fputs("</h4>\n", f);
        int all[PR_MAX_PANELS * PR_MAX_LINES], nall = 0;
        for (int i = 0; i < g[gi].npanels; i++)
            for (int k = 0; k < g[gi].panels[i].ny; k++)
                all[nall++] = g[gi].panels[i].ycols[k];
        for (int pi = 0; pi < g[gi].npanels; pi++) {
            const pr_panel *p = &g[gi].panels[pi];
            int cols[PR_MAX_LINES], ncols = p->ny;
            memcpy(cols, p->ycols, (size_t)ncols * sizeof cols[0]);
            char keys[PR_MAX_LINES][PR_KEY];
            unsigned rgb[PR_MAX_LINES];
            char ylabel[FG_TEXT];
            if (p->xcol != 0) {
                cols[0] = p->xcol; /* the deflection against time */
                ncols = 1;
                pr_curve_keys(r, p->ycols, 1, all, nall, keys, rgb);
                snprintf(keys[0], PR_KEY, "%s", sd_results_name(r, p->xcol));
                pr_values_label(r, cols, 1, ylabel, sizeof ylabel);
            } else {
                pr_curve_keys(r, cols, ncols, all, nall, keys, rgb);
                pr_values_label(r, cols, ncols, ylabel, sizeof ylabel);
            }
            const double *ys[PR_MAX_LINES];
            for (int k = 0; k < ncols; k++)
                ys[k] = sd_results_values(r, cols[k]);
            long nk = sd_decimate_rows(ys, ncols, n, buckets, keep);
            int id = (*nchart)++;
            fprintf(f, "<div class=\"chart\" id=\"chart%d\" data-run=\"%d\" data-series=\"%d\" "
                       "data-rows=\"%ld\"><div class=\"title\">",
                    id, index, ncols + p->nmarks, nk);
            rp_html(f, p->title); /* a group of one chart has its title in the heading */
            fputs("</div><div class=\"legend\"></div><div class=\"plot\"></div>"
                  "<div class=\"toggles\"></div></div>\n",
                  f);
            /* the chart's description for the script */
            fprintf(js, "%s{\"id\":\"chart%d\",\"xlabel\":", id ? ",\n" : "", id);
            rp_json_string(js, xlabel);
            fputs(",\"ylabel\":", js);
            rp_json_string(js, p->xcol != 0 && p->xlabel[0] ? p->xlabel : ylabel);
            fputs(",\"labels\":[", js);
            rp_json_string(js, xlabel);
            for (int k = 0; k < ncols; k++) {
                fputc(',', js);
                rp_json_string(js, keys[k]);
            }
            for (int k = 0; k < p->nmarks; k++) {
                char ml[PR_KEY + 32];
                snprintf(ml, sizeof ml, "%s (%s)", p->marks[k].label,
                         p->marks[k].vertical ? (p->marks[k].at > 0 ? "+" : "-")
                                              : (k % 2 ? "min" : "max"));
                fputc(',', js);
                rp_json_string(js, ml);
            }
            fputs("],\"colors\":[", js);
            for (int k = 0; k < ncols + p->nmarks; k++)
                fprintf(js, "%s\"#%06x\"", k ? "," : "", k < ncols ? rgb[k] : PR_MARK);
            fprintf(js, "],\"marks\":%d,\"rows\":[", p->nmarks);
            for (long i = 0; i < nk; i++) {
                long row = keep[i];
                fputs(i ? ",[" : "[", js);
                rp_json_number(js, t[row]);
                for (int k = 0; k < ncols; k++) {
                    fputc(',', js);
                    rp_json_number(js, ys[k][row]);
                }
                for (int k = 0; k < p->nmarks; k++) {
                    fputc(',', js);
                    rp_json_number(js, p->marks[k].at);
                }
                fputc(']', js);
            }
            fputs("]}", js);
        }
    }
    free(keep);
    free(g);
    return SD_OK;
}

/* The page's own script: draws every chart, and says in the page what it drew and any error,
 * so that a browser test reads both from the DOM. */
static const char rp_script[] =
    "(function () {\n"
    "  var status = document.getElementById('status');\n"
    "  var errors = [];\n"
    "  var drawn = 0;\n"
    "  function report() {\n"
    "    status.setAttribute('data-drawn', String(drawn));\n"
    "    status.setAttribute('data-errors', String(errors.length));\n"
    "    status.textContent = errors.length ? 'Errors: ' + errors.join('; ')\n"
    "                                       : drawn + ' charts drawn.';\n"
    "  }\n"
    "  window.addEventListener('error', function (e) { errors.push(String(e.message)); "
    "report(); });\n"
    "  var specs = JSON.parse(document.getElementById('chart-data').textContent);\n"
    "  specs.forEach(function (c) {\n"
    "    var box = document.getElementById(c.id);\n"
    "    try {\n"
    "      var series = {};\n"
    "      for (var k = c.labels.length - c.marks; k < c.labels.length; k++)\n"
    "        series[c.labels[k]] = {strokePattern: [6, 4], strokeWidth: 1.2};\n"
    "      var g = new Dygraph(box.querySelector('.plot'), c.rows, {\n"
    "        labels: c.labels, colors: c.colors, xlabel: c.xlabel, ylabel: c.ylabel,\n"
    "        series: series, strokeWidth: 1.6, legend: 'always',\n"
    "        labelsDiv: box.querySelector('.legend'), labelsKMB: false,\n"
    "        connectSeparatedPoints: true, animatedZooms: false,\n"
    "        drawCallback: function (graph, first) {\n"
    "          if (first) { box.setAttribute('data-drawn', String(graph.numRows())); drawn++; "
    "report(); }\n"
    "        }\n"
    "      });\n"
    "      var toggles = box.querySelector('.toggles');\n"
    "      c.labels.slice(1).forEach(function (name, i) {\n"
    "        var label = document.createElement('label');\n"
    "        var box2 = document.createElement('input');\n"
    "        box2.type = 'checkbox'; box2.checked = true;\n"
    "        box2.addEventListener('change', function () { g.setVisibility(i, box2.checked); });\n"
    "        label.appendChild(box2);\n"
    "        label.appendChild(document.createTextNode(' ' + name));\n"
    "        label.style.color = c.colors[i];\n"
    "        toggles.appendChild(label);\n"
    "      });\n"
    "    } catch (e) { errors.push(c.id + ': ' + e.message); report(); }\n"
    "  });\n"
    "  report();\n"
    "})();\n";

static const char rp_style[] =
    "body{font-family:'DejaVu Sans',Arial,sans-serif;color:#202020;max-width:1150px;"
    "margin:1.5em auto;padding:0 1em;line-height:1.4}\n"
    "h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:1px solid #ccc;margin-top:2em}"
    "h3{font-size:1.1em}h4{font-size:1em;margin:1.2em 0 .3em}\n"
    "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #d0d0d0;"
    "padding:.2em .5em;text-align:left}th{background:#f3f3f3}td.n{text-align:right;"
    "font-variant-numeric:tabular-nums}\n"
    "tr.bad td,p.bad{color:#b00020}p.note{color:#555}code{font-size:.95em}\n"
    ".chart{margin:.5em 0 1.5em}.chart .title{font-weight:bold}.chart .plot{width:100%;"
    "height:320px}.chart .legend{min-height:1.4em;font-size:.9em}.chart .legend span{"
    "margin-right:.6em}\n"
    ".toggles label{margin-right:1em;font-size:.9em;white-space:nowrap}\n"
    "#status{color:#555;font-size:.9em}\n";

int sd_report(const sd_results *const *r, int n, const sd_report_options *o, const char *path,
              sd_diags *d)
{
    sd_report_options def;
    if (!o) {
        sd_report_options_default(&def);
        o = &def;
    }
    if (n < 1) {
        sd_diags_add(d, path, 0, 0, "a report needs at least one results file");
        return SD_EMODEL;
    }
    for (int i = 0; i < n; i++)
        if (sd_results_kind_of(r[i]) != SD_RESULTS_HISTORY) {
            sd_diags_add(d, sd_results_path(r[i]), 0, 0,
                         "a report is of run results; this is a %s table (simple plot draws it)",
                         sd_results_kind_name(sd_results_kind_of(r[i])));
            return SD_EMODEL;
        }
    const char *env = getenv("SIMPLE_DYGRAPHS_JS");
    const char *js_path = o->script         ? o->script
                          : env && *env ? env
                                        : PR_DYGRAPHS_DIR "/dygraph.min.js";
    char css_path[1024];
    if (o->style)
        snprintf(css_path, sizeof css_path, "%s", o->style);
    else {
        const char *slash = strrchr(js_path, '/');
        snprintf(css_path, sizeof css_path, "%.*sdygraph.min.css",
                 slash ? (int)(slash - js_path + 1) : 0, js_path);
    }
    char *lib = rp_library(js_path, d);
    char *css = lib ? rp_library(css_path, d) : NULL;
    if (!lib || !css) {
        free(lib);
        return SD_EIO;
    }
    int buckets = o->buckets > 0 ? o->buckets : 1000;
    sd_outfile *out = sd_outfile_open(path, d);
    int rc = out ? SD_OK : SD_EIO;
    /* the charts' data goes to a scratch stream first: the HTML needs its divs in order */
    FILE *js = out ? tmpfile() : NULL;
    if (out && !js) {
        sd_diags_add(d, path, 0, 0, "cannot make a temporary file for the charts");
        sd_outfile_close(out, 0, d);
        rc = SD_EIO;
    }
    if (rc != SD_OK) {
        free(lib);
        free(css);
        return rc;
    }
    FILE *f = sd_outfile_stream(out);
    const char *title = o->title ? o->title : "SIMPLE report";
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", f);
    rp_html(f, title);
    fputs("</title>\n<meta name=\"generator\" content=\"simple report\">\n<style>\n", f);
    fputs(rp_style, f);
    rp_inline(f, css, 0);
    fputs("\n</style>\n<script>\n", f);
    rp_inline(f, lib, 1);
    fputs("\n</script>\n</head>\n<body>\n<h1>", f);
    rp_html(f, title);
    fprintf(f, "</h1>\n<p id=\"status\" data-drawn=\"0\" data-errors=\"0\">The charts need "
               "JavaScript.</p>\n");
    if (n > 1) {
        fputs("<ol class=\"contents\">\n", f);
        for (int i = 0; i < n; i++) {
            fprintf(f, "<li><a href=\"#run%d\">", i + 1);
            rp_html(f, sd_results_path(r[i]));
            fputs("</a></li>\n", f);
        }
        fputs("</ol>\n", f);
    }
    int nchart = 0;
    fputc('[', js);
    for (int i = 0; i < n && rc == SD_OK; i++) {
        fprintf(f, "<section id=\"run%d\">\n<h2>", i + 1);
        const sd_sidecar *run = sd_results_sidecar(r[i]);
        rp_html(f, run && sd_sidecar_name(run) ? sd_sidecar_name(run) : sd_results_path(r[i]));
        fputs("</h2>\n", f);
        rp_facts(f, r[i]);
        fputs("<h3>Peaks</h3>\n", f);
        rp_peak_table(f, r[i]);
        rp_envelope(f, r[i]);
        rp_bottoming(f, r[i]);
        rc = rp_charts(f, js, r[i], i + 1, buckets, &nchart, d);
        fputs("</section>\n", f);
    }
    fputs("]", js);
    if (rc == SD_OK) {
        fputs("<script type=\"application/json\" id=\"chart-data\">\n", f);
        rewind(js);
        char buf[65536];
        size_t k;
        while ((k = fread(buf, 1, sizeof buf, js)) > 0)
            fwrite(buf, 1, k, f);
        if (ferror(js))
            rc = SD_EIO;
        fputs("\n</script>\n<script>\n", f);
        fputs(rp_script, f);
        fputs("</script>\n<p class=\"note\">Written by <code>simple report</code>. Charts by "
              "dygraphs (MIT licence), inlined.</p>\n</body>\n</html>\n",
              f);
    }
    fclose(js);
    free(lib);
    free(css);
    int crc = sd_outfile_close(out, rc == SD_OK, d);
    return rc != SD_OK ? rc : crc;
}
