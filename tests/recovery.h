/* recovery.h: the synthetic recovery on the SIMPLE template (docs/calibration.md), shared by
 * tests/test_calibrate.c (one noise seed: the shipped record's) and
 * tests/bench/bench_calibrate.c (20 seeds: how often the intervals hold the truth).
 *
 * The default case run with known values (rc_params' truth) makes a record of the channels of
 * models/examples/calibration.vpd with noise of sigma 1/weight (sd_synthetic, as simple
 * synthesize and tools/make-inputs make models/inputs/shock_test_synthetic.csv); the six
 * constants are then searched within the bounds of models/examples/calibration.voc from 20 %
 * off the truth, and their profile intervals computed, on a runner's threads with native code
 * on: one compiled object serves every run. 0.3 s at dt 5e-4 identifies all six; the step is
 * within 7 % of the noise's sigma of the model's own 1e-4 on every channel.
 */
#ifndef SIMPLE_TESTS_RECOVERY_H
#define SIMPLE_TESTS_RECOVERY_H

#include <stdio.h>
#include <string.h>

#include "simple.h"
#include "studies.h"

#define RC_STOP 0.3
#define RC_DT 5e-4
#define RC_SAVEPER 0.002
enum { RC_SEED = 2, RC_NPARAMS = 6 }; /* the shipped record's seed; the searched constants */

/* The constants, in the control file's order: the values that make the record, and the
 * search's start, 20 % off them (cg offset[z] too: 2.4 for 2). */
static const struct {
    const char *name;
    double truth;
    double start;
} rc_params[RC_NPARAMS] = {
    {"cabinet weight", 380, 304},
    {"cg offset[z]", 2, 2.4},
    {"mount scale factor[base, ct]", 1.1, 0.88},
    {"mount scale factor[sway, shear]", 0.9, 1.08},
    {"percent Cr[base, ct]", 0.15, 0.18},
    {"percent Cr[sway, shear]", 0.2, 0.24},
};

typedef struct {
    sd_model *m;   /* the template */
    sd_payoff *p;  /* models/examples/calibration.vpd */
    sd_voc *c;     /* models/examples/calibration.voc, started 20 % off */
    sd_sim *made;  /* the run that makes records: the truth, every 2 ms */
    sd_runner *r;  /* the calibrations' runs (made with the first fit) */
    int jobs;      /* its threads */
} rc_case;

/* The case from the source tree at root. SD_OK, or a status with the reason in d. */
static int rc_open(rc_case *k, const char *root, int jobs, sd_diags *d)
{
    memset(k, 0, sizeof *k);
    k->jobs = jobs;
    char path[4096];
    snprintf(path, sizeof path, "%s/models/simple/simple.xmile", root);
    int rc = sd_model_load(path, d, &k->m);
    snprintf(path, sizeof path, "%s/models/examples/calibration.vpd", root);
    if (rc == SD_OK)
        rc = sd_payoff_read(path, &k->p, d);
    snprintf(path, sizeof path, "%s/models/examples/calibration.voc", root);
    if (rc == SD_OK)
        rc = sd_voc_read(path, &k->c, d);
    if (rc == SD_OK)
        rc = sd_voc_bind(k->c, k->m, d);
    for (int i = 0; rc == SD_OK && i < RC_NPARAMS; i++) {
        if (i >= k->c->nparams || strcmp(k->c->params[i].name, rc_params[i].name) != 0) {
            sd_diags_add(d, path, 0, 0, "parameter %d is not '%s'", i + 1, rc_params[i].name);
            rc = SD_EMODEL;
        } else {
            k->c->params[i].start = rc_params[i].start;
        }
    }
    if (rc != SD_OK)
        return rc;
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.stop = RC_STOP;
    o.dt = RC_DT;
    o.saveper = RC_SAVEPER;
    o.native = SD_NATIVE_ON;
    if (!(k->made = sd_sim_new(k->m, &o, d)))
        return SD_ENOMEM;
    for (int i = 0; rc == SD_OK && i < RC_NPARAMS; i++)
        rc = sd_sim_set(k->made, rc_params[i].name, rc_params[i].truth, d);
    return rc;
}

static void rc_close(rc_case *k)
{
    sd_runner_free(k->r);
    sd_sim_free(k->made);
    sd_voc_free(k->c);
    sd_payoff_free(k->p);
    sd_model_free(k->m);
}

/* The record of noise seed `seed` (the caller's, sd_csv_free). */
static int rc_record(rc_case *k, unsigned long seed, sd_csv **out, sd_diags *d)
{
    return sd_synthetic(k->m, k->p, k->made, seed, out, d);
}

/* Calibrates against record rec (named name in messages): the caller's result, profile
 * intervals. */
static int rc_calibrate(rc_case *k, const sd_csv *rec, const char *name, sd_calib_result **out,
                        sd_diags *d)
{
    *out = NULL;
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.stop = RC_STOP;
    o.dt = RC_DT;
    o.native = SD_NATIVE_ON;
    sd_fit *f = NULL;
    int rc = sd_fit_new(k->m, &o, k->p, rec, name, &f, d);
    if (rc == SD_OK && !k->r) {
        sd_runner_options ro = {.jobs = k->jobs, .vary = sd_voc_names(k->c),
                                .nvary = k->c->nparams};
        sd_fit_sim_options(f, &ro.sim);
        rc = sd_runner_new(k->m, &ro, &k->r, d);
    }
    sd_calib_options co = {.optimizer = SD_OPTIM_PRAXIS, .intervals = SD_INTERVALS_PROFILE};
    if (rc == SD_OK)
        rc = sd_calibrate(f, k->c, k->r, &co, out, d);
    sd_fit_free(f);
    return rc;
}

/* Whether parameter i's interval holds its truth. */
static int rc_inside(const sd_calib_result *r, int i)
{
    return r->lower[i] <= rc_params[i].truth && rc_params[i].truth <= r->upper[i];
}

#endif
