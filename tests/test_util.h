/* test_util.h - what every cmocka test program includes. cmocka needs these system headers
 * before its own; the helpers below print the compared values when an assertion fails. */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>

/* |actual - expected| <= tol, printing all three when it fails. */
#define assert_close(actual, expected, tol)                                                   \
    do {                                                                                      \
        double a_ = (actual), e_ = (expected), t_ = (tol);                                    \
        if (!(fabs(a_ - e_) <= t_)) {                                                         \
            print_error("%s = %.17g, expected %s = %.17g within %.3g (off by %.3g)\n",        \
                        #actual, a_, #expected, e_, t_, fabs(a_ - e_));                      \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

/* Relative: |actual - expected| <= rel * |expected|. */
#define assert_rel(actual, expected, rel)                                                     \
    do {                                                                                      \
        double a_ = (actual), e_ = (expected), r_ = (rel);                                    \
        if (!(fabs(a_ - e_) <= r_ * fabs(e_))) {                                              \
            print_error("%s = %.17g, expected %s = %.17g within %.3g relative (off by %.3g)\n", \
                        #actual, a_, #expected, e_, r_, fabs(a_ - e_) / fabs(e_));           \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

/* a < b (or <=) with values printed. */
#define assert_lt(a, b)                                                                       \
    do {                                                                                      \
        double a_ = (a), b_ = (b);                                                            \
        if (!(a_ < b_)) {                                                                     \
            print_error("expected %s < %s, got %.17g >= %.17g\n", #a, #b, a_, b_);            \
            fail();                                                                           \
        }                                                                                     \
    } while (0)
#define assert_le(a, b)                                                                       \
    do {                                                                                      \
        double a_ = (a), b_ = (b);                                                            \
        if (!(a_ <= b_)) {                                                                    \
            print_error("expected %s <= %s, got %.17g > %.17g\n", #a, #b, a_, b_);            \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

#endif
