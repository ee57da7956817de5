/* fuzzfile.h: what the fuzz targets share (prefix fz_). The readers under test take a path, as
 * users give them one, so an input is written to a file of this process's own in a memory file
 * system, named with the extension the reader expects; it is removed when the process ends. */
#ifndef SIMPLE_FUZZFILE_H
#define SIMPLE_FUZZFILE_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char fz_base[200];  /* this process's files: fz_base.EXT (a fuzz target is one process) */
static char fz_path[256];  /* the last one written */

static void fz_remove(void)
{
    if (fz_path[0])
        unlink(fz_path);
}

/* The size bytes at data as this process's file BASE.ext (ext "csv", "mnt", "csv.meta"), in
 * /dev/shm when there is one, else $TMPDIR or /tmp; the file of another extension written
 * before is removed. Its path, or NULL when it cannot be written. */
static inline const char *fz_file(const uint8_t *data, size_t size, const char *ext)
{
    if (!fz_base[0]) {
        const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");
        snprintf(fz_base, sizeof fz_base, "%s/simple-fuzz-%ld", dir ? dir : "/tmp",
                 (long)getpid());
        atexit(fz_remove);
    }
    char path[sizeof fz_path];
    snprintf(path, sizeof path, "%s.%s", fz_base, ext);
    if (fz_path[0] && strcmp(path, fz_path) != 0)
        unlink(fz_path);
    memcpy(fz_path, path, sizeof path);
    FILE *f = fopen(fz_path, "wb");
    if (!f)
        return NULL;
    size_t w = fwrite(data, 1, size, f);
    if (fclose(f) != 0 || w != size)
        return NULL;
    return fz_path;
}

/* A NUL-terminated copy of the input (malloc'd), for readers of text. */
static inline char *fz_text(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (s) {
        memcpy(s, data, size);
        s[size] = '\0';
    }
    return s;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif
