// The header compiles as C++ (extern "C", no C-only constructs) and links against the static library.
#include <cmath>

#include "quatdyn.h"

int main() {
    const double q[4] = {0.5, 0.5, 0.5, 0.5};  // 120 deg about (1, 1, 1): x -> y
    const double x[3] = {1.0, 0.0, 0.0};
    double y[3];
    if (qd_quat_rotate_d(q, x, y) != QD_STATUS_OK) return 1;
    return std::fabs(y[1] - 1.0) < 1e-15 && std::fabs(y[0]) < 1e-15 && std::fabs(y[2]) < 1e-15 ? 0 : 1;
}
