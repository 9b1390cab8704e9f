"""The transport simulator's step as a compiled loop (numba), for planning speed.

One kernel for every team size (:func:`advance_team_kernel`); with two robots it gives the numbers
the case study always had, bit for bit (a separate two-robot kernel was checked equal to it on
random states and then removed; it was 2 % faster).

The numpy implementation in :mod:`domains.collaborative_transport.simulator` is the
reference; this kernel computes the same numbers state by state (the tests check that
the two agree to 1e-12) and is what the simulator uses when numba is installed, unless
``EGTA_NO_NUMBA=1``. A replan advances 4 to 64 states 15 steps in sequence; numpy spends
~220 µs a step on call overhead at those sizes, the kernel well under 1 µs per state-step.
"""

from __future__ import annotations

import math

import numpy as np

from egta_core.jit import COMPILED, njit

#: Whether the kernel is compiled (numba installed and not disabled by ``EGTA_NO_NUMBA``).
AVAILABLE = COMPILED

#: Order of the scalar parameters in the array the kernel receives; then :data:`PER_ROBOT`.
PARAMETER_ORDER = (
    "dt",
    "rod_length",
    "rod_mass",
    "rod_drag",
    "rod_angular_drag",
    "goal_x",
    "goal_y",
    "goal_radius",
    "human1_goal_x",
    "human1_goal_y",
    "human2_goal_x",
    "human2_goal_y",
    "human3_goal_x",
    "human3_goal_y",
    "humans",
    "human_attraction",
    "human_repulsion",
    "human_damping",
    "human_max_speed",
    "goal_gain",
    "velocity_damping",
    "orientation_gain",
    "orientation_damping",
    "avoidance_gain",
    "avoidance_radius",
    "weight_distance",
    "beta",
    "min_distance",
    "load_scaling",
    "yield_slowdown",
    "yield_radius",
    "detour_gain",
)
#: Scaled by the team's load factor (:attr:`TransportParameters.load_factor`) before the kernel sees them.
SCALED = ("rod_mass", "rod_drag", "rod_angular_drag")
#: Per-robot parameters, robot 1's then robot 2's, after :data:`PARAMETER_ORDER` (the kernel takes the team's arrays).
PER_ROBOT = ("max_force", "time_cost", "proximity_cost", "control_cost")


def parameter_array(parameters) -> np.ndarray:
    """The parameters as the kernel's float array."""
    factor = parameters.load_factor
    values = [float(getattr(parameters, n)) * (factor if n in SCALED else 1.0) for n in PARAMETER_ORDER]
    for name in PER_ROBOT:
        values += [float(v) for v in parameters.robot(name)]
    return np.array(values)


@njit(cache=True, fastmath=False)
def advance_team_kernel(
    states, roles, steps, p, offsets, shares, fmax, weights, noise, noise_scale
):  # pragma: no cover
    """``steps`` steps of every state for ``N`` robots at ``offsets`` along the rod (the numpy reference's step).

    ``roles (B, N)`` holds each robot's control law (:data:`~.parameters.ROLE_LIBRARY` index: 0 leader,
    1 follower, 2 yield, 3 detour). ``shares`` is each robot's share of the levelling force in units of
    torque / half, ``fmax`` each robot's force limit and ``weights (3, N)`` each robot's cost weights;
    ``noise (H, 3, 2)`` is the humans' acceleration noise by clock, ``noise_scale`` 0 skips it (the
    noise-free numbers).
    """
    dt = p[0]
    length = p[1]
    mass = p[2]
    drag = p[3]
    angular_drag = p[4]
    goal_x = p[5]
    goal_y = p[6]
    goal_radius = p[7]
    hgx = np.array([p[8], p[10], p[12]])
    hgy = np.array([p[9], p[11], p[13]])
    nh = int(p[14])
    attract = p[15]
    repel = p[16]
    hdamp = p[17]
    hmax = p[18]
    goal_gain = p[19]
    vdamp = p[20]
    ogain = p[21]
    odamp = p[22]
    again = p[23]
    aradius = p[24]
    wdist = p[25]
    beta = p[26]
    dmin = p[27]
    ends_repel = p[28] > 0.5  # a load sized for the team: only the rod's two ends repel the humans
    yslow = p[29]
    yradius = p[30]
    dgain = p[31]
    n = offsets.shape[0]
    half = length / 2.0
    inertia = mass * length * length / 12.0
    out = states.copy()
    total = np.zeros((states.shape[0], n))
    px = np.empty(n)
    py = np.empty(n)
    ux = np.empty(n)
    uy = np.empty(n)
    hx = np.empty(3)
    hy = np.empty(3)
    for b in range(states.shape[0]):
        s = out[b]
        for _ in range(steps):
            if s[18] > 0.5:
                break
            c = math.cos(s[4])
            sn = math.sin(s[4])
            omega = s[5]
            angle = math.atan2(sn, c)
            torque_o = -ogain * angle - odamp * omega
            for h in range(nh):
                hx[h] = s[6 + 4 * h]
                hy[h] = s[7 + 4 * h]
            for i in range(n):
                px[i] = s[0] + offsets[i] * c
                py[i] = s[1] + offsets[i] * sn
            # least distance from the rod segment (robot 1 to robot N) to a human
            abx = px[n - 1] - px[0]
            aby = py[n - 1] - py[0]
            dh = 1e300
            for h in range(nh):
                rx = hx[h] - px[0]
                ry = hy[h] - py[0]
                t = min(max((rx * abx + ry * aby) / (length * length), 0.0), 1.0)
                qx = hx[h] - (px[0] + t * abx)
                qy = hy[h] - (py[0] + t * aby)
                dh = min(dh, math.sqrt(qx * qx + qy * qy))
            slow = min(max(dh / yradius, yslow), 1.0)  # the yield role's goal scale
            for i in range(n):
                vx = s[2] + omega * offsets[i] * (-sn)
                vy = s[3] + omega * offsets[i] * c
                tgx = goal_x + offsets[i] - px[i]
                tgy = goal_y - py[i]
                dist = math.sqrt(tgx * tgx + tgy * tgy)
                scale = goal_gain / max(dist, 0.5)
                ugx = scale * tgx - vdamp * vx
                ugy = scale * tgy - vdamp * vy
                uox = (torque_o / half) * shares[i] * (-sn)
                uoy = (torque_o / half) * shares[i] * c
                uax = 0.0
                uay = 0.0
                for h in range(nh):
                    ax = px[i] - hx[h]
                    ay = py[i] - hy[h]
                    gap = max(math.sqrt(ax * ax + ay * ay), 1e-6)
                    push = max(1.0 / gap - 1.0 / aradius, 0.0) / gap
                    uax += push * ax
                    uay += push * ay
                uax *= again
                uay *= again
                w = min(max(1.0 - dist / wdist, 0.0), 1.0)
                lx = (1 - w) * ugx + w * uox + uax
                ly = (1 - w) * ugy + w * uoy + uay
                law = roles[b, i]
                if law == 0:
                    fx, fy = lx, ly
                elif law == 1:
                    fx = w * beta * lx + (1 - w) * uox + uax
                    fy = w * beta * ly + (1 - w) * uoy + uay
                elif law == 2:  # yield: the leader's law with its goal push slowed near a human
                    fx = (1 - w) * slow * ugx + w * uox + uax
                    fy = (1 - w) * slow * ugy + w * uoy + uay
                else:  # detour: the leader's law with a stronger push away from the humans
                    fx = (1 - w) * ugx + w * uox + dgain * uax
                    fy = (1 - w) * ugy + w * uoy + dgain * uay
                norm = math.sqrt(fx * fx + fy * fy)
                k = min(1.0, fmax[i] / max(norm, 1e-12))
                ux[i] = fx * k
                uy[i] = fy * k
            dh = max(dh, dmin)
            for i in range(n):
                total[b, i] += (
                    weights[0, i] + weights[1, i] / dh + weights[2, i] * math.sqrt(ux[i] * ux[i] + uy[i] * uy[i])
                )
            torque = 0.0
            fx_total = 0.0
            fy_total = 0.0
            for i in range(n):
                torque += (offsets[i] * c) * uy[i] - (offsets[i] * sn) * ux[i]
                fx_total += ux[i]
                fy_total += uy[i]
            old_vx = s[2]
            old_vy = s[3]
            old_omega = s[5]
            s[2] += (fx_total - drag * old_vx) / mass * dt
            s[3] += (fy_total - drag * old_vy) / mass * dt
            s[0] += s[2] * dt
            s[1] += s[3] * dt
            s[5] += (torque - angular_drag * old_omega) / inertia * dt
            s[4] += s[5] * dt
            for h in range(nh):
                base = 6 + 4 * h
                tx = hgx[h] - hx[h]
                ty = hgy[h] - hy[h]
                d2 = max(tx * tx + ty * ty, 1.0)
                accx = attract * tx / d2
                accy = attract * ty / d2
                for i in range(n):
                    if ends_repel and 0 < i < n - 1:
                        continue
                    ax = hx[h] - px[i]
                    ay = hy[h] - py[i]
                    r2 = max(ax * ax + ay * ay, 0.09)
                    accx += repel * ax / r2
                    accy += repel * ay / r2
                accx -= hdamp * s[base + 2]
                accy -= hdamp * s[base + 3]
                if noise_scale > 0.0:  # the noise of this step (the clock before it), the same for every profile
                    tau = int(s[19]) % noise.shape[0]
                    accx += noise_scale * noise[tau, h, 0]
                    accy += noise_scale * noise[tau, h, 1]
                nvx = s[base + 2] + accx * dt
                nvy = s[base + 3] + accy * dt
                speed = math.sqrt(nvx * nvx + nvy * nvy)
                k = min(1.0, hmax / max(speed, 1e-12))
                nvx *= k
                nvy *= k
                s[base + 2] = nvx
                s[base + 3] = nvy
                s[base] = hx[h] + nvx * dt
                s[base + 1] = hy[h] + nvy * dt
            if math.hypot(s[0] - goal_x, s[1] - goal_y) < goal_radius:
                s[18] = 1.0
            s[19] += 1.0
    return out, total
