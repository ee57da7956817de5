/* bench_template_hand.c: the SIMPLE template's equations written by hand in plain C, timed, so
 * that the template's run time can be put beside it (issue 4, "Speed"). The equations are those
 * of the independent reference tests/sixdof_ref.c (../shared/spec/sixdof.md without the DSF
 * deck deformation), compiled into this executable: the state derivative is one loop over the
 * active mounts with everything precomputed, the integrator a plain RK2 loop over a fixed state
 * vector, nothing allocated during the run. Every step also computes what the template writes:
 * cg and angular acceleration, the 8 corner points' acceleration, velocity and relative
 * displacement (integrated states), mount deflection and force, the peaks, the bottoming and
 * topping counts and the excursion envelope.
 *
 * The case is "default-like" (simple-template.md, Defaults shipped; our own numbers, not the
 * template's): a 350 lb cabinet 24 (X) x 34 (Y) x 60 (Z) in, G 28 in above the base, inertia of
 * a uniform box about G; four base mounts under the bottom corners (elastic centre 2 in below
 * the base), two sway mounts on the back (+Y) face near the top with their CT axis along Y;
 * wire-rope-like curves (CT softening in compression, stiffening in tension; roll and shear
 * nearly linear), 12 % (CT) and 10 % (roll, shear) of critical damping by Eq. 7, strokes 2.0 in
 * compression and 1.5 in tension. Input, sampled every 1e-4 s like a graphical function of time:
 * a deck-simulator-like vertical velocity, the step response of a 14 Hz deck with 5 % damping,
 *   vz(t) = V (1 - exp(-z w t) (cos(wd t) + z w / wd sin(wd t))),  V = 60 in/s, w = 2 pi 14,
 * (a step that overshoots to 1.85 V and rings down at 14 Hz) and an athwartship step
 * vy = 0.25 V (1 - cos(pi t / 1 ms)) / 2, then 0.25 V. 2 s at dt = 1e-4, RK2 (explicit midpoint).
 * The 22-mount case adds 8 more base mounts (type 4) along the bottom edges, 4 more back sway
 * mounts (type 2) and 4 side sway mounts (type 3) on the +-X faces with their CT axis along X.
 *
 * Usage: bench_template_hand [-r repeats] [-m euler|rk2|rk4] [-t stop] [-d dt]
 * Prints, per case, the best and median run time of the repeats, steps/s and derivative
 * evaluations/s, and a few results (peak cg acceleration, envelope, bottoming counts).
 */
#include "../sixdof_ref.c"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BH_V 60.0     /* vertical velocity step, in/s */
#define BH_F 14.0     /* deck frequency, Hz */
#define BH_ZETA 0.05  /* deck damping */
#define BH_ATH 0.25   /* athwartship / vertical */
#define BH_RISE 1e-3  /* athwartship rise time, s */
#define BH_SAMPLE 1e-4

static double bh_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* wire-rope-like curves, scaled from a small-deflection stiffness k (lbf/in) */
static void bh_ct_curve(sx_curve *c, double k)
{
    const double d[] = {-2.5, -2, -1.5, -1, -0.5, 0, 0.25, 0.5, 1, 1.5, 2, 2.5, 3};
    const double f[] = {-4.4, -3.0, -1.95, -1.15, -0.53, 0, 0.24, 0.46, 0.80, 1.05, 1.22, 1.4, 2.6};
    double ff[13];
    for (int i = 0; i < 13; i++)
        ff[i] = k * f[i];
    sx_curve_set(c, 13, d, ff);
}

static void bh_lin_curve(sx_curve *c, double k)
{
    const double d[] = {-3, -2, -1, 0, 1, 2, 3};
    const double f[] = {-2.85, -1.93, -0.98, 0, 0.98, 1.93, 2.85};
    double ff[7];
    for (int i = 0; i < 7; i++)
        ff[i] = k * f[i];
    sx_curve_set(c, 7, d, ff);
}

static void bh_mount(sx_params *p, int i, int type, double x, double y, double z, double ax,
                     double ay, double az)
{
    p->mount_active[i] = 1;
    p->mount_type[i] = type;
    p->mount_position[i][0] = x;
    p->mount_position[i][1] = y;
    p->mount_position[i][2] = z;
    p->mount_angle[i][0] = ax;
    p->mount_angle[i][1] = ay;
    p->mount_angle[i][2] = az;
}

static void bh_case(sx_params *p, int all22, sx_series vs[3], const double *ts, const double *vy,
                    const double *vz, int ns)
{
    sx_defaults(p);
    const double W = 350, lx = 24, ly = 34, lz = 60, zg = 28, m = W / SX_G;
    p->weight = W;
    p->Ix = m / 12 * (ly * ly + lz * lz);
    p->Iy = m / 12 * (lx * lx + lz * lz);
    p->Iz = m / 12 * (lx * lx + ly * ly);
    p->cg_ref[2] = zg + 3; /* G 31 in above R's origin (the deck, 1 in below the mounts' centres) */
    const double zb = -zg - 2;       /* base mounts' elastic centre */
    const double zt = lz - zg - 4;   /* sway mounts near the top */
    /* types: 0 base, 1 sway (back), 2 side sway, 3 small base */
    bh_mount(p, 0, 0, 12, 17, zb, 0, 0, 0);
    bh_mount(p, 1, 0, -12, 17, zb, 0, 0, 0);
    bh_mount(p, 2, 0, -12, -17, zb, 0, 0, 0);
    bh_mount(p, 3, 0, 12, -17, zb, 0, 0, 0);
    /* back (+Y) sway mounts: tx = 90 makes CT = -d_y, compression when the body moves to +Y */
    bh_mount(p, 4, 1, 8, 19, zt, 90, 0, 0);
    bh_mount(p, 5, 1, -8, 19, zt, 90, 0, 0);
    if (all22) {
        int i = 6;
        const double bx[8] = {0, 0, 12, -12, 6, -6, 6, -6}, by[8] = {17, -17, 0, 0, 17, 17, -17, -17};
        for (int j = 0; j < 8; j++)
            bh_mount(p, i++, 3, bx[j], by[j], zb, 0, 0, 0);
        bh_mount(p, i++, 1, 0, 19, zt, 90, 0, 0);
        bh_mount(p, i++, 1, 10, 19, 12, 90, 0, 0);
        bh_mount(p, i++, 1, -10, 19, 12, 90, 0, 0);
        bh_mount(p, i++, 1, 0, 19, 12, 90, 0, 0);
        /* +X face: ty = -90 makes CT = -d_x; -X face: ty = +90, CT = +d_x */
        bh_mount(p, i++, 2, 14, 0, zt, 0, -90, 0);
        bh_mount(p, i++, 2, -14, 0, zt, 0, 90, 0);
        bh_mount(p, i++, 2, 14, 0, 12, 0, -90, 0);
        bh_mount(p, i++, 2, -14, 0, 12, 0, 90, 0);
    }
    const double kct[4] = {600, 250, 200, 150}, ksh[4] = {420, 180, 150, 110};
    for (int t = 0; t < 4; t++) {
        bh_lin_curve(&p->ld[t][SX_ROLL], ksh[t]);
        bh_lin_curve(&p->ld[t][SX_SHEAR], 0.9 * ksh[t]);
        bh_ct_curve(&p->ld[t][SX_CT], kct[t]);
        for (int k = 0; k < 3; k++) {
            p->zeta[t][k] = k == SX_CT ? 0.12 : 0.10;
            p->dN[t][k] = k == SX_CT ? 0.5 : 0.3;
        }
        p->stroke_compression[t] = 2.0;
        p->stroke_tension[t] = 1.5;
    }
    vs[0].n = 0;
    vs[1] = (sx_series){ns, ts, vy};
    vs[2] = (sx_series){ns, ts, vz};
    for (int k = 0; k < 3; k++)
        p->v_series[k] = vs[k];
    sx_box_corners(p, lx, ly, -zg, lz - zg); /* the cabinet's corners */
}

static int bh_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    int repeats = 10;
    sx_method method = SX_RK2;
    double stop = 2.0, dt = 1e-4;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-r") && i + 1 < argc)
            repeats = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-t") && i + 1 < argc)
            stop = atof(argv[++i]);
        else if (!strcmp(argv[i], "-d") && i + 1 < argc)
            dt = atof(argv[++i]);
        else if (!strcmp(argv[i], "-m") && i + 1 < argc) {
            const char *s = argv[++i];
            method = !strcmp(s, "euler") ? SX_EULER : !strcmp(s, "rk4") ? SX_RK4 : SX_RK2;
        } else {
            fprintf(stderr, "usage: %s [-r repeats] [-m euler|rk2|rk4] [-t stop] [-d dt]\n",
                    argv[0]);
            return 2;
        }
    }
    if (repeats < 1)
        repeats = 1;
    const char *mname = method == SX_EULER ? "euler" : method == SX_RK4 ? "rk4" : "rk2";
    int evals = method == SX_EULER ? 1 : method == SX_RK2 ? 2 : 4;

    /* the input, sampled */
    int ns = (int)lround(fmax(stop, 2.0) / BH_SAMPLE) + 1;
    double *ts = malloc(sizeof(double) * (size_t)ns), *vy = malloc(sizeof(double) * (size_t)ns),
           *vz = malloc(sizeof(double) * (size_t)ns);
    double *times = malloc(sizeof(double) * (size_t)repeats);
    if (!ts || !vy || !vz || !times)
        return 1;
    const double w = 2 * SX_PI * BH_F, wd = w * sqrt(1 - BH_ZETA * BH_ZETA);
    for (int i = 0; i < ns; i++) {
        double t = i * BH_SAMPLE;
        ts[i] = t;
        vz[i] = BH_V * (1 - exp(-BH_ZETA * w * t) * (cos(wd * t) + BH_ZETA * w / wd * sin(wd * t)));
        vy[i] = BH_ATH * BH_V * (t < BH_RISE ? (1 - cos(SX_PI * t / BH_RISE)) / 2 : 1);
    }

    printf("bench_template_hand: sixdof.md by hand in C (tests/sixdof_ref.c), %s, dt = %g, "
           "%g s, %d repeats\n",
           mname, dt, stop, repeats);
    printf("input: vz = 14 Hz deck step response, V = %g in/s, zeta %g; vy = %g V step\n", BH_V,
           BH_ZETA, BH_ATH);
    static sx_params p;
    static sx_model m;
    static sx_summary sum;
    sx_series vs[3];
    for (int all22 = 0; all22 < 2; all22++) {
        bh_case(&p, all22, vs, ts, vy, vz, ns);
        double tp0 = bh_now();
        if (sx_prepare(&m, &p) != 0) {
            fprintf(stderr, "bench_template_hand: the case does not prepare (equilibrium)\n");
            return 1;
        }
        double tprep = bh_now() - tp0;
        long steps = 0;
        for (int r = 0; r < repeats; r++) {
            double t0 = bh_now();
            steps = sx_run(&m, method, dt, stop, NULL, NULL, NULL, &sum);
            times[r] = bh_now() - t0;
        }
        qsort(times, (size_t)repeats, sizeof(double), bh_cmp);
        double best = times[0], med = times[repeats / 2];
        sx_modes md;
        sx_modal(&m, SX_K_TANGENT, &md);
        double fu[3];
        sx_uncoupled_frequency(&m, fu);

        printf("\n%d mounts (%d states): prepare + equilibrium %.3f ms (%d Newton iterations)\n",
               m.nm, m.nstate, 1e3 * tprep, m.eq_iterations);
        printf("  run time  best %.3f ms  median %.3f ms   %ld steps\n", 1e3 * best, 1e3 * med,
               steps);
        printf("  steps/s   %.4g (best)  %.4g (median)   derivative evaluations/s %.4g\n",
               (double)steps / best, (double)steps / med,
               (double)(steps * evals + 1) / best);
        printf("  static: z %.4f in, rx %.3g ry %.3g rad; base CT deflection %.4f in\n", m.xs[2],
               m.ths[0], m.ths[1], m.d0[0][2]);
        printf("  modes (tangent at rest) Hz: %.3f %.3f %.3f %.3f %.3f %.3f\n", md.freq[0],
               md.freq[1], md.freq[2], md.freq[3], md.freq[4], md.freq[5]);
        printf("  uncoupled Hz: x %.3f  y %.3f  z %.3f\n", fu[0], fu[1], fu[2]);
        printf("  peak cg acceleration g: x %.4f  y %.4f  z %.4f (z at %.4f s)\n",
               sum.peak_cg_acc[0], sum.peak_cg_acc[1], sum.peak_cg_acc[2], sum.t_peak_cg_acc[2]);
        double pk = 0;
        for (int j = 0; j < m.np; j++)
            for (int k = 0; k < 3; k++)
                pk = fmax(pk, sum.peak_point_acc[j][k]);
        printf("  peak point acceleration %.4f g\n", pk);
        printf("  envelope in: x %+.4f %+.4f  y %+.4f %+.4f  z %+.4f %+.4f\n", sum.env_min[0],
               sum.env_max[0], sum.env_min[1], sum.env_max[1], sum.env_min[2], sum.env_max[2]);
        int tb = 0, tt = 0;
        printf("  bottoming/topping per mount:");
        for (int j = 0; j < m.nm; j++) {
            int loc = m.mt[j].loc;
            tb += sum.bottoming[loc];
            tt += sum.topping[loc];
            printf(" m%d %d/%d", loc + 1, sum.bottoming[loc], sum.topping[loc]);
        }
        printf("\n  bottoming total %d, topping total %d; max CT %.4f in, min CT %.4f in (m1)\n",
               tb, tt, sum.ct_max[0], sum.ct_min[0]);
    }
    free(ts);
    free(vy);
    free(vz);
    free(times);
    return 0;
}
