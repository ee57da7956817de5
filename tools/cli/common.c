/* common.c: what the subcommands share: loading with diagnostics, exit statuses, signals. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

int cli_limit(const cli_opt *o, const char *val, void *dest, const char *who, sd_diags *d)
{
    (void)o;
    return sd_limits_parse(dest, val, who, d);
}

const char *cli_shipped_path(const char *path, char *buf, size_t size)
{
    if (!path || path[0] == '/' || access(path, F_OK) == 0)
        return path;
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return path;
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash)
        return path;
    *slash = '\0';
    /* PREFIX/bin/simple: the models are in PREFIX/share/simple/models */
    if ((size_t)snprintf(buf, size, "%s/../share/simple/%s", exe, path) >= size ||
        access(buf, F_OK) != 0)
        return path;
    return buf;
}

int cli_limits(const sd_limits *given, sd_limits *out, sd_diags *d)
{
    memset(out, 0, sizeof *out);
    const char *env = getenv("SIMPLE_LIMITS");
    int rc = 0;
    if (env && *env) {
        char *copy = strdup(env), *save = NULL;
        if (!copy)
            return -1;
        for (char *t = strtok_r(copy, ", \t\n", &save); t; t = strtok_r(NULL, ", \t\n", &save))
            if (sd_limits_parse(out, t, "SIMPLE_LIMITS", d) != 0)
                rc = -1;
        free(copy);
    }
    for (int k = 0; given && k < SD_NLIMITS; k++)
        if (given->max[k] > 0)
            out->max[k] = given->max[k];
    return rc;
}

int cli_print_limits(const sd_limits *given, FILE *out, sd_diags *d)
{
    sd_limits l;
    if (cli_limits(given, &l, d) != 0)
        return -1;
    fprintf(out, "%-20s %14s %14s  %s\n", "limit", "value", "default", "what it bounds");
    for (int k = 0; k < SD_NLIMITS; k++) {
        char v[32], def[32];
        snprintf(v, sizeof v, "%.15g", sd_limits_get(&l, (sd_limit)k));
        snprintf(def, sizeof def, "%.15g", sd_limit_default((sd_limit)k));
        fprintf(out, "%-20s %14s %14s  %s\n", sd_limit_name((sd_limit)k), v, def,
                sd_limit_what((sd_limit)k));
    }
    return 0;
}

sd_model *cli_load(const char *path, const sd_limits *limits, sd_diags *d)
{
    return cli_load_data(path, NULL, limits, d);
}

sd_model *cli_load_data(const char *path, const cli_strings *data, const sd_limits *limits,
                        sd_diags *d)
{
    char shipped[4200];
    path = cli_shipped_path(path, shipped, sizeof shipped);
    sd_model *m = NULL;
    int before = sd_diags_count(d);
    sd_limits l;
    if (cli_limits(limits, &l, d) != 0)
        return NULL;
    int rc = data && data->n ? sd_model_load_data_limited(path, data->v, data->n, &l, d, &m)
                             : sd_model_load_limited(path, &l, d, &m);
    /* A failure must never be silent (out of memory, say, comes without a diagnostic). */
    if (!m && sd_diags_count(d) == before)
        sd_diags_add(d, path, 0, 0, "%s",
                     rc == SD_ENOMEM ? "out of memory while reading the model"
                                     : "the model could not be loaded");
    return m;
}

int cli_status(int rc)
{
    switch (rc) {
    case SD_OK: return CLI_OK;
    case SD_ERUN: return CLI_RUN_FAILED;
    default: return CLI_BAD_INPUT;
    }
}

/* The only mutable global of the program: a signal handler can reach nothing else. */
static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

int cli_interrupted(void) { return interrupted != 0; }

void cli_catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

char *cli_strf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s) {
        va_start(ap, fmt);
        vsnprintf(s, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    return s;
}

int cli_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(x))
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    if (*end)
        return -1;
    *out = x;
    return 0;
}

char *cli_default_output(const char *input, const char *suffix)
{
    const char *base = strrchr(input, '/');
    base = base ? base + 1 : input;
    const char *dot = strrchr(base, '.');
    size_t n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    return cli_strf("%.*s%s", (int)n, base, suffix);
}

int cli_assignment(const char *arg, const char *who, const char *opt, char *name, size_t size,
                   const char **value, sd_diags *d)
{
    const char *eq = strrchr(arg, '=');
    if (!eq || eq == arg || !eq[1] || (size_t)(eq - arg) >= size) {
        sd_diags_add(d, NULL, 0, 0, "%s: %s needs NAME=VALUE, not '%s'", who, opt, arg);
        return -1;
    }
    memcpy(name, arg, (size_t)(eq - arg));
    name[eq - arg] = '\0';
    *value = eq + 1;
    return 0;
}

int cli_apply_sets(sd_sim *s, const cli_strings *sets, const char *who, sd_diags *d)
{
    for (int i = 0; i < sets->n; i++) {
        char name[512];
        const char *text;
        double v;
        if (cli_assignment(sets->v[i], who, "--set", name, sizeof name, &text, d) != 0)
            return -1;
        if (cli_number(text, &v) != 0) {
            sd_diags_add(d, NULL, 0, 0, "%s: --set %s: '%s' is not a number", who, name, text);
            return -1;
        }
        if (sd_sim_set(s, name, v, d) != SD_OK)
            return -1;
    }
    return 0;
}

int cli_pick_columns(const sd_model *m, const char *vars, const char *who, int **pick,
                     int *npick, sd_diags *d)
{
    *pick = NULL;
    *npick = 0;
    if (!vars)
        return 0;
    int cap = sd_model_var_count(m) + 1;
    for (const char *p = vars; *p; p++)
        cap += *p == ',';
    int *cols = malloc((size_t)cap * sizeof(int));
    char *copy = strdup(vars);
    int rc = 0;
    if (!cols || !copy) {
        free(cols);
        free(copy);
        return -1;
    }
    for (char *at = copy, *tok; (tok = sd_next_name(&at));) {
        if (!*tok)
            continue;
        int count;
        int i = sd_model_find_columns(m, tok, &count); /* an array's name: all its elements */
        if (i < 0) {
            char why[1200];
            sd_diags_add(d, NULL, 0, 0, "%s: --vars: %s", who,
                         sd_model_unknown(m, tok, why, sizeof why));
            rc = -1;
            continue;
        }
        for (int k = 0; k < count && *npick < cap; k++)
            cols[(*npick)++] = i + k;
    }
    free(copy);
    if (rc != 0 || *npick == 0) {
        if (rc == 0)
            sd_diags_add(d, NULL, 0, 0, "%s: --vars names no variable", who);
        free(cols);
        *npick = 0;
        return -1;
    }
    *pick = cols;
    return 0;
}
