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

int main(void) {
    int32_t s;
    golden_d();
    golden_f();
    errors_d();
    errors_f();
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
