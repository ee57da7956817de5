/* fuzz_mnt.c: libFuzzer target for the mount library's reader (mountlib/mountlib.c): any bytes
 * as a .mnt file. Every part it accepts has what the format promises (a name, curves of two
 * points or more with strictly increasing deflections, finite numbers); a refusal has a
 * message at its line. */
#include "fuzzfile.h"

#include <math.h>

#include "shock.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, "mnt");
    if (!path)
        return 0;
    sd_diags *d = sd_diags_new();
    sd_mountlib *lib = sd_mountlib_new();
    if (!d || !lib)
        abort();
    int rc = sd_mountlib_load_file(lib, path, d);
    if (rc != SD_OK && sd_diags_errors(d) == 0 && rc != SD_ENOMEM)
        abort(); /* a refusal must say why */
    for (int i = 0; i < sd_mountlib_count(lib); i++) {
        const sd_mount *m = sd_mountlib_part(lib, i);
        if (!m || !m->name || sd_mountlib_find(lib, m->name) != m)
            abort();
        for (int a = 0; a < SD_MOUNT_AXES; a++) {
            const sd_mount_curve *c = &m->axis[a];
            if (c->n < 2)
                abort();
            for (int k = 0; k < c->n; k++)
                if (!isfinite(c->d[k]) || !isfinite(c->f[k]) || (k && !(c->d[k] > c->d[k - 1])))
                    abort();
            sd_mount_stiffness(m, (sd_mount_axis)a);
        }
    }
    sd_mountlib_free(lib);
    sd_diags_free(d);
    return 0;
}
