/* The paper's plant and scenario in C, single precision, for flying the
 * controllers through the C ABI (fly_paper.c): the restructured model of
 * the paper (its equations, as crates/quadsmc-core/src/model/plant.rs
 * writes them, including the gyroscopic residual rotor speed of an ideal
 * plus mixer), one classical RK4 step per control period, the helix
 * reference and the sinusoidal disturbances of Table 3's scenario. Written
 * in C from the paper's equations (with the project's reading of them in
 * shared/DESIGN.md: a5 = -Jr/Iy, Omega from the rotor speeds of an
 * unlimited mixer), sharing no code with the Rust plant: the inputs enter
 * as the body torques the ABI returns, turned back into the paper's
 * u2 = tau_x / l, u3 = tau_y / l, u4 = tau_z. */
#ifndef QUADSMC_TESTS_PAPER_PLANT_H
#define QUADSMC_TESTS_PAPER_PLANT_H

#include "quadsmc.h"

/* The state [x, y, z], [phi, theta, psi], velocities, Euler-angle rates. */
typedef struct paper_state {
    float pos[3];
    float att[3];
    float vel[3];
    float rate[3];
} paper_state;

/* Table 3's initial state: position (0.5, 0.5, 0) m, angles 0.05 rad,
 * velocity (0, 0, 0.01) m/s, at rest in rotation. */
paper_state paper_initial_state(void);

/* The helix x = 5 sin(0.5t + 4), y = 5 cos(0.5t + 4), z = 0.2t + 1,
 * psi = 0.01 sin t, with two derivatives of each. */
qs_reference paper_helix(float t);

/* One RK4 step of length h from time t of the plant of `params` under the
 * collective thrust (N) and body torques (N m), held over the step, with
 * the disturbances Delta1..3 = cos(0.5t + 0.1), Delta4..6 = sin(t + 0.1). */
void paper_plant_step(const qs_params *params, float thrust, const float torque[3],
                      float t, float h, paper_state *state);

/* What the vehicle's sensors give for `state`: position, velocity, the
 * attitude as Euler angles (QS_ATTITUDE_EULER) or as the equivalent unit
 * quaternion (QS_ATTITUDE_QUATERNION), and the gyro's body rates
 * omega = W(phi, theta)^-1 * (Euler-angle rates). */
qs_measurement paper_measurement(const paper_state *state, qs_attitude attitude);

#endif
