/* Propagating a spinning body's attitude in single precision with quatdyn's C ABI (docs/embedded.md).
 *
 * Body rates in, quaternion out, as a flight computer does at 100 Hz: q_nb is stepped from the identity at a
 * constant omega_b for an hour of simulated time (or `attitude STEPS DT`), once by the exact constant-rate step
 * and once per stabilizing gain by RK4 of q' = 1/2 q (x) (k(1 - |q|^2)/2, omega_b). It prints |q| - 1 at the end
 * and its largest excursion, and the attitude error against the double-precision exact solution at the same
 * float rates and step (so only the integration and the float arithmetic are measured, not the rounding of the
 * inputs). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "quatdyn.h"

static double norm4f(const float q[4]) {
    return sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
}

/* The angle (rad) of the rotation between q_ref and q (normalized): 2 atan2(|vec(q_ref* (x) q)|, |w|). */
static double angle_between(const double q_ref[4], const float q[4]) {
    double qd[4], c[4], e[4], v;
    int i;
    for (i = 0; i < 4; i++) qd[i] = q[i];
    if (qd_quat_normalize_d(qd, qd) != QD_STATUS_OK || qd_quat_conj_d(q_ref, c) != QD_STATUS_OK ||
        qd_quat_mul_d(c, qd, e) != QD_STATUS_OK) {
        return NAN;
    }
    v = sqrt(e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
    return 2.0 * atan2(v, fabs(e[0]));
}

int main(int argc, char **argv) {
    const long steps = argc > 1 ? atol(argv[1]) : 360000L; /* one hour at 100 Hz */
    const float dt = argc > 2 ? (float)atof(argv[2]) : 0.01f;
    /* a spin of 30 rpm about body z with a slow transverse rate (rad/s) */
    const float omega_b[3] = {0.05f, -0.02f, 3.14159265f};
    const double omega_d[3] = {omega_b[0], omega_b[1], omega_b[2]}, identity[4] = {1, 0, 0, 0};
    const float gains[] = {0.0f, 0.1f, 1.0f, 10.0f};
    double q_ref[4];
    int g;
    QdStatus st;

    if (steps <= 0 || !(dt > 0.0f)) {
        fprintf(stderr, "attitude: usage: attitude [STEPS > 0] [DT > 0]\n");
        return 2;
    }
    /* the double-precision reference: one exact step over the whole time at the same (float) rates */
    st = qd_attitude_exact_d(identity, omega_d, (double)steps * (double)dt, q_ref);
    if (st != QD_STATUS_OK) {
        fprintf(stderr, "attitude: reference: %s\n", qd_status_message((int32_t)st));
        return 1;
    }
    printf("quatdyn %s: %ld float steps of %g s (%.0f s), omega_b = (%g, %g, %g) rad/s\n", qd_version(), steps,
           (double)dt, (double)steps * dt, (double)omega_b[0], (double)omega_b[1], (double)omega_b[2]);
    printf("%-22s %14s %14s %16s\n", "method", "|q| - 1", "max ||q| - 1|", "error (arcsec)");
    for (g = -2; g < (int)(sizeof gains / sizeof gains[0]); g++) {
        float q[4] = {1, 0, 0, 0};
        double worst = 0.0, dev;
        long k;
        char name[32];
        for (k = 0; k < steps; k++) {
            if (g < 0) {
                st = qd_attitude_exact_f(q, omega_b, dt, q);
                /* g = -1: renormalized after every exact step */
                if (st == QD_STATUS_OK && g == -1) st = qd_quat_normalize_f(q, q);
            } else {
                st = qd_attitude_rk4_f(q, omega_b, NULL, dt, gains[g], q);
            }
            if (st != QD_STATUS_OK) {
                fprintf(stderr, "attitude: step %ld: %s\n", k, qd_status_message((int32_t)st));
                return 1;
            }
            dev = fabs(norm4f(q) - 1.0);
            if (dev > worst) worst = dev;
        }
        if (g < 0) {
            snprintf(name, sizeof name, g == -2 ? "exact step" : "exact + normalize");
        } else {
            snprintf(name, sizeof name, "RK4, k = %g /s", (double)gains[g]);
        }
        printf("%-22s %14.3e %14.3e %16.3f\n", name, norm4f(q) - 1.0, worst, angle_between(q_ref, q) * 206264.806);
    }
    {
        /* the same RK4 (k = 1 /s) in double: its error is the method's truncation alone */
        double q[4] = {1, 0, 0, 0}, e[4], c[4];
        long k;
        for (k = 0; k < steps; k++) {
            if (qd_attitude_rk4_d(q, omega_d, NULL, (double)dt, 1.0, q) != QD_STATUS_OK) return 1;
        }
        qd_quat_normalize_d(q, e);
        qd_quat_conj_d(q_ref, c);
        qd_quat_mul_d(c, e, e);
        printf("%-22s %14.3e %14s %16.3f\n", "RK4 in double, k = 1", sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0,
               "", 2.0 * atan2(sqrt(e[1] * e[1] + e[2] * e[2] + e[3] * e[3]), fabs(e[0])) * 206264.806);
    }
    return 0;
}
