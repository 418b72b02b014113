/* The paper scenario flown through the C ABI and compared with the Rust
 * f32 runs of the same make run.
 *
 *   fly_paper REFERENCE
 *
 * REFERENCE is the output of `cargo run -p quadsmc-ffi --example
 * paper_reference` (lines "<flight> e_pos t=<s> <m>" and "<flight>
 * estimate <name> <value>"). Each flight here is the reference's flight
 * with the controller behind the ABI (qs_controller_init with the paper's
 * params, gains and limits) and the plant in C (paper_plant.c): Table 3
 * initial state, helix, sinusoidal disturbances, 20 s at 1 kHz, one RK4
 * step per millisecond, all in float.
 *
 * Flights: pc, sbc, bsmc, asmc (qs_step at 1 kHz, Euler angles and gyro
 * rates), pc-two-rate (qs_position_step at 100 Hz, qs_attitude_step at
 * 500 Hz), and pc-quaternion (pc with the attitude as a quaternion,
 * compared with pc). Every |e_pos| at 1, 2, 5, 10, 20 s must agree with
 * Rust's within abs + rel |e|, and every estimate at 20 s (by name) within
 * abs + rel |value|: for PC and SBC the firmware's tolerance (1e-4 m +
 * 1e-3 |e|, crates/quadsmc-core/tests/firmware.rs); for BSMC and ASMC,
 * whose exact sign(s) switches at the control rate, 1e-3 + 2e-2 |x|. A
 * switch flipped by a rounding difference dephases their chattering: the
 * Rust run alone, its plant stepped in f64 instead of f32, moves BSMC's
 * error by 1.4e-4 m at 5 s and 5.5e-4 m at 20 s, as much as the C plant
 * does; a wrong gain moves it by 1e-2 m or more. Prints the table and the
 * worst differences; exits 1 on any disagreement. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "paper_plant.h"
#include "quadsmc.h"

/* An agreement tolerance: |C - Rust| <= abs + rel |Rust|. */
typedef struct tolerance {
    double abs, rel;
} tolerance;

/* The firmware's (firmware.rs), for the continuous controllers. */
static const tolerance SMOOTH = {1e-4, 1e-3};
/* For the controllers that switch sign(s) at the control rate. */
static const tolerance SWITCHING = {1e-3, 2e-2};

enum { REPORTS = 5, MAX_ESTIMATES = 24, MAX_FLIGHTS = 8, NAME_LEN = 32 };
static const int REPORT_AT[REPORTS] = {1000, 2000, 5000, 10000, 20000};

/* One flight's numbers: the errors at REPORT_AT and the final estimates. */
typedef struct flight {
    char name[NAME_LEN];
    double e_pos[REPORTS];
    int n_e;
    char est_name[MAX_ESTIMATES][NAME_LEN];
    double est[MAX_ESTIMATES];
    int n_est;
} flight;

static flight reference[MAX_FLIGHTS];
static int n_reference;

static flight *reference_flight(const char *name, int create) {
    for (int i = 0; i < n_reference; ++i) {
        if (strcmp(reference[i].name, name) == 0) return &reference[i];
    }
    if (!create || n_reference == MAX_FLIGHTS) return NULL;
    flight *f = &reference[n_reference++];
    memset(f, 0, sizeof *f);
    snprintf(f->name, sizeof f->name, "%s", name);
    return f;
}

static int read_reference(const char *path) {
    FILE *file = fopen(path, "r");
    if (!file) {
        perror(path);
        return 0;
    }
    char line[256], name[NAME_LEN], what[NAME_LEN], arg[NAME_LEN];
    double value;
    while (fgets(line, sizeof line, file)) {
        if (sscanf(line, "%31s %31s %31s %lf", name, what, arg, &value) != 4) continue;
        flight *f = reference_flight(name, 1);
        if (!f) break;
        if (strcmp(what, "e_pos") == 0 && f->n_e < REPORTS) {
            f->e_pos[f->n_e++] = value;
        } else if (strcmp(what, "estimate") == 0 && f->n_est < MAX_ESTIMATES) {
            snprintf(f->est_name[f->n_est], NAME_LEN, "%s", arg);
            f->est[f->n_est++] = value;
        }
    }
    fclose(file);
    return n_reference;
}

/* How a flight uses the ABI. */
typedef struct plan {
    const char *name;      /* the flight's name in the output */
    const char *reference; /* the reference flight it is compared with */
    qs_kind kind;
    qs_attitude attitude;
    int two_rate;
    const tolerance *tol;
} plan;

static int fail(const char *what, qs_status status, const qs_error *e) {
    fprintf(stderr, "%s: %s (%s.%s = %g: %s)\n", what, qs_status_name((int)status),
            e->argument, e->field, (double)e->value, e->message);
    return 0;
}

/* Flies `p` and fills `out`; 0 when a call failed. */
static int fly(const plan *p, flight *out) {
    qs_params params;
    qs_gains gains;
    qs_limits limits;
    qs_error e;
    qs_status st;
    if (qs_params_paper(&params) != QS_OK || qs_gains_paper(&gains) != QS_OK) return 0;
    if ((st = qs_limits_for_params(&params, &limits, &e)) != QS_OK) return fail("limits", st, &e);
    static qs_controller controller; /* static storage: zeroed, 8-aligned */
    st = qs_controller_init(&controller, p->kind, QS_MODE_ROBUST, &params, &gains, &limits, &e);
    if (st != QS_OK) return fail("qs_controller_init", st, &e);

    memset(out, 0, sizeof *out);
    snprintf(out->name, sizeof out->name, "%s", p->name);
    paper_state state = paper_initial_state();
    const float dt = 1e-3f;
    const int steps = 20000;
    qs_attitude_setpoint setpoint;
    memset(&setpoint, 0, sizeof setpoint);
    float thrust = params.mass * params.g, torque[3] = {0.0f, 0.0f, 0.0f};
    for (int k = 0; k <= steps; ++k) {
        const float t = (float)k * dt;
        const qs_reference ref = paper_helix(t);
        for (int r = 0; r < REPORTS; ++r) {
            if (k == REPORT_AT[r]) {
                const float ex = state.pos[0] - ref.pos[0], ey = state.pos[1] - ref.pos[1];
                const float ez = state.pos[2] - ref.pos[2];
                out->e_pos[out->n_e++] = sqrtf(ex * ex + ey * ey + ez * ez);
            }
        }
        if (k == steps) break;
        const qs_measurement m = paper_measurement(&state, p->attitude);
        qs_output o;
        if (!p->two_rate) {
            if ((st = qs_step(&controller, &m, &ref, dt, &o, &e)) != QS_OK)
                return fail("qs_step", st, &e);
            thrust = o.thrust;
            memcpy(torque, o.torque, sizeof torque);
        } else {
            if (k % 10 == 0 &&
                (st = qs_position_step(&controller, &m, &ref, 10.0f * dt, &setpoint, &e)) != QS_OK)
                return fail("qs_position_step", st, &e);
            if (k % 2 == 0) {
                if ((st = qs_attitude_step(&controller, &m, &setpoint, 2.0f * dt, &o, &e)) != QS_OK)
                    return fail("qs_attitude_step", st, &e);
                thrust = o.thrust;
                memcpy(torque, o.torque, sizeof torque);
            }
        }
        paper_plant_step(&params, thrust, torque, t, dt, &state);
    }
    uint32_t count = 0;
    if (qs_estimate_count(&controller, &count) != QS_OK || count > MAX_ESTIMATES) return 0;
    for (uint32_t i = 0; i < count; ++i) {
        float value;
        const char *name;
        if ((st = qs_estimate(&controller, i, &value, &name, &e)) != QS_OK)
            return fail("qs_estimate", st, &e);
        snprintf(out->est_name[i], NAME_LEN, "%s", name);
        out->est[i] = value;
    }
    out->n_est = (int)count;
    return 1;
}

static int within(double got, double want, const tolerance *tol, double *worst) {
    const double diff = fabs(got - want);
    if (diff > *worst) *worst = diff;
    return diff <= tol->abs + tol->rel * fabs(want) && !isnan(got);
}

/* Compares a flight with its reference; prints the rows; 1 if they agree. */
static int compare(const flight *c, const flight *rust, const tolerance *tol) {
    int ok = c->n_e == REPORTS && rust->n_e == REPORTS && c->n_est == rust->n_est;
    double worst_e = 0.0, worst_est = 0.0;
    for (int r = 0; r < REPORTS && r < c->n_e && r < rust->n_e; ++r) {
        const int agree = within(c->e_pos[r], rust->e_pos[r], tol, &worst_e);
        printf("%-14s t = %2d s   C %.6f   Rust %.6f   |diff| %.2e m%s\n", c->name,
               REPORT_AT[r] / 1000, c->e_pos[r], rust->e_pos[r], fabs(c->e_pos[r] - rust->e_pos[r]),
               agree ? "" : "   DISAGREES");
        ok &= agree;
    }
    for (int i = 0; i < c->n_est && i < rust->n_est; ++i) {
        const int same_name = strcmp(c->est_name[i], rust->est_name[i]) == 0;
        const int agree = same_name && within(c->est[i], rust->est[i], tol, &worst_est);
        if (!agree) {
            printf("%-14s estimate %s = %.9g, Rust %s = %.9g   DISAGREES\n", c->name,
                   c->est_name[i], c->est[i], rust->est_name[i], rust->est[i]);
        }
        ok &= agree;
    }
    printf("%-14s max |diff|: e_pos %.2e m, %d estimates %.2e (tolerance %.0e + %.0e |x|): %s\n",
           c->name, worst_e, c->n_est, worst_est, tol->abs, tol->rel, ok ? "agrees" : "DISAGREES");
    return ok;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s REFERENCE (the output of the paper_reference example)\n", argv[0]);
        return 2;
    }
    if (!read_reference(argv[1])) {
        fprintf(stderr, "%s: no reference flights\n", argv[1]);
        return 2;
    }
    const plan plans[] = {
        {"pc", "pc", QS_KIND_PC, QS_ATTITUDE_EULER, 0, &SMOOTH},
        {"sbc", "sbc", QS_KIND_SBC, QS_ATTITUDE_EULER, 0, &SMOOTH},
        {"bsmc", "bsmc", QS_KIND_BSMC, QS_ATTITUDE_EULER, 0, &SWITCHING},
        {"asmc", "asmc", QS_KIND_ASMC, QS_ATTITUDE_EULER, 0, &SWITCHING},
        {"se3", "se3", QS_KIND_SE3, QS_ATTITUDE_EULER, 0, &SMOOTH},
        {"pc-two-rate", "pc-two-rate", QS_KIND_PC, QS_ATTITUDE_EULER, 1, &SMOOTH},
        {"pc-quaternion", "pc", QS_KIND_PC, QS_ATTITUDE_QUATERNION, 0, &SMOOTH},
    };
    const int n = (int)(sizeof plans / sizeof plans[0]);
    int passed = 0;
    for (int i = 0; i < n; ++i) {
        const flight *rust = reference_flight(plans[i].reference, 0);
        flight c;
        if (!rust) {
            printf("%s: no reference flight %s\n", plans[i].name, plans[i].reference);
        } else if (!fly(&plans[i], &c)) {
            printf("%s: the flight failed\n", plans[i].name);
        } else {
            passed += compare(&c, rust, plans[i].tol);
        }
    }
    printf("fly_paper: %d passed, %d failed\n", passed, n - passed);
    return passed == n ? 0 : 1;
}
