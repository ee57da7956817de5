/* optcontrol.c: Vensim's optimization control files, .voc (see studies.h).
 *
 * Options first, ":KEYWORD=value", as Vensim's help describes them: capitals, blanks and
 * underscores in keywords and values do not count, a keyword may be cut to its first four
 * letters, the last of repeated options wins, {comments} may stand anywhere (across lines too)
 * and ":COMMENT" lines are remarks. Then one searched constant a line. What this file reads
 * itself is the options and the comments; a parameter line goes to the engine's reader of
 * search bounds (sd_bound_parse), the one parser of those lines that the design tool's bounds
 * files use too. A keyword SIMPLE does not know is an error at its line, so that a misspelt
 * option never silently leaves a default in place; Vensim's keywords that mean nothing here
 * (its output level, its trace switch, ...) get a note.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "studies.h"
#include "text.h"

/* The options SIMPLE reads. */
enum {
    VC_OPTIMIZER, VC_SENSITIVITY, VC_FRACTIONAL_TOLERANCE, VC_MAX_ITERATIONS,
    VC_MULTIPLE_START, VC_RESTART_MAX, VC_SEED, VC_COMMENT, VC_NREAD
};
static const char *const vc_keys[] = {
    /* read (in the order of the enum above), written without blanks or underscores */
    "OPTIMIZER", "SENSITIVITY", "FRACTIONALTOLERANCE", "MAXITERATIONS", "MULTIPLESTART",
    "RESTARTMAX", "SEED", "COMMENT",
    /* Vensim's, with no use here */
    "OUTPUTLEVEL", "TRACE", "PASSLIMIT", "TOLERANCEMULTIPLIER", "ABSOLUTETOLERANCE",
    "SCALEABSOLUTE", "VECTORPOINTS", "RANDOMNUMBER",
};
enum { VC_NKEYS = sizeof vc_keys / sizeof vc_keys[0] };

/* s without blanks and underscores, in capitals, into out (size bytes). */
static char *vc_norm(const char *from, const char *to, char *out, size_t size)
{
    size_t n = 0;
    for (const char *p = from; p < to && n + 1 < size; p++)
        if (*p != ' ' && *p != '\t' && *p != '_')
            out[n++] = (char)toupper((unsigned char)*p);
    out[n] = '\0';
    return out;
}

/* The keyword a normalised key names: the whole of one, or its first four letters or more
 * (unambiguous); -1 for none, -2 for more than one. */
static int vc_keyword(const char *key)
{
    size_t n = strlen(key);
    if (strcmp(key, "COM") == 0)
        return VC_COMMENT; /* Vensim writes ":COM" */
    int found = -1;
    for (int k = 0; k < VC_NKEYS; k++) {
        if (strcmp(key, vc_keys[k]) == 0)
            return k;
        if (n >= 4 && strncmp(key, vc_keys[k], n) == 0)
            found = found == -1 ? k : -2;
    }
    return found;
}

/* A positive number (or any, with any set), the whole of s: 0 or -1. */
static int vc_number(const char *s, double *x)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    if (end == s || *end || errno == ERANGE || !isfinite(v))
        return -1;
    *x = v;
    return 0;
}

static int vc_whole(const char *s, double lo, double hi, long *out)
{
    double x;
    if (vc_number(s, &x) != 0 || x != floor(x) || x < lo || x > hi)
        return -1;
    *out = (long)x;
    return 0;
}

/* One option line (without its ':'), at column col of line. 0 or -1 after an error. */
static int vc_option(sd_voc *c, const char *file, int line, const char *text, int col,
                     sd_diags *d)
{
    const char *eq = strchr(text, '=');
    char key[64], val[64];
    const char *kend = eq ? eq : text + strcspn(text, " \t");
    vc_norm(text, kend, key, sizeof key);
    int k = vc_keyword(key);
    if (k == VC_COMMENT)
        return 0;
    char written[64];
    snprintf(written, sizeof written, "%.*s", (int)(kend - text), text);
    if (k == -2) {
        sd_diags_add(d, file, line, col, "':%s' could be more than one option: write more of "
                                         "its name", written);
        return -1;
    }
    if (k == -1) {
        sd_diags_add(d, file, line, col, "unknown option ':%s' (SIMPLE reads :OPTIMIZER, "
                                         ":SENSITIVITY, :FRACTIONAL_TOLERANCE, "
                                         ":MAX_ITERATIONS, :MULTIPLE_START, :RESTART_MAX, "
                                         ":SEED and :COMMENT)", written);
        return -1;
    }
    if (k >= VC_NREAD) {
        sd_diags_note(d, file, line, col, "Vensim's ':%s' has no use in SIMPLE: ignored",
                      written);
        return 0;
    }
    int vcol = col + (eq ? (int)(eq - text) + 1 : (int)strlen(text));
    if (!eq) {
        sd_diags_add(d, file, line, vcol, "':%s' needs a value: ':%s=...'", written, written);
        return -1;
    }
    const char *v = eq + 1;
    while (*v == ' ' || *v == '\t')
        v++;
    vc_norm(v, v + strlen(v), val, sizeof val);
    const char *bad = NULL; /* what the value should have been */
    switch (k) {
    case VC_OPTIMIZER:
        if (strcmp(val, "POWELL") == 0)
            c->optimize = 1;
        else if (strcmp(val, "OFF") == 0)
            c->optimize = 0;
        else
            bad = "POWELL or OFF";
        break;
    case VC_SENSITIVITY: {
        /* OFF, PAYOFF_VALUE[=v], PAYOFF_PERCENT[=v] */
        const char *veq = strchr(v, '=');
        char word[64];
        vc_norm(v, veq ? veq : v + strlen(v), word, sizeof word);
        double x = NAN;
        if (veq && vc_number(veq + 1, &x) != 0) {
            bad = "OFF, PAYOFF_VALUE=number or PAYOFF_PERCENT=number";
            break;
        }
        if (strcmp(word, "OFF") == 0 && !veq) {
            c->sensitivity = SD_VOC_SENS_OFF;
        } else if (strcmp(word, "PAYOFFVALUE") == 0) {
            c->sensitivity = SD_VOC_PAYOFF_VALUE;
            c->sens_value = veq ? x : 4.0;
        } else if (strcmp(word, "PAYOFFPERCENT") == 0) {
            c->sensitivity = SD_VOC_PAYOFF_PERCENT;
            c->sens_value = veq ? x : 10.0;
        } else if (strcmp(word, "PARAMETERPERCENT") == 0 || strcmp(word, "ALLCONSTANTS") == 0 ||
                   strcmp(word, "PAYOFFMCMC") == 0) {
            sd_diags_add(d, file, line, vcol, "SIMPLE computes the intervals where the payoff "
                                              "falls by a value (PAYOFF_VALUE) or a percent "
                                              "(PAYOFF_PERCENT), not %s", v);
            return -1;
        } else {
            bad = "OFF, PAYOFF_VALUE=number or PAYOFF_PERCENT=number";
            break;
        }
        if (c->sensitivity != SD_VOC_SENS_OFF && !(c->sens_value > 0)) {
            sd_diags_add(d, file, line, vcol, "the payoff's fall that bounds an interval must "
                                              "be above 0");
            return -1;
        }
        break;
    }
    case VC_FRACTIONAL_TOLERANCE: {
        double x;
        if (vc_number(v, &x) != 0 || !(x > 0) || !(x < 1))
            bad = "a number between 0 and 1";
        else
            c->tolerance = x;
        break;
    }
    case VC_MAX_ITERATIONS:
        if (vc_whole(v, 1, 1e9, &c->max_iterations) != 0)
            bad = "a whole number of at least 1";
        break;
    case VC_MULTIPLE_START:
        if (strcmp(val, "OFF") == 0)
            c->multiple_start = SD_VOC_START_OFF;
        else if (strcmp(val, "RANDOM") == 0)
            c->multiple_start = SD_VOC_START_RANDOM;
        else if (strcmp(val, "RRANDOM") == 0 || strcmp(val, "GRID") == 0 ||
                 strcmp(val, "XPARALLEL") == 0 || strcmp(val, "RPARALLEL") == 0 ||
                 strcmp(val, "VECTOR") == 0 || strcmp(val, "SVECTOR") == 0) {
            sd_diags_add(d, file, line, vcol, "SIMPLE restarts from random points "
                                              "(:MULTIPLE_START=RANDOM) only, not %s", v);
            return -1;
        } else
            bad = "OFF or RANDOM";
        break;
    case VC_RESTART_MAX:
        if (vc_whole(v, 0, 1e6, &c->restart_max) != 0)
            bad = "a whole number, 0 or more";
        break;
    case VC_SEED: {
        long seed;
        if (vc_whole(v, -9e15, 9e15, &seed) != 0)
            bad = "a whole number";
        else
            c->seed = seed;
        break;
    }
    }
    if (bad) {
        sd_diags_add(d, file, line, vcol, ":%s takes %s, not '%s'", vc_keys[k], bad, v);
        return -1;
    }
    return 0;
}

/* Blanks out every comment in braces (newlines kept, so lines keep their numbers). 0, or -1
 * with *line at the unclosed brace's line. */
static int vc_uncomment(char *text, int *line)
{
    int ln = 1, depth = 0;
    for (char *p = text; *p; p++) {
        int close = *p == '}' && depth > 0;
        if (*p == '{' && depth++ == 0)
            *line = ln;
        if (*p == '\n' || *p == '\r') {
            if (!(*p == '\r' && p[1] == '\n'))
                ln++;
        } else if (depth > 0) {
            *p = ' ';
        }
        depth -= close;
    }
    return depth > 0 ? -1 : 0;
}

/* A parameter line: min <= name [= start] <= max, through the engine's reader of bounds. */
static int vc_param(sd_voc *c, const char *file, int line, const char *text, sd_diags *d)
{
    sd_bound b;
    int rc = sd_bound_parse(text, file, line, &b, d);
    if (rc != SD_OK)
        return rc;
    if (b.tolerance)
        sd_diags_note(d, file, line, 0, "the tolerance after '|' is not used: SIMPLE's search "
                                        "stops at :FRACTIONAL_TOLERANCE of each range");
    char key[512], other[512];
    sd_canonical_name(b.name, key, sizeof key);
    for (int i = 0; i < c->nparams; i++)
        if (strcmp(sd_canonical_name(c->params[i].name, other, sizeof other), key) == 0) {
            sd_diags_add(d, file, line, 1, "'%s' is searched twice (first at line %d)", b.name,
                         c->params[i].line);
            sd_bound_clear(&b);
            return SD_EMODEL;
        }
    if (SD_GROW(c->params, c->capparams, c->nparams + 1) != 0) {
        sd_bound_clear(&b);
        return SD_ENOMEM;
    }
    sd_calib_param *p = &c->params[c->nparams++];
    p->name = b.name;
    p->min = b.min;
    p->max = b.max;
    p->min_name = b.min_name;
    p->max_name = b.max_name;
    p->start = b.initial;
    p->line = line;
    free(b.tolerance);
    return SD_OK;
}

void sd_voc_free(sd_voc *c)
{
    if (!c)
        return;
    for (int i = 0; i < c->nparams; i++) {
        free(c->params[i].name);
        free(c->params[i].min_name);
        free(c->params[i].max_name);
    }
    free(c->params);
    free(c->names);
    free(c->path);
    free(c);
}

int sd_voc_parse(const char *text, size_t len, const char *name, sd_voc **out, sd_diags *d)
{
    *out = NULL;
    sd_voc *c = calloc(1, sizeof *c);
    char *buf = malloc(len + 1);
    if (!c || !buf || !(c->path = strdup(name))) {
        free(buf);
        sd_voc_free(c);
        return SD_ENOMEM;
    }
    /* Vensim's defaults */
    c->optimize = 1;
    c->sensitivity = SD_VOC_SENS_OFF;
    c->tolerance = 0.0003;
    c->max_iterations = 1000;
    c->seed = 1;
    memcpy(buf, text, len);
    buf[len] = '\0';
    int errors = 0, open_line = 0, nomem = 0;
    if (memchr(buf, '\0', len)) {
        sd_diags_add(d, name, 0, 0, "not a text file (it holds a NUL byte)");
        free(buf);
        sd_voc_free(c);
        return SD_EMODEL;
    }
    int unclosed = vc_uncomment(buf, &open_line) != 0;
    if (unclosed) { /* the rest of the file would be one comment: nothing else to say */
        sd_diags_add(d, name, open_line, 0, "the comment '{' is not closed");
        errors++;
    }
    int line = 0;
    for (char *at = buf, *s; !unclosed && (s = st_line(&at));) {
        line++;
        if (line == 1 && (unsigned char)s[0] == 0xef && (unsigned char)s[1] == 0xbb &&
            (unsigned char)s[2] == 0xbf)
            s += 3; /* a UTF-8 byte-order mark */
        char *p = s;
        while (*p == ' ' || *p == '\t')
            p++;
        size_t n = strlen(p);
        while (n > 0 && (p[n - 1] == ' ' || p[n - 1] == '\t'))
            p[--n] = '\0';
        if (!*p)
            continue;
        if (*p == ':') {
            if (c->nparams > 0) {
                sd_diags_add(d, name, line, (int)(p - s) + 1, "options come before the "
                                                              "searched constants");
                errors++;
            } else if (vc_option(c, name, line, p + 1, (int)(p - s) + 2, d) != 0) {
                errors++;
            }
            continue;
        }
        int rc = vc_param(c, name, line, s, d);
        nomem |= rc == SD_ENOMEM;
        errors += rc != SD_OK;
    }
    free(buf);
    if (nomem) {
        sd_voc_free(c);
        return SD_ENOMEM;
    }
    if (!errors && c->nparams == 0) {
        sd_diags_add(d, name, 0, 0, "no constant to search: give 'min <= name = start <= max' "
                                    "lines after the options");
        errors++;
    }
    if (errors) {
        sd_voc_free(c);
        return SD_EMODEL;
    }
    *out = c;
    return SD_OK;
}

int sd_voc_read(const char *path, sd_voc **out, sd_diags *d)
{
    *out = NULL;
    char *text;
    size_t len;
    int rc = sd_read_file(path, &text, &len, d);
    if (rc != SD_OK)
        return rc;
    rc = sd_voc_parse(text, len, path, out, d);
    free(text);
    return rc;
}

/* A bound's constant: its model value into *x; 0 or -1 with an error. */
static int vc_bound_value(const sd_model *m, const sd_voc *c, const sd_calib_param *p,
                          const char *name, double *x, sd_diags *d)
{
    int col = sd_model_find_var(m, name);
    if (col < 0 || !sd_model_constant(m, col, x)) {
        sd_diags_add(d, c->path, p->line, 1, "in '%s': the bound '%s' is neither a number nor "
                                             "a constant of the model", p->name, name);
        return -1;
    }
    return 0;
}

int sd_voc_bind(sd_voc *c, const sd_model *m, sd_diags *d)
{
    int errors = 0;
    for (int i = 0; i < c->nparams; i++) {
        sd_calib_param *p = &c->params[i];
        int count, first = sd_model_find_columns(m, p->name, &count);
        if (first < 0) {
            sd_diags_add(d, c->path, p->line, 1, "the model has no constant '%s'", p->name);
            errors++;
            continue;
        }
        double value = NAN;
        int constant = 1;
        for (int k = 0; k < count && constant; k++)
            constant = sd_model_constant(m, first + k, k == 0 ? &value : NULL);
        if (!constant) {
            sd_diags_add(d, c->path, p->line, 1, "'%s' is not a constant (its equation is not "
                                                 "a number): it cannot be searched", p->name);
            errors++;
            continue;
        }
        p->first = first;
        p->count = count;
        if (p->min_name && vc_bound_value(m, c, p, p->min_name, &p->min, d) != 0) {
            errors++;
            continue;
        }
        if (p->max_name && vc_bound_value(m, c, p, p->max_name, &p->max, d) != 0) {
            errors++;
            continue;
        }
        if (!(p->min < p->max)) {
            sd_diags_add(d, c->path, p->line, 1, "in '%s': the lower bound %g must be below the "
                                                 "upper bound %g", p->name, p->min, p->max);
            errors++;
            continue;
        }
        if (isnan(p->start))
            p->start = value;
        if (p->start < p->min || p->start > p->max) {
            sd_diags_add(d, c->path, p->line, 1, "in '%s': the starting value %g (the model's "
                                                 "when none is given) lies outside [%g, %g]",
                         p->name, p->start, p->min, p->max);
            errors++;
        }
    }
    if (errors)
        return SD_EMODEL;
    free(c->names);
    c->names = malloc((size_t)c->nparams * sizeof *c->names);
    if (!c->names)
        return SD_ENOMEM;
    for (int i = 0; i < c->nparams; i++)
        c->names[i] = c->params[i].name;
    return SD_OK;
}

const char *const *sd_voc_names(const sd_voc *c) { return (const char *const *)c->names; }

int sd_voc_apply(const sd_voc *c, sd_sim *s, const double *value, sd_diags *d)
{
    for (int i = 0; i < c->nparams; i++)
        for (int k = 0; k < c->params[i].count; k++)
            if (sd_sim_set_column(s, c->params[i].first + k, value[i]) != SD_OK) {
                sd_diags_add(d, c->path, c->params[i].line, 1, "'%s' is no constant of the "
                                                               "simulation's model",
                             c->params[i].name);
                return SD_EMODEL;
            }
    return SD_OK;
}
