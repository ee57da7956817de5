/* fuzz_xmile.c: libFuzzer target for the XMILE reader (engine/xmile.c): any bytes, read as a
 * model file into an arena. The reader must return a status (with diagnostics when it is not
 * SD_OK), never crash, leak or touch memory it does not own. Seeds: the shipped models, the
 * test models and the conformance suite (tools/fuzz). */
#include "fuzzfile.h"

#include "arena.h"
#include "xmile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ar_arena a;
    ar_init(&a);
    sd_diags *d = sd_diags_new();
    xm_file *f = NULL;
    int rc = xm_read_buffer((const char *)data, size, "fuzz.xmile", NULL, &a, d, &f);
    if (rc != SD_OK && sd_diags_errors(d) == 0 && rc != SD_ENOMEM)
        abort(); /* a refusal must say why */
    sd_diags_free(d);
    ar_free(&a);
    return 0;
}
