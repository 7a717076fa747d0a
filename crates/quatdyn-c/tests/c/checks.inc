/* One precision's golden checks, included twice by test_quatdyn.c with REAL, BITS and S() defined:
 * each row of golden.h holds the inputs and the Rust core's results as bit patterns, and every output of the
 * C entry point must match them bit for bit. */

static void S(load)(REAL *dst, const BITS *src, size_t n) { memcpy(dst, src, n * sizeof(REAL)); }

static void S(same)(const char *what, size_t row, const REAL *got, const REAL *want, size_t n) {
    checks++;
    if (memcmp(got, want, n * sizeof(REAL)) != 0) {
        size_t i;
        failures++;
        for (i = 0; i < n; i++) {
            if (memcmp(&got[i], &want[i], sizeof(REAL)) != 0) {
                fprintf(stderr, "FAIL %s_%s row %zu element %zu: got %.17g, want %.17g\n", what, SUFFIX, row, i,
                        (double)got[i], (double)want[i]);
                return;
            }
        }
    }
}

static void S(ok)(const char *what, size_t row, QdStatus st) {
    checks++;
    if (st != QD_STATUS_OK) {
        failures++;
        fprintf(stderr, "FAIL %s_%s row %zu: status %d (%s)\n", what, SUFFIX, row, (int)st,
                qd_status_message((int32_t)st));
    }
}

static void S(golden)(void) {
    size_t i;
    REAL r[64], o[16], o2[16];
    int32_t lock;
    for (i = 0; i < S(G_quat_mul_ROWS); i++) {
        S(load)(r, S(G_quat_mul)[i], 12);
        S(ok)("quat_mul", i, S(qd_quat_mul)(r, r + 4, o));
        S(same)("quat_mul", i, o, r + 8, 4);
        /* in place: out aliases a */
        memcpy(o, r, 4 * sizeof(REAL));
        S(ok)("quat_mul in place", i, S(qd_quat_mul)(o, r + 4, o));
        S(same)("quat_mul in place", i, o, r + 8, 4);
    }
    for (i = 0; i < S(G_quat_conj_normalize_ROWS); i++) {
        S(load)(r, S(G_quat_conj_normalize)[i], 12);
        S(ok)("quat_conj", i, S(qd_quat_conj)(r, o));
        S(same)("quat_conj", i, o, r + 4, 4);
        S(ok)("quat_normalize", i, S(qd_quat_normalize)(r, o));
        S(same)("quat_normalize", i, o, r + 8, 4);
    }
    for (i = 0; i < S(G_quat_rotate_ROWS); i++) {
        S(load)(r, S(G_quat_rotate)[i], 13);
        S(ok)("quat_rotate", i, S(qd_quat_rotate)(r, r + 4, o));
        S(same)("quat_rotate", i, o, r + 7, 3);
        S(ok)("quat_transform", i, S(qd_quat_transform)(r, r + 4, o));
        S(same)("quat_transform", i, o, r + 10, 3);
    }
    for (i = 0; i < S(G_quat_matrix_ROWS); i++) {
        S(load)(r, S(G_quat_matrix)[i], 17);
        S(ok)("quat_to_matrix", i, S(qd_quat_to_matrix)(r, o));
        S(same)("quat_to_matrix", i, o, r + 4, 9);
        S(ok)("quat_from_matrix", i, S(qd_quat_from_matrix)(r + 4, o));
        S(same)("quat_from_matrix", i, o, r + 13, 4);
    }
    for (i = 0; i < S(G_quat_rotvec_ROWS); i++) {
        S(load)(r, S(G_quat_rotvec)[i], 11);
        S(ok)("quat_to_rotvec", i, S(qd_quat_to_rotvec)(r, o));
        S(same)("quat_to_rotvec", i, o, r + 4, 3);
        S(ok)("quat_from_rotvec", i, S(qd_quat_from_rotvec)(r + 4, o));
        S(same)("quat_from_rotvec", i, o, r + 7, 4);
    }
    for (i = 0; i < S(G_quat_ypr_ROWS); i++) {
        S(load)(r, S(G_quat_ypr)[i], 12);
        lock = -1;
        S(ok)("quat_to_ypr", i, S(qd_quat_to_ypr)(r, o, &lock));
        S(same)("quat_to_ypr", i, o, r + 4, 3);
        o[3] = (REAL)lock;
        S(same)("quat_to_ypr gimbal flag", i, o + 3, r + 7, 1);
        S(ok)("quat_from_ypr", i, S(qd_quat_from_ypr)(r[4], r[5], r[6], o));
        S(same)("quat_from_ypr", i, o, r + 8, 4);
    }
    for (i = 0; i < S(G_quat_slerp_ROWS); i++) {
        S(load)(r, S(G_quat_slerp)[i], 13);
        S(ok)("quat_slerp", i, S(qd_quat_slerp)(r, r + 4, r[8], o));
        S(same)("quat_slerp", i, o, r + 9, 4);
    }
    for (i = 0; i < S(G_quat_euler_ROWS); i++) {
        const char *seq;
        S(load)(r, S(G_quat_euler)[i], 13);
        seq = G_SEQUENCES[(int)r[0]];
        lock = -1;
        S(ok)("quat_to_euler", i, S(qd_quat_to_euler)(r + 1, seq, o, &lock));
        S(same)("quat_to_euler", i, o, r + 5, 3);
        o[3] = (REAL)lock;
        S(same)("quat_to_euler gimbal flag", i, o + 3, r + 8, 1);
        S(ok)("quat_from_euler", i, S(qd_quat_from_euler)(seq, r + 5, o));
        S(same)("quat_from_euler", i, o, r + 9, 4);
    }
    for (i = 0; i < S(G_attitude_step_ROWS); i++) {
        S(load)(r, S(G_attitude_step)[i], 20);
        S(ok)("attitude_exact", i, S(qd_attitude_exact)(r, r + 4, r[10], o));
        S(same)("attitude_exact", i, o, r + 12, 4);
        S(ok)("attitude_rk4", i, S(qd_attitude_rk4)(r, r + 4, r + 7, r[10], r[11], o));
        S(same)("attitude_rk4", i, o, r + 16, 4);
    }
    for (i = 0; i < S(G_dynamics_ROWS); i++) {
        S(INERTIA) body;
        S(load)(r, S(G_dynamics)[i], 40);
        S(ok)("inertia_init", i, S(qd_inertia_init)(r, &body));
        S(same)("inertia_init J", i, body.j_b, r, 9);
        S(same)("inertia_init J^-1", i, body.j_inv_b, r + 21, 9);
        S(ok)("euler_step", i, S(qd_euler_step)(&body, r + 13, r + 16, r[19], o));
        S(same)("euler_step", i, o, r + 30, 3);
        S(ok)("rigid_step", i, S(qd_rigid_step)(&body, r + 9, r + 13, r + 16, r[19], r[20], o, o2));
        S(same)("rigid_step q", i, o, r + 33, 4);
        S(same)("rigid_step omega", i, o2, r + 37, 3);
    }
    {
        /* the Kalman records: see kalman() in check/src/main.rs for the layout */
        static REAL rec[4096];
        static REAL x[12], p[144], u[144], d[12], nu[12], nis;
        size_t c, at = 0;
        for (c = 0; c < S(G_kf_CASES); c++) {
            size_t n, m, k = 0, nn, span;
            const REAL *x0, *p0, *phi, *q, *z, *h, *rr;
            S(load)(rec, &S(G_kf)[at], 2);
            n = (size_t)rec[0];
            m = (size_t)rec[1];
            nn = n * n;
            /* a bound on the record's length, cut at the table's end (the last record is shorter than the bound) */
            span = 2 + n + 3 * nn + m + m * n + m * m + 2 * n + 2 * nn + 2 * n + m + 1 + nn + n + 2 * (n + nn + n) + m +
                   1 + nn;
            if (span > sizeof(S(G_kf)) / sizeof(BITS) - at) span = sizeof(S(G_kf)) / sizeof(BITS) - at;
            S(load)(rec, &S(G_kf)[at], span);
            k = 2;
            x0 = rec + k; k += n;
            p0 = rec + k; k += nn;
            phi = rec + k; k += nn;
            q = rec + k; k += nn;
            z = rec + k; k += m;
            h = rec + k; k += m * n;
            rr = rec + k; k += m * m;
            memcpy(x, x0, n * sizeof(REAL));
            memcpy(p, p0, nn * sizeof(REAL));
            S(ok)("kf_predict", c, S(qd_kf_predict)(n, x, p, phi, q));
            S(same)("kf_predict x", c, x, rec + k, n); k += n;
            S(same)("kf_predict P", c, p, rec + k, nn); k += nn;
            S(ok)("kf_update_joseph", c, S(qd_kf_update_joseph)(n, m, x, p, z, h, rr, nu, &nis));
            S(same)("kf_update_joseph x", c, x, rec + k, n); k += n;
            S(same)("kf_update_joseph P", c, p, rec + k, nn); k += nn;
            S(same)("kf_update_joseph innovation", c, nu, rec + k, m); k += m;
            S(same)("kf_update_joseph nis", c, &nis, rec + k, 1); k += 1;
            S(ok)("ud_factor", c, S(qd_ud_factor)(n, rec + 2 + n + 3 * nn + m + m * n + m * m + n, u, d));
            S(same)("ud_factor U", c, u, rec + k, nn); k += nn;
            S(same)("ud_factor d", c, d, rec + k, n); k += n;
            memcpy(x, x0, n * sizeof(REAL));
            S(ok)("ud_factor P0", c, S(qd_ud_factor)(n, p0, u, d));
            S(ok)("kf_predict_ud", c, S(qd_kf_predict_ud)(n, x, u, d, phi, q));
            S(same)("kf_predict_ud x", c, x, rec + k, n); k += n;
            S(same)("kf_predict_ud U", c, u, rec + k, nn); k += nn;
            S(same)("kf_predict_ud d", c, d, rec + k, n); k += n;
            S(ok)("kf_update_ud", c, S(qd_kf_update_ud)(n, m, x, u, d, z, h, rr, nu, &nis));
            S(same)("kf_update_ud x", c, x, rec + k, n); k += n;
            S(same)("kf_update_ud U", c, u, rec + k, nn); k += nn;
            S(same)("kf_update_ud d", c, d, rec + k, n); k += n;
            S(same)("kf_update_ud innovation", c, nu, rec + k, m); k += m;
            S(same)("kf_update_ud nis", c, &nis, rec + k, 1); k += 1;
            S(ok)("ud_covariance", c, S(qd_ud_covariance)(n, u, d, p));
            S(same)("ud_covariance", c, p, rec + k, nn); k += nn;
            at += k;
        }
    }
}

/* Bad input: the status names the problem and the output buffer is left exactly as it was. */
static void S(expect)(const char *what, QdStatus got, QdStatus want, const REAL *out, size_t n) {
    size_t i;
    checks++;
    if (got != want) {
        failures++;
        fprintf(stderr, "FAIL %s_%s: status %d (%s), want %d (%s)\n", what, SUFFIX, (int)got,
                qd_status_message((int32_t)got), (int)want, qd_status_message((int32_t)want));
    }
    for (i = 0; i < n; i++) {
        if (out[i] != (REAL)SENTINEL) {
            failures++;
            fprintf(stderr, "FAIL %s_%s: output element %zu was written on error\n", what, SUFFIX, i);
            return;
        }
    }
}

static void S(fill)(REAL *a, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) a[i] = (REAL)SENTINEL;
}

static void S(errors)(void) {
    const REAL one[4] = {1, 0, 0, 0}, zero4[4] = {0, 0, 0, 0}, v[3] = {1, 2, 3};
    REAL nan4[4], big[4] = {0, 0, 0, 0}, o[16], o2[4];
    const REAL rot180[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1}, skewed[9] = {1, 0.1f, 0, 0, 1, 0, 0, 0, 1};
    const REAL mirror[9] = {1, 0, 0, 0, 1, 0, 0, 0, -1};
    const REAL j_ok[9] = {1, 0, 0, 0, 2, 0, 0, 0, 3}, j_asym[9] = {1, 0.5f, 0, 0, 2, 0, 0, 0, 3};
    const REAL j_neg[9] = {1, 0, 0, 0, -2, 0, 0, 0, 3}, j_triangle[9] = {1, 0, 0, 0, 1, 0, 0, 0, 3};
    const REAL j_triangle100[9] = {1, 0, 0, 0, 1, 0, 0, 0, 100}, j_disc[9] = {1, 0, 0, 0, 1, 0, 0, 0, 2};
    REAL j_extreme[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0}, j_tiny[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    REAL rv_axis[3] = {0, 0, 0}, rv_any[3], rv_over[3], r0[1] = {0}, rasym[4] = {1, 0.5f, -0.5f, 1};
    REAL qasym[4] = {1, 5, -5, 1};
    S(INERTIA) body, untouched;
    int32_t lock = 7;
    REAL x[2] = {0, 0}, p[4] = {1, 0, 0, 1}, phi[4] = {1, 0.1f, 0, 1}, q[4] = {0, 0, 0, 0.01f};
    REAL h[2] = {1, 0}, rr[1] = {1}, z[1] = {0.5f}, rneg[1] = {-1}, u[4] = {1, 0, 0, 1}, d[2] = {1, 1};
    REAL pneg[1] = {-1}, h1[1] = {1}, x1[1] = {0}, qbad[4] = {1, 2, 2, 1}, dneg[2] = {1, -1};
    REAL z2[2] = {0, 0}, i2[4] = {1, 0, 0, 1};
    big[0] = (REAL)(sizeof(REAL) == sizeof(double) ? 1e200 : 1e30);
    nan4[0] = one[0]; nan4[1] = (REAL)NAN; nan4[2] = 0; nan4[3] = 0;
    /* double: 1e300 and 1e-10 (the report's case), 1e-310 (1/J overflows); float: 1e30, 1e-10 and 1e-40 */
    j_extreme[0] = (REAL)(sizeof(REAL) == sizeof(double) ? 1e300 : 1e30);
    j_extreme[8] = (REAL)1e-10;
    j_tiny[0] = j_tiny[4] = j_tiny[8] = (REAL)(sizeof(REAL) == sizeof(double) ? 1e-310 : 1e-40);
    /* |r|² overflows (beyond ~1e154 / ~1e19), |r| does not; then |r| beyond the range */
    rv_axis[0] = (REAL)(sizeof(REAL) == sizeof(double) ? 1e200 : 1e20);
    rv_any[0] = rv_any[1] = rv_any[2] = (REAL)(sizeof(REAL) == sizeof(double) ? 1e308 : 1e20);
    rv_over[0] = rv_over[1] = (REAL)(sizeof(REAL) == sizeof(double) ? 1.7e308 : 3e38);
    rv_over[2] = 0;

    S(fill)(o, 16);
    S(expect)("quat_mul null a", S(qd_quat_mul)(NULL, one, o), QD_STATUS_NULL_POINTER, o, 4);
    S(expect)("quat_mul null out", S(qd_quat_mul)(one, one, NULL), QD_STATUS_NULL_POINTER, o, 4);
    S(expect)("quat_mul NaN", S(qd_quat_mul)(nan4, one, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_mul overflow", S(qd_quat_mul)(big, big, o), QD_STATUS_OVERFLOW, o, 4);
    S(expect)("quat_conj null", S(qd_quat_conj)(NULL, o), QD_STATUS_NULL_POINTER, o, 4);
    S(expect)("quat_conj NaN", S(qd_quat_conj)(nan4, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_normalize zero", S(qd_quat_normalize)(zero4, o), QD_STATUS_ZERO_NORM, o, 4);
    S(expect)("quat_normalize NaN", S(qd_quat_normalize)(nan4, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_rotate zero q", S(qd_quat_rotate)(zero4, v, o), QD_STATUS_ZERO_NORM, o, 3);
    S(expect)("quat_rotate null v", S(qd_quat_rotate)(one, NULL, o), QD_STATUS_NULL_POINTER, o, 3);
    S(expect)("quat_transform NaN q", S(qd_quat_transform)(nan4, v, o), QD_STATUS_NON_FINITE, o, 3);
    S(expect)("quat_to_matrix zero", S(qd_quat_to_matrix)(zero4, o), QD_STATUS_ZERO_NORM, o, 9);
    S(expect)("quat_from_matrix skewed", S(qd_quat_from_matrix)(skewed, o), QD_STATUS_NOT_ORTHOGONAL, o, 4);
    S(expect)("quat_from_matrix mirror", S(qd_quat_from_matrix)(mirror, o), QD_STATUS_REFLECTION, o, 4);
    S(expect)("quat_from_matrix null", S(qd_quat_from_matrix)(NULL, o), QD_STATUS_NULL_POINTER, o, 4);
    S(ok)("quat_from_matrix 180 deg", 0, S(qd_quat_from_matrix)(rot180, o2));
    checks++;
    if (!(o2[1] == 1 && o2[0] == 0 && o2[2] == 0 && o2[3] == 0)) {
        failures++;
        fprintf(stderr, "FAIL quat_from_matrix_%s: 180 deg about x gave (%g, %g, %g, %g)\n", SUFFIX, (double)o2[0],
                (double)o2[1], (double)o2[2], (double)o2[3]);
    }
    S(expect)("quat_from_euler repeated axis", S(qd_quat_from_euler)("ZZY", v, o), QD_STATUS_BAD_SEQUENCE, o, 4);
    S(expect)("quat_from_euler mixed case", S(qd_quat_from_euler)("xYz", v, o), QD_STATUS_BAD_SEQUENCE, o, 4);
    S(expect)("quat_from_euler four letters", S(qd_quat_from_euler)("XYZX", v, o), QD_STATUS_BAD_SEQUENCE, o, 4);
    S(expect)("quat_from_euler short", S(qd_quat_from_euler)("XY", v, o), QD_STATUS_BAD_SEQUENCE, o, 4);
    S(expect)("quat_from_euler empty", S(qd_quat_from_euler)("", v, o), QD_STATUS_BAD_SEQUENCE, o, 4);
    S(expect)("quat_from_euler null", S(qd_quat_from_euler)(NULL, v, o), QD_STATUS_NULL_POINTER, o, 4);
    S(expect)("quat_from_euler NaN", S(qd_quat_from_euler)("ZYX", nan4 + 1, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_to_euler bad seq", S(qd_quat_to_euler)(one, "abc", o, &lock), QD_STATUS_BAD_SEQUENCE, o, 3);
    checks++;
    if (lock != 7) {
        failures++;
        fprintf(stderr, "FAIL quat_to_euler_%s: gimbal flag written on error\n", SUFFIX);
    }
    S(ok)("quat_to_euler null flag", 0, S(qd_quat_to_euler)(one, "ZYX", o2, NULL));
    S(expect)("quat_from_ypr NaN", S(qd_quat_from_ypr)((REAL)NAN, 0, 0, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_to_ypr zero", S(qd_quat_to_ypr)(zero4, o, &lock), QD_STATUS_ZERO_NORM, o, 3);
    S(expect)("quat_from_rotvec NaN", S(qd_quat_from_rotvec)(nan4, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_to_rotvec zero", S(qd_quat_to_rotvec)(zero4, o), QD_STATUS_ZERO_NORM, o, 3);
    S(expect)("quat_from_rotvec |r| overflow", S(qd_quat_from_rotvec)(rv_over, o), QD_STATUS_OVERFLOW, o, 4);
    S(ok)("quat_from_rotvec huge on an axis", 0, S(qd_quat_from_rotvec)(rv_axis, o2));
    checks++;
    /* on an axis θ is exact: q = (cos θ/2, sin θ/2, 0, 0) by the C library's own cos and sin */
    if (fabs((double)o2[0] - cos(0.5 * (double)rv_axis[0])) > (sizeof(REAL) == sizeof(double) ? 1e-15 : 1e-6) ||
        fabs((double)o2[1] - sin(0.5 * (double)rv_axis[0])) > (sizeof(REAL) == sizeof(double) ? 1e-15 : 1e-6) ||
        o2[2] != 0 || o2[3] != 0) {
        failures++;
        fprintf(stderr, "FAIL quat_from_rotvec_%s: huge r on x gave (%g, %g, %g, %g)\n", SUFFIX, (double)o2[0],
                (double)o2[1], (double)o2[2], (double)o2[3]);
    }
    S(ok)("quat_from_rotvec huge", 0, S(qd_quat_from_rotvec)(rv_any, o2));
    checks++;
    /* any direction: a unit quaternion with equal vector components (r along (1, 1, 1)) */
    if (fabs((double)(o2[0] * o2[0] + o2[1] * o2[1] + o2[2] * o2[2] + o2[3] * o2[3]) - 1) > 1e-6 || o2[1] != o2[2] ||
        o2[2] != o2[3] || o2[0] != o2[0]) {
        failures++;
        fprintf(stderr, "FAIL quat_from_rotvec_%s: huge r gave (%g, %g, %g, %g)\n", SUFFIX, (double)o2[0],
                (double)o2[1], (double)o2[2], (double)o2[3]);
    }
    S(expect)("quat_slerp NaN t", S(qd_quat_slerp)(one, one, (REAL)NAN, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("quat_slerp zero q1", S(qd_quat_slerp)(one, zero4, 0.5f, o), QD_STATUS_ZERO_NORM, o, 4);
    S(expect)("attitude_exact NaN rate", S(qd_attitude_exact)(one, nan4 + 1, 0.01f, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("attitude_exact inf dt", S(qd_attitude_exact)(one, v, (REAL)INFINITY, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("attitude_rk4 negative gain", S(qd_attitude_rk4)(one, v, NULL, 0.01f, -1, o), QD_STATUS_BAD_PARAMETER,
              o, 4);
    S(expect)("attitude_rk4 NaN gain", S(qd_attitude_rk4)(one, v, NULL, 0.01f, (REAL)NAN, o), QD_STATUS_NON_FINITE, o,
              4);
    S(expect)("attitude_rk4 NaN q", S(qd_attitude_rk4)(nan4, v, NULL, 0.01f, 1, o), QD_STATUS_NON_FINITE, o, 4);
    S(expect)("attitude_rk4 null q", S(qd_attitude_rk4)(NULL, v, NULL, 0.01f, 1, o), QD_STATUS_NULL_POINTER, o, 4);
    S(expect)("attitude_rk4 overflow", S(qd_attitude_rk4)(big, v, NULL, (REAL)1e30, 0, o), QD_STATUS_OVERFLOW, o, 4);

    S(fill)(body.j_b, 9);
    S(fill)(body.j_inv_b, 9);
    untouched = body;
    S(expect)("inertia_init asymmetric", S(qd_inertia_init)(j_asym, &body), QD_STATUS_BAD_INERTIA, body.j_b, 9);
    S(expect)("inertia_init negative", S(qd_inertia_init)(j_neg, &body), QD_STATUS_BAD_INERTIA, body.j_inv_b, 9);
    S(expect)("inertia_init NaN", S(qd_inertia_init)(nan4, &body), QD_STATUS_NON_FINITE, body.j_b, 9);
    S(expect)("inertia_init null", S(qd_inertia_init)(j_ok, NULL), QD_STATUS_NULL_POINTER, body.j_b, 9);
    /* positive definite but no body's (3 > 1 + 1), and the defect report's 1e300 / 1e-10 tensor */
    S(expect)("inertia_init triangle", S(qd_inertia_init)(j_triangle, &body), QD_STATUS_BAD_INERTIA, body.j_b, 9);
    S(expect)("inertia_init triangle 100", S(qd_inertia_init)(j_triangle100, &body), QD_STATUS_BAD_INERTIA, body.j_b,
              9);
    S(expect)("inertia_init extreme", S(qd_inertia_init)(j_extreme, &body), QD_STATUS_BAD_INERTIA, body.j_inv_b, 9);
    /* physical, but 1/J beyond the range: refused at init, not at the first step */
    S(expect)("inertia_init overflow", S(qd_inertia_init)(j_tiny, &body), QD_STATUS_OVERFLOW, body.j_inv_b, 9);
    (void)untouched;
    S(ok)("inertia_init disc", 0, S(qd_inertia_init)(j_disc, &body));
    S(ok)("inertia_init", 0, S(qd_inertia_init)(j_ok, &body));
    S(expect)("euler_step NaN rate", S(qd_euler_step)(&body, nan4 + 1, v, 0.01f, o), QD_STATUS_NON_FINITE, o, 3);
    S(expect)("euler_step null body", S(qd_euler_step)(NULL, v, v, 0.01f, o), QD_STATUS_NULL_POINTER, o, 3);
    S(expect)("rigid_step negative gain", S(qd_rigid_step)(&body, one, v, v, 0.01f, -2, o, o + 4),
              QD_STATUS_BAD_PARAMETER, o, 8);
    S(expect)("rigid_step null out", S(qd_rigid_step)(&body, one, v, v, 0.01f, 1, o, NULL), QD_STATUS_NULL_POINTER, o,
              8);

    S(expect)("kf_predict n = 0", S(qd_kf_predict)(0, x, p, phi, q), QD_STATUS_BAD_DIMENSION, o, 0);
    S(expect)("kf_predict n = 13", S(qd_kf_predict)(QD_KF_CAPACITY + 1, x, p, phi, q), QD_STATUS_BAD_DIMENSION, o, 0);
    S(expect)("kf_predict null P", S(qd_kf_predict)(2, x, NULL, phi, q), QD_STATUS_NULL_POINTER, o, 0);
    p[1] = (REAL)NAN;
    S(expect)("kf_predict NaN P", S(qd_kf_predict)(2, x, p, phi, q), QD_STATUS_NON_FINITE, o, 0);
    p[1] = 0;
    S(expect)("kf_update_joseph m = 13", S(qd_kf_update_joseph)(2, 13, x, p, z, h, rr, NULL, NULL),
              QD_STATUS_BAD_DIMENSION, o, 0);
    S(expect)("kf_update_joseph R < 0", S(qd_kf_update_joseph)(2, 1, x, p, z, h, rneg, NULL, NULL),
              QD_STATUS_NOT_POSITIVE_DEFINITE, o, 0);
    S(expect)("kf_update_joseph S singular", S(qd_kf_update_joseph)(1, 1, x1, pneg, z, h1, rr, NULL, NULL),
              QD_STATUS_SINGULAR, o, 0);
    S(expect)("ud_factor indefinite", S(qd_ud_factor)(2, qbad, u, d), QD_STATUS_NOT_POSITIVE_DEFINITE, o, 0);
    S(expect)("kf_predict indefinite Q", S(qd_kf_predict)(2, x, p, phi, qbad), QD_STATUS_NOT_POSITIVE_DEFINITE, o, 0);
    S(expect)("kf_predict_ud indefinite Q", S(qd_kf_predict_ud)(2, x, u, d, phi, qbad),
              QD_STATUS_NOT_POSITIVE_DEFINITE, o, 0);
    S(expect)("kf_update_ud negative d", S(qd_kf_update_ud)(2, 1, x, u, dneg, z, h, rr, NULL, NULL),
              QD_STATUS_NOT_POSITIVE_DEFINITE, o, 0);
    S(expect)("ud_covariance n = 0", S(qd_ud_covariance)(0, u, d, p), QD_STATUS_BAD_DIMENSION, o, 0);
    S(expect)("kf_predict asymmetric Q", S(qd_kf_predict)(2, x, p, phi, qasym), QD_STATUS_NOT_SYMMETRIC, o, 0);
    S(expect)("kf_predict_ud asymmetric Q", S(qd_kf_predict_ud)(2, x, u, d, phi, qasym), QD_STATUS_NOT_SYMMETRIC, o,
              0);
    S(expect)("kf_update_joseph asymmetric R", S(qd_kf_update_joseph)(2, 2, x, p, z2, i2, rasym, NULL, NULL),
              QD_STATUS_NOT_SYMMETRIC, o, 0);
    S(expect)("kf_update_ud R = 0", S(qd_kf_update_ud)(2, 1, x, u, d, z, h, r0, NULL, NULL), QD_STATUS_NOISE_SINGULAR,
              o, 0);
    /* the filter state is what it was before the refused calls */
    checks++;
    if (x[0] != 0 || x[1] != 0 || p[0] != 1 || p[1] != 0 || p[3] != 1 || u[1] != 0 || d[0] != 1 || d[1] != 1 ||
        x1[0] != 0 || pneg[0] != -1) {
        failures++;
        fprintf(stderr, "FAIL kf_%s: a refused call changed the filter state\n", SUFFIX);
    }
    /* R = 0 (a noise-free measurement) is positive semi-definite and S = HPHᵀ = 1: Joseph takes it, and the
     * update is the exact x⁺ = z, P⁺ = diag(0, 1) */
    S(ok)("kf_update_joseph R = 0", 0, S(qd_kf_update_joseph)(2, 1, x, p, z, h, r0, NULL, NULL));
    checks++;
    if (x[0] != z[0] || x[1] != 0 || p[0] != 0 || p[1] != 0 || p[2] != 0 || p[3] != 1) {
        failures++;
        fprintf(stderr, "FAIL kf_update_joseph_%s R = 0: x = (%g, %g), P = (%g, %g, %g, %g)\n", SUFFIX, (double)x[0],
                (double)x[1], (double)p[0], (double)p[1], (double)p[2], (double)p[3]);
    }
}
