/* fuzz_vdata.c: libFuzzer target for Vensim's data readers (engine/vget.c, engine/sheet.c's
 * delimited text): any bytes as a data file given to a small .mdl model with data variables
 * (sd_model_load_data, as simple run --data reads it), and the same bytes as the file its
 * GET DIRECT DATA, CONSTANTS and SUBSCRIPT calls read (a .tab, a .csv: the first byte picks).
 * A load must end with a model or an error with a position, a run with a status and a
 * diagnostic; never a crash, a leak or a hang. */
#include "fuzzfile.h"

#include "simple.h"

#define FZ_CONTROL                                                                           \
    "FINAL TIME = 4 ~~|\nINITIAL TIME = 0 ~~|\nTIME STEP = 0.5 ~~|\nSAVEPER = TIME STEP ~~|\n" \
    "\\\\\\---/// Sketch information - do not modify anything except names\n"

/* data variables without equations, filled from --data files */
static const char fz_data_model[] = "{UTF-8}\n"
                                    "e: a, b ~~|\n"
                                    "x ~~|\n"
                                    "y[e] ~~|\n"
                                    "z = x + y[a] ~~|\n" FZ_CONTROL;

/* every GET DIRECT function over the one file */
static const char fz_get_model[] = "{UTF-8}\n"
                                   "s: GET DIRECT SUBSCRIPT('%s', '%s', 'A2', 'A', '') ~~|\n"
                                   "k[s] = GET DIRECT CONSTANTS('%s', '%s', 'B2*') ~~|\n"
                                   "c = GET DIRECT CONSTANTS('%s', '%s', 'B2') ~~|\n"
                                   "v := GET DIRECT DATA('%s', '%s', '1', 'B2') ~~|\n"
                                   "w := GET DIRECT DATA('%s', '%s', 'A', 'B2') ~~|\n"
                                   "u = c + v + w ~~|\n" FZ_CONTROL;

static void fz_load_run(const char *path, const char *const *files, int nfiles)
{
    sd_limits l = {0};
    l.max[SD_LIMIT_STEPS] = 100;
    l.max[SD_LIMIT_ARRAY_ELEMENTS] = 1e4;
    l.max[SD_LIMIT_MODEL_ELEMENTS] = 2e4;
    l.max[SD_LIMIT_DIMENSION_SIZE] = 1e4;
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    int rc = sd_model_load_data_limited(path, files, nfiles, &l, d, &m);
    if (rc != SD_OK && sd_diags_errors(d) == 0 && rc != SD_ENOMEM)
        abort(); /* a refusal must say why */
    if (m) {
        sd_sim_options o;
        sd_sim_options_default(&o);
        o.native = SD_NATIVE_OFF;
        sd_sim *s = sd_sim_new(m, &o, d);
        if (s) {
            int errors = sd_diags_errors(d);
            rc = sd_sim_run(s, NULL, NULL, d);
            if (rc != SD_OK && sd_diags_errors(d) == errors && rc != SD_ENOMEM)
                abort(); /* a failed run must say why */
        }
        sd_sim_free(s);
    }
    sd_model_free(m);
    sd_diags_free(d);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int csv = size && (data[0] & 1);
    const char *ext = csv ? "csv" : "tab", *sep = csv ? "," : "\\t";
    const char *file = fz_file(data, size, ext);
    if (!file)
        return 0;
    char datafile[256], model[256], base[256];
    snprintf(datafile, sizeof datafile, "%s", file);
    /* the models beside the data file, as the GET functions look there */
    snprintf(model, sizeof model, "%.*s-model.mdl", (int)(strlen(datafile) - 4), datafile);
    const char *slash = strrchr(datafile, '/');
    snprintf(base, sizeof base, "%s", slash ? slash + 1 : datafile);

    FILE *f = fopen(model, "w");
    if (!f)
        return 0;
    fputs(fz_data_model, f);
    fclose(f);
    const char *files[1] = {datafile};
    fz_load_run(model, files, 1);

    f = fopen(model, "w");
    if (!f)
        return 0;
    fprintf(f, fz_get_model, base, sep, base, sep, base, sep, base, sep, base, sep);
    fclose(f);
    fz_load_run(model, NULL, 0);
    unlink(model);
    return 0;
}
