/* fuzz_mdl.c: libFuzzer target for Vensim's .mdl reader (engine/mdl.c) and what follows it:
 * any bytes loaded as FILE.mdl (read, translated, compiled) under limits far below the
 * defaults, then run as `simple run` runs it, interpreted, for at most a few thousand steps.
 * A load or a run must end with a status and a diagnostic, never a crash, a leak or a hang.
 * Seeds: the shipped and test .mdl files and the conformance suite's (tools/fuzz). */
#include "fuzzfile.h"

#include "simple.h"

static int fz_row(void *user, double time, const double *values, int n)
{
    (void)user;
    (void)time;
    double sum = 0;
    for (int i = 0; i < n; i++)
        sum += values[i]; /* every value read, so that an uninitialised one would be seen */
    return sum != sum && 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* a file, as the reader looks for GET DIRECT files beside it and reads by the name */
    const char *path = fz_file(data, size, "mdl");
    if (!path)
        return 0;
    sd_limits l = {0};
    l.max[SD_LIMIT_STEPS] = 2000;
    l.max[SD_LIMIT_ARRAY_ELEMENTS] = 1e4;
    l.max[SD_LIMIT_MODEL_ELEMENTS] = 2e4;
    l.max[SD_LIMIT_VARIABLES] = 2e4;
    l.max[SD_LIMIT_DIMENSION_SIZE] = 1e4;
    l.max[SD_LIMIT_DELAY_ORDER] = 50;
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    int rc = sd_model_load_limited(path, &l, d, &m);
    if (rc != SD_OK && sd_diags_errors(d) == 0 && rc != SD_ENOMEM)
        abort(); /* a refusal must say why */
    if (m) {
        sd_sim_options o;
        sd_sim_options_default(&o);
        o.native = SD_NATIVE_OFF;
        sd_specs sp;
        sd_model_specs(m, &sp);
        if (sp.method == SD_RK45 || sp.method == SD_CVODE || sp.method == SD_CVODE_ADAMS)
            o.stop = sp.start + 20 * sp.dt < sp.stop ? sp.start + 20 * sp.dt : sp.stop;
        sd_sim *s = sd_sim_new(m, &o, d);
        if (s) {
            int errors = sd_diags_errors(d);
            rc = sd_sim_run(s, fz_row, NULL, d);
            if (rc != SD_OK && sd_diags_errors(d) == errors && rc != SD_ENOMEM)
                abort(); /* a failed run must say why */
        }
        sd_sim_free(s);
    }
    sd_model_free(m);
    sd_diags_free(d);
    return 0;
}
