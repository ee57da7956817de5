/* test_sixdof_ref.c: checks of the independent 6DOF reference (sixdof_ref.c) against closed
 * forms, before it is used to check the SIMPLE template:
 *   - Eq. 8 against the product of the three elementary rotations; Eq. 11 and Eq. 7 by hand;
 *   - a single-degree-of-freedom vertical case (4 identical linear mounts symmetric about G in
 *     G's horizontal plane): static deflection W / 4k, frequency sqrt(4 k g / W) / 2 pi, the
 *     response to a Z velocity step V0 (relative displacement d0 + V0 sin(wt)/w, acceleration
 *     V0 w sin(wt)), integrated and by modal superposition; bottoming/topping counts;
 *   - symmetry: mounts symmetric about G: an X step excites X only (SDOF closed form);
 *     mounts symmetric in X and Y but below G: an X step excites X and the rotation about Y
 *     only, at the two frequencies of the 2x2 closed form, the other four modes in closed form;
 *   - the 6x6 modal frequencies against the eigenvalues of the finite-difference Jacobian of the
 *     derivative, and the assembled K against -M J_vd J_dv (general asymmetric case, linear and
 *     nonlinear curves);
 *   - exact modal superposition against the integrated run (general case, translational and
 *     rotational step);
 *   - energy conservation of undamped nonlinear runs (RK4, 2 s, 0.1 %);
 *   - the static equilibrium with nonlinear curves (closed form inversion for the symmetric
 *     case; zero acceleration and no drift for an asymmetric one);
 *   - rotating the cabinet by tz = 90 degrees, and a mount's axes together with its curves.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>

#include "sixdof_ref.h"

static const double PI = 3.14159265358979323846;

/* a uniform box's inertia about its centre */
static void box(sx_params *p, double W, double g, double lx, double ly, double lz)
{
    double m = W / g;
    p->weight = W;
    p->g = g;
    p->Ix = m / 12 * (ly * ly + lz * lz);
    p->Iy = m / 12 * (lx * lx + lz * lz);
    p->Iz = m / 12 * (lx * lx + ly * ly);
}

/* four mounts at (+-a, +-b, h), type 0 */
static void four_mounts(sx_params *p, double a, double b, double h)
{
    const double sg[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    for (int i = 0; i < 4; i++) {
        p->mount_active[i] = 1;
        p->mount_type[i] = 0;
        p->mount_position[i][0] = sg[i][0] * a;
        p->mount_position[i][1] = sg[i][1] * b;
        p->mount_position[i][2] = h;
    }
}

typedef struct {
    double V[3], w[3];
} step_in;

static void step_v(double t, double out[3], void *user)
{
    const step_in *s = user;
    for (int k = 0; k < 3; k++)
        out[k] = t >= 0 ? s->V[k] : 0;
}

static void step_w(double t, double out[3], void *user)
{
    const step_in *s = user;
    for (int k = 0; k < 3; k++)
        out[k] = t >= 0 ? s->w[k] : 0;
}

/* ---- pieces ---- */

static void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            C[r][c] = 0;
            for (int k = 0; k < 3; k++)
                C[r][c] += A[r][k] * B[k][c];
        }
}

/* Eq. 8 is R1(tx) R2(ty) R3(tz), the successive (passive) rotations about z, then y, then x. */
static void test_rotation(void **state)
{
    (void)state;
    double ang[3] = {17, -33, 71}, A[3][3];
    sx_rotation(ang, A);
    double tx = ang[0] * PI / 180, ty = ang[1] * PI / 180, tz = ang[2] * PI / 180;
    double R1[3][3] = {{1, 0, 0}, {0, cos(tx), sin(tx)}, {0, -sin(tx), cos(tx)}};
    double R2[3][3] = {{cos(ty), 0, -sin(ty)}, {0, 1, 0}, {sin(ty), 0, cos(ty)}};
    double R3[3][3] = {{cos(tz), sin(tz), 0}, {-sin(tz), cos(tz), 0}, {0, 0, 1}};
    double T[3][3], P[3][3];
    mat_mul(R2, R3, T);
    mat_mul(R1, T, P);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            assert_close(A[r][c], P[r][c], 1e-15);
            double o = 0;
            for (int k = 0; k < 3; k++)
                o += A[r][k] * A[c][k];
            assert_close(o, r == c, 1e-15);
        }
    double z90[3] = {0, 0, 90};
    sx_rotation(z90, A);
    double E[3][3] = {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            assert_close(A[r][c], E[r][c], 1e-15);
}

static void test_curve(void **state)
{
    (void)state;
    sx_curve c;
    double d[] = {-1, 0, 1, 2}, f[] = {-300, 0, 100, 150};
    sx_curve_set(&c, 4, d, f);
    assert_close(sx_ld(&c, 0.5), 50, 1e-12);
    assert_close(sx_ld(&c, 3), 200, 1e-12);   /* slope 50 beyond 2 */
    assert_close(sx_ld(&c, -2), -600, 1e-12); /* slope 300 below -1 */
    assert_close(sx_ld_slope(&c, 1), 75, 1e-12);
    assert_close(sx_ld_slope(&c, 1.5), 50, 1e-12);
    /* Eq. 11: dN = 2: integral 50 + 125 = 175, K = 2 * 175 / 4 */
    assert_close(sx_eq11(&c, 2), 87.5, 1e-12);
    /* dN = 1.5: F = 125, integral 50 + 0.5 * 225 / 2 = 106.25, K = 2 * 106.25 / 2.25 */
    assert_close(sx_eq11(&c, 1.5), 2 * 106.25 / 2.25, 1e-12);
    /* dN = -0.5: F = -150, integral 37.5, K = 300 */
    assert_close(sx_eq11(&c, -0.5), 300, 1e-12);
    /* beyond the points: dN = 3: 175 + (150 + 200) / 2 = 350, K = 700 / 9 */
    assert_close(sx_eq11(&c, 3), 700.0 / 9, 1e-12);
    /* a curve without a point at 0 integrates from 0: F = 100 d on [0.2, 1] */
    double d2[] = {0.2, 1}, f2[] = {20, 100};
    sx_curve_set(&c, 2, d2, f2);
    assert_close(sx_eq11(&c, 0.5), 100, 1e-12);
    assert_close(sx_ld_energy(&c, -1), 50, 1e-12);
    /* sampled input: interpolated, held outside */
    double ts[] = {0, 1, 2}, xs[] = {0, 10, 4};
    sx_series s = {3, ts, xs};
    assert_close(sx_series_at(&s, -1), 0, 0);
    assert_close(sx_series_at(&s, 0.25), 2.5, 1e-12);
    assert_close(sx_series_at(&s, 1.5), 7, 1e-12);
    assert_close(sx_series_at(&s, 5), 4, 0);
}

/* Eq. 7 with 4 identical mounts: c = 2 zeta K sqrt(m / 4K), the four together critically
 * damped at zeta; a direct coefficient overrides; a mixed pattern by hand. */
static void test_damping(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    sx_defaults(&p);
    box(&p, 200, SX_G, 20, 20, 20);
    four_mounts(&p, 8, 8, 0);
    for (int k = 0; k < 3; k++) {
        sx_curve_linear(&p.ld[0][k], 500 + 100 * k, 2);
        sx_curve_linear(&p.ld[1][k], 300, 2);
        p.zeta[0][k] = 0.1;
        p.zeta[1][k] = 0.2;
    }
    p.scale[0][SX_CT] = 2;
    p.damping[0][SX_ROLL] = 3.5;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double mass = 200 / SX_G, K = 2 * 700;
    assert_close(m.K_eff[0][SX_CT], K, 1e-9);
    assert_close(m.mt[0].c[SX_CT], 2 * 0.1 * K * sqrt(mass / (4 * K)), 1e-12);
    assert_close(4 * m.mt[0].c[SX_CT], 2 * 0.1 * sqrt(4 * K * mass), 1e-12);
    assert_close(m.mt[2].c[SX_ROLL], 3.5, 0);
    /* make mount 4 a type-1 mount: the sums mix */
    p.mount_type[3] = 1;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double S = 3 * 600 + 300;
    assert_close(m.mt[3].c[SX_SHEAR], 2 * 0.2 * 300 * sqrt(mass / S), 1e-12);
    assert_close(m.mt[0].c[SX_SHEAR], 2 * 0.1 * 600 * sqrt(mass / S), 1e-12);
    double fu[3];
    sx_uncoupled_frequency(&m, fu);
    assert_close(fu[2], sqrt((3 * 1400 + 300) / mass) / (2 * PI), 1e-9);
}

/* ---- single degree of freedom ---- */

#define SD_W 300.0
#define SD_K 800.0 /* CT */
#define SD_KS 500.0

static void sdof_params(sx_params *p)
{
    sx_defaults(p);
    box(p, SD_W, SX_G, 20, 30, 40);
    four_mounts(p, 10, 15, 0);
    sx_curve_linear(&p->ld[0][SX_ROLL], SD_KS, 5);
    sx_curve_linear(&p->ld[0][SX_SHEAR], 1.3 * SD_KS, 5);
    sx_curve_linear(&p->ld[0][SX_CT], SD_K, 5);
    sx_box_corners(p, 20, 30, -20, 20);
}

typedef struct {
    const sx_model *m;
    double w, V0, d0, amp;
    int axis;           /* body direction of the response */
    double err_d, err_a, peak_a, other;
} sdof_check;

static void sdof_row(const sx_row *r, void *user)
{
    sdof_check *c = user;
    double s = sin(c->w * r->t);
    for (int j = 0; j < 4; j++) {
        double d = r->mount_defl[j][c->axis]; /* zero mount angles: principal = body */
        c->err_d = fmax(c->err_d, fabs(d - (c->d0 + c->V0 / c->w * s)));
    }
    for (int j = 0; j < 8; j++)
        c->err_d = fmax(c->err_d, fabs(r->point_rel[j][c->axis] -
                                       (c->m->dp0[j][c->axis] + c->V0 / c->w * s)));
    double a = r->cg_acc[c->axis];
    c->err_a = fmax(c->err_a, fabs(a - c->V0 * c->w * s / SX_G));
    c->peak_a = fmax(c->peak_a, fabs(a));
    for (int k = 0; k < 3; k++) {
        if (k != c->axis)
            c->other = fmax(c->other, fabs(r->cg_acc[k]));
        c->other = fmax(c->other, fabs(r->ang_acc[k]) * 20 / SX_G);
    }
}

/* A sampled input: evenly sampled series take a computed index, others a search; both give the
 * linear interpolation, held at the ends. At rest with zero angles, d_i' = V(t). */
static void test_sampled_input(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    enum { NS = 1001 };
    static double ts[NS], tu[NS], x[NS];
    for (int i = 0; i < NS; i++) {
        ts[i] = 0.5 * i / (NS - 1);
        tu[i] = ts[i] + (i > 0 && i < NS - 1 ? 1e-4 / (NS - 1) * sin(i) : 0);
        x[i] = 10 * sin(37 * ts[i]) + 3 * (i % 7);
    }
    for (int uneven = 0; uneven < 2; uneven++) {
        sdof_params(&p);
        p.v_series[2] = (sx_series){NS, uneven ? tu : ts, x};
        p.w_series[0] = (sx_series){NS, ts, x};
        p.input_scale[2] = 2;
        p.rotation_input_scale[0] = 0;
        assert_int_equal(sx_prepare(&m, &p), 0);
        assert_true(uneven ? m.ser_inv_h[0][2] == 0 : m.ser_inv_h[0][2] > 0);
        double y[SX_MAX_STATE], dy[SX_MAX_STATE];
        sx_initial_state(&m, y);
        for (int i = -5; i < 3 * NS; i++) {
            /* before the record, at its sample times, and between them */
            double t = i < 0            ? 0.01 * i
                       : i % 3 == 0     ? (uneven ? tu : ts)[(i / 3) % NS]
                                        : 0.6 * i / (3.0 * NS);
            sx_deriv(&m, t, y, dy, NULL);
            assert_close(dy[6 + 2], 2 * sx_series_at(&p.v_series[2], t), 1e-12);
            assert_close(dy[6 + 0], 0, 0);
        }
        assert_close(sx_series_at(&p.v_series[2], 1.0), x[NS - 1], 0);
    }
}

static void test_sdof_vertical(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    sdof_params(&p);
    step_in in = {{0, 0, 40}, {0, 0, 0}};
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double d0 = SD_W / (4 * SD_K);
    for (int j = 0; j < 4; j++) {
        assert_close(m.d0[j][2], d0, 1e-12);
        assert_close(m.d0[j][0], 0, 1e-14);
        assert_close(m.d0[j][1], 0, 1e-14);
    }
    assert_close(m.xs[2], -d0, 1e-12);
    double f = sqrt(4 * SD_K * SX_G / SD_W) / (2 * PI), fu[3];
    sx_uncoupled_frequency(&m, fu);
    assert_close_rel(fu[2], f, 1e-12);
    sx_modes md;
    assert_int_equal(sx_modal(&m, SX_K_TANGENT, &md), 0);
    int found = 0;
    for (int j = 0; j < 6; j++)
        if (fabs(md.phi[2][j]) > 0.5) {
            assert_close_rel(md.freq[j], f, 1e-10);
            found++;
        }
    assert_int_equal(found, 1);

    double w = 2 * PI * f;
    sdof_check c = {&m, w, 40, d0, 40 / w, 2, 0, 0, 0, 0};
    sx_summary sum;
    sx_run(&m, SX_RK4, 1e-5, 0.5, NULL, sdof_row, &c, &sum);
    assert_true(c.err_d < 1e-7 * c.amp);
    assert_true(c.err_a < 1e-6 * 40 * w / SX_G);
    assert_close_rel(sum.peak_cg_acc[2], 40 * w / SX_G, 1e-6);
    assert_true(c.other < 1e-12);
    /* the envelope: static + dynamic, every corner moves alike in z */
    assert_close(sum.env_max[2], d0 + 40 / w, 1e-6);
    assert_close(sum.env_min[2], d0 - 40 / w, 1e-6);

    /* modal superposition gives the same closed form */
    for (double t = 0; t < 0.3; t += 0.0123) {
        sx_modal_out o;
        sx_modal_step(&m, &md, in.V, in.w, t, &o);
        assert_close(o.cg_acc[2], 40 * w * sin(w * t) / SX_G, 1e-10);
        assert_close(o.mount_defl[1][2], d0 + 40 / w * sin(w * t), 1e-12);
        assert_close(o.point_rel[5][2], d0 + 40 / w * sin(w * t), 1e-12);
        assert_close(o.cg_acc[0], 0, 1e-12);
        assert_close(o.ang_acc[1], 0, 1e-12);
    }

    /* RK2 and Euler at their own truncation error */
    sdof_check c2 = {&m, w, 40, d0, 40 / w, 2, 0, 0, 0, 0};
    sx_run(&m, SX_RK2, 1e-4, 0.5, NULL, sdof_row, &c2, NULL);
    assert_true(c2.err_d < 2e-3 * c2.amp);
    sdof_check c1 = {&m, w, 40, d0, 40 / w, 2, 0, 0, 0, 0};
    sx_run(&m, SX_EULER, 1e-6, 0.5, NULL, sdof_row, &c1, NULL);
    assert_true(c1.err_d < 2e-3 * c1.amp);
}

/* Bottoming and topping: d(t) = d0 + A sin(wt) enters d > sc once per period, at
 * w t = asin((sc - d0) / A) + 2 pi k, and d < -st at w t = pi + asin((st + d0) / A) + 2 pi k. */
static void test_counts(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    sdof_params(&p);
    step_in in = {{0, 0, 40}, {0, 0, 0}};
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    p.stroke_compression[0] = 0.7;
    p.stroke_tension[0] = 0.5;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double d0 = SD_W / (4 * SD_K), w = sqrt(4 * SD_K * SX_G / SD_W), A = 40 / w, T = 1.0;
    sx_summary sum;
    sx_run(&m, SX_RK4, 1e-5, T, NULL, NULL, NULL, &sum);
    int nb = 0, nt = 0;
    for (int k = 0; k < 100; k++) {
        if ((asin((0.7 - d0) / A) + 2 * PI * k) / w < T)
            nb++;
        if ((PI + asin((0.5 + d0) / A) + 2 * PI * k) / w < T)
            nt++;
    }
    assert_true(nb > 3);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(sum.bottoming[i], nb);
        assert_int_equal(sum.topping[i], nt);
        assert_close(sum.ct_max[i], d0 + A, 1e-6);
        assert_close(sum.ct_min[i], d0 - A, 1e-6);
    }
    assert_int_equal(sum.bottoming[4], 0);
}

/* Mounts symmetric about G: an X step excites X only, w = sqrt(4 k_roll / m). */
static void test_symmetric_x(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    sdof_params(&p);
    step_in in = {{25, 0, 0}, {0, 0, 0}};
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double w = sqrt(4 * SD_KS * SX_G / SD_W);
    sdof_check c = {&m, w, 25, 0, 25 / w, 0, 0, 0, 0, 0};
    sx_run(&m, SX_RK4, 1e-5, 0.5, NULL, sdof_row, &c, NULL);
    assert_true(c.err_a < 1e-6 * 25 * w / SX_G);
    assert_true(c.err_d < 1e-7 * c.amp);
    assert_true(c.other < 1e-9);
}

/* Mounts at (+-a, +-b, -h), below G: roll (X) stiffness kx, shear (Y) ky, CT kz. With
 * q = (x, y, z, rx, ry, rz) and d = -(x + theta x e):
 *   z alone: 4 kz;  rz alone: 4 (kx b^2 + ky a^2);
 *   (x, ry): [4 kx, -4 kx h; -4 kx h, 4 (kx h^2 + kz a^2)]  against diag(m, Iy);
 *   (y, rx): [4 ky, 4 ky h; 4 ky h, 4 (ky h^2 + kz b^2)]    against diag(m, Ix).
 * An X step excites x and ry only. */
static void pair_freqs(double k11, double k12, double k22, double m1, double m2, double f[2])
{
    /* det(K - L M) = 0: m1 m2 L^2 - (k11 m2 + k22 m1) L + k11 k22 - k12^2 = 0 */
    double a = m1 * m2, b = -(k11 * m2 + k22 * m1), c = k11 * k22 - k12 * k12;
    double disc = sqrt(b * b - 4 * a * c);
    f[0] = sqrt((-b - disc) / (2 * a)) / (2 * PI);
    f[1] = sqrt((-b + disc) / (2 * a)) / (2 * PI);
}

typedef struct {
    const sx_model *m;
    const sx_modes *md;
    const double *V0, *w0;
    double other, err, peak;
} sym_ctx;

/* y, z accelerations (g), rx, rz (rad/s^2, times 20 in / g) stay zero; x and ry against the
 * modal superposition */
static void sym_row(const sx_row *r, void *u)
{
    sym_ctx *cx = u;
    sx_modal_out o;
    sx_modal_step(cx->m, cx->md, cx->V0, cx->w0, r->t, &o);
    cx->other = fmax(cx->other, fabs(r->cg_acc[1]));
    cx->other = fmax(cx->other, fabs(r->cg_acc[2]));
    cx->other = fmax(cx->other, fabs(r->ang_acc[0]) * 20 / SX_G);
    cx->other = fmax(cx->other, fabs(r->ang_acc[2]) * 20 / SX_G);
    cx->err = fmax(cx->err, fabs(r->cg_acc[0] - o.cg_acc[0]));
    cx->err = fmax(cx->err, fabs(r->ang_acc[1] - o.ang_acc[1]) * 20 / SX_G);
    cx->peak = fmax(cx->peak, fabs(o.cg_acc[0]));
}

static void test_symmetric_below(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    const double a = 10, b = 15, h = 25, kx = 400, ky = 550, kz = 900;
    sx_defaults(&p);
    box(&p, SD_W, SX_G, 20, 30, 60);
    p.Pxz = 0; /* a product of inertia would couple; keep the two planes of symmetry */
    four_mounts(&p, a, b, -h);
    sx_curve_linear(&p.ld[0][SX_ROLL], kx, 5);
    sx_curve_linear(&p.ld[0][SX_SHEAR], ky, 5);
    sx_curve_linear(&p.ld[0][SX_CT], kz, 5);
    sx_box_corners(&p, 20, 30, -30, 30);
    step_in in = {{25, 0, 0}, {0, 0, 0}};
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double mass = SD_W / SX_G;
    double fx[2], fy[2];
    pair_freqs(4 * kx, -4 * kx * h, 4 * (kx * h * h + kz * a * a), mass, p.Iy, fx);
    pair_freqs(4 * ky, 4 * ky * h, 4 * (ky * h * h + kz * b * b), mass, p.Ix, fy);
    double expect[6] = {fx[0], fx[1], fy[0], fy[1], sqrt(4 * kz / mass) / (2 * PI),
                        sqrt(4 * (kx * b * b + ky * a * a) / p.Iz) / (2 * PI)};
    sx_modes md;
    assert_int_equal(sx_modal(&m, SX_K_TANGENT, &md), 0);
    double K[6][6];
    sx_stiffness_matrix(&m, SX_K_TANGENT, K);
    assert_close(K[0][4], -4 * kx * h, 1e-9);
    assert_close(K[1][3], 4 * ky * h, 1e-9);
    assert_close(K[4][4], 4 * (kx * h * h + kz * a * a), 1e-7);
    /* every modal frequency matches one closed form */
    for (int i = 0; i < 6; i++) {
        double best = HUGE_VAL;
        for (int j = 0; j < 6; j++)
            best = fmin(best, fabs(md.freq[j] - expect[i]) / expect[i]);
        assert_true(best < 1e-10);
    }

    /* the X step: y, z, rx, rz stay at rest; x and ry follow the modal superposition */
    sym_ctx cx = {&m, &md, in.V, in.w, 0, 0, 0};
    sx_run(&m, SX_RK4, 1e-5, 0.5, NULL, sym_row, &cx, NULL);
    assert_true(cx.other < 1e-9);
    assert_true(cx.err < 1e-3 * cx.peak);
}

/* ---- a general asymmetric case ---- */

/* 6 mounts of 3 types, cabinet and mount angles, products of inertia, offset G. nonlinear: the
 * CT curves soften in compression and stiffen in tension. */
static void general_params(sx_params *p, int nonlinear, int damped)
{
    sx_defaults(p);
    box(p, 350, SX_G, 24, 34, 60);
    p->Pxy = 3.1;
    p->Pxz = -7.4;
    p->Pyz = 5.2;
    p->cg_ref[0] = 4;
    p->cg_ref[1] = -3;
    p->cg_ref[2] = 28;
    p->cabinet_angle[0] = 4;
    p->cabinet_angle[1] = -6;
    p->cabinet_angle[2] = 30;
    const double pos[6][3] = {{11, 16, -29}, {-12, 15, -30}, {-11, -17, -28},
                              {12, -16, -31}, {7, 19, 27}, {-8, 18, 26}};
    const double ang[6][3] = {{0, 0, 10}, {2, 0, -15}, {0, 3, 40},
                              {-2, 1, 0}, {90, 0, 0}, {88, 5, 20}};
    const int type[6] = {0, 0, 2, 0, 1, 1};
    for (int i = 0; i < 6; i++) {
        p->mount_active[i] = 1;
        p->mount_type[i] = type[i];
        for (int k = 0; k < 3; k++) {
            p->mount_position[i][k] = pos[i][k];
            p->mount_angle[i][k] = ang[i][k];
        }
    }
    const double kk[3][3] = {{420, 380, 650}, {250, 230, 300}, {500, 410, 720}};
    for (int t = 0; t < 3; t++)
        for (int k = 0; k < 3; k++) {
            if (nonlinear && k == SX_CT) {
                double s = kk[t][k];
                double d[] = {-2, -1.5, -1, -0.5, 0, 0.25, 0.5, 1, 1.5, 2, 3};
                double f[] = {-3.3 * s, -2.1 * s, -1.25 * s, -0.55 * s, 0,  0.24 * s,
                              0.45 * s, 0.8 * s,  1.05 * s,  1.25 * s,  1.6 * s};
                sx_curve_set(&p->ld[t][k], 11, d, f);
            } else if (nonlinear) {
                double s = kk[t][k];
                double d[] = {-3, -1, 0, 1, 3}, f[] = {-3.3 * s, -1.05 * s, 0, 1.0 * s, 2.8 * s};
                sx_curve_set(&p->ld[t][k], 5, d, f);
            } else {
                sx_curve_linear(&p->ld[t][k], kk[t][k], 5);
            }
            p->zeta[t][k] = damped ? 0.12 : 0;
            p->dN[t][k] = 0.3;
        }
    p->scale[1][SX_SHEAR] = 1.2;
    sx_box_corners(p, 24, 34, -28, 32);
}

/* eigenvalues of the Jacobian: the positive imaginary parts, ascending */
static int jac_freqs(const sx_model *m, const double *J, double *f)
{
    int n = m->nstate;
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
    gsl_eigen_nonsymm_workspace *ws = gsl_eigen_nonsymm_alloc((size_t)n);
    for (int r = 0; r < n; r++)
        for (int c = 0; c < n; c++)
            gsl_matrix_set(A, (size_t)r, (size_t)c, J[r * n + c]);
    gsl_eigen_nonsymm(A, ev, ws);
    int nf = 0;
    for (int i = 0; i < n; i++) {
        gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
        if (GSL_IMAG(z) > 1e-3)
            f[nf++] = GSL_IMAG(z) / (2 * PI);
        else
            assert_true(fabs(GSL_IMAG(z)) > 1e-3 || fabs(GSL_REAL(z)) < 1e-3);
    }
    for (int i = 0; i < nf; i++)
        for (int j = i + 1; j < nf; j++)
            if (f[j] < f[i]) {
                double t = f[i];
                f[i] = f[j];
                f[j] = t;
            }
    gsl_eigen_nonsymm_free(ws);
    gsl_vector_complex_free(ev);
    gsl_matrix_free(A);
    return nf;
}

/* K = -M J_vd J_dv, from the Jacobian blocks */
static void jac_stiffness(const sx_model *m, const double *J, double K[6][6])
{
    int n = m->nstate, nd = 3 * m->nm;
    double Mm[6][6], P[6][6];
    sx_mass_matrix(m, Mm);
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++) {
            double s = 0;
            for (int k = 0; k < nd; k++)
                s += J[r * n + 6 + k] * J[(6 + k) * n + c];
            P[r][c] = s;
        }
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++) {
            double s = 0;
            for (int k = 0; k < 6; k++)
                s += Mm[r][k] * P[k][c];
            K[r][c] = -s;
        }
}

static void check_linearisation(int nonlinear, int damped)
{
    static sx_params p;
    static sx_model m;
    general_params(&p, nonlinear, damped);
    assert_int_equal(sx_prepare(&m, &p), 0);
    double y[SX_MAX_STATE];
    sx_initial_state(&m, y);
    int n = m.nstate;
    double *J = malloc(sizeof(double) * (size_t)(n * n));
    assert_non_null(J);
    sx_jacobian(&m, y, 1e-6, J);
    double K[6][6], KJ[6][6], kmax = 0;
    sx_stiffness_matrix(&m, SX_K_TANGENT, K);
    jac_stiffness(&m, J, KJ);
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++)
            kmax = fmax(kmax, fabs(K[r][c]));
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++)
            assert_close(KJ[r][c], K[r][c], 1e-7 * kmax);
    if (!damped) {
        sx_modes md;
        assert_int_equal(sx_modal(&m, SX_K_TANGENT, &md), 0);
        double f[SX_MAX_STATE];
        int nf = jac_freqs(&m, J, f);
        assert_int_equal(nf, 6);
        for (int j = 0; j < 6; j++)
            assert_close_rel(f[j], md.freq[j], 1e-6);
        /* mode shapes: M-orthonormal, and K phi = w^2 M phi */
        for (int a = 0; a < 6; a++)
            for (int b = 0; b < 6; b++) {
                double mab = 0, kab = 0;
                for (int r = 0; r < 6; r++)
                    for (int c = 0; c < 6; c++) {
                        mab += md.phi[r][a] * md.M[r][c] * md.phi[c][b];
                        kab += md.phi[r][a] * md.K[r][c] * md.phi[c][b];
                    }
                assert_close(mab, a == b, 1e-10);
                assert_close(kab, a == b ? md.lambda[a] : 0, 1e-8 * md.lambda[5]);
            }
    }
    free(J);
}

static void test_linearisation(void **state)
{
    (void)state;
    check_linearisation(0, 0);
    check_linearisation(0, 1);
    check_linearisation(1, 0);
    check_linearisation(1, 1);
}

typedef struct {
    const sx_model *m;
    const sx_modes *md;
    const double *V0, *w0;
    double peak_ref[6], peak_run[6], ss[6];
    long nrow;
} modal_cmp;

static void modal_row(const sx_row *r, void *user)
{
    modal_cmp *c = user;
    sx_modal_out o;
    sx_modal_step(c->m, c->md, c->V0, c->w0, r->t, &o);
    for (int k = 0; k < 3; k++) {
        double e = r->cg_acc[k] - o.cg_acc[k];
        c->ss[k] += e * e;
        c->peak_ref[k] = fmax(c->peak_ref[k], fabs(o.cg_acc[k]));
        c->peak_run[k] = fmax(c->peak_run[k], fabs(r->cg_acc[k]));
        e = r->point_rel[6][k] - o.point_rel[6][k];
        c->ss[3 + k] += e * e;
        double x = fabs(o.point_rel[6][k] - c->m->dp0[6][k]);
        double xr = fabs(r->point_rel[6][k] - c->m->dp0[6][k]);
        c->peak_ref[3 + k] = fmax(c->peak_ref[3 + k], x);
        c->peak_run[3 + k] = fmax(c->peak_run[3 + k], xr);
    }
    c->nrow++;
}

/* The undamped linear general case under a velocity step, integrated (RK4) and by exact modal
 * superposition: peaks and the time history (RMS) within 0.1 % of the peak. The model is not
 * exactly linear: the gyroscopic term Omega x I Omega (and the centripetal term at points) are
 * left out of the modal solution, and their share grows with the amplitude (about 0.4 % of the
 * peak cg acceleration for V0 = (20, -15, 45) in/s, 1 % of the angular acceleration for
 * w0 = (0.1, -0.05, 0.08) rad/s here): the steps are kept small so that the check is tight. */
static void check_modal_step(const double V0[3], const double w0[3])
{
    static sx_params p;
    static sx_model m;
    general_params(&p, 0, 0);
    step_in in;
    memcpy(in.V, V0, sizeof in.V);
    memcpy(in.w, w0, sizeof in.w);
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    assert_int_equal(sx_prepare(&m, &p), 0);
    sx_modes md;
    assert_int_equal(sx_modal(&m, SX_K_TANGENT, &md), 0);
    modal_cmp c = {&m, &md, V0, w0, {0}, {0}, {0}, 0};
    sx_run(&m, SX_RK4, 2e-5, 1.0, NULL, modal_row, &c, NULL);
    for (int k = 0; k < 6; k++) {
        if (c.peak_ref[k] < 1e-6)
            continue;
        assert_close_rel(c.peak_run[k], c.peak_ref[k], 1e-3);
        double rms = sqrt(c.ss[k] / (double)c.nrow);
        assert_true(rms < 1e-3 * c.peak_ref[k]);
    }
}

static void test_modal_step(void **state)
{
    (void)state;
    const double V0[3] = {2, -1.5, 4.5}, zero[3] = {0, 0, 0}, w0[3] = {0.005, -0.0025, 0.004};
    check_modal_step(V0, zero);
    check_modal_step(zero, w0);
}

/* ---- energy ---- */

typedef struct {
    const sx_model *m;
    double e0, err;
    int first;
} energy_chk;

static void energy_row(const sx_row *r, void *user)
{
    energy_chk *c = user;
    double e = sx_energy(c->m, r->y);
    if (c->first) {
        c->e0 = e;
        c->first = 0;
    }
    c->err = fmax(c->err, fabs(e - c->e0));
}

static void test_energy(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    general_params(&p, 1, 0);
    p.gravity_on = 0;
    assert_int_equal(sx_prepare(&m, &p), 0);
    double y[SX_MAX_STATE];
    sx_initial_state(&m, y);
    /* a kick well into the nonlinear range: about 1 in of deflection */
    y[0] = 30;
    y[1] = -25;
    y[2] = 50;
    y[3] = 0.8;
    y[4] = -0.6;
    y[5] = 1.1;
    energy_chk c = {&m, 0, 0, 1};
    static sx_summary sum;
    sx_run(&m, SX_RK4, 2e-5, 2.0, y, energy_row, &c, &sum);
    assert_true(c.e0 > 0);
    assert_true(c.err < 1e-3 * c.e0);
    /* it did reach the curves' bends */
    double ctmax = 0;
    for (int i = 0; i < 6; i++)
        ctmax = fmax(ctmax, fmax(sum.ct_max[i], -sum.ct_min[i]));
    assert_true(ctmax > 0.6);
    /* with damping the energy falls */
    general_params(&p, 1, 1);
    p.gravity_on = 0;
    assert_int_equal(sx_prepare(&m, &p), 0);
    sx_initial_state(&m, y);
    y[2] = 50;
    double e0 = sx_energy(&m, y);
    sx_run(&m, SX_RK4, 2e-5, 0.5, y, NULL, NULL, NULL);
    assert_true(sx_energy(&m, y) < 0.1 * e0);
}

/* ---- equilibrium ---- */

static void test_equilibrium_nonlinear(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    /* symmetric: 4 LD(d) = W; the curve inverted on its segment */
    sdof_params(&p);
    double d[] = {-1, 0, 0.05, 0.1, 0.2, 0.4}, f[] = {-400, 0, 30, 52, 80, 100};
    sx_curve_set(&p.ld[0][SX_CT], 6, d, f);
    p.weight = 4 * 66; /* 66 lbf per mount: on the 0.1 .. 0.2 segment */
    assert_int_equal(sx_prepare(&m, &p), 0);
    double dz = 0.1 + (66 - 52) * 0.1 / 28;
    for (int j = 0; j < 4; j++)
        assert_close(m.d0[j][2], dz, 1e-10);
    /* beyond the last point */
    p.weight = 4 * 110;
    assert_int_equal(sx_prepare(&m, &p), 0);
    assert_close(m.d0[0][2], 0.4 + 10 * 0.2 / 20, 1e-10);

    /* asymmetric, nonlinear, damped: at rest, stays at rest */
    general_params(&p, 1, 1);
    assert_int_equal(sx_prepare(&m, &p), 0);
    double y[SX_MAX_STATE], y0[SX_MAX_STATE], dy[SX_MAX_STATE];
    sx_initial_state(&m, y);
    memcpy(y0, y, sizeof y);
    sx_deriv(&m, 0, y, dy, NULL);
    for (int k = 0; k < 3; k++) {
        assert_close(dy[k] / SX_G, 0, 1e-11);
        assert_close(dy[3 + k], 0, 1e-9);
    }
    /* a real static deflection with rotation */
    assert_true(fabs(m.xs[2]) > 0.05);
    assert_true(fabs(m.ths[0]) + fabs(m.ths[1]) > 1e-4);
    sx_run(&m, SX_RK2, 1e-4, 2.0, y, NULL, NULL, NULL);
    for (int i = 0; i < m.nstate; i++)
        assert_close(y[i], y0[i], 1e-6);
}

/* ---- orientation ---- */

typedef struct {
    double *buf;
    int n, cap, stride;
} rec;

static void rec_row(const sx_row *r, void *user)
{
    rec *c = user;
    if (c->n >= c->cap)
        return;
    double *o = c->buf + (size_t)c->n * (size_t)c->stride;
    for (int k = 0; k < 3; k++) {
        o[k] = r->cg_acc[k];
        o[3 + k] = r->ang_acc[k];
        o[6 + k] = r->point_rel[2][k];
    }
    c->n++;
}

/* Rotating the cabinet by tz = 90 degrees with the input turned alike leaves the body's response
 * unchanged; a symmetric case's X input becomes its Y response. And turning a mount's axes by 90
 * degrees about its CT axis while swapping its roll and shear curves changes nothing. */
static void test_orientation(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    const int N = 2001, S = 9;
    double *a = malloc(sizeof(double) * N * S), *b = malloc(sizeof(double) * N * S);
    assert_non_null(a);
    assert_non_null(b);
    step_in in = {{0, 30, 0}, {0, 0, 0}};

    /* cabinet: tz = 0 with input in R's Y, tz = 90 with input -X: the same body input */
    general_params(&p, 1, 1);
    p.cabinet_angle[0] = p.cabinet_angle[1] = p.cabinet_angle[2] = 0;
    p.cg_ref[0] = p.cg_ref[1] = 0;
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    assert_int_equal(sx_prepare(&m, &p), 0);
    rec ra = {a, 0, N, S};
    sx_run(&m, SX_RK2, 1e-4, 0.2, NULL, rec_row, &ra, NULL);
    p.cabinet_angle[2] = 90;
    in.V[0] = -30;
    in.V[1] = 0;
    assert_int_equal(sx_prepare(&m, &p), 0);
    rec rb = {b, 0, N, S};
    sx_run(&m, SX_RK2, 1e-4, 0.2, NULL, rec_row, &rb, NULL);
    double big = 0, diff = 0;
    for (int i = 0; i < N * S; i++) {
        big = fmax(big, fabs(a[i]));
        diff = fmax(diff, fabs(a[i] - b[i]));
    }
    assert_true(big > 0.1);
    assert_true(diff < 1e-10 * big);

    /* symmetric case: X input at tz = 0 is Y response at tz = 90 (x_b = y_R) */
    sdof_params(&p);
    for (int k = 0; k < 3; k++)
        sx_curve_linear(&p.ld[0][k], 700, 5); /* same roll and shear stiffness */
    p.zeta[0][0] = p.zeta[0][1] = p.zeta[0][2] = 0.1;
    p.v_fn = step_v;
    p.w_fn = step_w;
    p.input_user = &in;
    in.V[0] = 30;
    in.V[1] = 0;
    assert_int_equal(sx_prepare(&m, &p), 0);
    ra.n = 0;
    sx_run(&m, SX_RK2, 1e-4, 0.2, NULL, rec_row, &ra, NULL);
    p.cabinet_angle[2] = 90;
    in.V[0] = 0;
    in.V[1] = 30;
    assert_int_equal(sx_prepare(&m, &p), 0);
    rb.n = 0;
    sx_run(&m, SX_RK2, 1e-4, 0.2, NULL, rec_row, &rb, NULL);
    big = diff = 0;
    for (int i = 0; i < N; i++) {
        big = fmax(big, fabs(a[i * S]));
        diff = fmax(diff, fabs(a[i * S] - b[i * S])); /* body x at 90 deg is R's y */
        diff = fmax(diff, fabs(b[i * S + 1]));
    }
    assert_true(big > 0.1);
    assert_true(diff < 1e-10 * big);

    /* mount axes: mount 0 turned by tz = 90 (roll along body Y, shear along -X) with its curves
     * moved alike (type 3): roll takes the shear curve, shear the roll curve mirrored,
     * LD'(x) = -LD(-x). Damping is given directly, so that Eq. 7's per-axis sums stay put. */
    for (int pass = 0; pass < 2; pass++) {
        general_params(&p, 1, 0);
        in.V[0] = 20;
        in.V[1] = -30;
        in.V[2] = 40;
        p.v_fn = step_v;
        p.w_fn = step_w;
        p.input_user = &in;
        p.mount_angle[0][0] = p.mount_angle[0][1] = p.mount_angle[0][2] = 0;
        for (int t = 0; t < 4; t++)
            for (int k = 0; k < 3; k++)
                p.damping[t][k] = 1.5 + t + 0.25 * k;
        if (pass == 1) {
            const sx_curve *r = &p.ld[0][SX_ROLL];
            sx_curve *mr = &p.ld[3][SX_SHEAR];
            mr->n = r->n;
            for (int i = 0; i < r->n; i++) {
                mr->d[i] = -r->d[r->n - 1 - i];
                mr->f[i] = -r->f[r->n - 1 - i];
            }
            p.ld[3][SX_ROLL] = p.ld[0][SX_SHEAR];
            p.ld[3][SX_CT] = p.ld[0][SX_CT];
            p.damping[3][SX_ROLL] = p.damping[0][SX_SHEAR];
            p.damping[3][SX_SHEAR] = p.damping[0][SX_ROLL];
            p.damping[3][SX_CT] = p.damping[0][SX_CT];
            p.mount_type[0] = 3;
            p.mount_angle[0][2] = 90;
        }
        assert_int_equal(sx_prepare(&m, &p), 0);
        rec *rr = pass == 0 ? &ra : &rb;
        rr->n = 0;
        sx_run(&m, SX_RK2, 1e-4, 0.2, NULL, rec_row, rr, NULL);
    }
    big = diff = 0;
    for (int i = 0; i < N * S; i++) {
        big = fmax(big, fabs(a[i]));
        diff = fmax(diff, fabs(a[i] - b[i]));
    }
    assert_true(big > 0.1);
    assert_true(diff < 1e-9 * big);
    free(a);
    free(b);
}

/* The three integrators agree on a damped nonlinear case with a smooth input. */
static void smooth_v(double t, double out[3], void *user)
{
    (void)user;
    double w = 2 * PI * 14, s = 1 - exp(-0.05 * w * t) * cos(w * t);
    out[0] = 0;
    out[1] = 10 * s;
    out[2] = 60 * s;
}

static void test_integrators(void **state)
{
    (void)state;
    static sx_params p;
    static sx_model m;
    general_params(&p, 1, 1);
    p.v_fn = smooth_v;
    assert_int_equal(sx_prepare(&m, &p), 0);
    static sx_summary s4, s2, s1;
    sx_run(&m, SX_RK4, 1e-4, 0.5, NULL, NULL, NULL, &s4);
    sx_run(&m, SX_RK2, 1e-4, 0.5, NULL, NULL, NULL, &s2);
    sx_run(&m, SX_EULER, 1e-5, 0.5, NULL, NULL, NULL, &s1);
    for (int k = 0; k < 3; k++) {
        assert_true(s4.peak_cg_acc[k] > 0.05);
        assert_close_rel(s2.peak_cg_acc[k], s4.peak_cg_acc[k], 1e-3);
        assert_close_rel(s1.peak_cg_acc[k], s4.peak_cg_acc[k], 2e-2);
        assert_close(s2.env_max[k], s4.env_max[k], 1e-4);
        assert_close(s2.env_min[k], s4.env_min[k], 1e-4);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotation),
        cmocka_unit_test(test_curve),
        cmocka_unit_test(test_damping),
        cmocka_unit_test(test_sampled_input),
        cmocka_unit_test(test_sdof_vertical),
        cmocka_unit_test(test_counts),
        cmocka_unit_test(test_symmetric_x),
        cmocka_unit_test(test_symmetric_below),
        cmocka_unit_test(test_linearisation),
        cmocka_unit_test(test_modal_step),
        cmocka_unit_test(test_energy),
        cmocka_unit_test(test_equilibrium_nonlinear),
        cmocka_unit_test(test_orientation),
        cmocka_unit_test(test_integrators),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
