/* testutil.h: what every cmocka test here needs beside cmocka itself: the folders the build
 * names, and assert_close(actual, expected, tol): |actual - expected| <= tol, with both
 * printed, for doubles (cmocka's own float assert works in single precision). */
#ifndef SIMPLE_TESTUTIL_H
#define SIMPLE_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

/* The build (CMakeLists.txt) defines these for every test executable; the defaults let a file
 * compile on its own. SIMPLE_CONFORMANCE_DIR has its default in testmodel.h. */
#ifndef SIMPLE_SOURCE_DIR
#define SIMPLE_SOURCE_DIR "."
#endif
#ifndef SIMPLE_BINARY
#define SIMPLE_BINARY "simple"
#endif

#define assert_close(actual, expected, tol)                                                  \
    do {                                                                                     \
        double a_ = (actual), e_ = (expected), t_ = (tol);                                   \
        if (!(fabs(a_ - e_) <= t_)) {                                                        \
            print_error("%s = %.17g, expected %.17g (tolerance %g)\n", #actual, a_, e_, t_); \
            fail();                                                                          \
        }                                                                                    \
    } while (0)

/* TU_ASAN is 1 in a build with AddressSanitizer (tools/test's second build), whose allocator
 * cannot be interposed and whose shadow memory does not fit under a small RLIMIT_AS: the tests
 * that rely on either skip themselves there and say so (tu_skip_asan). */
#if defined(__SANITIZE_ADDRESS__)
#define TU_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TU_ASAN 1
#endif
#endif
#ifndef TU_ASAN
#define TU_ASAN 0
#endif
/* Skips the current test under AddressSanitizer, saying why. */
#define tu_skip_asan(why)                                                                    \
    do {                                                                                     \
        if (TU_ASAN) {                                                                       \
            print_message("skipped under AddressSanitizer: %s\n", (why));                    \
            skip();                                                                          \
        }                                                                                    \
    } while (0)

/* Relative tolerance: |a - e| <= rel * max(|e|, tiny). */
#define assert_close_rel(actual, expected, rel)                                              \
    do {                                                                                     \
        double e2_ = (expected);                                                             \
        assert_close((actual), e2_, (rel) * (fabs(e2_) > 1e-300 ? fabs(e2_) : 1e-300));      \
    } while (0)

#endif
