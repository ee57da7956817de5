/* cmd_design.c: `simple design MODEL [options]`: the mount design tool (mountlib/design.c) on a
 * SIMPLE template model: the static loads against the parts' ratings, the elastic centre, the
 * coupled modes and the linear sway, before any shock run; with --optimize, a search that
 * moves or turns mounts or picks parts, the new model written to -o and a before/after table
 * printed. The screen gets the report; -o REPORT.csv the same figures one a row.
 */
#include "shock.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

typedef struct {
    const char *model;      /* MODEL */
    const char *out;        /* -o */
    cli_model_args mo;      /* --set, --gf, --mount, --mount-path (the shared table) */
    const char *band;       /* --band LO-HI */
    const char *optimize;   /* --optimize positions|angles|parts */
    const char *bounds;     /* --bounds FILE */
    const char *symmetric;  /* --symmetric x,y */
    int max_evals;          /* --max-evals */
    sd_design_options opt;  /* --margin, --velocity (and the band, read from band) */
} design_args;

static const cli_opt design_opts[] = {
    CLI_MODEL_OPTS(design_args, mo)
    {"--band", "LO-HI", "the frequency band (Hz) the vertical frequency should lie in, e.g. 5-12",
     cli_text, offsetof(design_args, band)},
    {"--margin", "M", "flag a mount with less than M of a CT stroke left beyond its static\n"
                      "deflection (a fraction, default 0.5)",
     cli_fraction, offsetof(design_args, opt.margin), .refusal = "needs a fraction in [0, 1)"},
    {"--velocity", "V", "the velocity step (in/s) of the linear sway estimate (default 120)",
     cli_positive, offsetof(design_args, opt.velocity), .refusal = "needs a positive number"},
    {"--optimize", "WHAT", "search for a better layout: positions (move mounts) or angles (turn\n"
                           "them) within --bounds, by COBYLA; parts (try every library part\n"
                           "in each mount type in use)",
     cli_text, offsetof(design_args, optimize)},
    {"--bounds", "FILE", "what moves: lines 'MIN <= mount position[m1, x] <= MAX' (or mount\n"
                         "angle), as in Vensim's optimization control files",
     cli_file, offsetof(design_args, bounds)},
    {"--symmetric", "AXES", "keep mounts mirrored across the planes x = 0, y = 0 (z = 0) of the\n"
                            "positions mirrored: x, y, x,y, ...",
     cli_text, offsetof(design_args, symmetric)},
    {"--max-evals", "N", "analyses per search phase (default 2000)", cli_count,
     offsetof(design_args, max_evals), 1, 1e7, "needs a whole number of at least 1"},
    {"-o", "OUT", "without --optimize: the report, one figure a row (.csv, or .tsv), or\n"
                  "the model as analysed, parts and --set values in it (.xmile); with\n"
                  "--optimize: the new model (.xmile), required",
     cli_file, offsetof(design_args, out)},
};

static const cli_cmd design_cmd = {
    .name = "design",
    .synopsis =
        "usage: simple design MODEL [--set NAME=VALUE]... [--gf NAME=CSV]... [--mount TYPE=PART]...\n"
        "                     [--band LO-HI] [--margin M] [--velocity V]\n"
        "                     [-o REPORT.csv|MODEL.xmile]\n"
        "       simple design MODEL --optimize positions|angles|parts [--bounds FILE]\n"
        "                     [--symmetric x,y] [--max-evals N] ... -o NEW.xmile\n"
        "\n"
        "Judges the mount layout of a SIMPLE template model before any shock run, from its\n"
        "static equilibrium and its linearisation there: each active mount's static load and\n"
        "deflection against its part's rated load range and strokes; the elastic centre against\n"
        "the CG; the six undamped modes with their effective masses and coupling index; the\n"
        "uncoupled and coupled frequencies against the band; the sway space a velocity step\n"
        "needs by the linear estimate. docs/design.md defines every figure.\n",
    .epilog = "Exit status: 0 done, 1 the equilibrium, an eigen solve or the search failed, 2 bad\n"
              "model, bounds or usage. A flagged mount does not change the status.\n",
    .opts = design_opts,
    .nopts = CLI_NOPTS(design_opts),
    .col = 22,
    .operand = "model",
    .operand_dest = offsetof(design_args, model),
};

static const char *const DIRS6[6] = {"x", "y", "z", "rx", "ry", "rz"};

/* --band LO-HI into the options; 0 or -1. */
static int dc_band(const char *text, sd_design_options *o, sd_diags *d)
{
    char *end;
    double lo = strtod(text, &end), hi = NAN;
    if (end != text && *end == '-') {
        char *end2;
        hi = strtod(end + 1, &end2);
        if (end2 == end + 1 || *end2)
            hi = NAN;
    }
    if (!(lo > 0 && hi > lo) || !isfinite(hi)) {
        sd_diags_add(d, NULL, 0, 0, "design: --band needs LO-HI in Hz with 0 < LO < HI (e.g. "
                                    "5-12), not '%s'", text);
        return -1;
    }
    o->band_lo = lo;
    o->band_hi = hi;
    return 0;
}

/* --symmetric x,y as bits; 0 or -1. */
static int dc_symmetric(const char *text, unsigned *bits, sd_diags *d)
{
    *bits = 0;
    for (const char *p = text; *p; p++) {
        if (*p == ',' || *p == ' ')
            continue;
        const char *at = strchr("xyz", *p);
        if (!at || (p[1] && p[1] != ',' && p[1] != ' ')) {
            sd_diags_add(d, NULL, 0, 0, "design: --symmetric takes x, y or z, comma-separated "
                                        "(x,y), not '%s'", text);
            return -1;
        }
        *bits |= 1u << (at - "xyz");
    }
    if (!*bits) {
        sd_diags_add(d, NULL, 0, 0, "design: --symmetric names no axis");
        return -1;
    }
    return 0;
}

/* Refuses an output that cannot be written (a folder, a link to a file), before any work: the
 * one output policy of sd_outfile (a pipe or a device is written through). */
static int dc_output_ok(const char *out, sd_diags *d) { return sd_outfile_check(out, d); }

/* ---- printing ---- */

/* x as printed to 4 decimals, without a "-0.0000" */
static double dc_z(double x) { return fabs(x) < 5e-5 ? 0 : x; }

/* x less the rounding of a sum that should be exactly 0 (relative to scale) */
static double dc_tiny(double x, double scale) { return fabs(x) < 1e-9 * scale ? 0 : x; }

static const char *dc_flags(unsigned f, char *buf, size_t size)
{
    snprintf(buf, size, "%s%s%s%s", f & SD_DESIGN_OVERLOAD ? " OVERLOAD" : "",
             f & SD_DESIGN_TENSION ? " TENSION" : "", f & SD_DESIGN_STROKE ? " STROKE" : "",
             f & SD_DESIGN_LIGHT ? " light" : "");
    return buf[0] ? buf + 1 : "-";
}

/* The name of a mode's motion: its dominant direction, "+" the next when it is coupled. */
static void dc_motion(const sd_design_mode *md, char *buf, size_t size)
{
    int a = md->dominant, b = -1;
    for (int j = 0; j < 6; j++)
        if (j != a && (j < 3) != (a < 3) && (b < 0 || md->mass_share[j] > md->mass_share[b]))
            b = j;
    if (md->coupling > 0.01 && b >= 0)
        snprintf(buf, size, "%s + %s", DIRS6[a], DIRS6[b]);
    else
        snprintf(buf, size, "%s", DIRS6[a]);
}

static const char *dc_in_band(const sd_design_report *r, double f)
{
    if (isnan(r->band_lo))
        return "";
    return f < r->band_lo ? "below the band" : f > r->band_hi ? "above the band" : "in the band";
}

static void dc_print_mounts(const sd_design_report *r)
{
    printf("mount  type     part         static load roll/shear/ct (lbf)  ct deflection  rated "
           "(lbf)      ct stroke left c/t (in)  flags\n");
    for (int i = 0; i < r->nmounts; i++) {
        const sd_design_mount *m = &r->mounts[i];
        char rated[40] = "-", part[40] = "-", fl[64];
        if (m->part) {
            snprintf(part, sizeof part, "%s%s", m->part->name, m->recognised ? "*" : "");
            snprintf(rated, sizeof rated, "%.4g-%.4g", m->part->load_min, m->part->load_max);
        }
        printf("%-6s %-8s %-12s %8.2f %8.2f %8.2f       %8.4f in    %-15s %6.3f / %-6.3f "
               "(%3.0f%%/%3.0f%%)  %s\n",
               m->name, m->type_name, part, m->load[0], m->load[1], m->load[2],
               m->deflection[SD_MOUNT_CT], rated, m->left_c, m->left_t,
               100 * m->left_c / m->stroke_c, 100 * m->left_t / m->stroke_t,
               dc_flags(m->flags, fl, sizeof fl));
    }
    int recog = 0;
    for (int i = 0; i < r->nmounts; i++)
        recog |= r->mounts[i].recognised;
    if (recog)
        printf("  (* recognised from the model's curves)\n");
    printf("static balance: mount forces (%.6g, %.6g, %.6g) lbf, their moment about G (%.3g, "
           "%.3g, %.3g) lbf in; W = %.6g lbf\n",
           dc_tiny(r->force[0], r->weight), dc_tiny(r->force[1], r->weight),
           dc_tiny(r->force[2], r->weight), dc_tiny(r->moment[0], r->weight),
           dc_tiny(r->moment[1], r->weight), dc_tiny(r->moment[2], r->weight), r->weight);
}

static void dc_print_centre(const sd_design_report *r)
{
    if (isnan(r->offset)) {
        printf("elastic centre: none (the translational stiffness is singular: a free "
               "direction)\n");
        return;
    }
    printf("elastic centre from the CG: x %.4f, y %.4f, z %.4f in (offset %.4f in); coupling no "
           "point removes %.4f in\n",
           dc_z(r->centre[0]), dc_z(r->centre[1]), dc_z(r->centre[2]), r->offset, r->residual);
    static const char *const pairs[3][2] = {{"y", "z"}, {"x", "z"}, {"x", "y"}};
    for (int j = 0; j < 3; j++)
        printf("  a force along %s acts without rotation along the line %s = %.4f, %s = %.4f in "
               "(twist %.4f in)\n",
               DIRS6[j], pairs[j][0], dc_z(r->line[j][0]), pairs[j][1], dc_z(r->line[j][1]),
               dc_z(r->twist[j]));
}

static void dc_print_modes(const sd_design_report *r)
{
    if (!isnan(r->band_lo))
        printf("frequencies (Hz), band %g-%g Hz:\n", r->band_lo, r->band_hi);
    else
        printf("frequencies (Hz):\n");
    printf("  uncoupled: x %.4g, y %.4g, z %.4g, rx %.4g, ry %.4g, rz %.4g; vertical %.4g Hz%s%s\n",
           r->uncoupled[0], r->uncoupled[1], r->uncoupled[2], r->uncoupled[3], r->uncoupled[4],
           r->uncoupled[5], r->vertical, isnan(r->band_lo) ? "" : ", ",
           dc_in_band(r, r->vertical));
    printf("  mode  frequency  motion    coupling  effective mass %%: x     y     z     rx    ry"
           "    rz\n");
    for (int k = 0; k < 6; k++) {
        const sd_design_mode *md = &r->modes[k];
        char mo[32];
        dc_motion(md, mo, sizeof mo);
        printf("  %4d  %9.4g  %-8s  %8.3g", k + 1, md->freq, mo, md->coupling);
        printf("                  ");
        for (int j = 0; j < 6; j++)
            printf(" %5.1f", 100 * md->mass_share[j]);
        printf("  %s\n", dc_in_band(r, md->freq));
    }
}

static void dc_print_sway(const sd_design_report *r)
{
    printf("sway space a %g in/s velocity step needs (linear: the sum over the modes of |V Gamma "
           "/ w| at the worst output point):\n",
           r->velocity);
    for (int j = 0; j < 3; j++)
        printf("  step along %s: x %.3f in (p%d), y %.3f in (p%d), z %.3f in (p%d)\n", DIRS6[j],
               r->sway[j][0], r->sway_point[j][0] + 1, r->sway[j][1], r->sway_point[j][1] + 1,
               r->sway[j][2], r->sway_point[j][2] + 1);
}

static void dc_print(const char *model, const sd_design_report *r)
{
    printf("%s: %d active mount%s, W %.6g lbf; from the static equilibrium and its "
           "linearisation\n",
           model, r->nmounts, r->nmounts == 1 ? "" : "s", r->weight);
    dc_print_mounts(r);
    dc_print_centre(r);
    dc_print_modes(r);
    dc_print_sway(r);
    if (r->nflagged)
        printf("%d mount%s flagged\n", r->nflagged, r->nflagged == 1 ? "" : "s");
}

/* ---- the report as a table ---- */

static void dc_row(sd_table *t, double v, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void dc_row(sd_table *t, double v, const char *fmt, ...)
{
    char label[160];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(label, sizeof label, fmt, ap);
    va_end(ap);
    sd_table_text_row(t, label, &v, 1);
}

static int dc_write_report(const char *path, const sd_design_report *r, sd_diags *d)
{
    sd_table *t = sd_table_open(path, d);
    if (!t)
        return SD_EIO;
    const char *value = "value";
    sd_table_header(t, "quantity", &value, 1);
    for (int i = 0; i < r->nmounts; i++) {
        const sd_design_mount *m = &r->mounts[i];
        for (int a = 0; a < SD_MOUNT_AXES; a++) {
            const char *an = sd_mount_axis_name((sd_mount_axis)a);
            dc_row(t, m->load[a], "%s load %s (lbf)", m->name, an);
            dc_row(t, m->deflection[a], "%s deflection %s (in)", m->name, an);
            dc_row(t, m->stiffness[a], "%s stiffness %s (lbf/in)", m->name, an);
        }
        dc_row(t, m->left_c, "%s ct stroke left compression (in)", m->name);
        dc_row(t, m->left_t, "%s ct stroke left tension (in)", m->name);
        if (m->part) {
            dc_row(t, m->part->load_min, "%s rated load min (lbf)", m->name);
            dc_row(t, m->part->load_max, "%s rated load max (lbf)", m->name);
        }
        dc_row(t, m->flags, "%s flags (1 overload, 2 tension, 4 stroke, 8 light)", m->name);
    }
    for (int j = 0; j < 3; j++) {
        dc_row(t, r->force[j], "mount force sum %s (lbf)", DIRS6[j]);
        dc_row(t, r->moment[j], "mount moment sum %s (lbf in)", DIRS6[j]);
    }
    for (int j = 0; j < 3; j++)
        dc_row(t, r->centre[j], "elastic centre %s (in)", DIRS6[j]);
    dc_row(t, r->offset, "elastic centre offset (in)");
    dc_row(t, r->residual, "coupling no point removes (in)");
    for (int j = 0; j < 6; j++)
        dc_row(t, r->uncoupled[j], "uncoupled frequency %s (Hz)", DIRS6[j]);
    for (int k = 0; k < 6; k++) {
        const sd_design_mode *md = &r->modes[k];
        dc_row(t, md->freq, "mode %d frequency (Hz)", k + 1);
        dc_row(t, md->coupling, "mode %d coupling index", k + 1);
        for (int j = 0; j < 6; j++)
            dc_row(t, md->mass_share[j], "mode %d effective mass %s", k + 1, DIRS6[j]);
        for (int j = 0; j < 6; j++)
            dc_row(t, md->shape[j], "mode %d shape %s", k + 1, DIRS6[j]);
    }
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++)
            dc_row(t, r->sway[j][k], "sway step %s displacement %s (in)", DIRS6[j], DIRS6[k]);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            dc_row(t, r->K[i][j], "stiffness %s %s", DIRS6[i], DIRS6[j]);
    return sd_table_close(t, 1, d);
}

/* 1 when path names a model file (.xmile, .stmx, .itmx): -o writes the model as analysed. */
static int dc_is_model(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot && (strcmp(dot, ".xmile") == 0 || strcmp(dot, ".stmx") == 0 ||
                   strcmp(dot, ".itmx") == 0);
}

/* ---- the search's table ---- */

static void dc_print_result(const sd_design_result *res)
{
    const sd_design_report *a = res->first, *b = res->last;
    printf("search: %s, %d analyses\n", res->algorithm, res->evals);
    if (res->what == SD_DESIGN_PARTS)
        for (int i = 0; i < res->ntypes; i++)
            printf("  mount type %-10s %-14s -> %s\n", res->types[i],
                   res->part_before[i] ? res->part_before[i]->name : "(the model's curves)",
                   res->part_after[i] ? res->part_after[i]->name : "(the model's curves)");
    else
        for (int i = 0; i < res->n; i++)
            printf("  %-28s %10.4f -> %10.4f\n", res->names[i], res->before[i], res->after[i]);
    printf("                                   before      after\n");
    printf("  elastic centre offset (in)   %10.4f %10.4f\n", a->offset, b->offset);
    for (int j = 0; j < 3; j++)
        printf("    centre %s (in)               %10.4f %10.4f\n", DIRS6[j], dc_z(a->centre[j]),
               dc_z(b->centre[j]));
    printf("  coupling no point removes    %10.4f %10.4f\n", a->residual, b->residual);
    printf("  vertical frequency (Hz)      %10.4f %10.4f\n", a->vertical, b->vertical);
    for (int k = 0; k < 6; k++)
        printf("  mode %d (Hz), coupling        %10.4f %10.4f     %8.3g %8.3g\n", k + 1,
               a->modes[k].freq, b->modes[k].freq, a->modes[k].coupling, b->modes[k].coupling);
    double sa = 0, sb = 0;
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) {
            sa = fmax(sa, a->sway[j][k]);
            sb = fmax(sb, b->sway[j][k]);
        }
    printf("  largest linear sway (in)     %10.4f %10.4f\n", sa, sb);
    printf("  mounts flagged               %10d %10d\n", a->nflagged, b->nflagged);
}

/* ---- the command ---- */

static int dc_parse(int argc, char **argv, design_args *a, sd_diags *d)
{
    sd_design_options_default(&a->opt);
    if (cli_parse(&design_cmd, argc, argv, 1, 0, NULL, a, d) != 0)
        return -1;
    if (!a->model) {
        sd_diags_add(d, NULL, 0, 0, "design: no model given (see simple design --help)");
        return -1;
    }
    /* the analysis is of the static state and the modes: a record or data would change
     * nothing it computes, and to take them silently would be to mislead */
    if (a->mo.input || a->mo.data.n) {
        sd_diags_add(d, NULL, 0, 0, "design: %s changes nothing the design analysis computes (the "
                                    "static state, the modes, a velocity step's sway): give it to "
                                    "simple run",
                     a->mo.input ? "--input" : "--data");
        return -1;
    }
    if (a->band && dc_band(a->band, &a->opt, d) != 0)
        return -1;
    if (a->optimize && strcmp(a->optimize, "positions") != 0 &&
        strcmp(a->optimize, "angles") != 0 && strcmp(a->optimize, "parts") != 0) {
        sd_diags_add(d, NULL, 0, 0, "design: --optimize takes positions, angles or parts, not "
                                    "'%s'", a->optimize);
        return -1;
    }
    if (a->optimize && !a->out) {
        sd_diags_add(d, NULL, 0, 0, "design: --optimize needs -o NEW.xmile for the new model");
        return -1;
    }
    if (a->optimize && strcmp(a->optimize, "parts") != 0 && !a->bounds) {
        sd_diags_add(d, NULL, 0, 0, "design: --optimize %s needs --bounds FILE", a->optimize);
        return -1;
    }
    if (!a->optimize && (a->bounds || a->symmetric || a->max_evals)) {
        sd_diags_add(d, NULL, 0, 0, "design: --bounds, --symmetric and --max-evals belong to "
                                    "--optimize");
        return -1;
    }
    return a->out ? dc_output_ok(a->out, d) : 0;
}

/* The session: the model, the library, the parts and constants. */
static sd_design *dc_session(const design_args *a, sd_mountlib **lib, int *status, sd_diags *d)
{
    *status = CLI_BAD_INPUT;
    sd_design *g = sd_design_new(a->model, d);
    if (!g)
        return NULL;
    int lrc = sd_mountlib_open(a->mo.mount_path, lib, d);
    if (!*lib || lrc == SD_ENOMEM) {
        *status = CLI_RUN_FAILED;
        sd_design_free(g);
        return NULL;
    }
    sd_design_library(g, *lib);
    for (int i = 0; i < a->mo.mounts.n; i++) {
        char type[128];
        const sd_mount *p;
        if (cli_mount_split(a->mo.mounts.v[i], *lib, type, sizeof type, &p, d) != 0 ||
            sd_design_part(g, type, p, d) != SD_OK) {
            sd_design_free(g);
            return NULL;
        }
    }
    for (int i = 0; i < a->mo.gfs.n; i++) {
        char name[512], shipped[4200];
        const char *file;
        double *x = NULL, *y = NULL;
        int n = 0, rc = SD_EMODEL;
        if (cli_assignment(a->mo.gfs.v[i], "design", "--gf", name, sizeof name, &file, d) == 0 &&
            sd_points_read(cli_shipped_path(file, shipped, sizeof shipped), &x, &y, &n, d) == 0)
            rc = sd_design_table(g, name, x, y, n, d);
        free(x);
        free(y);
        if (rc != SD_OK) {
            sd_design_free(g);
            return NULL;
        }
    }
    for (int i = 0; i < a->mo.sets.n; i++) {
        char name[512];
        const char *text;
        double v;
        if (cli_assignment(a->mo.sets.v[i], "design", "--set", name, sizeof name, &text, d) != 0)
            break;
        if (cli_number(text, &v) != 0) {
            sd_diags_add(d, NULL, 0, 0, "design: --set %s: '%s' is not a number", name, text);
            break;
        }
        if (sd_design_set(g, name, v, d) != SD_OK)
            break;
        if (i == a->mo.sets.n - 1)
            *status = CLI_OK;
    }
    if (a->mo.sets.n == 0)
        *status = CLI_OK;
    if (*status != CLI_OK) {
        sd_design_free(g);
        return NULL;
    }
    return g;
}

static int dc_optimize(const design_args *a, sd_design *g, sd_diags *d)
{
    sd_design_search q = {0};
    q.what = strcmp(a->optimize, "positions") == 0 ? SD_DESIGN_POSITIONS
             : strcmp(a->optimize, "angles") == 0  ? SD_DESIGN_ANGLES
                                                   : SD_DESIGN_PARTS;
    q.max_evals = a->max_evals;
    q.bounds_file = a->bounds;
    if (a->symmetric && dc_symmetric(a->symmetric, &q.symmetric, d) != 0)
        return CLI_BAD_INPUT;
    sd_bounds *b = NULL;
    if (a->bounds) {
        if (!(b = sd_bounds_read(a->bounds, d)))
            return CLI_BAD_INPUT;
        if (b->noptions > 0)
            sd_diags_note(d, a->bounds, 0, 0, "its %d option line%s (':...') %s not used by the "
                                              "design tool",
                          b->noptions, b->noptions == 1 ? "" : "s",
                          b->noptions == 1 ? "is" : "are");
    }
    q.bounds = b;
    sd_design_result *res = NULL;
    int rc = sd_design_optimize(g, &a->opt, &q, &res, d);
    sd_bounds_free(b);
    if (rc != SD_OK)
        return cli_status(rc);
    printf("%s: before the search\n", a->model);
    dc_print(a->model, res->first);
    printf("\n%s: after the search\n", a->model);
    dc_print(a->model, res->last);
    printf("\n");
    dc_print_result(res);
    rc = sd_design_write(g, res, a->out, d);
    if (rc == SD_OK)
        printf("-> %s\n", a->out);
    sd_design_result_free(res);
    return cli_status(rc);
}

int cmd_design(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&design_cmd, argc, argv, &early);
    if (!d)
        return early;
    design_args a = {0};
    sd_mountlib *lib = NULL;
    sd_design *g = NULL;
    sd_design_report *r = NULL;
    int status = CLI_BAD_INPUT;
    if (dc_parse(argc, argv, &a, d) != 0)
        goto done;
    if (!(g = dc_session(&a, &lib, &status, d)))
        goto done;
    if (a.optimize) {
        status = dc_optimize(&a, g, d);
        goto done;
    }
    int rc = sd_design_analyse(g, &a.opt, &r, d);
    if (rc != SD_OK) {
        status = cli_status(rc);
        goto done;
    }
    dc_print(a.model, r);
    rc = !a.out ? SD_OK : dc_is_model(a.out) ? sd_design_write(g, NULL, a.out, d)
                                             : dc_write_report(a.out, r, d);
    if (rc == SD_OK && a.out)
        printf("-> %s\n", a.out);
    status = cli_status(rc);
done:
    fflush(stdout);
    sd_diags_print(d, stderr);
    sd_design_report_free(r);
    sd_design_free(g);
    sd_mountlib_free(lib);
    sd_diags_free(d);
    cli_model_args_free(&a.mo);
    return status;
}
