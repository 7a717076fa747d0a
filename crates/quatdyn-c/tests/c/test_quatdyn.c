/* quatdyn's C test (make test-c): every entry point against golden values written by the Rust side from the
 * same build (bit for bit), and every error status with its no-write guarantee. C11, -Wall -Wextra -Werror
 * -pedantic. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h> /* before quatdyn.h: the header must not redeclare what the C library declares */
#include <string.h>

#include "golden.h"
#include "quatdyn.h"

#define SENTINEL 12345.0

static size_t checks, failures;

#define REAL double
#define BITS uint64_t
#define SUFFIX "d"
#define S(name) name##_d
#define INERTIA_d QdInertiaD
#include "checks.inc"
#undef REAL
#undef BITS
#undef SUFFIX
#undef S

#define REAL float
#define BITS uint32_t
#define SUFFIX "f"
#define S(name) name##_f
#define INERTIA_f QdInertiaF
#include "checks.inc"

/* An hour at rest at 55°N from exact increments (ω_ib = ω_ie, f = −γ along down, body axes = NED): the
 * navigator must stay put. γ is Somigliana's normal gravity with its height correction (NIMA TR8350.2
 * eqs. 4-1, 4-3), written out here on its own; the bounds are pyins's stationary thresholds (1e-3 m, 1e-2 m,
 * 1e-6 m/s). Then its errors: a null pointer, NaN, a bad sample count; nothing written on any of them. */
static void ins_at_rest(void) {
    const double pi = 3.14159265358979323846, lat = 55.0 * pi / 180.0, lon = 37.6 * pi / 180.0, h = 150.0;
    const double omega = 7.292115e-5, a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f), m = 0.00344978650684;
    const double s2 = sin(lat) * sin(lat), dt = 0.1;
    const double g0 = 9.7803253359 * (1.0 + 0.00193185265241 * s2) / sqrt(1.0 - e2 * s2);
    const double g = g0 * (1.0 - 2.0 / a * (1.0 + f + m - 2.0 * f * s2) * h + 3.0 * h * h / (a * a));
    const double v0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    const double dth[3] = {omega * cos(lat) * dt, 0.0, -omega * sin(lat) * dt}, dv[3] = {0.0, 0.0, -g * dt};
    const double rn = a * (1.0 - e2) / pow(1.0 - e2 * s2, 1.5), re = a / sqrt(1.0 - e2 * s2);
    double lla[3], v[3], q[4], nan_dt = NAN;
    QdInsD ins, before;
    int k, bad = 0;
    bad |= qd_ins_init_d(lat, lon, h, v0, q0, 1, QD_INS_SCULLING | QD_INS_EXACT_ROTATION, &ins) != QD_STATUS_OK;
    for (k = 0; k < 36000; k++) {
        bad |= qd_ins_step_d(&ins, dth, dv, dt) != QD_STATUS_OK;
    }
    bad |= qd_ins_read_d(&ins, lla, v, q) != QD_STATUS_OK;
    checks++;
    if (bad || hypot((lla[0] - lat) * rn, (lla[1] - lon) * re * cos(lat)) > 1e-3 || fabs(lla[2] - h) > 1e-2 ||
        hypot(v[0], v[1]) > 1e-6) {
        failures++;
        fprintf(stderr, "FAIL ins at rest: %g m, %g m, %g m/s\n", hypot((lla[0] - lat) * rn, (lla[1] - lon) * re * cos(lat)),
                fabs(lla[2] - h), hypot(v[0], v[1]));
    }
    before = ins;
    checks++;
    if (qd_ins_step_d(NULL, dth, dv, dt) != QD_STATUS_NULL_POINTER || qd_ins_step_d(&ins, NULL, dv, dt) != QD_STATUS_NULL_POINTER ||
        qd_ins_step_d(&ins, dth, dv, nan_dt) != QD_STATUS_NON_FINITE || qd_ins_step_d(&ins, dth, dv, -dt) != QD_STATUS_NON_FINITE ||
        qd_ins_init_d(2.0, lon, h, v0, q0, 1, 0, &ins) != QD_STATUS_BAD_PARAMETER ||
        qd_ins_init_d(lat, lon, h, v0, q0, 5, 0, &ins) != QD_STATUS_BAD_PARAMETER || memcmp(&ins, &before, sizeof ins) != 0) {
        failures++;
        fprintf(stderr, "FAIL ins error statuses or a write on error\n");
    }
}

int main(void) {
    int32_t s;
    golden_d();
    golden_f();
    errors_d();
    errors_f();
    ins_at_rest();
    for (s = 0; s <= 14; s++) {
        checks++;
        if (qd_status_message(s) == NULL || strcmp(qd_status_message(s), "unknown status") == 0) {
            failures++;
            fprintf(stderr, "FAIL status %d has no message\n", (int)s);
        }
    }
    checks++;
    if (strcmp(qd_status_message(-1), "unknown status") != 0 || strcmp(qd_status_message(99), "unknown status") != 0) {
        failures++;
        fprintf(stderr, "FAIL unknown statuses\n");
    }
    printf("quatdyn C test (library %s): %zu checks, %zu failures\n", qd_version(), checks, failures);
    return failures == 0 ? 0 : 1;
}
