// Minimal test helpers: each CHECK prints what failed; main returns the failure count.
#pragma once
#include <cmath>
#include <cstdio>

inline int& failures() { static int n = 0; return n; }

#define CHECK(cond)                                                              \
    do {                                                                         \
        if (!(cond)) {                                                           \
            std::printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);          \
            ++failures();                                                        \
        }                                                                        \
    } while (0)

#define CHECK_NEAR(a, b, rel)                                                              \
    do {                                                                                   \
        const double a_ = (a), b_ = (b);                                                   \
        if (!(std::fabs(a_ - b_) <= (rel) * std::fmax(std::fabs(b_), 1e-300) ||            \
              (b_ == 0.0 && std::fabs(a_) <= (rel)))) {                                    \
            std::printf("FAIL %s:%d: %s = %.12g, expected %s = %.12g\n", __FILE__, __LINE__, \
                        #a, a_, #b, b_);                                                   \
            ++failures();                                                                  \
        }                                                                                  \
    } while (0)

// A vector (anything with .x, .y, .z) against an expected one, component by component,
// within rel times the expected vector's length (or rel itself when it is zero): the
// direction is checked, not only the magnitude.
#define CHECK_VEC_NEAR(a, b, rel)                                                          \
    do {                                                                                   \
        const auto va_ = (a), vb_ = (b);                                                   \
        const double len_ = std::sqrt(vb_.x * vb_.x + vb_.y * vb_.y + vb_.z * vb_.z);      \
        const double tol_ = (rel) * (len_ > 0.0 ? len_ : 1.0);                             \
        if (!(std::fabs(va_.x - vb_.x) <= tol_ && std::fabs(va_.y - vb_.y) <= tol_ &&      \
              std::fabs(va_.z - vb_.z) <= tol_)) {                                         \
            std::printf("FAIL %s:%d: %s = (%.12g, %.12g, %.12g), expected %s = "           \
                        "(%.12g, %.12g, %.12g)\n",                                          \
                        __FILE__, __LINE__, #a, va_.x, va_.y, va_.z, #b, vb_.x, vb_.y,     \
                        vb_.z);                                                            \
            ++failures();                                                                  \
        }                                                                                  \
    } while (0)

#define TEST_MAIN_END()                                                          \
    std::printf("%s: %d failure(s)\n", __FILE__, failures());                    \
    return failures() == 0 ? 0 : 1
