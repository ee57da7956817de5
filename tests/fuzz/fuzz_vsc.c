/* fuzz_vsc.c: libFuzzer target for the reader of Vensim's sensitivity control files
 * (studies/control.c): any bytes as a .vsc file; a control it accepts, or errors at
 * FILE:LINE:COLUMN. The same bytes as a batch's cases file (studies/batch.c, sd_cases_read) of
 * a small model, whose names the cells are checked against. */
#include "fuzzfile.h"

#include "studies.h"

static sd_model *fz_model; /* the cases' model, loaded once */

static const char fz_text_model[] =
    "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\">"
    "<sim_specs><start>0</start><stop>4</stop><dt>1</dt></sim_specs>"
    "<dimensions><dim name=\"r\"><elem name=\"a\"/><elem name=\"b\"/></dim></dimensions>"
    "<model><variables>"
    "<stock name=\"s\"><eqn>k</eqn><inflow>f</inflow></stock>"
    "<flow name=\"f\"><eqn>-s / tau + g(TIME)</eqn></flow>"
    "<aux name=\"k\"><eqn>1</eqn></aux><aux name=\"tau\"><eqn>2</eqn></aux>"
    "<aux name=\"p\"><dimensions><dim name=\"r\"/></dimensions><eqn>3</eqn></aux>"
    "<gf name=\"g\"><xscale min=\"0\" max=\"4\"/><ypts>0,1,0</ypts></gf>"
    "</variables></model></xmile>";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sd_diags *d = sd_diags_new();
    if (!fz_model && sd_model_load_buffer(fz_text_model, sizeof fz_text_model - 1, "m.xmile", d,
                                          &fz_model) != SD_OK)
        abort();
    const char *path = fz_file(data, size, "vsc");
    if (!path)
        return 0;
    sd_control *c = NULL;
    int rc = sd_control_read(path, &c, d);
    if (rc != SD_OK && sd_diags_errors(d) == 0 && rc != SD_ENOMEM)
        abort();
    sd_control_free(c);
    path = fz_file(data, size, "csv");
    sd_cases *cases = NULL;
    if (path) {
        int errors = sd_diags_errors(d);
        rc = sd_cases_read(path, fz_model, NULL, NULL, &cases, d);
        if (rc != SD_OK && sd_diags_errors(d) == errors && rc != SD_ENOMEM)
            abort();
        sd_cases_free(cases);
    }
    sd_diags_free(d);
    return 0;
}
