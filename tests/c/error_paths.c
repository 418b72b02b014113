/* Every error path of the C ABI, called from C: NULL for each pointer
 * argument, misaligned pointers, storage that holds no controller (zeroed
 * and garbage), refused parameters, gains, limits, kinds and modes (with
 * the field and value the error names), unusable numbers (the safe output,
 * the flag, the controller's state unchanged), bad periods, bad flag bits
 * and estimate indices; and the contracts around them: a failed init
 * leaves the storage as it was, a copy is a controller, reset restores
 * the initial state. Exits 1 when a check fails. */
#include <math.h>
#include <stdalign.h>
#include <stdio.h>
#include <string.h>

#include "quadsmc.h"

static int passed, failed;

static void check(int ok, const char *what, int line) {
    if (ok) {
        ++passed;
    } else {
        ++failed;
        printf("FAILED line %d: %s\n", line, what);
    }
}

#define CHECK(cond) check((cond), #cond, __LINE__)

/* The status, and the argument and field the error report names. The
 * report's strings are set to "" first, so that a call which wrote none
 * fails the comparison instead of reading garbage. */
#define CHECK_ERROR(status, want, e, arg, fld)                                 \
    do {                                                                       \
        (e).argument = (e).field = (e).message = (e).other = "";               \
        const qs_status got_ = (status);                                       \
        CHECK(got_ == (want));                                                 \
        if (got_ != (want)) printf("  got %s\n", qs_status_name((int)got_));   \
        CHECK(strcmp((e).argument, (arg)) == 0);                               \
        CHECK(strcmp((e).field, (fld)) == 0);                                  \
    } while (0)

/* Storage with room to misalign a pointer inside it. */
typedef union raw {
    qs_controller controller;
    unsigned char bytes[sizeof(qs_controller) + 16];
} raw;

static qs_params params;
static qs_gains gains;
static qs_limits limits;

/* A measurement at the start of the paper scenario, Euler angles. */
static qs_measurement measurement(void) {
    qs_measurement m = {
        .pos = {0.5f, 0.5f, 0.0f},
        .vel = {0.0f, 0.0f, 0.01f},
        .attitude = QS_ATTITUDE_EULER,
        .quaternion = {1.0f, 0.0f, 0.0f, 0.0f},
        .euler = {0.05f, 0.05f, 0.05f},
        .body_rates = {0.0f, 0.0f, 0.0f},
    };
    return m;
}

/* A setpoint a few centimetres away: no limit acts. */
static qs_reference reference(void) {
    qs_reference r = {
        .pos = {0.6f, 0.45f, 0.1f}, .vel = {0.0f, 0.0f, 0.0f}, .acc = {0.0f, 0.0f, 0.0f},
        .yaw = 0.0f, .yaw_rate = 0.01f, .yaw_acc = 0.0f,
    };
    return r;
}

static qs_status init(qs_controller *c, qs_kind kind) {
    qs_error e;
    return qs_controller_init(c, kind, QS_MODE_ROBUST, &params, &gains, &limits, &e);
}

static void paper_values(void) {
    qs_error e;
    CHECK(qs_params_paper(&params) == QS_OK);
    CHECK(qs_gains_paper(&gains) == QS_OK);
    CHECK(qs_limits_for_params(&params, &limits, &e) == QS_OK);
    CHECK(params.mass == 2.0f && params.arm_length == 0.2f && params.iz == 2.5f);
    CHECK(gains.c_pos[1] == 40.0f && gains.k_s_att[0] == 1.5f);
    CHECK(fabsf(limits.tilt_max - 0.610865238f) < 1e-6f);
    CHECK(limits.thrust_max == 2.0f * params.mass * params.g);
    CHECK(qs_controller_size() == QS_CONTROLLER_SIZE && qs_controller_align() == QS_CONTROLLER_ALIGN);
    CHECK(strcmp(qs_status_name(QS_INVALID_INPUT), "QS_INVALID_INPUT") == 0);
    CHECK(strcmp(qs_status_name(99), "QS_UNKNOWN_STATUS") == 0);

    /* NULL and misaligned outputs of the fill functions. */
    raw buffer;
    void *odd = buffer.bytes + 1;
    CHECK(qs_params_paper(NULL) == QS_NULL_POINTER);
    CHECK(qs_gains_paper(NULL) == QS_NULL_POINTER);
    CHECK(qs_params_paper((qs_params *)odd) == QS_MISALIGNED);
    CHECK(qs_gains_paper((qs_gains *)odd) == QS_MISALIGNED);
    CHECK_ERROR(qs_limits_for_params(NULL, &limits, &e), QS_NULL_POINTER, e, "params", "");
    CHECK_ERROR(qs_limits_for_params(&params, NULL, &e), QS_NULL_POINTER, e, "out", "");
    CHECK_ERROR(qs_limits_for_params(&params, (qs_limits *)odd, &e), QS_MISALIGNED, e, "out", "");
    CHECK(qs_limits_for_params(&params, &limits, (qs_error *)odd) == QS_MISALIGNED);
    qs_params bad = params;
    bad.mass = 0.0f;
    qs_limits untouched = limits;
    CHECK_ERROR(qs_limits_for_params(&bad, &untouched, &e), QS_INVALID_ARGUMENT, e, "params", "mass");
    CHECK(memcmp(&untouched, &limits, sizeof limits) == 0);
}

static void init_errors(void) {
    static qs_controller c;
    qs_error e;
    raw buffer;
    /* 4-aligned, not 8-aligned: what a packed struct or a float buffer gives. */
    qs_controller *misaligned = (qs_controller *)(void *)(buffer.bytes + 4);

    CHECK_ERROR(qs_controller_init(NULL, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &limits, &e),
                QS_NULL_POINTER, e, "controller", "");
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, NULL, &gains, &limits, &e),
                QS_NULL_POINTER, e, "params", "");
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, NULL, &limits, &e),
                QS_NULL_POINTER, e, "gains", "");
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, NULL, &e),
                QS_NULL_POINTER, e, "limits", "");
    CHECK_ERROR(qs_controller_init(misaligned, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &limits, &e),
                QS_MISALIGNED, e, "controller", "");
    CHECK(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &limits,
                             (qs_error *)(void *)(buffer.bytes + 1)) == QS_MISALIGNED);
    /* Without an error report the status alone. */
    CHECK(qs_controller_init(&c, 7, QS_MODE_ROBUST, &params, &gains, &limits, NULL) ==
          QS_INVALID_ARGUMENT);

    CHECK_ERROR(qs_controller_init(&c, 7, QS_MODE_ROBUST, &params, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "kind", "");
    CHECK(e.value == 7.0f);
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, 5, &params, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "mode", "");
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_SBC, QS_MODE_AS_PRINTED, &params, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "mode", "");
    CHECK(qs_controller_init(&c, QS_KIND_PC, QS_MODE_AS_PRINTED, &params, &gains, &limits, &e) == QS_OK);

    /* Parameters: the field, its value and what it must be. */
    qs_params p = params;
    p.mass = 0.0f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &p, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "params", "mass");
    CHECK(e.value == 0.0f && e.index == -1 && strcmp(e.message, "must be > 0") == 0);
    p.mass = NAN;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_SBC, QS_MODE_ROBUST, &p, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "params", "mass");
    CHECK(isnan(e.value) && strcmp(e.message, "must be finite") == 0);
    p = params;
    p.k_theta = -1e-3f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_ASMC, QS_MODE_ROBUST, &p, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "params", "k_theta");
    CHECK(strcmp(e.message, "must be >= 0") == 0);
    p = params;
    p.omega_min = 800.0f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &p, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "params", "omega_max");
    CHECK(strcmp(e.message, "must exceed") == 0 && strcmp(e.other, "omega_min") == 0);
    CHECK(e.value == 700.0f);

    /* Gains: PC's for every kind, k_s for BSMC only. */
    qs_gains g = gains;
    g.c_pos[1] = -1.0f;
    for (qs_kind kind = QS_KIND_PC; kind <= QS_KIND_ASMC; ++kind) {
        CHECK_ERROR(qs_controller_init(&c, kind, QS_MODE_ROBUST, &params, &g, &limits, &e),
                    QS_INVALID_ARGUMENT, e, "gains", "c_pos");
        CHECK(e.index == 1 && e.value == -1.0f);
    }
    g = gains;
    g.filter_omega = INFINITY;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &g, &limits, &e),
                QS_INVALID_ARGUMENT, e, "gains", "filter_omega");
    g = gains;
    g.k_s_att[2] = -0.5f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_BSMC, QS_MODE_ROBUST, &params, &g, &limits, &e),
                QS_INVALID_ARGUMENT, e, "gains", "k_s_att");
    CHECK(e.index == 2 && e.value == -0.5f);
    CHECK(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &g, &limits, &e) == QS_OK);

    /* Limits: torques named in N m, the bound of tilt_max. */
    qs_limits l = limits;
    l.tilt_max = 2.0f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &l, &e),
                QS_INVALID_ARGUMENT, e, "limits", "tilt_max");
    CHECK(strcmp(e.message, "must be below") == 0 && fabs(e.bound - 1.5707963267948966) < 1e-12);
    l = limits;
    l.torque_max[1] = 0.0f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_SBC, QS_MODE_ROBUST, &params, &gains, &l, &e),
                QS_INVALID_ARGUMENT, e, "limits", "torque_max");
    CHECK(e.index == 1 && e.value == 0.0f);
    l = limits;
    l.thrust_min = l.thrust_max;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &l, &e),
                QS_INVALID_ARGUMENT, e, "limits", "thrust_max");
    CHECK(strcmp(e.other, "thrust_min") == 0);

    /* A failed init leaves the storage as it was: still a PC. */
    CHECK(init(&c, QS_KIND_PC) == QS_OK);
    qs_controller before = c;
    p = params;
    p.mass = -2.0f;
    CHECK(qs_controller_init(&c, QS_KIND_SBC, QS_MODE_ROBUST, &p, &gains, &limits, &e) ==
          QS_INVALID_ARGUMENT);
    CHECK(memcmp(&before, &c, sizeof c) == 0);
    uint32_t n = 0;
    CHECK(qs_estimate_count(&c, &n) == QS_OK && n == 24);
}

static void uninitialised(void) {
    static qs_controller zeroed; /* static storage: zero */
    qs_controller garbage;
    memset(&garbage, 0xA5, sizeof garbage);
    qs_controller *storages[2] = {&zeroed, &garbage};
    const qs_measurement m = measurement();
    const qs_reference r = reference();
    for (int i = 0; i < 2; ++i) {
        qs_controller *c = storages[i];
        qs_error e;
        qs_output out;
        memset(&out, 0x5A, sizeof out);
        const qs_output sentinel = out;
        qs_attitude_setpoint sp;
        memset(&sp, 0, sizeof sp);
        uint32_t n = 12345;
        float value = 0.0f;
        const char *name = NULL;
        CHECK_ERROR(qs_step(c, &m, &r, 1e-3f, &out, &e), QS_NOT_INITIALISED, e, "controller", "");
        CHECK(memcmp(&out, &sentinel, sizeof out) == 0);
        CHECK_ERROR(qs_position_step(c, &m, &r, 1e-2f, &sp, &e), QS_NOT_INITIALISED, e, "controller", "");
        CHECK_ERROR(qs_attitude_step(c, &m, &sp, 2e-3f, &out, &e), QS_NOT_INITIALISED, e, "controller", "");
        CHECK_ERROR(qs_set_actuator_saturation(c, 0, &e), QS_NOT_INITIALISED, e, "controller", "");
        CHECK(qs_reset(c) == QS_NOT_INITIALISED);
        CHECK(qs_estimate_count(c, &n) == QS_NOT_INITIALISED && n == 12345);
        CHECK_ERROR(qs_estimate(c, 0, &value, &name, &e), QS_NOT_INITIALISED, e, "controller", "");
        CHECK(name == NULL);
    }
}

static void step_pointers(void) {
    static qs_controller c;
    CHECK(init(&c, QS_KIND_PC) == QS_OK);
    const qs_measurement m = measurement();
    const qs_reference r = reference();
    qs_attitude_setpoint sp;
    qs_output out;
    qs_error e;
    raw buffer;
    void *odd = buffer.bytes + 1;
    qs_controller *c4 = (qs_controller *)(void *)(buffer.bytes + 4);

    CHECK_ERROR(qs_step(NULL, &m, &r, 1e-3f, &out, &e), QS_NULL_POINTER, e, "controller", "");
    CHECK_ERROR(qs_step(&c, NULL, &r, 1e-3f, &out, &e), QS_NULL_POINTER, e, "measurement", "");
    CHECK_ERROR(qs_step(&c, &m, NULL, 1e-3f, &out, &e), QS_NULL_POINTER, e, "reference", "");
    CHECK_ERROR(qs_step(&c, &m, &r, 1e-3f, NULL, &e), QS_NULL_POINTER, e, "out", "");
    CHECK_ERROR(qs_step(c4, &m, &r, 1e-3f, &out, &e), QS_MISALIGNED, e, "controller", "");
    CHECK_ERROR(qs_step(&c, (const qs_measurement *)odd, &r, 1e-3f, &out, &e), QS_MISALIGNED, e,
                "measurement", "");
    CHECK_ERROR(qs_step(&c, &m, (const qs_reference *)odd, 1e-3f, &out, &e), QS_MISALIGNED, e,
                "reference", "");
    CHECK_ERROR(qs_step(&c, &m, &r, 1e-3f, (qs_output *)odd, &e), QS_MISALIGNED, e, "out", "");
    CHECK(qs_step(&c, &m, &r, 1e-3f, &out, (qs_error *)odd) == QS_MISALIGNED);

    CHECK_ERROR(qs_position_step(NULL, &m, &r, 1e-2f, &sp, &e), QS_NULL_POINTER, e, "controller", "");
    CHECK_ERROR(qs_position_step(&c, NULL, &r, 1e-2f, &sp, &e), QS_NULL_POINTER, e, "measurement", "");
    CHECK_ERROR(qs_position_step(&c, &m, NULL, 1e-2f, &sp, &e), QS_NULL_POINTER, e, "reference", "");
    CHECK_ERROR(qs_position_step(&c, &m, &r, 1e-2f, NULL, &e), QS_NULL_POINTER, e, "out", "");
    CHECK_ERROR(qs_position_step(&c, &m, &r, 1e-2f, (qs_attitude_setpoint *)odd, &e), QS_MISALIGNED,
                e, "out", "");
    CHECK(qs_position_step(&c, &m, &r, 1e-2f, &sp, &e) == QS_OK);

    CHECK_ERROR(qs_attitude_step(NULL, &m, &sp, 2e-3f, &out, &e), QS_NULL_POINTER, e, "controller", "");
    CHECK_ERROR(qs_attitude_step(&c, NULL, &sp, 2e-3f, &out, &e), QS_NULL_POINTER, e, "measurement", "");
    CHECK_ERROR(qs_attitude_step(&c, &m, NULL, 2e-3f, &out, &e), QS_NULL_POINTER, e, "setpoint", "");
    CHECK_ERROR(qs_attitude_step(&c, &m, &sp, 2e-3f, NULL, &e), QS_NULL_POINTER, e, "out", "");
    CHECK_ERROR(qs_attitude_step(&c, &m, (const qs_attitude_setpoint *)odd, 2e-3f, &out, &e),
                QS_MISALIGNED, e, "setpoint", "");

    CHECK_ERROR(qs_set_actuator_saturation(NULL, 0, &e), QS_NULL_POINTER, e, "controller", "");
    CHECK(qs_reset(NULL) == QS_NULL_POINTER);
    CHECK(qs_reset(c4) == QS_MISALIGNED);
    uint32_t n;
    float value;
    const char *name;
    CHECK(qs_estimate_count(NULL, &n) == QS_NULL_POINTER);
    CHECK(qs_estimate_count(&c, NULL) == QS_NULL_POINTER);
    CHECK(qs_estimate_count(&c, (uint32_t *)odd) == QS_MISALIGNED);
    CHECK_ERROR(qs_estimate(NULL, 0, &value, &name, &e), QS_NULL_POINTER, e, "controller", "");
    CHECK_ERROR(qs_estimate(&c, 0, NULL, &name, &e), QS_NULL_POINTER, e, "value", "");
    CHECK_ERROR(qs_estimate(&c, 0, &value, NULL, &e), QS_NULL_POINTER, e, "name", "");
    CHECK_ERROR(qs_estimate(&c, 0, (float *)odd, &name, &e), QS_MISALIGNED, e, "value", "");
}

/* A step on unusable numbers: QS_INVALID_INPUT, the safe output, the flag,
 * the field named, and the controller's bytes untouched. */
static void unusable_numbers(void) {
    static qs_controller c;
    CHECK(init(&c, QS_KIND_PC) == QS_OK);
    const float weight = params.mass * params.g;
    const qs_reference r = reference();
    qs_output out;
    qs_error e;
    /* Warm up so that the state is not the initial one. */
    qs_measurement m = measurement();
    for (int k = 0; k < 50; ++k) CHECK(qs_step(&c, &m, &r, 1e-3f, &out, &e) == QS_OK);
    CHECK(!(out.limits & QS_LIMIT_INVALID_INPUT));
    const qs_controller before = c;

    struct {
        qs_measurement m;
        qs_reference r;
        float dt;
        const char *argument, *field;
        int index;
    } cases[14];
    int n = 0;
    for (int i = 0; i < 14; ++i) {
        cases[i].m = measurement();
        cases[i].r = reference();
        cases[i].dt = 1e-3f;
        cases[i].index = -1;
    }
    cases[n].m.pos[0] = NAN, cases[n].argument = "measurement", cases[n].field = "pos", cases[n++].index = 0;
    cases[n].m.vel[2] = INFINITY, cases[n].argument = "measurement", cases[n].field = "vel", cases[n++].index = 2;
    cases[n].m.euler[1] = NAN, cases[n].argument = "measurement", cases[n].field = "euler", cases[n++].index = 1;
    cases[n].m.body_rates[0] = 2e6f, cases[n].argument = "measurement", cases[n].field = "body_rates", cases[n++].index = 0;
    /* Pitch at 90 degrees: the Euler-angle rates of a yaw rate blow up,
     * roll's first (the index names the Euler rate). */
    cases[n].m.euler[1] = 1.57079633f, cases[n].m.body_rates[2] = 1.0f;
    cases[n].argument = "measurement", cases[n].field = "body_rates", cases[n++].index = 0;
    cases[n].m.attitude = QS_ATTITUDE_QUATERNION, cases[n].m.quaternion[0] = 1.1f;
    cases[n].argument = "measurement", cases[n++].field = "quaternion";
    cases[n].r.yaw = NAN, cases[n].argument = "reference", cases[n++].field = "yaw";
    cases[n].r.acc[1] = -INFINITY, cases[n].argument = "reference", cases[n].field = "acc", cases[n++].index = 1;
    /* The jerk and the snap, which PC does not read, are checked alike. */
    cases[n].r.jerk[0] = NAN, cases[n].argument = "reference", cases[n].field = "jerk", cases[n++].index = 0;
    cases[n].r.snap[2] = 3e6f, cases[n].argument = "reference", cases[n].field = "snap", cases[n++].index = 2;
    cases[n].dt = 0.0f, cases[n].argument = "dt", cases[n++].field = "";
    cases[n].dt = -1e-3f, cases[n].argument = "dt", cases[n++].field = "";
    cases[n].dt = NAN, cases[n].argument = "dt", cases[n++].field = "";
    cases[n].dt = 2.0f, cases[n].argument = "dt", cases[n++].field = "";
    for (int i = 0; i < n; ++i) {
        memset(&out, 0x5A, sizeof out);
        CHECK_ERROR(qs_step(&c, &cases[i].m, &cases[i].r, cases[i].dt, &out, &e), QS_INVALID_INPUT, e,
                    cases[i].argument, cases[i].field);
        CHECK(e.index == cases[i].index);
        CHECK(out.thrust == weight && out.torque[0] == 0.0f && out.torque[1] == 0.0f &&
              out.torque[2] == 0.0f);
        CHECK(out.attitude_ref[0] == 0.0f && out.attitude_ref[1] == 0.0f);
        CHECK(out.limits == QS_LIMIT_INVALID_INPUT);
        CHECK(memcmp(&before, &c, sizeof c) == 0);
    }
    /* Without an error report: the status and the safe output alone. */
    CHECK(qs_step(&c, &cases[0].m, &cases[0].r, 1e-3f, &out, NULL) == QS_INVALID_INPUT);
    CHECK(out.limits == QS_LIMIT_INVALID_INPUT && memcmp(&before, &c, sizeof c) == 0);
    CHECK(qs_step(&c, &cases[5].m, &cases[5].r, 1e-3f, &out, &e) == QS_INVALID_INPUT);
    CHECK(fabsf(e.value - 1.1f) < 1e-6f); /* a bad quaternion's value is its norm */

    /* Two rates: the safe setpoint holds the measured yaw; the attitude
     * loop flies it with QS_OK and carries the flag. */
    qs_attitude_setpoint sp;
    qs_measurement bad = measurement();
    bad.pos[2] = NAN;
    CHECK_ERROR(qs_position_step(&c, &bad, &r, 1e-2f, &sp, &e), QS_INVALID_INPUT, e, "measurement", "pos");
    CHECK(sp.thrust == weight && sp.attitude[0] == 0.0f && sp.attitude[1] == 0.0f);
    CHECK(sp.attitude[2] == 0.05f && sp.yaw_rate == 0.0f && sp.limits == QS_LIMIT_INVALID_INPUT);
    CHECK(memcmp(&before, &c, sizeof c) == 0);
    m = measurement();
    CHECK(qs_attitude_step(&c, &m, &sp, 2e-3f, &out, &e) == QS_OK);
    CHECK(out.thrust == weight && (out.limits & QS_LIMIT_INVALID_INPUT));
    CHECK(memcmp(&before, &c, sizeof c) != 0); /* the attitude loop advanced */

    /* Each loop checks every number given, also those its control law
     * does not read (the attitude loop: position, velocity, s_pos; the
     * robust position loop: the attitude and the rates), and refuses those
     * it does read (the setpoint's thrust) alike: the field named, the
     * safe output, the controller's bytes untouched. */
    {
        static qs_controller probe;
        probe = c;
        const qs_controller kept = probe;
        qs_attitude_setpoint good;
        qs_controller scratch = c;
        CHECK(qs_position_step(&scratch, &m, &r, 1e-2f, &good, &e) == QS_OK);
        struct {
            qs_measurement m;
            qs_attitude_setpoint sp;
            const char *argument, *field;
        } loop_cases[4];
        for (int i = 0; i < 4; ++i) loop_cases[i].m = measurement(), loop_cases[i].sp = good;
        loop_cases[0].m.pos[1] = NAN, loop_cases[0].argument = "measurement", loop_cases[0].field = "pos";
        loop_cases[1].m.vel[0] = INFINITY, loop_cases[1].argument = "measurement", loop_cases[1].field = "vel";
        loop_cases[2].sp.s_pos[2] = NAN, loop_cases[2].argument = "setpoint", loop_cases[2].field = "s_pos";
        loop_cases[3].sp.thrust = NAN, loop_cases[3].argument = "setpoint", loop_cases[3].field = "thrust";
        for (int i = 0; i < 4; ++i) {
            memset(&out, 0x5A, sizeof out);
            CHECK_ERROR(qs_attitude_step(&probe, &loop_cases[i].m, &loop_cases[i].sp, 2e-3f, &out, &e),
                        QS_INVALID_INPUT, e, loop_cases[i].argument, loop_cases[i].field);
            CHECK(out.thrust == weight && out.torque[0] == 0.0f && out.limits == QS_LIMIT_INVALID_INPUT);
            CHECK(memcmp(&kept, &probe, sizeof probe) == 0);
        }
        qs_measurement unread = measurement();
        unread.euler[0] = NAN;
        CHECK_ERROR(qs_position_step(&probe, &unread, &r, 1e-2f, &sp, &e), QS_INVALID_INPUT, e,
                    "measurement", "euler");
        CHECK(sp.attitude[2] == 0.0f && sp.limits == QS_LIMIT_INVALID_INPUT);
        unread = measurement();
        unread.body_rates[1] = -INFINITY;
        CHECK_ERROR(qs_position_step(&probe, &unread, &r, 1e-2f, &sp, &e), QS_INVALID_INPUT, e,
                    "measurement", "body_rates");
        CHECK(e.index == 1 && sp.attitude[2] == 0.05f);
        CHECK(memcmp(&kept, &probe, sizeof probe) == 0);
    }

    /* Refused arguments of a step write nothing. */
    memset(&out, 0x5A, sizeof out);
    const qs_output sentinel = out;
    m.attitude = 9;
    CHECK_ERROR(qs_step(&c, &m, &r, 1e-3f, &out, &e), QS_INVALID_ARGUMENT, e, "measurement", "attitude");
    CHECK(memcmp(&out, &sentinel, sizeof out) == 0);
    /* ... even with unusable numbers beside them. */
    CHECK(qs_step(&c, &m, &r, NAN, &out, &e) == QS_INVALID_ARGUMENT);
    m = measurement();
    sp.limits = 1u << 20;
    CHECK_ERROR(qs_attitude_step(&c, &m, &sp, 2e-3f, &out, &e), QS_INVALID_ARGUMENT, e, "setpoint", "limits");
    CHECK(memcmp(&out, &sentinel, sizeof out) == 0);
}

static void saturation_and_estimates(void) {
    static qs_controller pc, sbc, asmc;
    CHECK(init(&pc, QS_KIND_PC) == QS_OK);
    CHECK(init(&sbc, QS_KIND_SBC) == QS_OK);
    CHECK(init(&asmc, QS_KIND_ASMC) == QS_OK);
    const qs_measurement m = measurement();
    const qs_reference r = reference();
    qs_output out;
    qs_error e;

    CHECK_ERROR(qs_set_actuator_saturation(&pc, 1u << 4, &e), QS_INVALID_ARGUMENT, e, "saturation", "");
    CHECK(e.value == 16.0f);
    /* Saturated actuators freeze the adaptation, and the output says so. */
    qs_controller frozen = pc;
    const uint32_t all = QS_SATURATION_ROLL | QS_SATURATION_PITCH | QS_SATURATION_YAW |
                         QS_SATURATION_THRUST;
    CHECK(qs_set_actuator_saturation(&frozen, all, &e) == QS_OK);
    CHECK(qs_step(&frozen, &m, &r, 1e-3f, &out, &e) == QS_OK);
    CHECK(out.limits & QS_LIMIT_ADAPTATION_FROZEN);
    CHECK(qs_step(&pc, &m, &r, 1e-3f, &out, &e) == QS_OK);
    CHECK(!(out.limits & QS_LIMIT_ADAPTATION_FROZEN));
    float adapted, held;
    const char *name;
    CHECK(qs_estimate(&pc, 12, &adapted, &name, &e) == QS_OK && strcmp(name, "delta1_hat") == 0);
    CHECK(qs_estimate(&frozen, 12, &held, &name, &e) == QS_OK);
    CHECK(held == 0.0f && adapted != 0.0f);
    CHECK(qs_set_actuator_saturation(&frozen, 0, &e) == QS_OK);
    CHECK(qs_step(&frozen, &m, &r, 1e-3f, &out, &e) == QS_OK);
    CHECK(!(out.limits & QS_LIMIT_ADAPTATION_FROZEN));
    CHECK(qs_set_actuator_saturation(&sbc, all, &e) == QS_OK); /* accepted, ignored */

    /* Counts, names, indices. */
    uint32_t n;
    float value;
    CHECK(qs_estimate_count(&pc, &n) == QS_OK && n == 24);
    CHECK(qs_estimate(&pc, 0, &value, &name, &e) == QS_OK && strcmp(name, "d1_phi") == 0);
    CHECK(qs_estimate(&pc, 23, &value, &name, &e) == QS_OK && strcmp(name, "mu_z_hat") == 0);
    name = NULL;
    value = -1.0f;
    CHECK_ERROR(qs_estimate(&pc, 24, &value, &name, &e), QS_INVALID_ARGUMENT, e, "index", "");
    CHECK(e.value == 24.0f && name == NULL && value == -1.0f);
    CHECK(qs_estimate(&pc, 0xFFFFFFFFu, &value, &name, &e) == QS_INVALID_ARGUMENT);
    CHECK(qs_estimate_count(&sbc, &n) == QS_OK && n == 0);
    CHECK(qs_estimate(&sbc, 0, &value, &name, &e) == QS_INVALID_ARGUMENT);
    CHECK(qs_estimate_count(&asmc, &n) == QS_OK && n == 6);
    CHECK(qs_estimate(&asmc, 0, &value, &name, &e) == QS_OK && strcmp(name, "k_x_hat") == 0);
    CHECK(qs_estimate(&asmc, 5, &value, &name, &e) == QS_OK && strcmp(name, "k_psi_hat") == 0);
    CHECK(qs_estimate(&asmc, 6, &value, &name, &e) == QS_INVALID_ARGUMENT);
}

/* A copy is a controller; reset restores the state after init. */
static void copies_and_reset(void) {
    static qs_controller a, fresh;
    CHECK(init(&a, QS_KIND_PC) == QS_OK);
    fresh = a;
    const qs_measurement m = measurement();
    const qs_reference r = reference();
    qs_output out_a, out_b;
    qs_error e;
    for (int k = 0; k < 100; ++k) CHECK(qs_step(&a, &m, &r, 1e-3f, &out_a, &e) == QS_OK);
    qs_controller b = a;
    CHECK(qs_step(&a, &m, &r, 1e-3f, &out_a, &e) == QS_OK);
    CHECK(qs_step(&b, &m, &r, 1e-3f, &out_b, &e) == QS_OK);
    CHECK(memcmp(&out_a, &out_b, sizeof out_a) == 0);

    CHECK(qs_reset(&a) == QS_OK);
    CHECK(qs_step(&a, &m, &r, 1e-3f, &out_a, &e) == QS_OK);
    CHECK(qs_step(&fresh, &m, &r, 1e-3f, &out_b, &e) == QS_OK);
    CHECK(memcmp(&out_a, &out_b, sizeof out_a) == 0);
    uint32_t n;
    CHECK(qs_estimate_count(&a, &n) == QS_OK);
    for (uint32_t i = 0; i < n; ++i) {
        float va, vb;
        const char *name;
        CHECK(qs_estimate(&a, i, &va, &name, &e) == QS_OK);
        CHECK(qs_estimate(&fresh, i, &vb, &name, &e) == QS_OK);
        CHECK(va == vb);
    }
}

/* A controller by the gain rule for a vehicle: the presets, its errors,
 * and steps of each kind on a Crazyflie that stay within its rotors'
 * thrust and give finite torques. */
static void vehicles(void) {
    static qs_controller c;
    qs_error e;
    qs_vehicle cf, bad;
    raw buffer;
    CHECK(qs_vehicle_crazyflie(&cf) == QS_OK);
    CHECK(cf.frame == QS_FRAME_X && cf.tau_up > 0.0f && cf.params.mass < 0.1f);
    CHECK(qs_vehicle_crazyflie(NULL) == QS_NULL_POINTER);
    CHECK(qs_vehicle_x500((qs_vehicle *)(void *)(buffer.bytes + 1)) == QS_MISALIGNED);
    CHECK_ERROR(qs_controller_init_for_vehicle(NULL, QS_KIND_PC, QS_MODE_ROBUST, &cf, 100.0f, 500.0f, &e),
                QS_NULL_POINTER, e, "controller", "");
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, NULL, 100.0f, 500.0f, &e),
                QS_NULL_POINTER, e, "vehicle", "");
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, 9, QS_MODE_ROBUST, &cf, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "kind", "");
    bad = cf;
    bad.frame = 5;
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "vehicle", "frame");
    bad = cf;
    bad.tau_down = -0.01f;
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "vehicle", "tau_down");
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &cf, NAN, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "position_rate_hz", "");
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &cf, 100.0f, 0.0f, &e),
                QS_INVALID_ARGUMENT, e, "attitude_rate_hz", "");
    bad = cf;
    bad.params.omega_max = cf.params.omega_max / 4.0f;
    CHECK(qs_controller_init_for_vehicle(&c, QS_KIND_ASMC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e) ==
          QS_INVALID_ARGUMENT);
    CHECK(strcmp(e.field, "omega_max") == 0);

    for (qs_kind kind = QS_KIND_PC; kind <= QS_KIND_PX4; ++kind) {
        CHECK(qs_controller_init_for_vehicle(&c, kind, QS_MODE_ROBUST, &cf, 100.0f, 500.0f, &e) == QS_OK);
        qs_measurement m = measurement();
        qs_reference r = reference();
        qs_attitude_setpoint sp;
        qs_output out;
        CHECK(qs_position_step(&c, &m, &r, 0.01f, &sp, &e) == QS_OK);
        CHECK(qs_attitude_step(&c, &m, &sp, 0.002f, &out, &e) == QS_OK);
        /* The rotors' most thrust, 4 b Ω_max². */
        const float most = 4.0f * cf.params.thrust_factor * cf.params.omega_max * cf.params.omega_max;
        CHECK(out.thrust > 0.0f && out.thrust <= most * 1.0001f);
        CHECK(isfinite(out.torque[0]) && isfinite(out.torque[1]) && isfinite(out.torque[2]));
    }
}

/* Issue 28 through the ABI: angles a turn off measure as the same
 * attitude; a caller's setpoint is held or refused; no QS_OK with a
 * number that is not finite; construction refuses what would overflow,
 * and every refusal names the argument and field that were given. */
static void issue_28(void) {
    static qs_controller a, b, printed, c;
    qs_error e;
    const qs_reference r = reference();
    qs_output out_a, out_b;

    /* 1. Roll -0.05 rad and 2 pi - 0.05: the same torques (were 43.1 and
     *    -1 135 N m). */
    CHECK(init(&a, QS_KIND_PC) == QS_OK && init(&b, QS_KIND_PC) == QS_OK);
    qs_measurement m = measurement();
    m.euler[0] = -0.05f;
    qs_measurement turned = m;
    turned.euler[0] = 6.28318531f - 0.05f;
    CHECK(qs_step(&a, &m, &r, 1e-3f, &out_a, &e) == QS_OK);
    CHECK(qs_step(&b, &turned, &r, 1e-3f, &out_b, &e) == QS_OK);
    CHECK(out_a.torque[0] > 0.0f && fabsf(out_a.torque[0] - out_b.torque[0]) < 1e-3f * fabsf(out_a.torque[0]));

    /* 2. The attitude loop holds a setpoint: 1e6 N to thrust_max with the
     *    bit; -1000 N and a setpoint never written are refused. */
    qs_attitude_setpoint sp;
    m = measurement();
    CHECK(qs_position_step(&a, &m, &r, 1e-2f, &sp, &e) == QS_OK);
    qs_attitude_setpoint high = sp;
    high.thrust = 1e6f;
    CHECK(qs_attitude_step(&a, &m, &high, 2e-3f, &out_a, &e) == QS_OK);
    CHECK(out_a.thrust == limits.thrust_max && (out_a.limits & QS_LIMIT_THRUST));
    qs_attitude_setpoint low = sp;
    low.thrust = -1000.0f;
    CHECK_ERROR(qs_attitude_step(&a, &m, &low, 2e-3f, &out_a, &e), QS_INVALID_INPUT, e, "setpoint", "thrust");
    const qs_attitude_setpoint never = {0};
    CHECK_ERROR(qs_attitude_step(&a, &m, &never, 2e-3f, &out_a, &e), QS_INVALID_INPUT, e, "setpoint", "thrust");
    CHECK(out_a.thrust == params.mass * params.g && (out_a.limits & QS_LIMIT_INVALID_INPUT));

    /* 3. As printed, position and reference 2e6 m apart across y: the laws
     *    give NaN (an arcsin past 1), which is refused, not returned with
     *    QS_OK. (Apart along z they give a finite thrust of -4.86e19 N:
     *    as printed, with no limit.) */
    CHECK(qs_controller_init(&printed, QS_KIND_PC, QS_MODE_AS_PRINTED, &params, &gains, &limits, &e) == QS_OK);
    qs_measurement far = measurement();
    far.pos[1] = 1e6f;
    qs_reference other = reference();
    other.pos[1] = -1e6f;
    CHECK_ERROR(qs_step(&printed, &far, &other, 1e-3f, &out_a, &e), QS_INVALID_INPUT, e, "controller", "");
    CHECK(isfinite(out_a.thrust) && isfinite(out_a.torque[0]) && isfinite(out_a.torque[1]));
    CHECK(out_a.thrust == params.mass * params.g);
    /* ... and what would overflow is refused at init, with its bound. */
    qs_params heavy = params;
    heavy.mass = 1e19f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_AS_PRINTED, &heavy, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "params", "mass");
    CHECK(strcmp(e.message, "must be <=") == 0 && e.bound == 1000.0);
    qs_params strong = params;
    strong.g = 1e30f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &strong, &gains, &limits, &e),
                QS_INVALID_ARGUMENT, e, "params", "g");
    qs_gains fast = gains;
    fast.filter_omega = 1e30f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_ASMC, QS_MODE_ROBUST, &params, &fast, &limits, &e),
                QS_INVALID_ARGUMENT, e, "gains", "filter_omega");
    CHECK(e.bound == 1e6);

    /* 11. Refusals name what was given. */
    qs_vehicle cf, bad;
    CHECK(qs_vehicle_crazyflie(&cf) == QS_OK);
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &cf, 1e-30f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "position_rate_hz", "");
    CHECK(strcmp(e.message, "must be >=") == 0 && e.bound == 1.0);
    bad = cf;
    bad.tau_up = 1e30f;
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "vehicle", "tau_up");
    bad = cf;
    bad.params.omega_max = 3e38f;
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "vehicle.params", "omega_max");
    bad = cf;
    bad.params.mass = 1e30f;
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "vehicle.params", "mass");
    CHECK(strcmp(e.message, "must be <=") == 0);
    bad = cf;
    bad.params.omega_max = cf.params.omega_max / 4.0f; /* cannot lift it */
    CHECK_ERROR(qs_controller_init_for_vehicle(&c, QS_KIND_PC, QS_MODE_ROBUST, &bad, 100.0f, 500.0f, &e),
                QS_INVALID_ARGUMENT, e, "vehicle.params", "omega_max");
    CHECK(strcmp(e.message, "must exceed") == 0 && strcmp(e.other, "hover_speed") == 0);
    qs_limits huge = limits;
    huge.torque_max[0] = 3e38f;
    CHECK_ERROR(qs_controller_init(&c, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &huge, &e),
                QS_INVALID_ARGUMENT, e, "limits", "torque_max");
    CHECK(e.index == 0 && e.value == 3e38f && strcmp(e.message, "must be <=") == 0);
    CHECK(fabs(e.bound - 1e6 * params.arm_length) < 1.0);
    m = measurement();
    m.euler[0] = 0.78539816f, m.euler[1] = 0.0f;
    m.body_rates[1] = 1e6f, m.body_rates[2] = 1e6f;
    CHECK_ERROR(qs_step(&a, &m, &r, 1e-3f, &out_a, &e), QS_INVALID_INPUT, e, "measurement", "body_rates");
    CHECK(e.index == 2 && e.value > 1.4e6f);
}

/* SE3's and PX4's own gains, set by name on a built controller; every
 * refusal names what was refused and leaves the controller as it was. */
static void own_gains(void) {
    qs_controller se3, pc, px4, before;
    qs_error e;
    CHECK(init(&se3, QS_KIND_SE3) == QS_OK);
    CHECK(init(&pc, QS_KIND_PC) == QS_OK);
    CHECK(init(&px4, QS_KIND_PX4) == QS_OK);
    const qs_measurement m = measurement();
    qs_reference r = reference();
    r.jerk[0] = 2.0f; /* SE3's rate feed-forward reads it unless k_ff = 0 */
    qs_output stock, soft;
    qs_controller fresh = se3;
    CHECK(qs_step(&fresh, &m, &r, 1e-3f, &stock, &e) == QS_OK);
    const float kp[3] = {1.0f, 1.0f, 1.0f}, zero = 0.0f;
    CHECK(qs_controller_set_gain(&se3, "kp_pos", kp, 3, &e) == QS_OK);
    CHECK(qs_controller_set_gain(&se3, "k_ff", &zero, 1, &e) == QS_OK);
    fresh = se3;
    CHECK(qs_step(&fresh, &m, &r, 1e-3f, &soft, &e) == QS_OK);
    /* A softer position loop asks for less tilt toward the setpoint. */
    CHECK(fabsf(soft.attitude_ref[0]) < fabsf(stock.attitude_ref[0]) ||
          fabsf(soft.attitude_ref[1]) < fabsf(stock.attitude_ref[1]));
    const float rate_p = 0.2f;
    CHECK(qs_controller_set_gain(&px4, "mc_rollrate_p", &rate_p, 1, &e) == QS_OK);

    before = se3;
    const float two = 2.0f, one[3] = {1.0f, -1.0f, 1.0f};
    CHECK_ERROR(qs_controller_set_gain(&se3, "mc_rollrate_p", &rate_p, 1, &e), QS_INVALID_ARGUMENT, e,
                "name", "");
    CHECK_ERROR(qs_controller_set_gain(&se3, "kp_pos", kp, 1, &e), QS_INVALID_ARGUMENT, e, "count", "");
    CHECK(e.value == 1.0f);
    CHECK_ERROR(qs_controller_set_gain(&se3, "k_ff", kp, 2, &e), QS_INVALID_ARGUMENT, e, "count", "");
    CHECK_ERROR(qs_controller_set_gain(&se3, "k_ff", &two, 1, &e), QS_INVALID_ARGUMENT, e, "gains", "k_ff");
    CHECK(e.value == 2.0f);
    CHECK_ERROR(qs_controller_set_gain(&se3, "kp_pos", one, 3, &e), QS_INVALID_ARGUMENT, e, "gains", "kp_pos");
    CHECK(e.index == 1 && e.value == -1.0f);
    CHECK_ERROR(qs_controller_set_gain(&se3, NULL, kp, 3, &e), QS_NULL_POINTER, e, "name", "");
    CHECK_ERROR(qs_controller_set_gain(&se3, "kp_pos", NULL, 3, &e), QS_NULL_POINTER, e, "values", "");
    CHECK(memcmp(&before, &se3, sizeof se3) == 0);
    before = pc;
    CHECK_ERROR(qs_controller_set_gain(&pc, "kp_pos", kp, 3, &e), QS_INVALID_ARGUMENT, e, "controller", "");
    CHECK(e.value == (float)QS_KIND_PC);
    CHECK(memcmp(&before, &pc, sizeof pc) == 0);
    qs_controller never;
    memset(&never, 0, sizeof never);
    CHECK(qs_controller_set_gain(&never, "k_ff", &zero, 1, &e) == QS_NOT_INITIALISED);
}

int main(void) {
    CHECK(alignof(qs_controller) == QS_CONTROLLER_ALIGN);
    paper_values();
    init_errors();
    uninitialised();
    step_pointers();
    unusable_numbers();
    saturation_and_estimates();
    copies_and_reset();
    vehicles();
    issue_28();
    own_gains();
    printf("error_paths: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
