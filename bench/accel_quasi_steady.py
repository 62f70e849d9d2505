#!/usr/bin/env python3
"""accel_quasi_steady.py — an independent check of dogbox's acceleration event:
a quasi-steady point-mass integration of the 75 m from standstill, written
from the thesis and the car file alone (it shares no code with dogbox), and
the time budget of the 75 m: launch, each gear, each shift, drag.

The model (thesis §2.2 and §3, simplified to a point mass):
  * drive force F = min(x Φ_x(F_z,r / 2) F_z,r,  i T(n) / R_e) with
    n = max(n_start, i u / R_e) (§2.2: the clutch holds n_start until the car
    catches up, eq. 27), x the event's traction limit (§5.1: 0.8);
  * rear load with static share, downforce at the centre of pressure and the
    longitudinal load transfer of the accelerating mass (eq. 42, 46, 207);
  * Φ_x = λ (pDx1 + pDx2 dfz) per tyre (eq. 86, 93);
  * effective mass m + (J_w + i² J_eng) / R_e² while coupled, m + J_w / R_e²
    while the clutch slips or the upshift cuts the drive (eq. 106);
  * upshift at the speed of eq. (14), P(n) = P(n i_k+1 / i_k), or n_max;
    the drive is cut for Δt_shift (eq. 119: the speed is kept);
  * aerodynamic drag ½ ρ C_D A u², and no rolling resistance (dogbox has none).
Integration: classical RK4 in time at 0.5 ms, the events (clutch lock, shift
start and end, finish) located by linear interpolation inside the step.

  python3 bench/accel_quasi_steady.py [CAR.yaml] --ratios 13.3,9.37,7.13
                                     [--telemetry dogbox-accel.csv]
With --telemetry (from `dogbox accel --telemetry F.csv`, best with
--set lap.telemetry_rate_Hz=1000) the same budget is printed for dogbox's run
next to this one.
SPDX-License-Identifier: GPL-3.0-or-later
"""
import argparse
import csv
import math
import os
import sys

import yaml

G = 9.81  # m/s², as dogbox (SIM_G)


def load_car(path):
    with open(path) as f:
        y = yaml.safe_load(f)
    v, a, e, t = y["vehicle"], y["aero"], y["engine"], y["tyre"]
    car = dict(
        m=v["mass_kg"], Jw=v["wheel_inertia_kg_m2"], Rd=v["rear_weight_fraction"],
        L=v["wheelbase_m"], h=v["cog_height_m"], rho=a["air_density_kg_per_m3"],
        CdA=a["drag_area_m2"], ClA=a["lift_area_m2"], cop_r=a["cop_rear_fraction"],
        h_a=a["cop_height_m"], Je=e["inertia_kg_m2"], n_min=e["n_min_rpm"],
        n_max=e["n_max_rpm"], R=t["rolling_radius_m"], lam=t["friction_scale"],
        Fz0=t["Fz0_N"], pDx1=t["pDx1"], pDx2=t["pDx2"],
        x_event=y["driver"]["traction_limit_x_accel_event"],
        dt_shift=y["shifting"]["shift_time_s"],
        distance=y.get("accel", {}).get("distance_m", 75.0))
    if e.get("torque_source", "polynomial") == "table":
        rpm, tq = e["torque_table"]["rpm"], e["torque_table"]["torque_Nm"]

        def torque(n):
            if n >= car["n_max"] or n <= car["n_min"]:
                return 0.0
            if n <= rpm[0]:  # linear to zero at n_min below the table
                return tq[0] * (n - car["n_min"]) / (rpm[0] - car["n_min"])
            for k in range(1, len(rpm)):
                if n <= rpm[k]:
                    f = (n - rpm[k - 1]) / (rpm[k] - rpm[k - 1])
                    return tq[k - 1] + f * (tq[k] - tq[k - 1])
            return tq[-1]
    else:
        c = e["torque_polynomial_Nm"]
        n_from = e.get("torque_polynomial_from_rpm", car["n_min"])

        def poly(n):
            x = n / 1000.0
            return sum(ck * x ** k for k, ck in enumerate(c))

        def torque(n):
            if n >= car["n_max"] or n <= car["n_min"]:
                return 0.0
            if n < n_from:
                return poly(n_from) * (n - car["n_min"]) / (n_from - car["n_min"])
            return max(poly(n), 0.0)
    car["T"] = torque
    return car


def phi_x(car, fz_wheel):
    return car["lam"] * (car["pDx1"] + car["pDx2"] * (fz_wheel - car["Fz0"]) / car["Fz0"])


def traction_force(car, u, m_eff, F_engine):
    """Drive force at the traction limit with load transfer, capped by the
    engine force: fixed point on the force (the load depends on ax)."""
    FD = 0.5 * car["rho"] * car["CdA"] * u * u
    FL = 0.5 * car["rho"] * car["ClA"] * u * u
    F = min(F_engine, 0.5 * car["m"] * G)
    for _ in range(100):
        ax = (F - FD) / m_eff
        Fzr = (car["m"] * G * car["Rd"] + FL * car["cop_r"]
               + (car["h"] * car["m"] * ax + FD * car["h_a"]) / car["L"])
        lim = car["x_event"] * phi_x(car, 0.5 * Fzr) * Fzr
        Fn = min(lim, F_engine)
        if abs(Fn - F) < 1e-9:
            break
        F = 0.5 * (F + Fn)
    return F


def n_start_eq27(car, i1):
    """Eq. (27): T(n_start) = T_r,max / i_1 on the falling branch, with its
    two edge cases; T_r,max from eq. (207) (standing car, event traction)."""
    m = car["m"]
    F = 0.3 * m * G
    for _ in range(200):  # eq. (207): F = x Φ(F_z,r/2) F_z,r, F_z,r = m g R_d + h F / L
        Fzr = m * G * car["Rd"] + car["h"] * F / car["L"]
        Fn = car["x_event"] * phi_x(car, 0.5 * Fzr) * Fzr
        if abs(Fn - F) < 1e-10:
            break
        F = Fn
    Tr = F * car["R"]
    ns = [car["n_min"] + k * (car["n_max"] - car["n_min"]) / 20000.0 for k in range(20001)]
    n_peak = max(ns, key=car["T"])
    target = Tr / i1
    if target > car["T"](n_peak):
        return n_peak, Tr
    if target < car["T"](car["n_max"] - 1e-6):
        return car["n_max"], Tr
    lo, hi = n_peak, car["n_max"] - 1e-6
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if car["T"](mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi), Tr


def upshift_rpm(car, i_k, i_next):
    """Eq. (14)/(16): the first speed from n_Tmax up where P(n) <= P(n i_k+1/i_k)."""
    r = i_next / i_k
    n = car["n_min"] / r
    while n < car["n_max"]:
        if n * car["T"](n) <= n * r * car["T"](n * r) and n * r > car["n_min"] * 1.5:
            return n
        n += 1.0
    return car["n_max"]


def simulate(car, ratios, drag=True, dt=5e-4):
    R, m = car["R"], car["m"]
    cd = car["CdA"] if drag else 0.0
    ns, Tr = n_start_eq27(car, ratios[0])
    w = lambda rpm: rpm * math.pi / 30.0
    ups = [upshift_rpm(car, ratios[k], ratios[k + 1]) for k in range(len(ratios) - 1)]
    t = s = u = 0.0
    gear, phase, shift_end = 0, "launch", None
    budget = []  # (label, t0, t1, s0, s1)
    seg = ["launch", 0.0, 0.0]

    def accel(u, gear, phase):
        i = ratios[gear]
        FD = 0.5 * car["rho"] * cd * u * u
        if phase == "shift":
            return -FD / (m + car["Jw"] / R ** 2)
        if phase == "launch":
            me = m + car["Jw"] / R ** 2
            Fe = i * car["T"](ns) / R
        else:
            me = m + (car["Jw"] + i * i * car["Je"]) / R ** 2
            n = i * u / R * 30.0 / math.pi
            Fe = i * car["T"](n) / R
        c2 = car["CdA"]
        car["CdA"] = cd
        F = traction_force(car, u, me, Fe)
        car["CdA"] = c2
        return (F - FD) / me

    while s < car["distance"]:
        def f(y):
            return (y[1], accel(y[1], gear, phase))
        y0 = (s, u)
        k1 = f(y0)
        k2 = f((s + 0.5 * dt * k1[0], u + 0.5 * dt * k1[1]))
        k3 = f((s + 0.5 * dt * k2[0], u + 0.5 * dt * k2[1]))
        k4 = f((s + dt * k3[0], u + dt * k3[1]))
        s1 = s + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        u1 = u + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        t1 = t + dt
        if s1 >= car["distance"]:
            fr = (car["distance"] - s) / (s1 - s)
            t = t + fr * dt
            s = car["distance"]
            break
        n1 = ratios[gear] * u1 / R * 30.0 / math.pi
        if phase == "launch" and n1 >= ns:  # the clutch locks
            seg[2] = t1
            budget.append((seg[0], seg[1], seg[2], s1))
            phase, seg = "gear", ["gear 1", t1, t1]
        elif phase == "gear" and gear + 1 < len(ratios) and n1 >= ups[gear]:
            seg[2] = t1
            budget.append((seg[0], seg[1], seg[2], s1))
            phase, shift_end = "shift", t1 + car["dt_shift"]
            seg = ["shift %d-%d" % (gear + 1, gear + 2), t1, t1]
        elif phase == "shift" and t1 >= shift_end - 1e-12:
            gear += 1
            seg[2] = t1
            budget.append((seg[0], seg[1], seg[2], s1))
            phase, seg = "gear", ["gear %d" % (gear + 1), t1, t1]
        t, s, u = t1, s1, u1
    budget.append((seg[0], seg[1], t, s))
    return dict(time=t, u_end=u, budget=budget, n_start=ns, T_rmax=Tr, upshift=ups)


def dogbox_budget(path):
    """The same segments from a dogbox telemetry file: launch while the engine
    stays at n_start, each gear, and each upshift (the drive cut: ax < 0 at
    full throttle at the end of a gear)."""
    rows = []
    with open(path) as f:
        # by the header's names (docs/lapsim.md, the telemetry columns), not
        # by position: the column set grew when lap and accel shared one writer
        cols = None
        for line in f:
            if line.startswith("#"):
                continue
            r = line.strip().split(",")
            if cols is None:
                cols = {name: i for i, name in enumerate(r)}
                continue
            rows.append(dict(t=float(r[cols["t_s"]]), s=float(r[cols["s_m"]]),
                             v=float(r[cols["speed_m_per_s"]]), ax=float(r[cols["ax_m_per_s2"]]),
                             gear=int(r[cols["gear"]]), rpm=float(r[cols["engine_rpm"]]),
                             thr=float(r[cols["throttle"]])))
    if not rows:
        return []
    n0 = rows[0]["rpm"]
    out, k = [], 0
    while k < len(rows) and abs(rows[k]["rpm"] - n0) < 0.5:
        k += 1
    out.append(("launch", 0.0, rows[k]["t"] if k < len(rows) else rows[-1]["t"]))
    while k < len(rows):
        g = rows[k]["gear"]
        j = k
        while j < len(rows) and rows[j]["gear"] == g:
            j += 1
        q = j  # the upshift: the trailing run of ax < 0 in this gear
        while q > k and rows[q - 1]["ax"] < 0 and j < len(rows):
            q -= 1
        t_end = rows[j]["t"] if j < len(rows) else rows[-1]["t"]
        t_q = rows[q]["t"] if q < len(rows) else t_end
        out.append(("gear %d" % g, rows[k]["t"], t_q))
        if q < j:
            out.append(("shift %d-%d" % (g, g + 1), t_q, t_end))
        k = j
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("car", nargs="?", default=os.path.join(here, "..", "data", "cars", "prom2019.yaml"))
    ap.add_argument("--ratios", required=True)
    ap.add_argument("--telemetry")
    ap.add_argument("--check-percent", type=float,
                    help="with --telemetry: exit 1 unless dogbox's 75 m time, its launch and "
                         "its shifts agree with this model's within this percent "
                         "of the whole run (the test suite's use)")
    a = ap.parse_args()
    car = load_car(a.car)
    ratios = [float(x) for x in a.ratios.split(",")]
    full = simulate(car, ratios)
    nodrag = simulate(car, ratios, drag=False)
    print("quasi-steady point mass, %s, ratios %s" % (os.path.basename(a.car), a.ratios))
    print("  n_start %.0f rpm (eq. 27, T_r,max %.1f N·m), upshifts at %s rpm (eq. 14)" % (
        full["n_start"], full["T_rmax"], ", ".join("%.0f" % n for n in full["upshift"])))
    print("  %.0f m in %.3f s, %.1f km/h at the finish" % (car["distance"], full["time"], full["u_end"] * 3.6))
    print("  budget: %-10s %8s %8s" % ("segment", "time_s", "to_m"))
    for lab, t0, t1, s1 in full["budget"]:
        print("          %-10s %8.3f %8.1f" % (lab, t1 - t0, s1))
    print("          %-10s %8.3f  (time the drag costs: the same run without it takes %.3f s)" % (
        "drag", full["time"] - nodrag["time"], nodrag["time"]))
    if a.telemetry:
        print("dogbox telemetry %s:" % a.telemetry)
        segs = dogbox_budget(a.telemetry)
        for lab, t0, t1 in segs:
            print("          %-10s %8.3f" % (lab, t1 - t0))
        if a.check_percent is not None:
            tol = a.check_percent / 100 * full["time"]
            ours = [(lab, t1 - t0) for lab, t0, t1, _ in full["budget"]]
            theirs = [(lab, t1 - t0) for lab, t0, t1 in segs]
            t_dogbox = segs[-1][2] if segs else float("nan")
            bad = []
            if [l for l, _ in ours] != [l for l, _ in theirs]:
                bad.append("segments differ: %s against %s" % ([l for l, _ in theirs], [l for l, _ in ours]))
            else:
                # every segment: the launch, each gear and each shift (the
                # gears were only printed while dogbox upshifted at n_max
                # wherever its analytic evaluation failed; MUR 2014's gear 1
                # took 1.207 s against 1.051 s)
                bad += ["%s %.3f s against %.3f s" % (l, d, q) for (l, q), (_, d) in zip(ours, theirs)
                        if not abs(d - q) <= tol]
            if not abs(t_dogbox - full["time"]) <= tol:
                bad.append("75 m in %.3f s against %.3f s" % (t_dogbox, full["time"]))
            if bad:
                print("FAIL (tolerance %.1f %% of %.3f s): %s" % (a.check_percent, full["time"], "; ".join(bad)))
                return 1
            print("agree within %.1f %% of the run (%.3f s)" % (a.check_percent, tol))
    return 0


if __name__ == "__main__":
    sys.exit(main())
