/* test_gf.c: graphical-function evaluation (engine/gf.c) for each type at, between, before
 * and after the points, on evenly and unevenly spaced x, against values worked out by hand
 * and the conformance suite's lookup tests.
 */
#include "testutil.h"

#include "gf.h"

/* A table over caller-owned arrays (gf_eval never writes to them). */
static xm_gf table(xm_gf_type type, int n, double *x, double *y)
{
    xm_gf g = {.type = type, .n = n, .x = x, .y = y};
    return g;
}

/* Three uneven points (0, 0), (1, 10), (3, 20): slopes 10 and 5. */
static double ux[] = {0, 1, 3}, uy[] = {0, 10, 20};

static void test_continuous(void **state)
{
    xm_gf g = table(XM_GF_CONTINUOUS, 3, ux, uy);

    (void)state;
    assert_close(gf_eval(&g, 0), 0, 0);
    assert_close(gf_eval(&g, 1), 10, 0);
    assert_close(gf_eval(&g, 3), 20, 0);
    assert_close(gf_eval(&g, 0.5), 5, 0);
    assert_close(gf_eval(&g, 0.25), 2.5, 0);
    assert_close(gf_eval(&g, 2), 15, 0);
    assert_close(gf_eval(&g, 2.5), 17.5, 0);
    /* Clamped outside the x range. */
    assert_close(gf_eval(&g, -1), 0, 0);
    assert_close(gf_eval(&g, 4), 20, 0);
    assert_close(gf_eval(&g, 1e300), 20, 0);
    assert_close(gf_eval(&g, -INFINITY), 0, 0);
    assert_close(gf_eval(&g, INFINITY), 20, 0);
    assert_true(isnan(gf_eval(&g, NAN)));
}

/* Vensim's LOOKUP FORWARD and :LOOK FORWARD: data: the next point's y, held at the ends; :RAW:
 * data: a point's y exactly there, :NA: (-1.298074214633707e33) anywhere else; no area. */
static void test_forward_and_raw(void **state)
{
    xm_gf f = table(XM_GF_FORWARD, 3, ux, uy);
    xm_gf r = table(XM_GF_RAW, 3, ux, uy);
    const double na = -1.298074214633707e33;

    (void)state;
    assert_close(gf_eval(&f, 0), 0, 0);
    assert_close(gf_eval(&f, 0.5), 10, 0);
    assert_close(gf_eval(&f, 1), 10, 0);
    assert_close(gf_eval(&f, 1.01), 20, 0);
    assert_close(gf_eval(&f, -1), 0, 0);
    assert_close(gf_eval(&f, 4), 20, 0);
    assert_close(gf_area(&f, 0, 3), 1 * 10 + 2 * 20, 0);
    assert_close(gf_eval(&r, 0), 0, 0);
    assert_close(gf_eval(&r, 1), 10, 0);
    assert_close(gf_eval(&r, 3), 20, 0);
    assert_close(gf_eval(&r, 0.5), na, 0);
    assert_close(gf_eval(&r, 2.999), na, 0);
    assert_close(gf_eval(&r, -1), na, 0);
    assert_close(gf_eval(&r, 4), na, 0);
    assert_true(isnan(gf_eval(&r, NAN)));
    assert_true(isnan(gf_area(&r, 0, 3)));
    double one = 2, y1 = 7;
    xm_gf single = table(XM_GF_RAW, 1, &one, &y1);
    assert_close(gf_eval(&single, 2), 7, 0);
    assert_close(gf_eval(&single, 1), na, 0);
}

static void test_extrapolate(void **state)
{
    xm_gf g = table(XM_GF_EXTRAPOLATE, 3, ux, uy);

    (void)state;
    /* Inside: as continuous. */
    assert_close(gf_eval(&g, 0), 0, 0);
    assert_close(gf_eval(&g, 0.5), 5, 0);
    assert_close(gf_eval(&g, 2), 15, 0);
    assert_close(gf_eval(&g, 3), 20, 0);
    /* Outside: the first segment's slope 10 below, the last one's slope 5 above. */
    assert_close(gf_eval(&g, -1), -10, 0);
    assert_close(gf_eval(&g, -0.5), -5, 0);
    assert_close(gf_eval(&g, 5), 30, 0);
    assert_close(gf_eval(&g, 13), 70, 0);
    assert_true(isinf(gf_eval(&g, INFINITY)) && gf_eval(&g, INFINITY) > 0);
    assert_true(isinf(gf_eval(&g, -INFINITY)) && gf_eval(&g, -INFINITY) < 0);
    assert_true(isnan(gf_eval(&g, NAN)));

    /* A flat end segment stays flat, even at infinity (no 0 * inf). */
    double fx[] = {0, 1, 2}, fy[] = {4, 4, 6};
    xm_gf f = table(XM_GF_EXTRAPOLATE, 3, fx, fy);
    assert_close(gf_eval(&f, -INFINITY), 4, 0);
    assert_close(gf_eval(&f, -7), 4, 0);
    assert_close(gf_eval(&f, 3), 8, 0);
}

static void test_discrete(void **state)
{
    xm_gf g = table(XM_GF_DISCRETE, 3, ux, uy);

    (void)state;
    /* y[i] for x[i] <= x < x[i+1]; the first y before, the last y from the last x on. */
    assert_close(gf_eval(&g, -1), 0, 0);
    assert_close(gf_eval(&g, 0), 0, 0);
    assert_close(gf_eval(&g, 0.999), 0, 0);
    assert_close(gf_eval(&g, 1), 10, 0);
    assert_close(gf_eval(&g, 2.5), 10, 0);
    assert_close(gf_eval(&g, 2.999999), 10, 0);
    assert_close(gf_eval(&g, 3), 20, 0);
    assert_close(gf_eval(&g, 100), 20, 0);
    assert_close(gf_eval(&g, INFINITY), 20, 0);
    assert_true(isnan(gf_eval(&g, NAN)));
}

static void test_single_point(void **state)
{
    double x[] = {2}, y[] = {7};
    static const xm_gf_type types[] = {XM_GF_CONTINUOUS, XM_GF_EXTRAPOLATE, XM_GF_DISCRETE};

    (void)state;
    for (int k = 0; k < 3; k++) {
        xm_gf g = table(types[k], 1, x, y);
        assert_close(gf_eval(&g, -5), 7, 0);
        assert_close(gf_eval(&g, 2), 7, 0);
        assert_close(gf_eval(&g, 9), 7, 0);
        assert_close(gf_eval(&g, INFINITY), 7, 0);
        assert_true(isnan(gf_eval(&g, NAN)));
    }
}

/* tests/lookups: x = 0, 5, ..., 45 (evenly spaced), y = 0 0 1 1 0 0 -1 -1 0 0, read at TIME
 * with DT 0.25; output.tab gives the values checked here. */
static void test_suite_uniform(void **state)
{
    double x[] = {0, 5, 10, 15, 20, 25, 30, 35, 40, 45};
    double y[] = {0, 0, 1, 1, 0, 0, -1, -1, 0, 0};
    xm_gf g = table(XM_GF_CONTINUOUS, 10, x, y);
    static const double t[] = {0, 5, 5.25, 7, 9.75, 10, 12.5, 15.25, 19.75, 20, 26.5, 30, 33,
                               39.75, 45, 50, -3};
    static const double want[] = {0, 0, 0.05, 0.4, 0.95, 1, 1, 0.95, 0.05, 0, -0.3, -1, -1,
                                  -0.05, 0, 0, 0};

    (void)state;
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        assert_close(gf_eval(&g, t[i]), want[i], 1e-12);
}

/* tests/lookups_inline: unevenly spaced x, read every 5; output.tab gives six digits. */
static void test_suite_nonuniform(void **state)
{
    double x[] = {0, 8.75764, 19.7556, 33.6049, 49.0835, 63.3401, 81.6701, 92.057, 100};
    double y[] = {-1, -0.630332, -0.07109, 0.232227, -0.118483, -0.2891, 0.184834, 0.744076, 1};
    xm_gf g = table(XM_GF_CONTINUOUS, 9, x, y);
    static const double t[] = {0, 5, 10, 15, 20, 35, 50, 65, 85, 90, 100};
    static const double want[] = {-1,        -0.788945, -0.567158, -0.31291,  -0.0657374, 0.200617,
                                  -0.129451, -0.246182, 0.36412,   0.633325,  1};

    (void)state;
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        assert_close(gf_eval(&g, t[i]), want[i], 1e-6);
}

/* Many points, even (x = k / 10, so the guess is tested against rounding at every point) and
 * uneven (x = k^2, so the binary search does the work). y = 3x - 2 is a straight line, so any
 * x inside must give 3x - 2, and discrete must give the y of the last point at or below x. */
static void test_many_points(void **state)
{
    enum { N = 1001 };
    static double ex[N], ey[N], qx[N], qy[N];

    (void)state;
    for (int k = 0; k < N; k++) {
        ex[k] = k / 10.0;
        ey[k] = 3 * ex[k] - 2;
        qx[k] = (double)k * k;
        qy[k] = 3 * qx[k] - 2;
    }
    double *xs[] = {ex, qx}, *ys[] = {ey, qy};
    for (int s = 0; s < 2; s++) {
        xm_gf c = table(XM_GF_CONTINUOUS, N, xs[s], ys[s]);
        xm_gf d = table(XM_GF_DISCRETE, N, xs[s], ys[s]);
        for (int k = 0; k < N; k++) {
            double at = xs[s][k];
            assert_close(gf_eval(&c, at), ys[s][k], 0);
            assert_close(gf_eval(&d, at), ys[s][k], 0);
            if (k + 1 < N) {
                double mid = (xs[s][k] + xs[s][k + 1]) / 2;
                double just_below = nextafter(xs[s][k + 1], 0);
                assert_close_rel(gf_eval(&c, mid), 3 * mid - 2, 1e-12);
                assert_close(gf_eval(&d, mid), ys[s][k], 0);
                assert_close(gf_eval(&d, just_below), ys[s][k], 0);
            }
        }
        assert_close(gf_eval(&c, xs[s][N - 1] + 1), ys[s][N - 1], 0);
        assert_close(gf_eval(&d, -1), ys[s][0], 0);
    }
}

/* Repeated x values make a vertical jump, taken at that x. */
static void test_repeated_x(void **state)
{
    double x[] = {0, 1, 1, 2}, y[] = {0, 0, 5, 5};
    xm_gf c = table(XM_GF_CONTINUOUS, 4, x, y);
    xm_gf d = table(XM_GF_DISCRETE, 4, x, y);

    (void)state;
    assert_close(gf_eval(&c, 0.5), 0, 0);
    assert_close(gf_eval(&c, 0.999), 0, 0);
    assert_close(gf_eval(&c, 1), 5, 0);
    assert_close(gf_eval(&c, 1.5), 5, 0);
    assert_close(gf_eval(&d, 0.999), 0, 0);
    assert_close(gf_eval(&d, 1), 5, 0);

    /* An end segment of zero width has no slope: extrapolation holds its end value. */
    double ex[] = {0, 0, 1}, ey[] = {1, 2, 3};
    xm_gf e = table(XM_GF_EXTRAPOLATE, 3, ex, ey);
    assert_close(gf_eval(&e, -1), 1, 0);
    assert_close(gf_eval(&e, 0.5), 2.5, 0);
    assert_close(gf_eval(&e, 2), 4, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_continuous),     cmocka_unit_test(test_extrapolate),
        cmocka_unit_test(test_forward_and_raw),
        cmocka_unit_test(test_discrete),       cmocka_unit_test(test_single_point),
        cmocka_unit_test(test_suite_uniform),  cmocka_unit_test(test_suite_nonuniform),
        cmocka_unit_test(test_many_points),    cmocka_unit_test(test_repeated_x),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
