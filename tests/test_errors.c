/* test_errors.c: what SIMPLE says about bad models. Each model in tests/data/bad/ is loaded with
 * sd_model_load and checked with `simple check`; both must give exactly the diagnostics listed
 * here (FILE as passed) and the right status, and print nothing else. Then: NaN at run time
 * (sd_sim_run and `simple run`), an endless file, a light fuzz of a valid model and an
 * over-long equation, the last two in a child process so that a crash is reported instead of
 * ending the test.
 * Cases with a `finding` show what the engine should say but does not yet: they fail, printing
 * the finding, until the engine is fixed (search for FINDING).
 */
#include "testutil.h"

#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "clirun.h"
#include "simple.h"
#include "testmodel.h"

#define BAD_DIR "tests/data/bad/" /* relative to SIMPLE_SOURCE_DIR */
#define MAX_LINES 8

/* One bad model and everything it must produce. */
typedef struct {
    const char *file;              /* in tests/data/bad/ */
    int status;                    /* what sd_model_load returns */
    const char *lines[MAX_LINES];  /* each diagnostic after the file name, in order */
    const char *finding;           /* NULL, or why the engine does not say `lines` yet */
    int warnings;                  /* how many of the lines are warnings */
    const char *secret[3];         /* text that no message may contain */
} bad_case;

static const bad_case cases[] = {
    /* ---- the file itself ---- */
    {.file = "malformed_unclosed_tag.xmile", .status = SD_EMODEL,
     .lines = {":13:21: error: Opening and ending tag mismatch: aux line 11 and variables",
               ":14:13: error: Opening and ending tag mismatch: variables line 10 and model",
               ":15:9: error: Opening and ending tag mismatch: model line 9 and xmile",
               ":16:1: error: Premature end of data in tag xmile line 3"}},
    {.file = "doctype_internal_entity.xmile", .status = SD_EMODEL,
     .lines = {":2:1: error: DOCTYPE declarations are not allowed (entities could read local "
               "files)"},
     .secret = {"SECRET-ENTITY-TEXT-42"}},
    /* /etc/hostname's contents are checked by test_external_entity_not_read. */
    {.file = "doctype_external_entity.xmile", .status = SD_EMODEL,
     .lines = {":2:1: error: DOCTYPE declarations are not allowed (entities could read local "
               "files)"},
     .secret = {"XXE-SECRET-FILE-CONTENTS"}},
    {.file = "no_such_model.xmile", .status = SD_EIO,
     .lines = {": error: cannot open file: No such file or directory"}},
    {.file = "not_xmile_root.xmile", .status = SD_EMODEL,
     .lines = {":3:1: error: not an XMILE file: the root element is <svg>"}},

    /* ---- sim_specs ---- */
    {.file = "specs_not_numeric.xmile", .status = SD_EMODEL,
     .lines = {":6:15: error: bad number 'ten' in <stop>"}},
    {.file = "specs_dt_zero.xmile", .status = SD_EMODEL,
     .lines = {":7:9: error: dt must be positive, not 0"}},
    {.file = "specs_stop_before_start.xmile", .status = SD_EMODEL,
     .lines = {":4:5: error: stop time 0 is before start time 10"}},

    /* ---- variables and their links ---- */
    {.file = "duplicate_variable.xmile", .status = SD_EMODEL,
     .lines = {":14:13: error: in 'Growth_Rate': defined twice (first at line 11; case, spaces "
               "and underscores do not make names different)"}},
    {.file = "unknown_inflow.xmile", .status = SD_EMODEL,
     .lines = {":11:13: error: in 'Water': unknown inflow 'Rain'"}},
    {.file = "stock_as_inflow.xmile", .status = SD_EMODEL,
     .lines = {":11:13: error: in 'Water': inflow 'Reservoir' is a stock, not a flow"}},
    {.file = "gf_mismatched_points.xmile", .status = SD_EMODEL,
     .lines = {":13:17: error: in 'Effect': graphical function has 3 x points but 4 y points"}},
    {.file = "gf_repeated_x.xmile", .status = SD_EMODEL, .warnings = 1,
     .lines = {":14:13: warning: in 'Step': x values of the graphical function repeat at point "
               "3 (1): the table jumps there from 1 to 3",
               ":19:17: error: in 'Flat': <xscale> needs min below max, not min 5 and max 5",
               ":22:13: error: in 'Backwards': x values of the graphical function decrease at "
               "point 3 (1 after 2)"}},
    {.file = "dimension_duplicate_element.xmile", .status = SD_EMODEL,
     .lines = {":14:13: error: in 'Region': element 'north' is in the dimension twice (first at "
               "line 12; case, spaces and underscores do not make names different)"}},
    {.file = "unknown_dimension.xmile", .status = SD_EMODEL,
     .lines = {":17:13: error: in 'Population': unknown dimension 'Regions'"}},
    {.file = "escaped_columns.xmile", .status = SD_EMODEL,
     .lines = {":9:57: error: in 'a': unknown variable 'nosuch'",
               ":10:49: error: in 'b': unknown variable 'nosuch2'",
               ":11:20: error: in 'c': unknown variable '\xc3\xa9\xc3\xa9'",
               ":11:35: error: in 'c': unknown variable 'nosuch3'",
               ":13:4: error: in 'd': unknown variable 'x'",
               ":13:20: error: in 'd': unknown variable 'nosuch4'"}},
    {.file = "element_without_subscript.xmile", .status = SD_EMODEL,
     .lines = {":18:13: error: in 'Population': element 1 has no equation",
               ":22:17: error: in 'Population': <element> without a subscript attribute"}},
    {.file = "connect_without_from.xmile", .status = SD_EMODEL,
     .lines = {":16:17: error: in 'Growth': <connect> needs both to and from"}},
    {.file = "macro_recursive.xmile", .status = SD_EMODEL,
     .lines = {":12:43: error: in 'FACT#32.result': macro 'FACT' expands 33 levels deep (is it "
               "recursive without end?), more than the limit macro-depth=32 (raise it with "
               "--limit macro-depth=N)"}},
    {.file = "module_without_model.xmile", .status = SD_EMODEL,
     .lines = {":11:13: error: in 'Hares': module refers to model 'Hares', which the file does "
               "not define"}},

    /* ---- equations: lexer and parser ---- */
    {.file = "bad_number.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'Rate': bad number '1.2.3'"}},
    {.file = "empty_equation.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'Nothing': empty equation"}},
    {.file = "unterminated_comment.xmile", .status = SD_EMODEL,
     .lines = {":12:26: error: in 'Commented': unterminated comment"}},
    {.file = "unterminated_quote.xmile", .status = SD_EMODEL,
     .lines = {":15:22: error: in 'Quoted': unterminated quoted name"}},
    {.file = "broken_conversion.xmile", .status = SD_EMODEL,
     .lines = {":12:23: error: in 'Converted': equation is '?\?\?' (left by a model conversion "
               "that failed)"}},

    /* ---- equations: names and functions ---- */
    {.file = "unknown_variable.xmile", .status = SD_EMODEL,
     .lines = {":15:42: error: in 'Heat Loss': unknown variable 'Outside_Temp'"}},
    {.file = "unknown_function.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'Smoothed': unknown function 'FROBNICATE'"}},
    {.file = "abs_two_args.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'Size': ABS takes 1 argument, not 2"}},
    {.file = "ramp_one_arg.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'Ramp Input': RAMP takes 2 to 3 arguments, not 1"}},
    {.file = "gf_without_argument.xmile", .status = SD_EMODEL,
     .lines = {":16:22: error: in 'Effect': graphical function 'Effect_Table' takes 1 "
               "argument, not 0"}},

    /* ---- ordering ---- */
    {.file = "cycle_two_aux.xmile", .status = SD_EMODEL,
     .lines = {":11:13: error: in 'Price': circular definition among 2 variables: 'Price', "
               "'Demand'"}},
    {.file = "cycle_three_aux.xmile", .status = SD_EMODEL,
     .lines = {":11:13: error: in 'Alpha': circular definition among 3 variables: 'Alpha', "
               "'Gamma', 'Beta'"}},
    {.file = "cycle_initial_values.xmile", .status = SD_EMODEL,
     .lines = {":11:13: error: in 'Stock A': circular definition of initial values among 2 "
               "variables: 'Stock A', 'Stock B'"}},

    /* ---- several errors in one file: all of them, in file order ---- */
    {.file = "several_errors_same_stage.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'First': unknown variable 'Missing_One'",
               ":15:22: error: in 'Second': ABS takes 1 argument, not 2",
               ":18:22: error: in 'Third': unknown function 'FOO'",
               ":21:30: error: in 'Fourth': unknown variable 'Missing_Two'"}},
    {.file = "several_errors.xmile", .status = SD_EMODEL,
     .lines = {":12:22: error: in 'First': unknown variable 'Missing_One'",
               ":15:25: error: in 'Second': unexpected end of equation",
               ":18:22: error: in 'Third': SQRT takes 1 argument, not 2"}},
    {.file = "several_errors_with_specs.xmile", .status = SD_EMODEL,
     .lines = {":8:9: error: dt must be positive, not 0",
               ":12:13: error: in 'Water': unknown inflow 'Rain'",
               ":17:30: error: in 'Level': unknown variable 'Area'"}},
};
#define NCASES ((int)(sizeof cases / sizeof cases[0]))

/* ---- helpers ---- */

/* A scratch folder for `simple` run from the source folder, killed (failing the test) after
 * 10 s. */
static cr_run *scratch(void)
{
    cr_run *r = cr_new("errors");
    assert_non_null(r);
    r->cwd = SIMPLE_SOURCE_DIR;
    r->timeout = 10;
    return r;
}

/* The expected text: every line of c prefixed with file, each ending in a newline. */
static char *expected_text(const bad_case *c, const char *file)
{
    size_t len = 1;
    for (int i = 0; i < MAX_LINES && c->lines[i]; i++)
        len += strlen(file) + strlen(c->lines[i]) + 1;
    char *s = malloc(len);
    assert_non_null(s);
    s[0] = '\0';
    for (int i = 0; i < MAX_LINES && c->lines[i]; i++) {
        strcat(s, file);
        strcat(s, c->lines[i]);
        strcat(s, "\n");
    }
    return s;
}

/* All diagnostics of d, one a line. */
static char *diags_text(const sd_diags *d)
{
    size_t len = 1;
    for (int i = 0; i < sd_diags_count(d); i++)
        len += strlen(sd_diags_message(d, i)) + 1;
    char *s = malloc(len);
    assert_non_null(s);
    s[0] = '\0';
    for (int i = 0; i < sd_diags_count(d); i++) {
        strcat(s, sd_diags_message(d, i));
        strcat(s, "\n");
    }
    return s;
}

static void report_mismatch(const bad_case *c, const char *how, const char *expected,
                            const char *got)
{
    if (c->finding)
        print_error("%s\n", c->finding);
    print_error("%s: %s: expected\n%s---- got\n%s----\n", c->file, how, expected, got);
}

/* ---- the bad models ---- */

static void test_bad_model(void **state)
{
    const bad_case *c = *state;
    char path[2048], rel[512];
    snprintf(rel, sizeof rel, BAD_DIR "%s", c->file);
    snprintf(path, sizeof path, "%s/%s", SIMPLE_SOURCE_DIR, rel);

    /* The library, with the absolute path. */
    sd_diags *d = sd_diags_new();
    sd_model *m = (sd_model *)1;
    tm_capture cap;
    tm_capture_begin(&cap);
    int rc = sd_model_load(path, d, &m);
    char *printed;
    tm_capture_end(&cap, &printed);
    char *want = expected_text(c, path);
    char *got = diags_text(d);
    int ok = rc == c->status && m == NULL && strcmp(want, got) == 0 &&
             sd_diags_errors(d) == sd_diags_count(d) - c->warnings && printed && !*printed;
    if (!ok) {
        report_mismatch(c, "sd_model_load", want, got);
        print_error("status %d (expected %d), model %p, %d errors of %d, printed '%s'\n", rc,
                    c->status, (void *)m, sd_diags_errors(d), sd_diags_count(d),
                    printed ? printed : "?");
    }
    for (int k = 0; k < 3 && c->secret[k]; k++)
        if (strstr(got, c->secret[k])) {
            print_error("%s: a message shows '%s'\n", c->file, c->secret[k]);
            ok = 0;
        }
    free(want);
    free(got);
    free(printed);
    sd_model_free(m == (sd_model *)1 ? NULL : m);
    sd_diags_free(d);

    /* The command line, from the source folder with the relative path: FILE as passed. */
    cr_run *p = scratch();
    const char *args[] = {rel, NULL};
    cr_do(p, SIMPLE_BINARY, "check", args);
    want = expected_text(c, rel);
    if (p->status != 2 || strcmp(p->err, want) != 0 || *p->out) {
        report_mismatch(c, "simple check", want, p->err);
        print_error("exit status %d (expected 2), stdout '%s'\n", p->status, p->out);
        ok = 0;
    }
    for (int k = 0; k < 3 && c->secret[k]; k++)
        if (strstr(p->err, c->secret[k]) || strstr(p->out, c->secret[k])) {
            print_error("%s: simple check shows '%s'\n", c->file, c->secret[k]);
            ok = 0;
        }
    free(want);
    cr_free(p);
    if (!ok)
        fail();
}

/* The file an external entity names is never read: nothing of /etc/hostname shows. */
static void test_external_entity_not_read(void **state)
{
    (void)state;
    char *host = cr_slurp("/etc/hostname");
    if (!host) {
        skip();
        return;
    }
    host[strcspn(host, "\r\n")] = '\0';
    char path[2048];
    snprintf(path, sizeof path, "%s/" BAD_DIR "doctype_external_entity.xmile",
             SIMPLE_SOURCE_DIR);
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load(path, d, &m), SD_EMODEL);
    assert_true(sd_diags_errors(d) >= 1);
    if (strlen(host) >= 2)
        for (int i = 0; i < sd_diags_count(d); i++) {
            /* After the file name, which is ours. */
            const char *msg = sd_diags_message(d, i) + strlen(path);
            if (strstr(msg, host)) {
                print_error("message shows /etc/hostname ('%s'): %s\n", host,
                            sd_diags_message(d, i));
                fail();
            }
        }
    sd_diags_free(d);
    free(host);
}

/* A "model" that never ends (/dev/zero): loading must fail with a diagnostic, never silently.
 * Run with 512 MB of address space so that a reader without a size limit (the engine's, for
 * now) fails fast instead of exhausting the machine. */
static void test_endless_file(void **state)
{
    (void)state;
    if (access("/dev/zero", R_OK) != 0) {
        skip();
        return;
    }
    tu_skip_asan("its address space limit leaves no room for the sanitizer's shadow memory");
    cr_run *p = scratch();
    p->mem_limit = (size_t)512 << 20;
    const char *args[] = {"/dev/zero", NULL};
    cr_do(p, SIMPLE_BINARY, "check", args);
    if (p->status != 2 || strncmp(p->err, "/dev/zero: error: ", 18) != 0) {
        print_error("simple check /dev/zero: exit %d, stderr '%s'. FINDING (engine): "
                    "xm_read_file reads without a size limit, doubling its buffer, and when "
                    "realloc fails returns SD_ENOMEM with no diagnostic; it should stop at a "
                    "limit with e.g. '/dev/zero: error: file too large'\n",
                    p->status, p->err);
        cr_free(p);
        fail();
    }
    cr_free(p);
}

/* ---- NaN and infinity at run time ---- */

typedef struct {
    int rows;         /* rows delivered */
    int nonfinite;    /* rows holding a NaN or an infinity */
    double last;      /* time of the last row */
} rows_seen;

static int on_row(void *user, double time, const double *values, int n)
{
    rows_seen *r = user;
    r->rows++;
    r->last = time;
    for (int i = 0; i < n; i++)
        if (!isfinite(values[i])) {
            r->nonfinite++;
            break;
        }
    return 0;
}

/* Runs tests/data/bad/file with the library and with `simple run`: the run fails with exactly
 * `line` (after the file name), `simple run` exits 1 and leaves nothing in the output folder. */
static void check_run_failure(const char *file, const char *line)
{
    char path[2048], rel[512], want[2048];
    snprintf(rel, sizeof rel, BAD_DIR "%s", file);
    snprintf(path, sizeof path, "%s/%s", SIMPLE_SOURCE_DIR, rel);

    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load(path, d, &m), SD_OK);
    sd_sim *s = sd_sim_new(m, NULL, d);
    assert_non_null(s);
    rows_seen r = {0, 0, 0};
    int rc = sd_sim_run(s, on_row, &r, d);
    snprintf(want, sizeof want, "%s%s", path, line);
    if (rc != SD_ERUN || sd_diags_count(d) != 1 || strcmp(sd_diags_message(d, 0), want) != 0) {
        print_error("sd_sim_run returned %d, expected %d; expected\n%s\n---- got\n", rc, SD_ERUN,
                    want);
        sd_diags_print(d, stderr);
        fail();
    }
    /* No row carries the bad value (the run stops before delivering it). */
    assert_int_equal(r.nonfinite, 0);
    assert_true(r.rows <= 3 && r.last < 3);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);

    cr_run *p = scratch();
    const char *args[] = {rel, "-o", cr_path(p, "result.csv", 0), NULL};
    cr_do(p, SIMPLE_BINARY, "run", args);
    snprintf(want, sizeof want, "%s%s\n", rel, line);
    int ok = 1;
    if (p->status != 1 || strcmp(p->err, want) != 0) {
        print_error("simple run: exit %d (expected 1); expected stderr\n%s---- got\n%s----\n",
                    p->status, want, p->err);
        ok = 0;
    }
    char *left = cr_list(p->dir);
    if (*left) {
        print_error("simple run left files behind in the output folder:\n%s", left);
        ok = 0;
    }
    free(left);
    cr_free(p);
    if (!ok)
        fail();
}

static void test_run_division_by_zero(void **state)
{
    (void)state;
    check_run_failure("division_by_zero_at_time_3.xmile",
                      ":14:13: error: in 'Ratio': value is +infinity at time 3");
}

static void test_run_sqrt_negative(void **state)
{
    (void)state;
    check_run_failure("sqrt_negative_at_time_3.xmile",
                      ":11:13: error: in 'Root': value is NaN at time 3");
}

/* ---- robustness: runs in a child so that a crash or a hang is a failure, not the end ---- */

/* Runs body(arg) in a child with a 20 s alarm. The child writes its progress (an int) to fd,
 * which the parent reads back to say where a crash happened. Returns the last progress
 * value and sets *how to 0 (exited 0), the exit status, or 128 + signal. */
static int in_child(void (*body)(int fd, void *arg), void *arg, int *how)
{
    int fds[2];
    assert_int_equal(pipe(fds), 0);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fds[0]);
        alarm(20);
        body(fds[1], arg);
        _exit(0);
    }
    close(fds[1]);
    int last = -1, v;
    while (read(fds[0], &v, sizeof v) == (ssize_t)sizeof v)
        last = v;
    close(fds[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    *how = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return last;
}

static void progress(int fd, int v)
{
    if (write(fd, &v, sizeof v) != (ssize_t)sizeof v)
        _exit(3);
}

/* In a child: a failed invariant exits with a message instead of calling cmocka. */
#define child_check(cond, ...)                                                               \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, __VA_ARGS__);                                                    \
            _exit(4);                                                                        \
        }                                                                                    \
    } while (0)

/* Loads buf and checks the contract: SD_OK with no error and a model, or SD_EMODEL with at
 * least one error, no model, and every message starting with the name. A model that loads
 * is also run when it is short, to see the run cannot crash either. */
static void load_and_check(const char *buf, size_t len, int iter, const char *what)
{
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    int rc = sd_model_load_buffer(buf, len, "fuzz.xmile", d, &m);
    child_check(rc == SD_OK || rc == SD_EMODEL, "%s %d: status %d\n", what, iter, rc);
    if (rc == SD_OK)
        child_check(m && sd_diags_errors(d) == 0, "%s %d: OK with %d errors\n", what, iter,
                    sd_diags_errors(d));
    else
        child_check(!m && sd_diags_errors(d) >= 1, "%s %d: SD_EMODEL with no error\n", what,
                    iter);
    for (int i = 0; i < sd_diags_count(d); i++)
        child_check(strncmp(sd_diags_message(d, i), "fuzz.xmile", 10) == 0,
                    "%s %d: a message without the file name: %s\n", what, iter,
                    sd_diags_message(d, i));
    if (m) {
        sd_specs sp;
        sd_model_specs(m, &sp);
        double steps = (sp.stop - sp.start) / sp.dt;
        if (steps >= 0 && steps <= 2000 && (sp.saveper == 0 || sp.saveper >= sp.dt)) {
            sd_sim *s = sd_sim_new(m, NULL, d);
            if (s) {
                rows_seen r = {0, 0, 0};
                int run = sd_sim_run(s, on_row, &r, d);
                child_check(run == SD_OK || run == SD_ERUN, "%s %d: run status %d\n", what, iter,
                            run);
                sd_sim_free(s);
            }
        }
        sd_model_free(m);
    }
    sd_diags_free(d);
}

static uint64_t rng_next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* Mutations per run; SIMPLE_FUZZ_RUNS in the environment asks for more. */
static int fuzz_runs(void)
{
    const char *e = getenv("SIMPLE_FUZZ_RUNS");
    int n = e ? atoi(e) : 0;
    return n > 0 ? n : 2000;
}

/* Mutation iter of src (deterministic: the same iter gives the same bytes). */
static size_t mutate(const char *src, size_t n, int iter, char *out)
{
    static const char special[] = "<>/&;\"'{}()[]*+-^=.,:?!0123456789eE \n\t";
    static const char *const tokens[] = {"(", ")", "+", "*", "^", "/", "-", " IF ", " THEN ",
                                         " ELSE ", "ABS(", ",", "1e308", "Teacup_Temperature",
                                         "\"", "{", "}", "0", "TIME", "1.2.3", "&amp;", "&lt;",
                                         "\xc3\xa9", "\xff", "DT", "SMTH1(", "INIT("};
    uint64_t s = 0x9E3779B97F4A7C15ull * (uint64_t)(iter + 1);
    rng_next(&s);
    size_t len = n, pos = (size_t)(rng_next(&s) % n);
    memcpy(out, src, n);
    switch (iter % 6) {
    case 0: /* flip bytes */
        for (int k = 0, nk = 1 + (int)(rng_next(&s) % 8); k < nk; k++)
            out[rng_next(&s) % n] = (char)(rng_next(&s) & 0xff);
        break;
    case 1: /* truncate */
        len = pos;
        break;
    case 2: /* a markup or equation character */
        for (int k = 0, nk = 1 + (int)(rng_next(&s) % 4); k < nk; k++)
            out[rng_next(&s) % n] = special[rng_next(&s) % (sizeof special - 1)];
        break;
    case 3: { /* delete a span */
        size_t k = 1 + (size_t)(rng_next(&s) % 64);
        if (pos + k > n)
            k = n - pos;
        memmove(out + pos, src + pos + k, n - pos - k);
        len = n - k;
        break;
    }
    case 4: { /* duplicate a span */
        size_t k = 1 + (size_t)(rng_next(&s) % 64);
        if (pos + k > n)
            k = n - pos;
        memcpy(out + pos + k, src + pos, n - pos);
        len = n + k;
        break;
    }
    default: { /* replace the text of one <eqn> with a soup of tokens */
        const char *e[16];
        int ne = 0;
        for (const char *p = src; ne < 16 && (p = strstr(p, "<eqn>")); p += 5)
            e[ne++] = p + 5;
        if (ne == 0)
            break;
        const char *start = e[rng_next(&s) % (uint64_t)ne];
        const char *end = strstr(start, "</eqn>");
        size_t at = (size_t)(start - src), k = 0;
        char soup[256];
        for (int t = 0, nt = (int)(rng_next(&s) % 10); t < nt; t++) {
            const char *tok = tokens[rng_next(&s) % (sizeof tokens / sizeof tokens[0])];
            size_t tl = strlen(tok);
            if (k + tl < sizeof soup) {
                memcpy(soup + k, tok, tl);
                k += tl;
            }
        }
        memcpy(out + at, soup, k);
        size_t rest = n - (size_t)(end - src);
        memcpy(out + at + k, end, rest);
        len = at + k + rest;
        break;
    }
    }
    return len;
}

static void fuzz_body(int fd, void *arg)
{
    const char *src = arg;
    size_t n = strlen(src);
    char *buf = malloc(2 * n + 512);
    child_check(buf != NULL, "out of memory\n");
    /* libxml2 must print nothing, but a fuzz log of 2000 runs would drown the report. */
    int devnull = open("/dev/null", O_WRONLY);
    int saved = dup(2);
    dup2(devnull, 2);
    for (int i = 0, n_runs = fuzz_runs(); i < n_runs; i++) {
        progress(fd, i);
        size_t len = mutate(src, n, i, buf);
        dup2(saved, 2); /* child_check's message must get out */
        load_and_check(buf, len, i, "mutation");
        dup2(devnull, 2);
    }
    free(buf);
}

static void test_fuzz_mutations(void **state)
{
    (void)state;
    char path[2048];
    snprintf(path, sizeof path, "%s/models/examples/teacup.xmile", SIMPLE_SOURCE_DIR);
    char *src = cr_slurp(path);
    assert_non_null(src);
    int how;
    int last = in_child(fuzz_body, src, &how);
    if (how != 0) {
        print_error("mutation %d of teacup.xmile (kind %d of mutate()) %s %d\n", last, last % 6,
                    how >= 128 ? "killed the loader with signal" : "broke the contract, status",
                    how >= 128 ? how - 128 : how);
        fail();
    }
    assert_int_equal(last, fuzz_runs() - 1);
    free(src);
}

/* A long sum, 1+1+...+1 with 200 000 terms (400 kB: a generated model could hold one). */
static void long_sum_body(int fd, void *arg)
{
    (void)arg;
    const int terms = 200000;
    const char *head = "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/"
                       "XMILE/v1.0\"><sim_specs><start>0</start><stop>1</stop><dt>1</dt>"
                       "</sim_specs><model><variables><aux name=\"Sum\"><eqn>";
    const char *tail = "</eqn></aux></variables></model></xmile>";
    size_t cap = strlen(head) + strlen(tail) + 2 * (size_t)terms + 1;
    char *buf = malloc(cap);
    child_check(buf != NULL, "out of memory\n");
    char *p = buf + sprintf(buf, "%s", head);
    for (int i = 0; i < terms; i++) {
        *p++ = i ? '+' : ' ';
        *p++ = '1';
    }
    p += sprintf(p, "%s", tail);
    progress(fd, 1);
    load_and_check(buf, (size_t)(p - buf), 0, "long sum");
    free(buf);
}

static void test_long_equation(void **state)
{
    (void)state;
    int how;
    in_child(long_sum_body, NULL, &how);
    if (how != 0) {
        print_error("FINDING: an equation summing 200 000 terms %s %d. The parser caps nesting "
                    "at 100 levels, but a left-associative chain makes a tree as deep as it is "
                    "long and the compiler recurses over it (cc_lower_node, then the name and "
                    "code passes), overflowing the C stack; it should compile, or fail with a "
                    "diagnostic such as 'equation too long'\n",
                    how >= 128 ? "crashes the loader with signal" : "breaks the contract, status",
                    how >= 128 ? how - 128 : how);
        fail();
    }
}

int main(void)
{
    struct CMUnitTest tests[NCASES + 6];
    int n = 0;
    for (int i = 0; i < NCASES; i++) {
        struct CMUnitTest t = {cases[i].file, test_bad_model, NULL, NULL, (void *)&cases[i]};
        tests[n++] = t;
    }
    const struct CMUnitTest more[] = {
        cmocka_unit_test(test_external_entity_not_read),
        cmocka_unit_test(test_endless_file),
        cmocka_unit_test(test_run_division_by_zero),
        cmocka_unit_test(test_run_sqrt_negative),
        cmocka_unit_test(test_fuzz_mutations),
        cmocka_unit_test(test_long_equation),
    };
    for (size_t i = 0; i < sizeof more / sizeof more[0]; i++)
        tests[n++] = more[i];
    return cmocka_run_group_tests_name("test_errors", tests, NULL, NULL);
}
