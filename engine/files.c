/* files.c: reading a file whole and writing one whole or not at all (simple.h), for the
 * engine and every program built on it: one reader with one size limit, one writer that goes
 * through a temporary file beside the target and renames it into place only when complete, so
 * that a failed or interrupted program never leaves half a file, and that never replaces what
 * is not a regular file (a folder, a link, a device). Errors are diagnostics that name the
 * file. Nothing here parses what it reads.
 */
#include "simple.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* strerror's text for err into buf (strerror itself is not thread-safe). */
static const char *fl_reason(int err, char *buf, size_t size)
{
    if (strerror_r(err, buf, size) != 0)
        snprintf(buf, size, "error %d", err);
    return buf;
}

int sd_read_file(const char *path, char **text, size_t *len, sd_diags *d)
{
    *text = NULL;
    *len = 0;
    char why[256];
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        sd_diags_add(d, path, 0, 0, "cannot open file: %s", fl_reason(errno, why, sizeof why));
        return SD_EIO;
    }
    char *buf = NULL;
    int cap = 0, rc = SD_OK;
    size_t n = 0;
    for (;;) {
        if (SD_GROW(buf, cap, (int)n + (1 << 16) + 1) != 0) {
            rc = SD_ENOMEM;
            break;
        }
        size_t k = fread(buf + n, 1, (size_t)cap - 1 - n, fp);
        n += k;
        if (n > SD_FILE_MAX) {
            sd_diags_add(d, path, 0, 0, "file is larger than %d MiB", (int)(SD_FILE_MAX >> 20));
            rc = SD_EMODEL;
            break;
        }
        if (k == 0) {
            if (ferror(fp)) {
                sd_diags_add(d, path, 0, 0, "cannot read file: %s",
                             fl_reason(errno, why, sizeof why));
                rc = SD_EIO;
            }
            break;
        }
    }
    fclose(fp);
    if (rc == SD_ENOMEM)
        sd_diags_add(d, path, 0, 0, "out of memory reading the file");
    if (rc != SD_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return SD_OK;
}

struct sd_outfile {
    FILE *f;    /* the temporary file */
    char *path; /* the final name */
    char *tmp;  /* the temporary name, beside it */
    int failed; /* a write failed */
};

int sd_outfile_check(const char *path, sd_diags *d)
{
    struct stat st;
    if (!*path) {
        sd_diags_add(d, NULL, 0, 0, "no output file name given");
        return -1;
    }
    /* lstat: a link is not followed, so that what it points to is never written through it,
     * and the rename would replace the link itself */
    if (lstat(path, &st) != 0 || S_ISREG(st.st_mode))
        return 0;
    if (S_ISDIR(st.st_mode))
        sd_diags_add(d, path, 0, 0, "the output is a folder, not a file");
    else
        sd_diags_add(d, path, 0, 0, "exists and is not a regular file (%s): not replaced",
                     S_ISLNK(st.st_mode) ? "a symbolic link" : "a device, pipe or socket");
    return -1;
}

sd_outfile *sd_outfile_open(const char *path, sd_diags *d)
{
    /* refused before anything is computed, not at the rename */
    if (sd_outfile_check(path, d) != 0)
        return NULL;
    sd_outfile *o = calloc(1, sizeof *o);
    size_t n = strlen(path) + 16;
    if (o) {
        o->path = strdup(path);
        o->tmp = malloc(n);
    }
    if (!o || !o->path || !o->tmp) {
        if (o) {
            free(o->path);
            free(o->tmp);
        }
        free(o);
        return NULL;
    }
    snprintf(o->tmp, n, "%s.tmpXXXXXX", path);
    int fd = mkstemp(o->tmp);
    /* mkstemp makes the file 0600; the result is an ordinary file, as the umask says */
    mode_t mask = umask(0);
    umask(mask);
    if (fd >= 0)
        fchmod(fd, 0666 & ~mask);
    if (fd < 0 || !(o->f = fdopen(fd, "w"))) {
        char why[256];
        sd_diags_add(d, path, 0, 0, "cannot write the output file: %s",
                     fl_reason(errno, why, sizeof why));
        if (fd >= 0) {
            close(fd);
            unlink(o->tmp);
        }
        free(o->path);
        free(o->tmp);
        free(o);
        return NULL;
    }
    return o;
}

FILE *sd_outfile_stream(const sd_outfile *o) { return o->f; }

int sd_outfile_close(sd_outfile *o, int keep, sd_diags *d)
{
    int rc = SD_OK;
    char why[256];
    if (ferror(o->f))
        o->failed = 1;
    if (fclose(o->f) != 0)
        o->failed = 1;
    if (keep && o->failed) {
        sd_diags_add(d, o->path, 0, 0, "writing the output file failed: %s",
                     fl_reason(errno, why, sizeof why));
        rc = SD_EIO;
        keep = 0;
    }
    /* checked again: the target may have become a folder or a link while we wrote */
    if (keep && sd_outfile_check(o->path, d) != 0) {
        rc = SD_EIO;
        keep = 0;
    }
    if (keep && rename(o->tmp, o->path) != 0) {
        sd_diags_add(d, o->path, 0, 0, "cannot rename the output into place: %s",
                     fl_reason(errno, why, sizeof why));
        rc = SD_EIO;
        keep = 0;
    }
    if (!keep)
        unlink(o->tmp);
    free(o->path);
    free(o->tmp);
    free(o);
    return rc;
}

int sd_write_file(const char *path, const void *data, size_t len, sd_diags *d)
{
    sd_outfile *o = sd_outfile_open(path, d);
    if (!o)
        return SD_EIO;
    if (fwrite(data, 1, len, o->f) != len)
        o->failed = 1;
    return sd_outfile_close(o, 1, d);
}
