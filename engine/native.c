/* native.c: compiling generated source into a shared object in the cache and loading it (see
 * native.h).
 *
 * A source file is named by a hash of its text; the text is kept beside the object, and an
 * object is used only when the kept text equals the new one byte for byte, so a hash collision
 * costs a compilation, never a wrong program. Files are written under temporary names and
 * renamed into place, so that runs in parallel (threads or processes) never see half a file.
 * The compiler is run directly (no shell), in ISO C mode without -ffast-math, so that it keeps
 * the VM's order of operations and contracts nothing.
 */
#define _GNU_SOURCE /* mkstemps */
#include "native.h"

#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

const char *nt_reason(int status)
{
    switch (status) {
    case NT_OK: return "native code in use";
    case NT_OFF: return "native code is off";
    case NT_SHORT: return "the run is too short to gain from compiling";
    case NT_TOO_BIG: return "the unrolled program is too big to compile";
    case NT_UNSUPPORTED: return "the program has a shape the code generator does not handle";
    case NT_NO_COMPILER: return "no C compiler was found ($SIMPLE_CC or cc)";
    case NT_NO_CACHE:
        return "no cache folder could be made ($SIMPLE_CACHE_DIR, $XDG_CACHE_HOME or $HOME)";
    case NT_COMPILE_FAILED: return "the C compiler failed";
    case NT_LOAD_FAILED: return "the compiled code could not be loaded";
    case NT_NOT_CACHED: return "compiling would take longer than the run gains from it";
    default: return "unknown";
    }
}

/* mkdir -p with mode 0700 for what it creates. */
static int nt_mkdirs(char *path)
{
    for (char *p = path + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        int rc = mkdir(path, 0700);
        *p = '/';
        if (rc != 0 && errno != EEXIST)
            return -1;
    }
    if (mkdir(path, 0700) != 0 && errno != EEXIST)
        return -1;
    return 0;
}

int nt_cache_dir(char *out, size_t size)
{
    const char *dir = getenv("SIMPLE_CACHE_DIR"), *xdg = getenv("XDG_CACHE_HOME");
    const char *home = getenv("HOME");
    int n;
    if (dir && *dir)
        n = snprintf(out, size, "%s", dir);
    else if (xdg && *xdg == '/')
        n = snprintf(out, size, "%s/simple", xdg);
    else if (home && *home == '/')
        n = snprintf(out, size, "%s/.cache/simple", home);
    else
        return -1;
    if (n < 0 || (size_t)n >= size)
        return -1;
    return nt_mkdirs(out);
}

/* FNV-1a, 64 bits, twice with different starting points: a 128-bit name for a text. */
static void nt_hash(const char *s, size_t n, char out[33])
{
    uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
    for (size_t i = 0; i < n; i++) {
        a = (a ^ (unsigned char)s[i]) * 1099511628211ull;
        b = (b ^ (unsigned char)s[i]) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
    }
    snprintf(out, 33, "%016llx%016llx", (unsigned long long)a, (unsigned long long)b);
}

/* 1 when the file holds exactly text. */
static int nt_same_file(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    int same = 1;
    char buf[65536];
    size_t at = 0, got;
    while (same && (got = fread(buf, 1, sizeof buf, f)) > 0) {
        if (at + got > n || memcmp(buf, text + at, got) != 0)
            same = 0;
        at += got;
    }
    fclose(f);
    return same && at == n;
}

/* Writes text to path through a temporary file in the same folder. */
static int nt_write_file(const char *path, const char *text, size_t n)
{
    char tmp[4200];
    if (snprintf(tmp, sizeof tmp, "%s.XXXXXX", path) >= (int)sizeof tmp)
        return -1;
    int fd = mkstemp(tmp);
    if (fd < 0)
        return -1;
    FILE *f = fdopen(fd, "wb");
    if (!f) {
        close(fd);
        unlink(tmp);
        return -1;
    }
    int ok = fwrite(text, 1, n, f) == n;
    ok &= fclose(f) == 0;
    if (!ok || rename(tmp, path) != 0) {
        unlink(tmp);
        return -1;
    }
    return 0;
}

/* The compiler to use: $SIMPLE_CC, else cc; NULL when it is not an executable found on PATH. */
static const char *nt_compiler(char *buf, size_t size)
{
    const char *cc = getenv("SIMPLE_CC");
    if (!cc || !*cc)
        cc = "cc";
    if (strchr(cc, '/'))
        return access(cc, X_OK) == 0 ? cc : NULL;
    const char *path = getenv("PATH");
    if (!path)
        path = "/usr/bin:/bin";
    while (*path) {
        const char *end = strchr(path, ':');
        size_t len = end ? (size_t)(end - path) : strlen(path);
        if (len > 0 && snprintf(buf, size, "%.*s/%s", (int)len, path, cc) < (int)size &&
            access(buf, X_OK) == 0)
            return buf;
        path += len + (end ? 1 : 0);
    }
    return NULL;
}

/* Runs the compiler on src into obj (a temporary name), its messages into log. */
static int nt_compile(const char *cc, const char *src, const char *obj, const char *log)
{
#define X(flag) flag,
    char *argv[] = {(char *)cc, NT_FLAGS "-o", (char *)obj, (char *)src, "-lm", NULL};
#undef X
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa) != 0)
        return -1;
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid;
    int rc = posix_spawn(&pid, cc, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return -1;
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

static int nt_open(const char *obj, nt_code *code)
{
    void *h = dlopen(obj, RTLD_NOW | RTLD_LOCAL);
    if (!h)
        return NT_LOAD_FAILED;
    /* POSIX: a function pointer travels through void * */
    void *c = dlsym(h, "simple_constants"), *e = dlsym(h, "simple_eval");
    if (!c || !e) {
        dlclose(h);
        return NT_LOAD_FAILED;
    }
    code->handle = h;
    memcpy(&code->constants, &c, sizeof c);
    memcpy(&code->eval, &e, sizeof e);
    return NT_OK;
}

int nt_load(const nt_source *src, int may_compile, nt_code *code, char *log, size_t logsize)
{
    const char *text = src->text;
    size_t size = src->size;
    char dir[4096], name[33], base[4200], cpath[4300], opath[4300], tmpobj[4300], ccbuf[4096];
    memset(code, 0, sizeof *code);
    if (log && logsize)
        log[0] = '\0';
    if (nt_cache_dir(dir, sizeof dir) != 0)
        return NT_NO_CACHE;
    nt_hash(text, size, name);
    snprintf(base, sizeof base, "%s/%s", dir, name);
    snprintf(cpath, sizeof cpath, "%s.c", base);
    snprintf(opath, sizeof opath, "%s.so", base);
    if (nt_same_file(cpath, text, size) && access(opath, R_OK) == 0 &&
        nt_open(opath, code) == NT_OK)
        return NT_OK; /* an object that does not load (damaged, say) is compiled again */
    if (!may_compile)
        return NT_NOT_CACHED;

    const char *cc = nt_compiler(ccbuf, sizeof ccbuf);
    if (!cc)
        return NT_NO_COMPILER;
    /* compile a private copy of the source, so that a parallel run's rename cannot swap it */
    char tmpsrc[4300], logpath[4300];
    snprintf(tmpsrc, sizeof tmpsrc, "%s.XXXXXX.c", base);
    int fd = mkstemps(tmpsrc, 2);
    if (fd < 0)
        return NT_LOAD_FAILED;
    FILE *f = fdopen(fd, "wb");
    int ok = f && fwrite(text, 1, size, f) == size;
    if (f)
        ok &= fclose(f) == 0;
    else
        close(fd);
    snprintf(tmpobj, sizeof tmpobj, "%.*s.so", (int)(strlen(tmpsrc) - 2), tmpsrc);
    snprintf(logpath, sizeof logpath, "%s.log", base);
    int rc = ok ? (nt_compile(cc, tmpsrc, tmpobj, logpath) == 0 ? NT_OK : NT_COMPILE_FAILED)
                : NT_LOAD_FAILED;
    unlink(tmpsrc);
    if (rc == NT_OK) {
        /* the object first, then the source that vouches for it */
        if (rename(tmpobj, opath) != 0 || nt_write_file(cpath, text, size) != 0)
            rc = NT_LOAD_FAILED;
        else
            unlink(logpath);
    }
    unlink(tmpobj);
    if (rc == NT_COMPILE_FAILED && log && logsize)
        snprintf(log, logsize, "%s", logpath);
    if (rc != NT_OK)
        return rc;
    return nt_open(opath, code);
}

void nt_unload(nt_code *code)
{
    if (code->handle)
        dlclose(code->handle);
    memset(code, 0, sizeof *code);
}
