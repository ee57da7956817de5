/* files.c: reading a file whole and writing one whole or not at all (simple.h), for the
 * engine and every program built on it: one reader with one size limit, one writer that goes
 * through an unnamed (or else a named) temporary file beside the target and puts it into place
 * only when complete, so that a failed or interrupted program never leaves half a file, and
 * that writes standard output, a pipe or a device as it is instead of replacing it. Errors are diagnostics that name the
 * file. Nothing here parses what it reads.
 */
/* O_TMPFILE is Linux's; elsewhere the named temporary serves */
#define _GNU_SOURCE
#include "simple.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* strerror's text for err into buf (strerror itself is not thread-safe). */
static const char *fl_reason(int err, char *buf, size_t size)
{
    /* _GNU_SOURCE's strerror_r returns the text, in buf or not */
    const char *m = strerror_r(err, buf, size);
    if (m != buf)
        snprintf(buf, size, "%s", m ? m : "unknown error");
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

int sd_read_text(const char *path, char **text, size_t *len, sd_diags *d)
{
    int rc = sd_read_file(path, text, len, d);
    const char *nul = rc == SD_OK ? memchr(*text, '\0', *len) : NULL;
    if (!nul)
        return rc;
    int line = 1;
    const char *bol = *text;
    for (const char *p = *text; p < nul; p++)
        if (*p == '\n' || (*p == '\r' && p[1] != '\n')) {
            line++;
            bol = p + 1;
        }
    sd_diags_add(d, path, line, (int)(nul - bol) + 1, "a NUL byte: not a text file");
    free(*text);
    *text = NULL;
    *len = 0;
    return SD_EMODEL;
}

struct sd_outfile {
    FILE *f;      /* the stream: the unnamed or named temporary file, or the target itself */
    char *path;   /* the final name */
    char *tmp;    /* the named temporary (mkstemp), or NULL */
    int unnamed;  /* f is an O_TMPFILE file, linked into place at the close */
    int through;  /* f is the target itself (standard output, a pipe, a device) */
    int failed;   /* a write failed */
};

/* The descriptor a name stands for without being a file to replace: "-" and /dev/stdout are
 * standard output, /dev/stderr standard error, /dev/fd/N descriptor N (as the shell and GNU
 * tools read them; reopening /proc's link would start a second offset); else -1. */
static int fl_std_fd(const char *path)
{
    if (strcmp(path, "-") == 0 || strcmp(path, "/dev/stdout") == 0)
        return 1;
    if (strcmp(path, "/dev/stderr") == 0)
        return 2;
    if (strncmp(path, "/dev/fd/", 8) == 0 && path[8] >= '0' && path[8] <= '9') {
        char *end;
        long fd = strtol(path + 8, &end, 10);
        if (!*end && fd <= 1 << 20)
            return (int)fd;
    }
    return -1;
}

/* What to do with an output path: FL_REPLACE (absent or a regular file: a temporary renamed
 * over it), FL_THROUGH (a pipe, a character device or a link to one: opened and written as
 * it is), FL_STD (fl_std_fd), or -1 after the reason is in d. */
enum { FL_REPLACE, FL_THROUGH, FL_STD };

static int fl_kind(const char *path, sd_diags *d)
{
    struct stat st, to;
    if (!*path) {
        sd_diags_add(d, NULL, 0, 0, "no output file name given");
        return -1;
    }
    if (fl_std_fd(path) >= 0)
        return FL_STD;
    /* lstat: a link to a regular file is refused, not followed, so that the file it points to
     * is never replaced through it */
    if (lstat(path, &st) != 0 || S_ISREG(st.st_mode))
        return FL_REPLACE;
    if (S_ISDIR(st.st_mode) || (S_ISLNK(st.st_mode) && stat(path, &to) == 0 &&
                                S_ISDIR(to.st_mode))) {
        sd_diags_add(d, path, 0, 0, "the output is a folder, not a file");
        return -1;
    }
    if (S_ISLNK(st.st_mode) && stat(path, &to) != 0) {
        sd_diags_add(d, path, 0, 0, "is a symbolic link to nothing: not written through");
        return -1;
    }
    const struct stat *t = S_ISLNK(st.st_mode) ? &to : &st;
    if (S_ISREG(t->st_mode)) {
        sd_diags_add(d, path, 0, 0,
                     "exists and is not a regular file (a symbolic link): not replaced");
        return -1;
    }
    if (S_ISFIFO(t->st_mode) || S_ISCHR(t->st_mode))
        return FL_THROUGH;
    sd_diags_add(d, path, 0, 0, "is %s: not written",
                 S_ISBLK(t->st_mode) ? "a block device (a disk)" : "a socket");
    return -1;
}

int sd_outfile_check(const char *path, sd_diags *d) { return fl_kind(path, d) < 0 ? -1 : 0; }

int sd_outfile_is_file(const char *path) { return fl_kind(path, NULL) == FL_REPLACE; }

/* The folder of path, and path's last part, for the temporaries beside it. */
static void fl_split(const char *path, char *dir, size_t size, const char **base)
{
    const char *slash = strrchr(path, '/');
    *base = slash ? slash + 1 : path;
    if (!slash)
        snprintf(dir, size, ".");
    else if (slash == path)
        snprintf(dir, size, "/");
    else
        snprintf(dir, size, "%.*s", (int)(slash - path), path);
}

/* Removes the temporaries of path that processes which have died left (kill -9 where
 * O_TMPFILE is not to be had, or between the link and the rename): BASE.tmp-PID-XXXXXX of a PID that no longer runs, owned by us.
 * A PID reused since is taken as alive, which leaves the file for a later run. */
static void fl_clean_stale(const char *path)
{
    char dir[4096];
    const char *base;
    fl_split(path, dir, sizeof dir, &base);
    size_t nb = strlen(base);
    DIR *dp = opendir(dir);
    if (!dp)
        return;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL) {
        const char *n = e->d_name;
        if (strncmp(n, base, nb) != 0 || strncmp(n + nb, ".tmp-", 5) != 0)
            continue;
        char *end;
        long pid = strtol(n + nb + 5, &end, 10);
        if (pid <= 0 || *end != '-' || strlen(end + 1) != 6)
            continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue;
        struct stat st;
        if (fstatat(dirfd(dp), n, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) &&
            st.st_uid == geteuid())
            unlinkat(dirfd(dp), n, 0);
    }
    closedir(dp);
}

/* A file for o's output beside o->path: unnamed (O_TMPFILE) where the file system allows, so
 * that a process killed before the close leaves nothing behind, else BASE.tmp-PID-XXXXXX. The
 * descriptor, or -1 with errno. */
static int fl_temp(sd_outfile *o)
{
    char dir[4096];
    const char *base;
    fl_split(o->path, dir, sizeof dir, &base);
    mode_t mask = umask(0);
    umask(mask);
    int fd;
#ifdef O_TMPFILE
    fd = open(dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666 & ~mask);
    if (fd >= 0) {
        o->unnamed = 1;
        return fd;
    }
#endif
    size_t n = strlen(o->path) + 40;
    if (!(o->tmp = malloc(n))) {
        errno = ENOMEM;
        return -1;
    }
    snprintf(o->tmp, n, "%s.tmp-%ld-XXXXXX", o->path, (long)getpid());
    fd = mkstemp(o->tmp);
    /* mkstemp makes the file 0600; the result is an ordinary file, as the umask says */
    if (fd >= 0)
        fchmod(fd, 0666 & ~mask);
    else {
        free(o->tmp);
        o->tmp = NULL;
    }
    return fd;
}

sd_outfile *sd_outfile_open(const char *path, sd_diags *d)
{
    /* refused before anything is computed, not at the rename */
    int kind = fl_kind(path, d);
    if (kind < 0)
        return NULL;
    sd_outfile *o = calloc(1, sizeof *o);
    if (!o || !(o->path = strdup(path))) {
        free(o);
        return NULL;
    }
    int fd;
    if (kind == FL_STD) {
        /* a copy, so that closing the stream leaves the process's descriptor open */
        fd = fcntl(fl_std_fd(path), F_DUPFD_CLOEXEC, 3);
        o->through = 1;
    } else if (kind == FL_THROUGH) {
        /* a pipe waits here for its reader, as a shell's > would */
        fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
        o->through = 1;
    } else {
        fl_clean_stale(path);
        fd = fl_temp(o);
    }
    if (fd < 0 || !(o->f = fdopen(fd, "w"))) {
        char why[256];
        sd_diags_add(d, path, 0, 0, "cannot write the output file: %s",
                     fl_reason(errno, why, sizeof why));
        if (fd >= 0)
            close(fd);
        if (o->tmp)
            unlink(o->tmp);
        free(o->path);
        free(o->tmp);
        free(o);
        return NULL;
    }
    return o;
}

FILE *sd_outfile_stream(const sd_outfile *o) { return o->f; }

/* Links the unnamed file of o into place: under a fresh name beside the target first (linkat
 * will not replace), then renamed over it. 0, or -1 with errno. */
static int fl_link_unnamed(sd_outfile *o)
{
    char proc[64], *tmp = NULL;
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", fileno(o->f));
    size_t n = strlen(o->path) + 40;
    if (!(tmp = malloc(n)))
        return -1;
    for (int tries = 0; tries < 100; tries++) {
        /* unique within this process (o's address), and the PID sets it apart from others */
        snprintf(tmp, n, "%s.tmp-%ld-%06u", o->path, (long)getpid(),
                 (unsigned)(((uintptr_t)o / 16 + (unsigned)tries * 7919u) % 1000000u));
        if (linkat(AT_FDCWD, proc, AT_FDCWD, tmp, AT_SYMLINK_FOLLOW) == 0) {
            int rc = rename(tmp, o->path);
            int err = errno;
            if (rc != 0)
                unlink(tmp);
            free(tmp);
            errno = err;
            return rc;
        }
        if (errno != EEXIST)
            break;
    }
    int err = errno;
    free(tmp);
    errno = err;
    return -1;
}

int sd_outfile_close(sd_outfile *o, int keep, sd_diags *d)
{
    int rc = SD_OK;
    char why[256];
    if (fflush(o->f) != 0 || ferror(o->f))
        o->failed = 1;
    int err = errno;
    if (keep && o->failed) {
        sd_diags_add(d, o->path, 0, 0, "writing the output file failed: %s",
                     fl_reason(err, why, sizeof why));
        rc = SD_EIO;
        keep = 0;
    }
    /* checked again: the target may have become a folder or a link while we wrote */
    if (keep && !o->through && fl_kind(o->path, d) != FL_REPLACE) {
        rc = SD_EIO;
        keep = 0;
    }
    if (keep && o->unnamed && fl_link_unnamed(o) != 0) {
        sd_diags_add(d, o->path, 0, 0, "cannot link the output into place: %s",
                     fl_reason(errno, why, sizeof why));
        rc = SD_EIO;
        keep = 0;
    }
    if (fclose(o->f) != 0 && keep) {
        /* a pipe's or device's last write may fail only here */
        sd_diags_add(d, o->path, 0, 0, "writing the output file failed: %s",
                     fl_reason(errno, why, sizeof why));
        rc = SD_EIO;
        keep = 0;
    }
    if (keep && o->tmp && rename(o->tmp, o->path) != 0) {
        sd_diags_add(d, o->path, 0, 0, "cannot rename the output into place: %s",
                     fl_reason(errno, why, sizeof why));
        rc = SD_EIO;
        keep = 0;
    }
    if (!keep && o->tmp)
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
