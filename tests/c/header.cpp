// The C header compiles as C++17 (g++ -std=c++17 -Wall -Wextra -Werror
// -pedantic) with its extern "C" block, its alignment macro and its static
// assertions, its types mean in C++ what they mean in C, and a C++ program
// links against the library and builds a controller (exit status 0).
#include "quadsmc.h"

#include <cstddef>
#include <type_traits>

static_assert(alignof(qs_controller) == QS_CONTROLLER_ALIGN, "8-aligned storage");
static_assert(sizeof(qs_controller) == QS_CONTROLLER_SIZE, "fixed-size storage");
static_assert(std::is_trivially_copyable<qs_controller>::value, "a copy is a controller");
static_assert(std::is_standard_layout<qs_measurement>::value, "plain C structs");
static_assert(sizeof(qs_measurement) == 16 * sizeof(float) + sizeof(qs_attitude), "no padding");
static_assert(QS_OK == 0, "QS_OK is zero");
static_assert(std::is_same<decltype(QS_MAX_DT), float>::value, "float limits: no double in f32 code");
static_assert(std::is_same<decltype(QS_QUATERNION_TOLERANCE), float>::value, "float tolerance");
static_assert(std::is_same<decltype(QS_LIMIT_TILT), unsigned>::value, "unsigned flag bits");

// Each entry point, by its C++ type: the prototypes are usable as written.
static_assert(std::is_same<decltype(&qs_step),
                           qs_status (*)(qs_controller *, const qs_measurement *,
                                         const qs_reference *, float, qs_output *,
                                         qs_error *)>::value,
              "qs_step's prototype");
static_assert(std::is_same<decltype(&qs_controller_size), std::size_t (*)()>::value,
              "qs_controller_size returns size_t");

// A controller as a member of a C++ object: the storage a flight stack
// would hold in its own control class.
struct Flight {
    qs_controller controller;
    qs_attitude_setpoint setpoint;
};
static_assert(alignof(Flight) >= QS_CONTROLLER_ALIGN, "members keep the alignment");

int main() {
    Flight flight{};
    qs_error error{};
    qs_params params{};
    qs_gains gains{};
    qs_limits limits{};
    if (qs_params_paper(&params) != QS_OK || qs_gains_paper(&gains) != QS_OK) return 1;
    if (qs_limits_for_params(&params, &limits, &error) != QS_OK) return 1;
    return qs_controller_init(&flight.controller, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains,
                              &limits, &error) == QS_OK
               ? 0
               : 1;
}
