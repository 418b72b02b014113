/* The paper's plant and scenario in C: see paper_plant.h. */
#include "paper_plant.h"

#include <math.h>

paper_state paper_initial_state(void) {
    paper_state s = {
        .pos = {0.5f, 0.5f, 0.0f},
        .att = {0.05f, 0.05f, 0.05f},
        .vel = {0.0f, 0.0f, 0.01f},
        .rate = {0.0f, 0.0f, 0.0f},
    };
    return s;
}

qs_reference paper_helix(float t) {
    const float r = 5.0f, w = 0.5f, phase = 4.0f, z0 = 1.0f, climb = 0.2f;
    const float a = 0.01f, wy = 1.0f;
    const float s = sinf(w * t + phase), c = cosf(w * t + phase);
    const float sy = sinf(wy * t), cy = cosf(wy * t);
    qs_reference ref = {
        .pos = {r * s, r * c, z0 + climb * t},
        .vel = {r * w * c, -r * w * s, climb},
        .acc = {-r * w * w * s, -r * w * w * c, 0.0f},
        .jerk = {-r * w * w * w * c, r * w * w * w * s, 0.0f},
        .snap = {r * w * w * w * w * s, r * w * w * w * w * c, 0.0f},
        .yaw = a * sy,
        .yaw_rate = a * wy * cy,
        .yaw_acc = -a * wy * wy * sy,
    };
    return ref;
}

/* The 12 state variables in the order pos, att, vel, rate. */
enum { N = 12 };

static void to_vector(const paper_state *s, float x[N]) {
    for (int i = 0; i < 3; ++i) {
        x[i] = s->pos[i];
        x[3 + i] = s->att[i];
        x[6 + i] = s->vel[i];
        x[9 + i] = s->rate[i];
    }
}

static void from_vector(const float x[N], paper_state *s) {
    for (int i = 0; i < 3; ++i) {
        s->pos[i] = x[i];
        s->att[i] = x[3 + i];
        s->vel[i] = x[6 + i];
        s->rate[i] = x[9 + i];
    }
}

/* The paper's inputs u1..u4 and the residual rotor speed of the plus
 * mixer that produces them, every rotor unlimited (the paper's ideal
 * actuators): w_i = Omega_i^2 from u1 = b(w1 + w2 + w3 + w4),
 * u2 = b(w4 - w2), u3 = b(w1 - w3), u4 = d(-w1 + w2 - w3 + w4), and
 * Omega = Omega1 - Omega2 + Omega3 - Omega4. */
typedef struct inputs {
    float u[4];
    float omega_r;
} inputs;

static inputs paper_inputs(const qs_params *p, float thrust, const float torque[3]) {
    inputs in = {{thrust, torque[0] / p->arm_length, torque[1] / p->arm_length, torque[2]}, 0.0f};
    const float inv_b = 1.0f / p->thrust_factor, inv_d = 1.0f / p->drag_factor;
    const float odd = (in.u[0] * inv_b - in.u[3] * inv_d) * 0.25f;
    const float even = (in.u[0] * inv_b + in.u[3] * inv_d) * 0.25f;
    const float pitch = in.u[2] * inv_b * 0.5f, roll = in.u[1] * inv_b * 0.5f;
    const float w[4] = {odd + pitch, even - roll, odd - pitch, even + roll};
    float omega[4];
    for (int i = 0; i < 4; ++i) {
        omega[i] = sqrtf(w[i] > 0.0f ? w[i] : 0.0f);
    }
    in.omega_r = omega[0] - omega[1] + omega[2] - omega[3];
    return in;
}

/* The restructured model (the paper's equations, a_i and b_i from the
 * parameters):
 *   phi''   = a1 theta' psi' - a2 theta' Omega - a3 phi' + b1 (u2 + Delta1)
 *   theta'' = a4 phi' psi'   - a5 phi' Omega   - a6 theta' + b2 (u3 + Delta2)
 *   psi''   = a7 phi' theta' - a8 psi' + b3 (u4 + Delta3)
 *   x'' = -a9 x' + ux/m + Delta4, y'' = -a10 y' + uy/m + Delta5,
 *   z'' = -a11 z' + cos(phi) cos(theta) u1/m - g + Delta6
 * with ux = (cos phi sin theta cos psi + sin phi sin psi) u1,
 *      uy = (cos phi sin theta sin psi - sin phi cos psi) u1,
 * a5 = -Jr/Iy (the physical model's sign, see core's Params::coeffs). */
static void derivative(const qs_params *p, const inputs *in, float t, const float x[N],
                       float dx[N]) {
    const float a1 = (p->iy - p->iz) / p->ix, a2 = p->jr / p->ix, a3 = p->k_phi / p->ix;
    const float a4 = (p->iz - p->ix) / p->iy, a5 = -p->jr / p->iy, a6 = p->k_theta / p->iy;
    const float a7 = (p->ix - p->iy) / p->iz, a8 = p->k_psi / p->iz;
    const float a9 = p->k_x / p->mass, a10 = p->k_y / p->mass, a11 = p->k_z / p->mass;
    const float b1 = p->arm_length / p->ix, b2 = p->arm_length / p->iy, b3 = 1.0f / p->iz;
    const float d_att = cosf(t * 0.5f + 0.1f), d_pos = sinf(t + 0.1f);
    const float phi = x[3], theta = x[4], psi = x[5];
    const float vx = x[6], vy = x[7], vz = x[8];
    const float dphi = x[9], dtheta = x[10], dpsi = x[11];
    const float *u = in->u;
    const float om = in->omega_r;
    const float sphi = sinf(phi), cphi = cosf(phi), stheta = sinf(theta), ctheta = cosf(theta);
    const float spsi = sinf(psi), cpsi = cosf(psi);
    const float fx = (cphi * stheta * cpsi + sphi * spsi) * u[0];
    const float fy = (cphi * stheta * spsi - sphi * cpsi) * u[0];
    const float fz = cphi * ctheta * u[0];
    dx[0] = vx;
    dx[1] = vy;
    dx[2] = vz;
    dx[3] = dphi;
    dx[4] = dtheta;
    dx[5] = dpsi;
    dx[6] = -a9 * vx + fx / p->mass + d_pos;
    dx[7] = -a10 * vy + fy / p->mass + d_pos;
    dx[8] = -a11 * vz + fz / p->mass - p->g + d_pos;
    dx[9] = a1 * dtheta * dpsi - a2 * dtheta * om - a3 * dphi + b1 * (u[1] + d_att);
    dx[10] = a4 * dphi * dpsi - a5 * dphi * om - a6 * dtheta + b2 * (u[2] + d_att);
    dx[11] = a7 * dphi * dtheta - a8 * dpsi + b3 * (u[3] + d_att);
}

void paper_plant_step(const qs_params *params, float thrust, const float torque[3],
                      float t, float h, paper_state *state) {
    const inputs in = paper_inputs(params, thrust, torque);
    const float half = h * 0.5f, sixth = h / 6.0f;
    float x[N], k1[N], k2[N], k3[N], k4[N], tmp[N];
    to_vector(state, x);
    derivative(params, &in, t, x, k1);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k1[i] * half;
    derivative(params, &in, t + half, tmp, k2);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k2[i] * half;
    derivative(params, &in, t + half, tmp, k3);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k3[i] * h;
    derivative(params, &in, t + h, tmp, k4);
    for (int i = 0; i < N; ++i) {
        x[i] = x[i] + (k1[i] + (k2[i] + k3[i]) * 2.0f + k4[i]) * sixth;
    }
    from_vector(x, state);
}

qs_measurement paper_measurement(const paper_state *s, qs_attitude attitude) {
    const float phi = s->att[0], theta = s->att[1], psi = s->att[2];
    const float dphi = s->rate[0], dtheta = s->rate[1], dpsi = s->rate[2];
    const float sphi = sinf(phi), cphi = cosf(phi), stheta = sinf(theta), ctheta = cosf(theta);
    /* q = qz(psi) qy(theta) qx(phi), from the half angles. */
    const float hr = 0.5f * phi, hp = 0.5f * theta, hy = 0.5f * psi;
    const float sr = sinf(hr), cr = cosf(hr), sp = sinf(hp), cp = cosf(hp);
    const float sy = sinf(hy), cy = cosf(hy);
    qs_measurement m = {
        .pos = {s->pos[0], s->pos[1], s->pos[2]},
        .vel = {s->vel[0], s->vel[1], s->vel[2]},
        .attitude = attitude,
        .quaternion = {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                       cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy},
        .euler = {phi, theta, psi},
        /* omega = W^-1 * (Euler-angle rates):
         * p = phi' - sin(theta) psi', q = cos(phi) theta' + sin(phi) cos(theta) psi',
         * r = -sin(phi) theta' + cos(phi) cos(theta) psi'. */
        .body_rates = {dphi - stheta * dpsi, cphi * dtheta + sphi * ctheta * dpsi,
                       -sphi * dtheta + cphi * ctheta * dpsi},
    };
    return m;
}
