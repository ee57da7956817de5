/* fuzz_csv.c: libFuzzer target for the engine's readers of tables (engine/table.c,
 * sidecar.c): any bytes as a CSV or TSV file read by sd_csv_read_flags (the first byte picks
 * the flags: empty cells, labels), as the points of a graphical function (sd_points_read, as
 * --gf reads them) and as the sidecar of a results table. Each returns its result or an error
 * with a position, never a crash or a leak. */
#include "fuzzfile.h"

#include "simple.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned flags = size ? data[0] & (SD_CSV_EMPTY | SD_CSV_LABELS) : 0;
    const char *path = fz_file(data, size, size && (data[0] & 4) ? "tsv" : "csv");
    if (!path)
        return 0;
    sd_diags *d = sd_diags_new();
    sd_csv *t = sd_csv_read_flags(path, flags, d);
    if (!t && sd_diags_errors(d) == 0)
        abort(); /* a refusal must say why */
    if (t) {
        for (int c = 0; c < t->ncols; c++)
            for (int r = 0; r < t->nrows; r++)
                if (!(t->cols[c][r] == t->cols[c][r]) && !(flags & SD_CSV_EMPTY) &&
                    !(c == 0 && t->labels))
                    abort(); /* NaN only where an empty cell or a label was allowed */
        if (t->ncols > 0)
            sd_csv_column(t, t->names[t->ncols - 1], path, d);
        sd_csv_free(t);
    }
    double *x = NULL, *y = NULL;
    int n = 0;
    if (sd_points_read(path, &x, &y, &n, d) == 0) {
        for (int i = 1; i < n; i++)
            if (!(x[i] > x[i - 1]))
                abort(); /* the points' x must increase strictly */
    }
    free(x);
    free(y);
    /* the same bytes as a sidecar (FILE.meta beside FILE.csv) of a table of two columns */
    const char *cols[] = {"time", "a"};
    sd_sidecar *meta = NULL;
    const char *meta_path = fz_file(data, size, "csv.meta");
    if (meta_path) {
        char results[256];
        snprintf(results, sizeof results, "%.*s", (int)(strlen(meta_path) - 5), meta_path);
        if (sd_sidecar_read(results, cols, 2, 3, d, &meta) == SD_OK && meta) {
            int nn;
            sd_sidecar_notes(meta, &nn);
            double v;
            sd_sidecar_value(meta, "b", &v);
            sd_sidecar_units(meta, 1);
        }
        sd_sidecar_free(meta);
    }
    sd_diags_free(d);
    return 0;
}
