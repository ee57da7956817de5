/* test_conformance.c: runs every XMILE model of the public conformance suite (XMILE-INDEX.tsv),
 * and every Vensim .mdl model that has a reference output beside it, through the public API and
 * compares it with the reference output (rules in csvcompare.c). Each case runs in a forked
 * child under a time limit, so an engine crash or hang is one failed case, not a dead runner.
 * Only cases listed in tests/conformance/expected-pass.txt (XMILE) and expected-pass-mdl.txt
 * (Vensim) can fail the test: the lists are ratchets, the rest is a report. */
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "clirun.h"
#include "csvcompare.h"
#include "rows.h"
#include "simple.h"
#include "testmodel.h"

#define CF_TIMEOUT 20 /* seconds a case may take before it counts as hung */
#define CF_EXPECTED SIMPLE_SOURCE_DIR "/tests/conformance/expected-pass.txt"
#define CF_EXPECTED_MDL SIMPLE_SOURCE_DIR "/tests/conformance/expected-pass-mdl.txt"

/* One case: a model file and the reference output of its folder. */
typedef struct {
    char *model;  /* path relative to the suite directory (malloc'd) */
    char *output; /* the same for the reference output (malloc'd) */
} cf_case;

/* A growable list of malloc'd strings. */
typedef struct {
    char **items; /* n strings, owned */
    int n, cap;   /* used, allocated */
} cf_list;

static int cf_list_add(cf_list *l, const char *s, size_t len)
{
    if (l->n == l->cap) {
        int cap = l->cap ? l->cap * 2 : 64;
        char **items = realloc(l->items, (size_t)cap * sizeof *items);
        if (!items)
            return -1;
        l->items = items;
        l->cap = cap;
    }
    char *copy = malloc(len + 1);
    if (!copy)
        return -1;
    memcpy(copy, s, len);
    copy[len] = '\0';
    l->items[l->n++] = copy;
    return 0;
}

static void cf_list_free(cf_list *l)
{
    for (int i = 0; i < l->n; i++)
        free(l->items[i]);
    free(l->items);
    memset(l, 0, sizeof *l);
}

static int cf_list_has(const cf_list *l, const char *s)
{
    for (int i = 0; i < l->n; i++)
        if (strcmp(l->items[i], s) == 0)
            return 1;
    return 0;
}

static int cf_strcmp_p(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Splits text into lines in place (LF, CRLF or CR) and calls fn on each, trimmed. */
static int cf_each_line(char *text, int (*fn)(void *user, char *line), void *user)
{
    char *p = text;
    while (*p) {
        char *s = p;
        while (*p && *p != '\r' && *p != '\n')
            p++;
        char *e = p;
        if (*p == '\r' && p[1] == '\n')
            p += 2;
        else if (*p)
            p++;
        *e = '\0';
        while (*s == ' ' || *s == '\t')
            s++;
        while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
            *--e = '\0';
        if (fn(user, s) != 0)
            return -1;
    }
    return 0;
}

/* The index: "folder TAB model model ... TAB output", one header line starting "dir". */
typedef struct {
    cf_case *cases; /* n cases, owned */
    int n, cap;     /* used, allocated */
} cf_index;

static char *cf_join(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    char *s = malloc(la + lb + 2);
    if (s) {
        memcpy(s, a, la);
        s[la] = '/';
        memcpy(s + la + 1, b, lb + 1);
    }
    return s;
}

static int cf_index_line(void *user, char *line)
{
    cf_index *ix = user;
    if (line[0] == '\0' || line[0] == '#')
        return 0;
    char *folder = line, *models = strchr(line, '\t');
    if (!models)
        return 0;
    *models++ = '\0';
    char *output = strchr(models, '\t');
    if (!output || strcmp(folder, "dir") == 0)
        return 0;
    *output++ = '\0';
    char *outpath = cf_join(folder, output);
    if (!outpath)
        return -1;
    char *save = NULL;
    for (char *m = strtok_r(models, " ", &save); m; m = strtok_r(NULL, " ", &save)) {
        if (ix->n == ix->cap) {
            int cap = ix->cap ? ix->cap * 2 : 128;
            cf_case *c = realloc(ix->cases, (size_t)cap * sizeof *c);
            if (!c) {
                free(outpath);
                return -1;
            }
            ix->cases = c;
            ix->cap = cap;
        }
        cf_case *c = &ix->cases[ix->n];
        c->model = cf_join(folder, m);
        c->output = strdup(outpath);
        if (!c->model || !c->output) {
            free(c->model);
            free(c->output);
            free(outpath);
            return -1;
        }
        ix->n++;
    }
    free(outpath);
    return 0;
}

static void cf_index_free(cf_index *ix)
{
    for (int i = 0; i < ix->n; i++) {
        free(ix->cases[i].model);
        free(ix->cases[i].output);
    }
    free(ix->cases);
    memset(ix, 0, sizeof *ix);
}

/* expected-pass.txt: one case path a line, '#' starts a comment. */
static int cf_expected_line(void *user, char *line)
{
    char *hash = strchr(line, '#');
    if (hash)
        *hash = '\0';
    size_t len = strlen(line);
    while (len > 0 && (line[len - 1] == ' ' || line[len - 1] == '\t'))
        len--;
    return len ? cf_list_add(user, line, len) : 0;
}

/* ---- running one case (in the child) ---- */

/* The rows a run saves, grown as they come; the step loop may not allocate, this may. */
typedef struct {
    int nvars;      /* values a row must carry */
    int nrows, cap; /* rows saved, allocated */
    double *times;  /* nrows */
    double *values; /* nrows * nvars */
    int bad_width;  /* a row came with this many values instead of nvars (0 = none) */
    int nomem;      /* growing failed */
} cf_rows;

static int cf_on_row(void *user, double time, const double *values, int nvalues)
{
    cf_rows *r = user;
    if (nvalues != r->nvars) {
        r->bad_width = nvalues ? nvalues : -1;
        return 1;
    }
    if (r->nrows == r->cap) {
        int cap = r->cap ? r->cap * 2 : 256;
        double *t = realloc(r->times, (size_t)cap * sizeof *t);
        if (t)
            r->times = t;
        double *v = realloc(r->values, (size_t)cap * (size_t)(r->nvars ? r->nvars : 1) *
                                           sizeof *v);
        if (v)
            r->values = v;
        if (!t || !v) {
            r->nomem = 1;
            return 1;
        }
        r->cap = cap;
    }
    r->times[r->nrows] = time;
    memcpy(r->values + (size_t)r->nrows * (size_t)r->nvars, values,
           (size_t)r->nvars * sizeof *values);
    r->nrows++;
    return 0;
}

/* Appends the first error of d (else its first warning) to out, shortened: the suite
 * directory is dropped from the file name and the text kept on one line. */
static void cf_first_diag(const sd_diags *d, const char *dir, char *out, size_t outlen)
{
    const char *msg = NULL;
    int n = sd_diags_count(d);
    for (int i = 0; i < n && !msg; i++) {
        const char *m = sd_diags_message(d, i);
        if (m && strstr(m, ": error: "))
            msg = m;
    }
    if (!msg && n > 0)
        msg = sd_diags_message(d, 0);
    if (!msg)
        msg = "(no diagnostic)";
    size_t dl = strlen(dir);
    if (strncmp(msg, dir, dl) == 0 && msg[dl] == '/')
        msg += dl + 1;
    size_t used = strlen(out);
    snprintf(out + used, outlen - used, "%s", msg);
    for (char *p = out + used; *p; p++)
        if (*p == '\n' || *p == '\r' || *p == '\t')
            *p = ' ';
}

/* The models whose data variables read a data file of their folder, as the run that made
 * their reference loaded it (Vensim's data sets; their folder's README says which). */
static const struct {
    const char *model; /* path in the suite */
    const char *data;  /* the data file, in the same folder */
} cf_data_of[] = {
    /* "model_to_generate_data.mdl is used to generate data.vdf, which is used by
     * test_data_from_other_model.mdl": data.tab is that run */
    {"tests/data_from_other_model/test_data_from_other_model.mdl", "data.tab"},
};

static void cf_run_case(const char *dir, const cf_case *c, cc_result *res)
{
    memset(res, 0, sizeof *res);
    char *model_path = cf_join(dir, c->model), *output_path = cf_join(dir, c->output);
    cc_table expected = {0};
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    sd_sim *s = NULL;
    cf_rows rows = {0};
    const char **names = NULL;
    char err[400];
    if (!model_path || !output_path || !d) {
        snprintf(res->reason, sizeof res->reason, "out of memory");
        goto done;
    }
    if (cc_table_read(output_path, &expected, err, sizeof err) != 0) {
        snprintf(res->reason, sizeof res->reason, "reference output: %s", err);
        goto done;
    }
    const char *data = NULL;
    for (size_t k = 0; k < sizeof cf_data_of / sizeof cf_data_of[0]; k++)
        if (strcmp(c->model, cf_data_of[k].model) == 0)
            data = cf_data_of[k].data;
    char *data_path = NULL;
    if (data) {
        const char *slash = strrchr(model_path, '/');
        size_t n = slash ? (size_t)(slash - model_path) + 1 : 0;
        data_path = malloc(n + strlen(data) + 1);
        if (data_path) {
            memcpy(data_path, model_path, n);
            strcpy(data_path + n, data);
        }
    }
    int rc = data_path ? sd_model_load_data(model_path, (const char *const *)&data_path, 1, d, &m)
                       : sd_model_load(model_path, d, &m);
    free(data_path);
    if (rc != SD_OK || !m) {
        snprintf(res->reason, sizeof res->reason, "load failed (%d): ", rc);
        cf_first_diag(d, dir, res->reason, sizeof res->reason);
        goto done;
    }
    sd_sim_options o;
    sd_sim_options_default(&o);
    if (!(s = sd_sim_new(m, &o, d))) {
        snprintf(res->reason, sizeof res->reason, "sd_sim_new failed: ");
        cf_first_diag(d, dir, res->reason, sizeof res->reason);
        goto done;
    }
    rows.nvars = sd_model_var_count(m);
    names = calloc((size_t)(rows.nvars > 0 ? rows.nvars : 1), sizeof *names);
    if (!names) {
        snprintf(res->reason, sizeof res->reason, "out of memory");
        goto done;
    }
    for (int i = 0; i < rows.nvars; i++)
        names[i] = sd_model_var_name(m, i);
    rc = sd_sim_run(s, cf_on_row, &rows, d);
    if (rows.bad_width) {
        snprintf(res->reason, sizeof res->reason,
                 "the row callback got %d values, the model has %d variables",
                 rows.bad_width < 0 ? 0 : rows.bad_width, rows.nvars);
        goto done;
    }
    if (rows.nomem) {
        snprintf(res->reason, sizeof res->reason, "out of memory after %d rows", rows.nrows);
        goto done;
    }
    if (rc != SD_OK) {
        snprintf(res->reason, sizeof res->reason, "run failed (%d) after %d rows: ", rc,
                 rows.nrows);
        cf_first_diag(d, dir, res->reason, sizeof res->reason);
        goto done;
    }
    cc_run run = {rows.nvars, names, rows.nrows, rows.times, rows.values};
    cc_compare(&expected, &run, res);

done:
    free(names);
    free(rows.times);
    free(rows.values);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
    cc_table_free(&expected);
    free(model_path);
    free(output_path);
}

/* Runs one case in a child process and reads its verdict back over a pipe. A child that dies
 * by a signal or runs past the limit (alarm in the child; a SIGKILL from here if it ignores
 * that) becomes a failed case with the reason said. */
static void cf_run_isolated(const char *dir, const cf_case *c, int timeout, cc_result *res)
{
    memset(res, 0, sizeof *res);
    int fds[2];
    if (pipe(fds) != 0) {
        snprintf(res->reason, sizeof res->reason, "pipe: %s", strerror(errno));
        return;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(res->reason, sizeof res->reason, "fork: %s", strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return;
    }
    if (pid == 0) {
        /* cmocka catches these to fail a test; in the child they must kill it instead, or a
         * crash would resume the whole suite inside the child. */
        static const int sigs[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM};
        for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
            signal(sigs[i], SIG_DFL);
        close(fds[0]);
        alarm((unsigned)timeout);
        cc_result r;
        cf_run_case(dir, c, &r);
        ssize_t w = write(fds[1], &r, sizeof r);
        _exit(w == (ssize_t)sizeof r ? 0 : 3);
    }
    close(fds[1]);

    cc_result r;
    size_t got = 0;
    int killed = 0;
    time_t deadline = time(NULL) + timeout + 5;
    while (got < sizeof r) {
        int left = (int)(deadline - time(NULL));
        struct pollfd p = {fds[0], POLLIN, 0};
        int pr = left > 0 ? poll(&p, 1, left * 1000) : 0;
        if (pr < 0 && errno == EINTR)
            continue;
        if (pr == 0) {
            kill(pid, SIGKILL);
            killed = 1;
            break;
        }
        ssize_t n = read(fds[0], (char *)&r + got, sizeof r - got);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        got += (size_t)n;
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (killed || (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)) {
        snprintf(res->reason, sizeof res->reason, "timed out after %d s", timeout);
    } else if (WIFSIGNALED(status)) {
        snprintf(res->reason, sizeof res->reason, "crashed: signal %d (%s)", WTERMSIG(status),
                 strsignal(WTERMSIG(status)));
    } else if (got < sizeof r || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        snprintf(res->reason, sizeof res->reason, "the case exited with status %d unreported",
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    } else {
        *res = r;
        res->reason[sizeof res->reason - 1] = '\0';
    }
}

/* ---- the test ---- */

static int cf_index_has(const cf_index *ix, const char *model)
{
    for (int i = 0; i < ix->n; i++)
        if (strcmp(ix->cases[i].model, model) == 0)
            return 1;
    return 0;
}

/* Rewrites expected-pass.txt: the passing cases of this run, plus the listed cases of the
 * index this run did not try (so that SIMPLE_CONFORMANCE_ONLY does not drop the rest). */
static int cf_write_expected(const char *path, const char *kind, const cf_index *ix,
                             const cf_list *listed, const cf_list *ran, const cf_list *passed)
{
    cf_list all = {0};
    for (int i = 0; i < listed->n; i++)
        if (cf_index_has(ix, listed->items[i]) && !cf_list_has(ran, listed->items[i]) &&
            cf_list_add(&all, listed->items[i], strlen(listed->items[i])) != 0)
            goto fail;
    for (int i = 0; i < passed->n; i++)
        if (!cf_list_has(&all, passed->items[i]) &&
            cf_list_add(&all, passed->items[i], strlen(passed->items[i])) != 0)
            goto fail;
    if (all.n > 1)
        qsort(all.items, (size_t)all.n, sizeof *all.items, cf_strcmp_p);
    FILE *f = fopen(path, "w");
    if (!f) {
        printf("conformance: cannot write %s: %s\n", path, strerror(errno));
        goto fail;
    }
    fprintf(f, "# %s conformance cases that must keep passing at the suite tolerance (2e-3):\n"
               "# one model path a line, relative to the suite directory.\n"
               "# tests/test_conformance.c fails when one of them fails. Rewritten from the\n"
               "# cases passing now by SIMPLE_CONFORMANCE_WRITE=1 ctest -R test_conformance.\n",
            kind);
    for (int i = 0; i < all.n; i++)
        fprintf(f, "%s\n", all.items[i]);
    int bad = fclose(f) != 0;
    printf("conformance: wrote %d cases to %s\n", all.n, path);
    cf_list_free(&all);
    return bad ? -1 : 0;
fail:
    cf_list_free(&all);
    return -1;
}

/* ---- the Vensim models: every .mdl of the suite with an output.tab or output.csv beside it */

static int cf_ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), k = strlen(tail);
    return n >= k && strcasecmp(s + n - k, tail) == 0;
}

static int cf_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f)
        fclose(f);
    return f != NULL;
}

/* The .mdl files whose reference is not the folder's output file, and why (their folder's
 * README says so); NULL: the model has none, and is no case. */
static const struct {
    const char *model;  /* path in the suite */
    const char *output; /* its reference, in the same folder, or NULL */
} cf_reference_of[] = {
    /* "model_to_generate_data.mdl is used to generate data.vdf ... The conversion of data.vdf to
     * tab file is provided": data.tab is this model's run, output.tab the other model's */
    {"tests/data_from_other_model/model_to_generate_data.mdl", "data.tab"},
    /* "test_get_time_value_simple.mdl currently used simple model. test_get_time_value.mdl,
     * future model": output.tab is the simple model's run (time -10 to 50, offsets
     * (dim - 20)/3); this one runs from 50 to 100 and has no reference yet */
    {"tests/get_time_value/test_get_time_value.mdl", NULL},
};

/* Adds the .mdl files under dir/rel (rel "" for dir itself) to ix, depth first. */
static int cf_scan_mdl(cf_index *ix, const char *dir, const char *rel, int depth)
{
    char *path = rel[0] ? cf_join(dir, rel) : strdup(dir);
    if (!path)
        return -1;
    DIR *dp = opendir(path);
    if (!dp) {
        free(path);
        return 0;
    }
    cf_list names = {0};
    struct dirent *de;
    int rc = 0;
    while ((de = readdir(dp)) != NULL)
        if (de->d_name[0] != '.' && cf_list_add(&names, de->d_name, strlen(de->d_name)) != 0)
            rc = -1;
    closedir(dp);
    if (names.n > 1)
        qsort(names.items, (size_t)names.n, sizeof *names.items, cf_strcmp_p);
    /* the reference output of this folder, if any */
    const char *output = NULL;
    char *tab = cf_join(path, "output.tab"), *csv = cf_join(path, "output.csv");
    if (tab && cf_exists(tab))
        output = "output.tab";
    else if (csv && cf_exists(csv))
        output = "output.csv";
    free(tab);
    free(csv);
    for (int i = 0; i < names.n && rc == 0; i++) {
        char *sub = rel[0] ? cf_join(rel, names.items[i]) : strdup(names.items[i]);
        if (!sub) {
            rc = -1;
            break;
        }
        if (cf_ends_with(sub, ".mdl")) {
            if (output) {
                if (ix->n == ix->cap) {
                    int cap = ix->cap ? ix->cap * 2 : 128;
                    cf_case *c = realloc(ix->cases, (size_t)cap * sizeof *c);
                    if (!c) {
                        free(sub);
                        rc = -1;
                        break;
                    }
                    ix->cases = c;
                    ix->cap = cap;
                }
                const char *ref = output;
                int listed = 0;
                for (size_t k = 0; k < sizeof cf_reference_of / sizeof cf_reference_of[0]; k++)
                    if (strcmp(sub, cf_reference_of[k].model) == 0) {
                        ref = cf_reference_of[k].output;
                        listed = 1;
                    }
                if (listed && !ref) {
                    free(sub);
                    continue;
                }
                ix->cases[ix->n].model = sub;
                ix->cases[ix->n].output = rel[0] ? cf_join(rel, ref) : strdup(ref);
                ix->n++;
                continue;
            }
        } else if (depth < 8) {
            rc = cf_scan_mdl(ix, dir, sub, depth + 1);
        }
        free(sub);
    }
    cf_list_free(&names);
    free(path);
    return rc;
}

/* Runs the cases of ix, reports each, and checks them against the ratchet list at expected
 * (kind names it in messages). Environment: SIMPLE_CONFORMANCE_ONLY (run the cases whose path
 * contains this), SIMPLE_CONFORMANCE_TIMEOUT (seconds a case, default 20),
 * SIMPLE_CONFORMANCE_WRITE=1 (rewrite the list from this run; never fails then). */
static void cf_run_suite(const char *dir, const cf_index *ix, const char *expected,
                         const char *kind)
{
    cf_list listed = {0};
    char *expected_text = cr_slurp(expected);
    if (expected_text) {
        assert_int_equal(cf_each_line(expected_text, cf_expected_line, &listed), 0);
        free(expected_text);
    } else {
        printf("conformance: %s not readable (%s): no case is required to pass\n", expected,
               strerror(errno));
    }

    const char *only = getenv("SIMPLE_CONFORMANCE_ONLY");
    const char *write_env = getenv("SIMPLE_CONFORMANCE_WRITE");
    int rewrite = write_env && strcmp(write_env, "1") == 0;
    const char *timeout_env = getenv("SIMPLE_CONFORMANCE_TIMEOUT");
    int timeout = timeout_env ? atoi(timeout_env) : CF_TIMEOUT;
    if (timeout <= 0)
        timeout = CF_TIMEOUT;

    cf_list ran = {0}, passed = {0}, regressions = {0};
    int ncases = 0, npass = 0, nstrict = 0, nfail = 0;
    for (int i = 0; i < ix->n; i++) {
        const cf_case *c = &ix->cases[i];
        if (only && !strstr(c->model, only))
            continue;
        cc_result res;
        cf_run_isolated(dir, c, timeout, &res);
        ncases++;
        const char *tag = "FAIL  ";
        if (res.pass_strict) {
            tag = "PASS  ";
            nstrict++;
        } else if (res.pass_suite) {
            tag = "PASS* ";
        }
        printf("%s%s%s%s\n", tag, c->model, res.reason[0] ? "  " : "", res.reason);
        assert_int_equal(cf_list_add(&ran, c->model, strlen(c->model)), 0);
        if (res.pass_suite) {
            npass++;
            assert_int_equal(cf_list_add(&passed, c->model, strlen(c->model)), 0);
        } else {
            nfail++;
            if (cf_list_has(&listed, c->model)) {
                char line[1024];
                snprintf(line, sizeof line, "%s  %s", c->model, res.reason);
                assert_int_equal(cf_list_add(&regressions, line, strlen(line)), 0);
            }
        }
    }
    printf("conformance (%s): %d cases, %d pass at 2e-3, %d pass strict, %d fail\n", kind, ncases,
           npass, nstrict, nfail);

    for (int i = 0; i < listed.n; i++)
        if (!cf_index_has(ix, listed.items[i]))
            printf("conformance: note: %s lists %s, which the suite has not\n", expected,
                   listed.items[i]);
    for (int i = 0; i < regressions.n; i++)
        printf("REGRESSION  %s\n", regressions.items[i]);
    int nreg = regressions.n;
    if (rewrite)
        assert_int_equal(cf_write_expected(expected, kind, ix, &listed, &ran, &passed), 0);

    cf_list_free(&ran);
    cf_list_free(&passed);
    cf_list_free(&regressions);
    cf_list_free(&listed);
    if (nreg && !rewrite)
        fail_msg("%d %s case(s) of %s no longer pass", nreg, kind, expected);
}

/* The XMILE models of XMILE-INDEX.tsv. SIMPLE_CONFORMANCE_DIR says where the suite is. */
static void test_conformance_suite(void **state)
{
    (void)state;
    const char *dir = tm_suite_dir();
    char *index_path = cf_join(dir, "XMILE-INDEX.tsv");
    assert_non_null(index_path);
    char *index_text = cr_slurp(index_path);
    free(index_path);
    if (!index_text) {
        printf("conformance suite not found at %s: skipped\n", dir);
        skip();
    }
    cf_index ix = {0};
    int rc = cf_each_line(index_text, cf_index_line, &ix);
    free(index_text);
    assert_int_equal(rc, 0);
    cf_run_suite(dir, &ix, CF_EXPECTED, "XMILE");
    cf_index_free(&ix);
}

/* The Vensim models (.mdl) of the suite that have a reference output. */
static void test_conformance_mdl(void **state)
{
    (void)state;
    const char *dir = tm_suite_dir();
    char *index_path = cf_join(dir, "XMILE-INDEX.tsv");
    assert_non_null(index_path);
    int present = cf_exists(index_path);
    free(index_path);
    if (!present) {
        printf("conformance suite not found at %s: skipped\n", dir);
        skip();
    }
    cf_index ix = {0};
    assert_int_equal(cf_scan_mdl(&ix, dir, "", 0), 0);
    cf_run_suite(dir, &ix, CF_EXPECTED_MDL, "Vensim");
    cf_index_free(&ix);
}

/* ---- simple convert, and the two readers ---- */

/* Every row of a run of m (NULL when it fails). */
static int cf_run_flat(const sd_model *m, tr_flat *out)
{
    memset(out, 0, sizeof *out);
    sd_sim_options o;
    sd_sim_options_default(&o);
    sd_sim *s = sd_sim_new(m, &o, NULL);
    int rc = s ? sd_sim_run(s, tr_keep_flat, out, NULL) : SD_EMODEL;
    sd_sim_free(s);
    return rc == SD_OK && !out->overflow ? 0 : -1;
}

/* The model at path written as XMILE by sd_model_convert and loaded back (NULL on failure). */
static sd_model *cf_converted(const char *path)
{
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    if (!mem)
        return NULL;
    sd_diags *d = sd_diags_new();
    int rc = sd_model_convert(path, mem, d);
    fclose(mem);
    sd_model *m = NULL;
    if (rc == SD_OK)
        sd_model_load_buffer(text, len, "converted.xmile", d, &m);
    if (!m)
        sd_diags_print(d, stdout);
    sd_diags_free(d);
    free(text);
    return m;
}

/* simple convert round-trips the suite: each .mdl that runs, converted to XMILE and read back,
 * has the same columns and the same rows to the last bit. Every one must. */
static void test_conformance_convert(void **state)
{
    (void)state;
    const char *dir = tm_suite_dir();
    char *index_path = cf_join(dir, "XMILE-INDEX.tsv");
    assert_non_null(index_path);
    int present = cf_exists(index_path);
    free(index_path);
    if (!present) {
        printf("conformance suite not found at %s: skipped\n", dir);
        skip();
    }
    cf_index ix = {0};
    assert_int_equal(cf_scan_mdl(&ix, dir, "", 0), 0);
    const char *only = getenv("SIMPLE_CONFORMANCE_ONLY");
    int same = 0, differ = 0, skipped = 0;
    for (int i = 0; i < ix.n; i++) {
        if (only && !strstr(ix.cases[i].model, only))
            continue;
        char *path = cf_join(dir, ix.cases[i].model);
        assert_non_null(path);
        sd_model *a = NULL;
        tr_flat fa, fb = {0};
        if (sd_model_load(path, NULL, &a) != SD_OK || cf_run_flat(a, &fa) != 0) {
            skipped++; /* the .mdl itself does not run: the conformance test says why */
            sd_model_free(a);
            free(path);
            continue;
        }
        sd_model *b = cf_converted(path);
        int ok = b && sd_model_var_count(a) == sd_model_var_count(b);
        for (int k = 0; ok && k < sd_model_var_count(a); k++)
            ok = strcmp(sd_model_var_name(a, k), sd_model_var_name(b, k)) == 0;
        ok = ok && cf_run_flat(b, &fb) == 0 && tr_same_flat(&fa, &fb);
        if (ok) {
            same++;
        } else {
            differ++;
            printf("CONVERT DIFFERS  %s\n", ix.cases[i].model);
        }
        free(fa.v);
        free(fb.v);
        sd_model_free(a);
        sd_model_free(b);
        free(path);
    }
    printf("convert: %d .mdl models converted to XMILE give the same results bit for bit, %d do "
           "not, %d do not run\n",
           same, differ, skipped);
    cf_index_free(&ix);
    assert_int_equal(differ, 0);
}

/* The pairs of the suite whose .xmile (an xmutil conversion) says something else than its
 * .mdl, so that the two readers cannot agree; each with what differs. */
static const struct {
    const char *xmile; /* the XMILE model, relative to the suite */
    const char *why;   /* shown in the report */
} cf_known_apart[] = {
    {"tests/input_functions/test_inputs.xmile",
     "the conversion wrote Vensim's PULSE(3, 2) as XMILE's PULSE(DT, 3, 2)"},
    {"tests/subscripted_delays/test_subscripted_delays.xmile",
     "the .xmile's time step is 0.125, the .mdl's 0.25 (the .xmile fails the reference)"},
    {"tests/zeroled_decimals/test_zeroled_decimals.xmile",
     "the .xmile runs RK4, the .mdl Euler (the .xmile fails the reference)"},
};

/* The value of column key in a run of m with n columns, by canonical name; -1 if none. */
static int cf_column(const sd_model *m, const char *key)
{
    char have[1024];
    for (int i = 0; i < sd_model_var_count(m); i++)
        if (strcmp(sd_canonical_name(sd_model_var_name(m, i), have, sizeof have), key) == 0)
            return i;
    return -1;
}

/* Every .mdl of the suite that has an .xmile beside it gives the same results through both
 * readers: every column they share, at every time they share, identical or within the
 * suite's tolerance (2e-3). A pair that differs fails the test unless cf_known_apart says
 * why it must. */
static void test_conformance_readers(void **state)
{
    (void)state;
    const char *dir = tm_suite_dir();
    char *index_path = cf_join(dir, "XMILE-INDEX.tsv");
    assert_non_null(index_path);
    char *index_text = cr_slurp(index_path);
    free(index_path);
    if (!index_text) {
        printf("conformance suite not found at %s: skipped\n", dir);
        skip();
    }
    cf_index xml = {0}, mdl = {0};
    assert_int_equal(cf_each_line(index_text, cf_index_line, &xml), 0);
    free(index_text);
    assert_int_equal(cf_scan_mdl(&mdl, dir, "", 0), 0);
    int exact = 0, close = 0, apart = 0, known = 0, pairs = 0;
    for (int i = 0; i < mdl.n; i++) {
        const char *slash = strrchr(mdl.cases[i].model, '/');
        size_t folder = slash ? (size_t)(slash - mdl.cases[i].model) : 0;
        for (int j = 0; j < xml.n; j++) {
            const char *x = xml.cases[j].model;
            if (strncmp(x, mdl.cases[i].model, folder) != 0 || x[folder] != '/' ||
                !cf_ends_with(x, ".xmile"))
                continue;
            pairs++;
            char *pm = cf_join(dir, mdl.cases[i].model), *px = cf_join(dir, x);
            sd_model *a = NULL, *b = NULL;
            tr_flat fa = {0}, fb = {0};
            int ran = sd_model_load(pm, NULL, &a) == SD_OK &&
                      sd_model_load(px, NULL, &b) == SD_OK && cf_run_flat(a, &fa) == 0 &&
                      cf_run_flat(b, &fb) == 0;
            double worst = ran ? 0 : INFINITY;
            int same = ran, shared = 0;
            int na = sd_model_var_count(a), nb = ran ? sd_model_var_count(b) : 0;
            size_t rows_a = ran ? fa.n / (size_t)(1 + na) : 0;
            size_t rows_b = ran ? fb.n / (size_t)(1 + nb) : 0;
            for (int c = 0; ran && c < na; c++) {
                char key[1024];
                int k = cf_column(b, sd_canonical_name(sd_model_var_name(a, c), key, sizeof key));
                if (k < 0)
                    continue;
                shared++;
                for (size_t ra = 0, rb = 0; ra < rows_a && rb < rows_b;) {
                    double ta = fa.v[ra * (size_t)(1 + na)], tb = fb.v[rb * (size_t)(1 + nb)];
                    if (ta < tb) {
                        ra++;
                        continue;
                    }
                    if (tb < ta) {
                        rb++;
                        continue;
                    }
                    double va = fa.v[ra * (size_t)(1 + na) + 1 + (size_t)c];
                    double vb = fb.v[rb * (size_t)(1 + nb) + 1 + (size_t)k];
                    same &= va == vb || (isnan(va) && isnan(vb));
                    if (fabs(va - vb) > worst || isnan(va) != isnan(vb))
                        worst = isnan(va) != isnan(vb) ? INFINITY : fabs(va - vb);
                    ra++;
                    rb++;
                }
            }
            const char *why = NULL;
            for (size_t q = 0; q < sizeof cf_known_apart / sizeof cf_known_apart[0]; q++)
                if (strcmp(cf_known_apart[q].xmile, x) == 0)
                    why = cf_known_apart[q].why;
            if (same && shared) {
                exact++;
            } else if (shared && worst <= 2e-3) {
                close++;
                printf("READERS CLOSE  %s and %s: at most %.3g apart\n", mdl.cases[i].model, x,
                       worst);
            } else if (why) {
                known++;
                printf("READERS APART  %s and %s: %s\n", mdl.cases[i].model, x, why);
            } else {
                apart++;
                printf("READERS DIFFER  %s and %s: %s\n", mdl.cases[i].model, x,
                       ran ? "results differ" : "one of them does not run");
            }
            free(fa.v);
            free(fb.v);
            sd_model_free(a);
            sd_model_free(b);
            free(pm);
            free(px);
        }
    }
    printf("readers: %d .mdl/.xmile pairs: %d identical, %d within 2e-3, %d apart as their "
           "files say, %d differing\n",
           pairs, exact, close, known, apart);
    cf_index_free(&xml);
    cf_index_free(&mdl);
    assert_int_equal(apart, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conformance_suite),
        cmocka_unit_test(test_conformance_mdl),
        cmocka_unit_test(test_conformance_convert),
        cmocka_unit_test(test_conformance_readers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
