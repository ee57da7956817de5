/* test_modes.c: the modes of a model (engine/modes.h) against closed forms computed here:
 * spring-mass oscillators undamped and damped (sqrt(k/m), zeta = c / (2 sqrt(k m))), a
 * two-mass chain (the 2x2 generalised eigenproblem and its amplitude ratios), first-order
 * decay (-1/tau), Lotka-Volterra at its equilibrium (sqrt(a c)) and away from it (the 2x2
 * Jacobian by hand), a zero mode, a badly scaled matrix, a model with no stocks, a NaN
 * Jacobian; then `simple modes` end to end (--set, -o, exit statuses).
 * Frequencies within 1e-6 relative: the models are linear or quadratic in each stock, where
 * central differences are exact up to rounding.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "clirun.h"
#include "simple.h"
#include "testmodel.h"

#define PI 3.14159265358979323846
#define REL 1e-6

/* ---- models written here ---- */

/* An XMILE model with the given <variables> body; time in seconds. malloc'd. */
static char *xmile(const char *vars)
{
    static const char head[] =
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
        "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\">\n"
        "<header><name>t</name><vendor>SIMPLE project</vendor>"
        "<product version=\"0.1.0\">SIMPLE</product></header>\n"
        "<sim_specs method=\"RK4\" time_units=\"seconds\"><start>0</start><stop>1</stop>"
        "<dt>0.01</dt></sim_specs>\n<model><variables>\n";
    static const char tail[] = "</variables></model>\n</xmile>\n";
    char *s = malloc(sizeof head + strlen(vars) + sizeof tail);
    assert_non_null(s);
    strcpy(s, head);
    strcat(s, vars);
    strcat(s, tail);
    return s;
}

/* Appends printf-formatted text to a growing buffer of 16 kB. */
static void add(char *buf, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    size_t n = strlen(buf);
    vsnprintf(buf + n, 16384 - n, fmt, ap);
    va_end(ap);
}

static void stock(char *b, const char *name, const char *init, const char *inflow)
{
    add(b, "<stock name=\"%s\"><eqn>%s</eqn>", name, init);
    if (inflow)
        add(b, "<inflow>%s</inflow>", inflow);
    add(b, "</stock>\n");
}
static void flow(char *b, const char *name, const char *eqn)
{
    add(b, "<flow name=\"%s\"><eqn>%s</eqn></flow>\n", name, eqn);
}
static void aux(char *b, const char *name, double value)
{
    add(b, "<aux name=\"%s\"><eqn>%.17g</eqn></aux>\n", name, value);
}

/* m x'' + c x' + k x = 0 as two stocks x, v. */
static char *spring_model(double m, double c, double k)
{
    static char b[16384];
    b[0] = '\0';
    stock(b, "x", "0.3", "dx");
    stock(b, "v", "0", "dv");
    flow(b, "dx", "v");
    flow(b, "dv", "-(k * x + c * v) / m");
    aux(b, "m", m);
    aux(b, "c", c);
    aux(b, "k", k);
    return xmile(b);
}

/* The modes of an XMILE text (fails the test on any error); also returns the model. */
static sd_modes *modes_of(const char *text, sd_model **mout)
{
    sd_model *m = tm_load_buffer(text, strlen(text), "test.xmile");
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(m, NULL, d);
    assert_non_null(s);
    sd_modes *r = NULL;
    int rc = sd_modes_compute(s, NULL, d, &r);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    assert_non_null(r);
    assert_int_equal(2 * r->nosc + r->nreal + r->nzero, r->nstocks);
    sd_sim_free(s);
    sd_diags_free(d);
    *mout = m;
    return r;
}

/* The index of stock `name` in m. */
static int stock_index(const sd_model *m, const char *name)
{
    for (int i = 0; i < sd_model_stock_count(m); i++)
        if (strcmp(sd_model_stock_name(m, i), name) == 0)
            return i;
    fail_msg("no stock '%s'", name);
    return -1;
}

/* ---- oscillators ---- */

static void test_undamped_spring(void **state)
{
    (void)state;
    double m = 2, k = 50, wn = sqrt(k / m);
    sd_model *md;
    char *text = spring_model(m, 0, k);
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nstocks, 2);
    assert_int_equal(r->nosc, 1);
    assert_int_equal(r->nmodes, 1);
    const sd_mode *p = &r->modes[0];
    assert_int_equal(p->kind, SD_MODE_OSCILLATORY);
    assert_close_rel(p->freq, wn / (2 * PI), REL);
    assert_close_rel(p->damped_freq, wn / (2 * PI), REL);
    assert_close(p->zeta, 0, 0);
    assert_close(p->re, 0, 1e-9 * wn);
    assert_true(isnan(p->tau));
    /* v = i wn x: the velocity is the largest component (wn > 1), the position 1/wn of it,
     * 90 degrees behind. */
    int x = stock_index(md, "x"), v = stock_index(md, "v");
    assert_close(p->mag[v], 1, 0);
    assert_close(p->phase[v], 0, 0);
    assert_close_rel(p->mag[x], 1 / wn, REL);
    assert_close(p->phase[x], -90, 1e-6);
    /* the Jacobian itself */
    assert_close(r->jac[x * 2 + x], 0, 1e-12);
    assert_close_rel(r->jac[x * 2 + v], 1, 1e-9);
    assert_close_rel(r->jac[v * 2 + x], -k / m, 1e-9);
    assert_close(r->jac[v * 2 + v], 0, 1e-12);
    assert_close(r->dydt[x], 0, 0);
    assert_close_rel(r->dydt[v], -k / m * 0.3, 1e-12);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

static void test_damped_spring(void **state)
{
    (void)state;
    double m = 2, c = 3, k = 50, wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m));
    sd_model *md;
    char *text = spring_model(m, c, k);
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nosc, 1);
    const sd_mode *p = &r->modes[0];
    assert_close_rel(p->freq, wn / (2 * PI), REL);
    assert_close_rel(p->zeta, zeta, REL);
    assert_close_rel(p->damped_freq, wn * sqrt(1 - zeta * zeta) / (2 * PI), REL);
    assert_close_rel(p->re, -zeta * wn, REL);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);

    /* overdamped: two real modes, -wn (zeta -+ sqrt(zeta^2 - 1)), slowest first */
    c = 30;
    zeta = c / (2 * sqrt(k * m));
    text = spring_model(m, c, k);
    r = modes_of(text, &md);
    assert_int_equal(r->nosc, 0);
    assert_int_equal(r->nreal, 2);
    double slow = -wn * (zeta - sqrt(zeta * zeta - 1)), fast = -wn * (zeta + sqrt(zeta * zeta - 1));
    assert_close_rel(r->modes[0].re, slow, REL);
    assert_close_rel(r->modes[0].tau, -1 / slow, REL);
    assert_close_rel(r->modes[1].re, fast, REL);
    assert_true(isnan(r->modes[0].freq) && isnan(r->modes[0].zeta));
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

/* wall -k1- m1 -k2- m2 -k3- wall: K = [[k1+k2, -k2], [-k2, k2+k3]], M = diag(m1, m2). */
static void test_two_masses(void **state)
{
    (void)state;
    double m1 = 1, m2 = 2, k1 = 100, k2 = 50, k3 = 30;
    static char b[16384];
    b[0] = '\0';
    stock(b, "x1", "0.01", "dx1");
    stock(b, "v1", "0", "dv1");
    stock(b, "x2", "0", "dx2");
    stock(b, "v2", "0", "dv2");
    flow(b, "dx1", "v1");
    flow(b, "dx2", "v2");
    flow(b, "dv1", "(-(k1 + k2) * x1 + k2 * x2) / m1");
    flow(b, "dv2", "(k2 * x1 - (k2 + k3) * x2) / m2");
    aux(b, "m1", m1);
    aux(b, "m2", m2);
    aux(b, "k1", k1);
    aux(b, "k2", k2);
    aux(b, "k3", k3);
    char *text = xmile(b);
    sd_model *md;
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nosc, 2);
    assert_int_equal(r->nmodes, 2);
    /* det(K - w^2 M) = 0: m1 m2 w^4 - (m1 K22 + m2 K11) w^2 + K11 K22 - k2^2 = 0 */
    double K11 = k1 + k2, K22 = k2 + k3;
    double A = m1 * m2, B = m1 * K22 + m2 * K11, C = K11 * K22 - k2 * k2;
    double disc = sqrt(B * B - 4 * A * C);
    double w2[2] = {(B - disc) / (2 * A), (B + disc) / (2 * A)};
    int x1 = stock_index(md, "x1"), x2 = stock_index(md, "x2");
    int v1 = stock_index(md, "v1"), v2 = stock_index(md, "v2");
    for (int k = 0; k < 2; k++) {
        const sd_mode *p = &r->modes[k];
        double w = sqrt(w2[k]);
        assert_close_rel(p->freq, w / (2 * PI), REL);
        assert_close(p->zeta, 0, 0);
        /* the amplitude ratio x2/x1 from the first row of (K - w^2 M) u = 0 */
        double ratio = (K11 - w2[k] * m1) / k2;
        double got = p->mag[x2] / p->mag[x1] * cos((p->phase[x2] - p->phase[x1]) * PI / 180);
        assert_close_rel(got, ratio, REL);
        assert_close_rel(p->mag[v2] / p->mag[v1], fabs(ratio), REL);
        assert_close_rel(p->mag[v1] / p->mag[x1], w, REL);
        /* undamped: the masses move exactly in phase or in opposition */
        double dphi = fabs(p->phase[x2] - p->phase[x1]);
        assert_true(dphi < 1e-6 || fabs(dphi - 180) < 1e-6);
    }
    assert_true(r->modes[0].freq < r->modes[1].freq);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

/* ---- first-order systems ---- */

static void test_decay(void **state)
{
    (void)state;
    /* at 100, at 0 (an absolute step) and at 1e8 (a relative one) */
    const char *inits[] = {"100", "0", "1e8"};
    for (int i = 0; i < 3; i++) {
        static char b[16384];
        b[0] = '\0';
        add(b, "<stock name=\"y\"><eqn>%s</eqn><outflow>loss</outflow></stock>\n", inits[i]);
        flow(b, "loss", "y / tau");
        aux(b, "tau", 4);
        char *text = xmile(b);
        sd_model *md;
        sd_modes *r = modes_of(text, &md);
        assert_int_equal(r->nreal, 1);
        assert_int_equal(r->nmodes, 1);
        assert_int_equal(r->modes[0].kind, SD_MODE_REAL);
        assert_close_rel(r->modes[0].re, -1.0 / 4, REL);
        assert_close_rel(r->modes[0].tau, 4, REL);
        assert_close(r->modes[0].mag[0], 1, 0);
        sd_modes_free(r);
        sd_model_free(md);
        free(text);
    }
}

/* A non-negative stock at 0 is differenced on its own side: below 0, SQRT gives NaN. */
static void test_nonnegative_at_zero(void **state)
{
    (void)state;
    static char b[16384];
    b[0] = '\0';
    add(b, "<stock name=\"y\"><eqn>0</eqn><outflow>loss</outflow><non_negative/></stock>\n");
    flow(b, "loss", "y / 2 + 0 * SQRT(y)");
    char *text = xmile(b);
    sd_model *md;
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nreal, 1);
    assert_close_rel(r->modes[0].re, -0.5, REL);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

/* A stock fed at a constant rate is an integrator: a zero mode beside the lag it feeds. */
static void test_zero_mode(void **state)
{
    (void)state;
    static char b[16384];
    b[0] = '\0';
    stock(b, "a", "1", "fill");
    stock(b, "b", "0", "follow");
    flow(b, "fill", "3");
    flow(b, "follow", "(a - b) / 2");
    char *text = xmile(b);
    sd_model *md;
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nzero, 1);
    assert_int_equal(r->nreal, 1);
    assert_close_rel(r->modes[0].tau, 2, REL);
    const sd_mode *z = &r->modes[1];
    assert_int_equal(z->kind, SD_MODE_ZERO);
    assert_true(fabs(z->re) <= r->zero_tol);
    /* its shape is J's null vector (1, 1) */
    assert_close_rel(z->mag[stock_index(md, "a")], 1, REL);
    assert_close_rel(z->mag[stock_index(md, "b")], 1, REL);
    assert_close(fabs(z->phase[0] - z->phase[1]), 0, 1e-9);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

/* ---- Lotka-Volterra ---- */

static char *lotka_volterra(double a, double b, double c, double d, double h0, double l0)
{
    static char v[16384];
    v[0] = '\0';
    add(v, "<stock name=\"H\"><eqn>%.17g</eqn><inflow>births</inflow><outflow>eaten</outflow>"
           "</stock>\n", h0);
    add(v, "<stock name=\"L\"><eqn>%.17g</eqn><inflow>fed</inflow><outflow>deaths</outflow>"
           "</stock>\n", l0);
    flow(v, "births", "a * H");
    flow(v, "eaten", "b * H * L");
    flow(v, "fed", "d * H * L");
    flow(v, "deaths", "c * L");
    aux(v, "a", a);
    aux(v, "b", b);
    aux(v, "c", c);
    aux(v, "d", d);
    return xmile(v);
}

static void test_lotka_volterra_equilibrium(void **state)
{
    (void)state;
    double a = 1.5, b = 0.2, c = 0.8, d = 0.05;
    char *text = lotka_volterra(a, b, c, d, c / d, a / b);
    sd_model *md;
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nosc, 1);
    const sd_mode *p = &r->modes[0];
    double w = sqrt(a * c);
    assert_close_rel(p->freq, w / (2 * PI), REL);
    assert_close_rel(p->damped_freq, w / (2 * PI), REL);
    assert_close(p->zeta, 0, 0);
    /* J = [[0, -b c/d], [d a/b, 0]]: L / H = -i w / (b c / d) */
    int h = stock_index(md, "H"), l = stock_index(md, "L");
    assert_close(p->mag[h], 1, 0);
    assert_close_rel(p->mag[l], w / (b * c / d), REL);
    assert_close(p->phase[l], -90, 1e-6);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

/* The shipped model starts away from its equilibrium: linearised there all the same. */
static void test_lotka_volterra_shipped(void **state)
{
    (void)state;
    sd_model *m = tm_load(SIMPLE_SOURCE_DIR "/models/examples/predator_prey.xmile");
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(m, NULL, d);
    sd_modes *r = NULL;
    assert_int_equal(sd_modes_compute(s, NULL, d, &r), SD_OK);
    double a = 1, b = 0.1, dd = 0.02, c = 0.5, H = 40, L = 9;
    double j11 = a - b * L, j12 = -b * H, j21 = dd * L, j22 = dd * H - c;
    double tr = j11 + j22, det = j11 * j22 - j12 * j21;
    double re = tr / 2, im = sqrt(det - tr * tr / 4);
    assert_int_equal(r->nosc, 1);
    assert_close_rel(r->modes[0].re, re, REL);
    assert_close_rel(r->modes[0].im, im, REL);
    assert_close_rel(r->modes[0].freq, sqrt(det) / (2 * PI), REL);
    assert_close_rel(r->modes[0].zeta, -re / sqrt(det), REL); /* negative: it grows */
    sd_modes_free(r);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
}

/* ---- the eigen step alone ---- */

/* A spring-mass with x in micrometres and v in m/s, beside a decay in other units: entries
 * from 1e-6 to 1e6. Checks the frequencies and J v = lambda v for every mode. */
static void test_badly_scaled(void **state)
{
    (void)state;
    double w = 7;
    double J[9] = {0, 1e6, 0, -w * w * 1e-6, 0, 0, 0, 0, -3e-3};
    sd_modes *r = NULL;
    assert_int_equal(sd_modes_from_jacobian(J, 3, 0, &r), SD_OK);
    assert_int_equal(r->nosc, 1);
    assert_int_equal(r->nreal, 1);
    assert_close_rel(r->modes[0].freq, w / (2 * PI), 1e-12);
    assert_close_rel(r->modes[1].re, -3e-3, 1e-12);
    assert_close(r->modes[0].mag[0], 1, 0); /* i w x = 1e6 v: |v| = |x| w / 1e6 */
    assert_close_rel(r->modes[0].mag[1], w / 1e6, 1e-9);
    for (int k = 0; k < r->nmodes; k++) {
        const sd_mode *p = &r->modes[k];
        double vr[3], vi[3], scale = 0;
        for (int i = 0; i < 3; i++) {
            vr[i] = p->mag[i] * cos(p->phase[i] * PI / 180);
            vi[i] = p->mag[i] * sin(p->phase[i] * PI / 180);
        }
        for (int i = 0; i < 3; i++) {
            double sr = -(p->re * vr[i] - p->im * vi[i]), si = -(p->re * vi[i] + p->im * vr[i]);
            for (int j = 0; j < 3; j++) {
                sr += J[i * 3 + j] * vr[j];
                si += J[i * 3 + j] * vi[j];
                scale = fmax(scale, fabs(J[i * 3 + j] * p->mag[j]));
            }
            assert_close(hypot(sr, si), 0, 1e-12 * scale);
        }
    }
    sd_modes_free(r);

    double bad[4] = {0, 1, NAN, 0};
    assert_int_equal(sd_modes_from_jacobian(bad, 2, 0, &r), SD_EMODEL);
    assert_null(r);
}

/* ---- no stocks, a NaN Jacobian ---- */

static void test_no_stocks(void **state)
{
    (void)state;
    static char b[16384];
    b[0] = '\0';
    aux(b, "k", 3);
    add(b, "<aux name=\"twice\"><eqn>2 * k</eqn></aux>\n");
    char *text = xmile(b);
    sd_model *md;
    sd_modes *r = modes_of(text, &md);
    assert_int_equal(r->nstocks, 0);
    assert_int_equal(r->nmodes, 0);
    sd_modes_free(r);
    sd_model_free(md);
    free(text);
}

static const char nan_vars[] =
    "<stock name=\"Level\"><eqn>1</eqn><outflow>drain</outflow></stock>\n"
    "<flow name=\"drain\"><eqn>SQRT(Level - 1)</eqn></flow>\n";

static void test_nan_jacobian(void **state)
{
    (void)state;
    char *text = xmile(nan_vars);
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_buffer(text, strlen(text), "nan.xmile", d, &m), SD_OK);
    sd_sim *s = sd_sim_new(m, NULL, d);
    sd_modes *r = NULL;
    assert_int_equal(sd_modes_compute(s, NULL, d, &r), SD_ERUN);
    assert_null(r);
    assert_int_equal(sd_diags_errors(d), 1);
    const char *msg = sd_diags_message(d, 0);
    if (!strstr(msg, "nan.xmile:") || !strstr(msg, "'Level'") || !strstr(msg, "NaN")) {
        print_error("message: %s\n", msg);
        fail();
    }
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
    free(text);
}

/* ---- the command line ---- */

/* `simple modes ARGS...` from the source folder, its streams captured in r's folder. */
#define MODES(r, ...) CR_DO((r), SIMPLE_BINARY, "modes", __VA_ARGS__)

static void expect(const cr_run *r, int status, const char *in_out, const char *in_err)
{
    if (r->status != status || (in_out && !strstr(r->out, in_out)) ||
        (in_err && !strstr(r->err, in_err))) {
        print_error("exit %d (expected %d)\n--- stdout\n%s--- stderr\n%s---\n", r->status,
                    status, r->out, r->err);
        fail();
    }
}

/* Line `row` (0: the header) of a CSV file, split at commas into at most 32 cells (empty ones kept). */
static int csv_row(const char *path, int row, char cells[32][64])
{
    char *text = cr_slurp(path);
    assert_non_null(text);
    char *line = text;
    for (int r = 0; r < row && line; r++) {
        line = strchr(line, '\n');
        line = line ? line + 1 : NULL;
    }
    assert_non_null(line);
    int n = 0;
    for (char *p = line; n < 32; n++) {
        size_t k = strcspn(p, ",\n");
        snprintf(cells[n], 64, "%.*s", (int)k, p);
        if (p[k] != ',')
            break;
        p += k + 1;
    }
    free(text);
    return n + 1;
}

static void test_cli(void **state)
{
    (void)state;
    cr_run *r = cr_new("modes");
    assert_non_null(r);
    r->cwd = SIMPLE_SOURCE_DIR;
    const char *csv = cr_path(r, "modes.csv", 0), *model = cr_path(r, "spring.xmile", 1);
    const char *nanmodel = cr_path(r, "nan.xmile", 2), *empty = cr_path(r, "empty.xmile", 3);

    /* the shipped oscillator: m = 1, k = 4; --set changes the frequency as sqrt(k/m) says */
    const double ks[] = {4, 9, 0.25};
    const char *sets[] = {NULL, "Spring Constant=9", "spring_constant=0.25"};
    for (int i = 0; i < 3; i++) {
        if (sets[i])
            MODES(r, "models/examples/oscillator.xmile", "--set", sets[i], "-o", csv);
        else
            MODES(r, "models/examples/oscillator.xmile", "-o", csv);
        expect(r, 0, "oscillatory modes: 1 pair (frequencies in Hz)", NULL);
        char cells[32][64];
        assert_int_equal(csv_row(csv, 1, cells), 11);
        assert_string_equal(cells[0], "oscillatory");
        assert_close_rel(strtod(cells[1], NULL), sqrt(ks[i] / 1) / (2 * PI), REL);
        assert_close_rel(strtod(cells[2], NULL), sqrt(ks[i] / 1) / (2 * PI), REL);
        assert_string_equal(cells[3], "0");
        assert_string_equal(cells[4], ""); /* no time constant for a pair */
        assert_close_rel(strtod(cells[6], NULL), sqrt(ks[i]), REL);
    }
    char *table = cr_slurp(csv);
    assert_non_null(table);
    const char *head = "kind,frequency (Hz),damped frequency (Hz),damping ratio,"
                       "time constant (seconds),eigenvalue re,eigenvalue im,Position,Velocity,"
                       "Position phase (deg),Velocity phase (deg)\n";
    assert_memory_equal(table, head, strlen(head));
    int lines = 0;
    for (const char *c = table; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 2); /* the header and one pair */
    free(table);
    unlink(csv);

    /* a model written here: the mass through --set */
    char *text = spring_model(1, 0, 16);
    cr_put(model, text);
    free(text);
    MODES(r, model, "--set", "m=4", "--eps", "1e-7");
    expect(r, 0, "0.3183099", NULL); /* sqrt(16/4) / (2 pi) */

    /* no stocks: said, exit 0 */
    text = xmile("<aux name=\"k\"><eqn>3</eqn></aux>\n");
    cr_put(empty, text);
    free(text);
    MODES(r, empty);
    expect(r, 0, "no stocks", NULL);

    /* a NaN Jacobian: exit 1 naming the stock, no output file */
    text = xmile(nan_vars);
    cr_put(nanmodel, text);
    free(text);
    MODES(r, nanmodel, "-o", csv);
    expect(r, 1, NULL, "'Level'");
    assert_int_equal(access(csv, F_OK), -1);

    /* bad model, bad usage: exit 2 */
    MODES(r, "no/such/model.xmile");
    expect(r, 2, NULL, "no/such/model.xmile");
    cr_put(empty, "<xmile><model><variables><stock name=\"x\"><eqn>1 +</eqn></stock>"
                  "</variables></model></xmile>");
    MODES(r, empty);
    expect(r, 2, NULL, "error");
    MODES(r, model, "--set", "nothing=1");
    expect(r, 2, NULL, "nothing");
    MODES(r, model, "--eps", "0");
    expect(r, 2, NULL, "--eps");
    MODES(r, model, "--frobnicate");
    expect(r, 2, NULL, "unknown option");
    const char *none[] = {NULL};
    cr_do(r, SIMPLE_BINARY, "modes", none);
    expect(r, 2, NULL, "no model");
    MODES(r, "--help");
    expect(r, 0, "usage: simple modes", NULL);

    unlink(model);
    unlink(nanmodel);
    unlink(empty);
    assert_int_equal(rmdir(r->dir), 0); /* nothing else was left there */
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_undamped_spring),
        cmocka_unit_test(test_damped_spring),
        cmocka_unit_test(test_two_masses),
        cmocka_unit_test(test_decay),
        cmocka_unit_test(test_nonnegative_at_zero),
        cmocka_unit_test(test_zero_mode),
        cmocka_unit_test(test_lotka_volterra_equilibrium),
        cmocka_unit_test(test_lotka_volterra_shipped),
        cmocka_unit_test(test_badly_scaled),
        cmocka_unit_test(test_no_stocks),
        cmocka_unit_test(test_nan_jacobian),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
