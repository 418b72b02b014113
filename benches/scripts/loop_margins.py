"""Phase margins of the sliding-mode cascade's linearised loops on the
Crazyflie, under the former one-σ gain rule and under issue 31's per-loop
bandwidths, with the model's 72 ms motors and with motors twice as slow
(docs/vehicles.md, "Slower motors"):

    .venv/bin/python benches/scripts/loop_margins.py

The loops are those of ``quadsmc_core::tuning::bandwidth``'s criterion:
a channel with rates (c, λ) closes C(s)/s², C = (c + λ)s + cλ, behind the
motor lag 1/(1 + τs) and a zero-order hold e^(−s/(2f)) per loop; the
position loop's x and y also pass the command filter ω_f²/(s + ω_f)² and
the attitude loop closed with its feedforward. This script computes the
phase margin of each whole loop (crossover by bisection on |L| = 1), which
the rule itself does not use: it bounds what the vehicle adds, this
measures what is left. The gains are the rules' outputs for the
Crazyflie at 100/500 Hz (docs/vehicles.md's table; the one-σ rule's are
Table 3 × σ = 0.139).
"""

from __future__ import annotations

import numpy as np

H_ATT, H_POS = 0.5 / 500.0, 0.5 / 100.0

RULES = {
    # (c_att of roll, λ_att, c_pos of y, λ_pos, ω_f): y flies by roll.
    "one σ = 0.139": (15.0 * 0.139, 10.0 * 0.139, 40.0 * 0.139, 1.0 * 0.139, 50.0 * 0.139),
    "per loop (issue 31)": (3.8255, 3.8255, 2.5613, 1.0, 10.6265),
}


def attitude_loop(w: float, c: float, lam: float, tau: float) -> complex:
    s = 1j * w
    return ((c + lam) * s + c * lam) / s**2 * np.exp(-s * H_ATT) / (1.0 + tau * s)


def attitude_closed(w: float, c: float, lam: float, tau: float) -> complex:
    s = 1j * w
    md = np.exp(-s * H_ATT) / (1.0 + tau * s)
    law = (c + lam) * s + c * lam
    return md * (s**2 + law) / (s**2 + md * law)


def position_loop(w: float, rule: tuple, tau: float) -> complex:
    c_att, l_att, c_pos, l_pos, w_f = rule
    s = 1j * w
    nominal = ((c_pos + l_pos) * s + c_pos * l_pos) / s**2
    filt = w_f**2 / (s + w_f) ** 2
    return nominal * filt * attitude_closed(w, c_att, l_att, tau) * np.exp(-s * H_POS)


def margin(loop) -> tuple[float, float]:
    """(crossover rad/s, phase margin deg): 180° + the phase at the
    crossover, the phase taken in (−360°, 0°] (a loop of these forms lags)."""
    lo, hi = 1e-3, 1e3
    for _ in range(200):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if abs(loop(mid)) > 1.0 else (lo, mid)
    phase = np.degrees(np.angle(loop(lo)))
    return lo, 180.0 + (phase if phase <= 0.0 else phase - 360.0)


def main() -> None:
    print("| rule | motors | roll loop: crossover, margin | y position loop: crossover, margin |")
    print("|---|---|---|---|")
    for name, rule in RULES.items():
        for tau in (0.072, 0.144):
            att = margin(lambda w: attitude_loop(w, rule[0], rule[1], tau))
            pos = margin(lambda w: position_loop(w, rule, tau))
            print(f"| {name} | {tau * 1e3:.0f} ms | {att[0]:.2f} rad/s, {att[1]:.1f}° "
                  f"| {pos[0]:.2f} rad/s, {pos[1]:.1f}° |")


if __name__ == "__main__":
    main()
