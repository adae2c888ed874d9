#!/usr/bin/env python3
"""Plain-Python port of the MATLAB appendix of the 2005 NPS thesis
"Follow the Leader: formation control of multiple AUVs using forward looking
sonar" (Grabelle), with the same fixes as reference/follow_the_leader.m.

Standard library only. Statement order and floating-point operation order
follow the MATLAB where practical. Writes one CSV row per simulation step.

    python3 reference/appendix.py [--uc M_PER_S] [--vc M_PER_S] [--out FILE.csv]
"""

import argparse
import math
import sys

HEADER = ("step,t_s,x_leader_m,y_leader_m,psi_leader_rad,v_leader_mps,"
          "r_leader_radps,rudder_leader_rad,waypoint,x_follower_m,y_follower_m,"
          "psi_follower_rad,v_follower_mps,r_follower_radps,rudder_follower_rad,"
          "speed_follower_mps,range_m,bearing_rad")


# ---------------------------------------------------------------- helpers
def sign(x):
    """MATLAB sign: -1, 0 or 1 (NaN stays NaN)."""
    if x > 0:
        return 1.0
    if x < 0:
        return -1.0
    if x == 0:
        return 0.0
    return x


def fdiv(a, b):
    """IEEE division as MATLAB does it (no exception on a zero divisor)."""
    if b != 0:
        return a / b
    if a == 0 or math.isnan(a):
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def matmul(P, Q):
    n, m, p = len(P), len(Q), len(Q[0])
    R = [[0.0] * p for _ in range(n)]
    for i in range(n):
        for j in range(p):
            acc = P[i][0] * Q[0][j]
            for k in range(1, m):
                acc = acc + P[i][k] * Q[k][j]
            R[i][j] = acc
    return R


def inv3(M):
    """3x3 inverse by the adjugate."""
    (a, b, c), (d, e, f), (g, h, i) = M
    c00 = e * i - f * h
    c01 = -(d * i - f * g)
    c02 = d * h - e * g
    c10 = -(b * i - c * h)
    c11 = a * i - c * g
    c12 = -(a * h - b * g)
    c20 = b * f - c * e
    c21 = -(a * f - c * d)
    c22 = a * e - b * d
    det = a * c00 + b * c01 + c * c02
    return [[c00 / det, c10 / det, c20 / det],
            [c01 / det, c11 / det, c21 / det],
            [c02 / det, c12 / det, c22 / det]]


def mat_minus_scalar_eye(M, p):
    return [[M[i][j] - (p if i == j else 0.0) for j in range(3)] for i in range(3)]


def col(v):
    return [[x] for x in v]


# ------------------------------------------------------------- the model
def build_model():
    # REMUS Characteristic Specifications
    W = 2.99e02
    g = 9.81
    m = W / g
    V = 1.543
    # State Model Parameters
    Uo = 1.543
    Iy = 3.45
    Iz = Iy
    # MIT REMUS Coeff (Dimensionalized)
    Nvdot = 1.93
    Nrddot = -4.88
    Yvdot = -3.55e01
    Yrddot = 1.93
    Nv = -4.47
    Nr = -6.87
    Yv = -6.66e01
    Yr = 2.2
    Nd = -3.46e01 / 3.5
    Yd = 5.06e01 / 3.5
    # REMUS Steering Equations
    MM = [[(m - Yvdot), -Yrddot, 0.0], [-Nvdot, (Iz - Nrddot), 0.0], [0.0, 0.0, 1.0]]
    AA = [[Yv, (Yr - m * V), 0.0], [Nv, Nr, 0.0], [0.0, 1.0, 0.0]]
    BB = [[Yd], [Nd], [0.0]]
    iMM = inv3(MM)
    A = matmul(iMM, AA)
    B = [row[0] for row in matmul(iMM, BB)]
    return Uo, A, B


def acker(A, B, poles):
    """k = [0 0 1] * inv([B AB A^2B]) * prod(A - p_i I)."""
    AB = [r[0] for r in matmul(A, col(B))]
    A2B = [r[0] for r in matmul(A, col(AB))]
    Ctrb = [[B[i], AB[i], A2B[i]] for i in range(3)]
    iC = inv3(Ctrb)
    phi = mat_minus_scalar_eye(A, poles[0])
    for p in poles[1:]:
        phi = matmul(phi, mat_minus_scalar_eye(A, p))
    k = matmul([iC[2]], phi)[0]
    return k


def sliding_vector(A, B, k):
    """Unit left null vector of Ac = A - B k, sign chosen so that S.B < 0."""
    Ac = [[A[i][j] - B[i] * k[j] for j in range(3)] for i in range(3)]
    c1 = [Ac[0][0], Ac[1][0], Ac[2][0]]
    c2 = [Ac[0][1], Ac[1][1], Ac[2][1]]
    S = [c1[1] * c2[2] - c1[2] * c2[1],
         c1[2] * c2[0] - c1[0] * c2[2],
         c1[0] * c2[1] - c1[1] * c2[0]]
    nrm = math.sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2])
    S = [x / nrm for x in S]
    if S[0] * B[0] + S[1] * B[1] + S[2] * B[2] > 0:
        S = [-x for x in S]
    return S


# -------------------------------------------------------------- mission
def simulate(Uc=0.0, Vc=0.0):
    pi = math.pi
    Uo, A, B = build_model()
    k = acker(A, B, [-1.4, -1.45, 0.0])
    S = sliding_vector(A, B, k)

    dt = 0.125 / 2
    n_t = int(round(1800 / dt)) + 1   # length(t), t = 0:dt:1800

    # initial conditions
    v = 0.0; r = 0.0; psi = 0.0 * (pi / 180)
    vf = 0.0; rf = 0.0; psif = 0.0 * (pi / 180)
    X = 0.0; Y = 100.0
    Xf = -25.0; Yf = 125.0

    No_tracks = 7
    X_Way_c = [100.0, 200.0, 200.0, 300.0, 300.0, 400.0, 400.0]
    Y_Way_c = [100.0, 100.0, 250.0, 250.0, 100.0, 100.0, 250.0]
    PrevX_Way_c = [0.0] * No_tracks
    PrevY_Way_c = [0.0] * No_tracks
    PrevX_Way_c[0] = X
    PrevY_Way_c[0] = Y

    sat = 9
    W_R = 2.0
    rabbit = 7
    Eta_FlightHeading = 0.5
    Phi_FlightHeading = 0.1

    SegLen = [0.0] * No_tracks
    psi_track = [0.0] * No_tracks
    SegLen[0] = math.sqrt((X_Way_c[0] - PrevX_Way_c[0]) ** 2 + (Y_Way_c[0] - PrevY_Way_c[0]) ** 2)
    psi_track[0] = math.atan2(Y_Way_c[0] - PrevY_Way_c[0], X_Way_c[0] - PrevX_Way_c[0])
    for j in range(1, No_tracks):
        SegLen[j] = math.sqrt((X_Way_c[j] - X_Way_c[j - 1]) ** 2 + (Y_Way_c[j] - Y_Way_c[j - 1]) ** 2)
        psi_track[j] = math.atan2(Y_Way_c[j] - Y_Way_c[j - 1], X_Way_c[j] - X_Way_c[j - 1])

    j = 0  # 0-based active waypoint
    psint_prev = 0.0
    psiapf = 0.0
    r_com = 0.0
    xdot_prev = [0.0, 0.0, 0.0]   # x_dot(:,1) is zero-filled
    xdotf_prev = [0.0, 0.0, 0.0]

    rows = []
    for i in range(1, n_t):       # MATLAB i = 1 .. length(t)-1
        X_Way_Error = X_Way_c[j] - X
        Y_Way_Error = Y_Way_c[j] - Y

        # DeWrap psi to within +/- 2.0*pi
        psi_cont = psi
        while abs(psi_cont) > 2.0 * pi:
            psi_cont = psi_cont - sign(psi_cont) * 2.0 * pi

        # DeWrap psi_error to within +/- pi (only used by the dead CTE test)
        psi_errorCTE = psi_cont - psi_track[j]
        while abs(psi_errorCTE) > pi:
            psi_errorCTE = psi_errorCTE - sign(psi_errorCTE) * 2.0 * pi

        s = X_Way_Error * (X_Way_c[j] - PrevX_Way_c[j]) + Y_Way_Error * (Y_Way_c[j] - PrevY_Way_c[j])
        s = s / SegLen[j]
        ss = math.sqrt(X_Way_Error ** 2 + Y_Way_Error ** 2)

        dp = (math.atan2((Y_Way_c[j] - PrevY_Way_c[j]), (X_Way_c[j] - PrevX_Way_c[j]))
              - math.atan2(Y_Way_Error, X_Way_Error))
        if dp > pi:
            dp = dp - 2.0 * pi
        cte = s * math.sin(dp)

        if not (abs(psi_errorCTE) >= 00.0 * pi / 180.0):
            raise RuntimeError("CTE branch reached (dead code in the appendix)")

        # Use LOS Control
        psi_comLOS = math.atan2(Y_Way_Error, X_Way_Error)
        psioatot = 0.0
        if i > 1:
            psint = psint_prev + dt * cte
        else:
            psint = 0.0
        psint_prev = psint

        psi_errorLOS = (psi_comLOS - psi_cont - (math.atan2(cte, rabbit)) * 1.0
                        - 0.0 * psint + 0.0 * psioatot + 1.0 * psiapf)
        if abs(psi_errorLOS) > pi:
            psi_errorLOS = psi_errorLOS - 2.0 * pi * psi_errorLOS / abs(psi_errorLOS)

        Sigma_FlightHeading = (-S[0] * v) * 0.0 + S[1] * (r_com - r) + S[2] * psi_errorLOS
        dr = ((-k[0] * v) * 0.0 - k[1] * r
              - Eta_FlightHeading * math.tanh(Sigma_FlightHeading / Phi_FlightHeading))

        if abs(dr) > sat * pi / 180:
            dr = sat * pi / 180 * sign(dr)

        # Range and Bearing
        Rcom = 10
        rng = math.sqrt((Y - Yf) ** 2 + (X - Xf) ** 2)
        R_err = rng - Rcom
        U = fdiv(-sign(R_err) * rng + Uo * math.cos(psi) * (Xf - X) + Uo * math.sin(psi) * (Yf - Y),
                 math.cos(psi) * (Xf - X) + math.sin(psi) * (Yf - Y))
        Bcom = 0
        bearing = math.atan2((Y - Yf), (X - Xf)) - psif
        B_err = bearing - Bcom
        if abs(B_err) > pi:
            B_err = B_err - 2 * pi * sign(B_err)
        drf = -5 * B_err + 10 * rf
        maxspeed = 2
        minspeed = 1
        if U < minspeed:
            U = float(minspeed)
        if U > maxspeed:
            U = float(maxspeed)

        rows.append((i, (i - 1) * dt, X, Y, psi, v, r, dr, j + 1,
                     Xf, Yf, psif, vf, rf, drf, U, rng, bearing))

        # State Variable Formulation (integrates the previous step's x_dot)
        xdot_new = [A[0][0] * v + A[0][1] * r + B[0] * dr,
                    A[1][0] * v + A[1][1] * r + B[1] * dr,
                    r]
        xdotf_new = [A[0][0] * vf + A[0][1] * rf + B[0] * drf,
                     A[1][0] * vf + A[1][1] * rf + B[1] * drf,
                     rf]
        v_n = v + dt * xdot_prev[0]
        r_n = r + dt * xdot_prev[1]
        psi_n = psi + dt * xdot_prev[2]
        vf_n = vf + dt * xdotf_prev[0]
        rf_n = rf + dt * xdotf_prev[1]
        psif_n = psif + dt * xdotf_prev[2]
        xdot_prev = xdot_new
        xdotf_prev = xdotf_new

        # Kinematics (current state)
        X_n = X + (Uc + (Uo) * math.cos(psi) - v * math.sin(psi)) * dt
        Y_n = Y + (Vc + (Uo) * math.sin(psi) + v * math.cos(psi)) * dt
        Xf_n = Xf + (Uc + (U) * math.cos(psif) - vf * math.sin(psif)) * dt
        Yf_n = Yf + (Vc + (U) * math.sin(psif) + vf * math.cos(psif)) * dt

        v, r, psi = v_n, r_n, psi_n
        vf, rf, psif = vf_n, rf_n, psif_n
        X, Y, Xf, Yf = X_n, Y_n, Xf_n, Yf_n

        # Waypoint switch (values computed at the start of the step)
        if (math.sqrt(X_Way_Error ** 2.0 + Y_Way_Error ** 2.0) <= W_R or s < 0.0 or ss < rabbit):
            if j + 1 == No_tracks:
                break
            PrevX_Way_c[j + 1] = X_Way_c[j]
            PrevY_Way_c[j + 1] = Y_Way_c[j]
            j = j + 1

    return {"k": k, "S": S, "A": A, "B": B, "rows": rows}


def fmt(x):
    if isinstance(x, int):
        return "%d" % x
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "Inf" if x > 0 else "-Inf"
    return "%.17g" % x


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--uc", type=float, default=0.0, help="current, north (m/s)")
    ap.add_argument("--vc", type=float, default=0.0, help="current, east (m/s)")
    ap.add_argument("--out", default=None, help="CSV file (default: stdout)")
    args = ap.parse_args(argv)
    res = simulate(args.uc, args.vc)
    lines = [HEADER] + [",".join(fmt(x) for x in row) for row in res["rows"]]
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
