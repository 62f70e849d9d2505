#!/usr/bin/python3
"""check_dxf.py -- independent check of a dogbox wire-EDM DXF.

Reads the file with ezdxf (Debian's python3-ezdxf), runs its recover/audit,
checks the header units, the layers and that every contour is one closed
polyline, and measures the largest distance between the arcs in the TEETH
contour and the exact tooth profile, which this script computes on its own:
the involute from the base circle, and the fillet as the offset (by the tool
tip radius) of the path that the tool tip radius' centre traces while the
rack rolls on the reference circle -- a different construction from the one
dogbox uses (the normal through the pitch point).

usage: check_dxf.py FILE --m MM --z Z --x X --alpha DEG --rack HA,HF,RHO
                    --da MM --df MM --tol UM [--holes N] [--pockets N]
                    [--measure-d MM]
TEXT entities are allowed on the layer DATA only (the gear's data sheet; they
are returned as data_lines). --measure-d intersects the TEETH contour with the
circle of that diameter and returns every tooth's arc thickness there (mm),
so that a test can measure the backlash a pair of files leaves.
Prints one JSON line with the figures; exits 1 on any failure.
"""
import argparse
import json
import math
import sys

import ezdxf
from ezdxf import recover


def read_audited(path, problems):
    """The document as ezdxf's recover reads it; recover's and audit's errors
    are appended to problems (also used by check_drum_dxf.py)."""
    doc, auditor = recover.readfile(path)
    if auditor.has_errors:
        problems.append("recover: %d errors" % len(auditor.errors))
    audit = doc.audit()
    if audit.has_errors:
        problems.append("audit: %d errors" % len(audit.errors))
    return doc


def inv(a):
    return math.tan(a) - a


class Profile:
    """Half tooth around its centre line (polar angle psi from it), mm."""

    def __init__(self, m, z, x, alpha, ha, hf, rho, da, df):
        self.m, self.z, self.x, self.al = m, z, x, alpha
        self.r = m * z / 2
        self.rb = self.r * math.cos(alpha)
        self.ra, self.rf = da / 2, df / 2
        self.rho = rho * m
        s = m * (math.pi / 2 + 2 * x * math.tan(alpha))
        self.psi0 = s / (2 * self.r) + inv(alpha)
        self.pitch = 2 * math.pi / z
        # tool tip radius centre, relative to the rolling line (depth eta)
        self.eta_c = hf * m - x * m - self.rho
        xi0 = math.pi * m / 4 + x * m * math.tan(alpha)
        self.xi_c = xi0 + self.eta_c * math.tan(alpha) + self.rho / math.cos(alpha)
        h_ff = m * (hf - rho * (1 - math.sin(alpha)) - x)
        L = self.r * math.sin(alpha) - h_ff / math.sin(alpha)
        self.rff = math.hypot(self.rb, max(L, 0.0))

    def flank(self, r):  # (x, y) in the frame with the tooth on +y
        psi = self.psi0 - inv(math.acos(self.rb / r))
        return r * math.sin(psi), r * math.cos(psi)

    def centre(self, phi):
        """Tool tip centre in the gear frame after the gear turned by phi."""
        t = self.r * phi
        X, Y = self.xi_c - t, self.r - self.eta_c
        c, s = math.cos(phi), math.sin(phi)
        return c * X + s * Y, -s * X + c * Y

    def fillet(self, phi):
        """Offset of the centre path by rho, on the side towards the gear body."""
        h = 1e-7
        x0, y0 = self.centre(phi - h)
        x1, y1 = self.centre(phi + h)
        tx, ty = x1 - x0, y1 - y0
        n = math.hypot(tx, ty)
        nx, ny = ty / n, -tx / n  # right-hand normal of the path
        cx, cy = self.centre(phi)
        # pick the normal that points away from the tool tooth (at the root
        # circle that is towards the gear centre)
        if nx * cx + ny * cy > 0:
            nx, ny = -nx, -ny
        return cx + self.rho * nx, cy + self.rho * ny


def nearest(f, lo, hi, px, py, n=48):
    """Distance from (px, py) to the curve f(t), t in [lo, hi]."""
    best_t, best = lo, float("inf")
    for k in range(n + 1):
        t = lo + (hi - lo) * k / n
        x, y = f(t)
        d = (x - px) ** 2 + (y - py) ** 2
        if d < best:
            best, best_t = d, t
    step = (hi - lo) / n
    a, b = max(lo, best_t - step), min(hi, best_t + step)
    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c, d = b - g * (b - a), a + g * (b - a)
        fc = (lambda q: (q[0] - px) ** 2 + (q[1] - py) ** 2)(f(c))
        fd = (lambda q: (q[0] - px) ** 2 + (q[1] - py) ** 2)(f(d))
        if fc < fd:
            b = d
        else:
            a = c
    x, y = f(0.5 * (a + b))
    return min(math.sqrt(best), math.hypot(x - px, y - py))


def profile_distance(P, X, Y):
    """Distance from a drawing point to the exact toothed outline."""
    R, th = math.hypot(X, Y), math.atan2(Y, X)
    k = round(th / P.pitch)
    phi = abs(th - k * P.pitch)  # angle from the nearest tooth centre line
    px, py = R * math.sin(phi), R * math.cos(phi)  # that tooth on +y
    psi_a = P.psi0 - inv(math.acos(P.rb / P.ra))
    cands = []
    if phi <= psi_a:
        cands.append(abs(R - P.ra))
    cands.append(nearest(P.flank, P.rff, P.ra, px, py))
    phi_root = P.xi_c / P.r  # the centre path is over the pitch point here
    phi_form = (P.xi_c + P.eta_c / math.tan(P.al)) / P.r
    cands.append(nearest(P.fillet, phi_root, phi_form, px, py))
    # root circle between the fillets of one space
    x_r, y_r = P.fillet(phi_root)
    psi_root = math.atan2(x_r, y_r)
    if psi_root <= phi <= P.pitch / 2 + 1e-12:
        cands.append(abs(R - P.rf))
    return min(cands)


def arc_points(p, q, bulge, k):
    """k interior points of the segment p -> q with the given bulge."""
    if bulge == 0:
        return [(p[0] + (q[0] - p[0]) * j / (k + 1), p[1] + (q[1] - p[1]) * j / (k + 1)) for j in range(1, k + 1)]
    th = 4 * math.atan(bulge)  # included angle, > 0 counter-clockwise
    L = math.hypot(q[0] - p[0], q[1] - p[1])
    nx, ny = -(q[1] - p[1]) / L, (q[0] - p[0]) / L  # left normal of the chord
    d = (L / 2) / math.tan(th / 2)
    cx, cy = (p[0] + q[0]) / 2 + nx * d, (p[1] + q[1]) / 2 + ny * d
    R = math.hypot(p[0] - cx, p[1] - cy)
    a0 = math.atan2(p[1] - cy, p[0] - cx)
    return [(cx + R * math.cos(a0 + th * j / (k + 1)), cy + R * math.sin(a0 + th * j / (k + 1))) for j in range(1, k + 1)]


def thickness_at(v, r, z):
    """Arc thicknesses (mm) of the teeth of the closed contour v (vertices
    with bulges, counter-clockwise) on the circle of radius r: the contour
    sampled densely along its arcs, each crossing of r placed by linear
    interpolation of the angle (the samples are a few um apart, so the
    chord error is far below a um); a tooth runs from an outward crossing
    to the next inward one."""
    pts = []
    n = len(v)
    for i in range(n):
        p, q, b = v[i][:2], v[(i + 1) % n][:2], v[i][2]
        pts.append(p)
        pts.extend(arc_points(p, q, b, 24))
    cross = []  # (angle, +1 outward / -1 inward)
    m = len(pts)
    for i in range(m):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % m]
        r0, r1 = math.hypot(x0, y0), math.hypot(x1, y1)
        if (r0 - r) * (r1 - r) < 0:
            t = (r - r0) / (r1 - r0)
            a0, a1 = math.atan2(y0, x0), math.atan2(y1, x1)
            da = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi
            cross.append((a0 + t * da, 1 if r1 > r0 else -1))
    out = []
    k = len(cross)
    for i in range(k):
        if cross[i][1] == 1 and cross[(i + 1) % k][1] == -1:
            da = (cross[(i + 1) % k][0] - cross[i][0]) % (2 * math.pi)
            out.append(r * da)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--m", type=float, required=True)
    ap.add_argument("--z", type=int, required=True)
    ap.add_argument("--x", type=float, required=True)
    ap.add_argument("--alpha", type=float, required=True)
    ap.add_argument("--rack", required=True)
    ap.add_argument("--da", type=float, required=True)
    ap.add_argument("--df", type=float, required=True)
    ap.add_argument("--tol", type=float, required=True, help="micrometres")
    ap.add_argument("--pockets", type=int, default=0)
    ap.add_argument("--measure-d", type=float, default=0.0)
    a = ap.parse_args()
    ha, hf, rho = (float(v) for v in a.rack.split(","))
    problems = []

    doc = read_audited(a.file, problems)
    if doc.header.get("$INSUNITS") != 4:
        problems.append("$INSUNITS is %r, not 4 (mm)" % doc.header.get("$INSUNITS"))
    msp = doc.modelspace()
    by_layer = {}
    data_lines = []
    drive_lines = []
    for e in msp:
        if e.dxftype() == "TEXT" and e.dxf.layer == "DATA":
            data_lines.append(e.dxf.text)
            continue
        if e.dxftype() == "LINE" and e.dxf.layer == "DRIVE":
            drive_lines.append(e)
            continue
        if e.dxftype() != "POLYLINE":
            problems.append("unexpected entity %s" % e.dxftype())
            continue
        if not e.is_closed:
            problems.append("open polyline on layer %s" % e.dxf.layer)
        by_layer.setdefault(e.dxf.layer, []).append(e)
    if len(by_layer.get("TEETH", [])) != 1:
        problems.append("expected 1 TEETH contour, got %d" % len(by_layer.get("TEETH", [])))
    if len(by_layer.get("BORE", [])) != 1:
        problems.append("expected 1 BORE contour, got %d" % len(by_layer.get("BORE", [])))
    if len(by_layer.get("POCKETS", [])) != a.pockets:
        problems.append("expected %d POCKETS contours, got %d" % (a.pockets, len(by_layer.get("POCKETS", []))))

    # the drive flanks (layer DRIVE): one per pocket or dog when they are
    # marked, each over a straight segment (bulge 0) of its contour
    if drive_lines:
        feats = by_layer.get("POCKETS", []) + by_layer.get("DOGS", [])
        if len(drive_lines) != len(feats):
            problems.append("expected %d DRIVE lines (one per pocket or dog), got %d" %
                            (len(feats), len(drive_lines)))
        segs = []
        for pl in feats:
            vs = list(pl.vertices)
            for i, v in enumerate(vs):
                if v.dxf.get("bulge", 0) == 0:
                    q = vs[(i + 1) % len(vs)].dxf.location
                    segs.append((v.dxf.location, q))
        for ln in drive_lines:
            s0, s1 = ln.dxf.start, ln.dxf.end
            if not any(math.dist(s0, p) < 1e-6 and math.dist(s1, q) < 1e-6 for p, q in segs):
                problems.append("DRIVE line %s-%s is not a straight pocket or dog segment" % (s0, s1))
    P = Profile(a.m, a.z, a.x, math.radians(a.alpha), ha, hf, rho, a.da, a.df)
    worst, arcs, kinks = 0.0, 0, 0
    if by_layer.get("TEETH"):
        pl = by_layer["TEETH"][0]
        v = [(vx.dxf.location[0], vx.dxf.location[1], vx.dxf.bulge) for vx in pl.vertices]
        n = len(v)
        for i in range(n):
            p, q = v[i][:2], v[(i + 1) % n][:2]
            b = v[i][2]
            arcs += b != 0
            for X, Y in arc_points(p, q, b, 3):
                worst = max(worst, profile_distance(P, X, Y))
        # tangent continuity: the direction leaving vertex i+1 against the one arriving
        def leave(i):
            p, q, b = v[i][:2], v[(i + 1) % n][:2], v[i][2]
            ang = math.atan2(q[1] - p[1], q[0] - p[0]) - 2 * math.atan(b)
            return ang

        def arrive(i):
            p, q, b = v[i][:2], v[(i + 1) % n][:2], v[i][2]
            return math.atan2(q[1] - p[1], q[0] - p[0]) + 2 * math.atan(b)

        for i in range(n):
            d = (leave((i + 1) % n) - arrive(i) + math.pi) % (2 * math.pi) - math.pi
            if abs(d) > 1e-6:
                kinks += 1
        if kinks != 2 * a.z:  # the tip corners, and nowhere else
            problems.append("%d tangent breaks in the tooth contour, expected %d (the tip corners)" % (kinks, 2 * a.z))
    thick = []
    if a.measure_d > 0 and by_layer.get("TEETH"):
        thick = thickness_at(v, a.measure_d / 2, a.z)
        if len(thick) != a.z:
            problems.append("%d teeth cross d = %.4f mm, expected %d" % (len(thick), a.measure_d, a.z))
    worst_um = worst * 1e3
    if worst_um > a.tol:
        problems.append("largest distance from the exact profile %.4f um > %.4f um" % (worst_um, a.tol))
    print(json.dumps({"arcs": arcs, "max_deviation_um": worst_um, "tangent_breaks": kinks,
                      "layers": {k: len(v) for k, v in by_layer.items()},
                      "thickness_mm": thick, "data_lines": data_lines, "problems": problems}))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
