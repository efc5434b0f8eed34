#!/usr/bin/env python3
"""Tables (CSV) and simple SVG plots of the paper's Figs. 9-11 from a 05_rotor_fuselage run.

Standard library only: reads loads.csv, probes.csv, manifest.json and the snapshots (VTK XML
PolyData with inline base64 binary arrays, docs/file-formats.md) of RUN_DIR.

    python3 cases/05_rotor_fuselage/figures.py RUN_DIR [--rotor-off STEADY_RUN_DIR]...
        [--out DIR] [--label NAME=RUN_DIR]

writes into DIR (default RUN_DIR/figures):
  ct_history.csv / .svg        rotor.CT per step, with blade-1 azimuth and revolution
  transducer.csv / .svg        Cp history of the first probe (x 100 = Ref. 11's Cp)
  transducer_harmonics.csv     amplitudes of harmonics k Omega over the last full revolution,
                               mean removed (and after removing a linear trend as well)
  centreline.csv / .svg        Cp along the upper fuselage centreline: rotor on at the snapshot
                               of the last revolution nearest psi = 45 deg (mod 90, four blades),
                               and the steady rotor-off runs given with --rotor-off / --label
  blade_sections.csv / .svg    chordwise Cp at r/R = 0.7 of the blades nearest psi = 90 deg
                               (advancing, y/R = +0.7) and 270 deg (retreating, y/R = -0.7), from
                               the snapshot of the last revolution where a blade is nearest 90
  summary.json                 the numbers the README quotes
Azimuth psi: helicopter convention, 0 over the tail (+x of the fuselage, x aft), counted in the
sense of rotation; the blade azimuths are measured from the snapshot geometry itself.
"""
import argparse
import base64
import csv
import json
import math
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET

# ---------------------------------------------------------------- reading

_FMT = {"Int32": "i", "Int64": "q", "UInt8": "B", "UInt32": "I", "UInt64": "Q", "Float32": "f", "Float64": "d"}


def _decode(el):
    raw = base64.b64decode("".join(el.text.split()))
    nbytes = struct.unpack("<Q", raw[:8])[0]
    data = raw[8:8 + nbytes]
    t = el.get("type")
    if t == "String":
        return [s.decode() for s in data.split(b"\0")[:-1]]
    code = _FMT[t]
    return list(struct.unpack("<%d%s" % (nbytes // struct.calcsize(code), code), data))


def read_vtp(path):
    """Cells of a snapshot: dict with points [(x,y,z)], cells [[vertex ids]], cell arrays, field data."""
    root = ET.parse(path).getroot()
    poly = root.find("PolyData")
    out = {"field": {}, "cell": {}}
    fd = poly.find("FieldData")
    if fd is not None:
        for el in fd:
            out["field"][el.get("Name")] = _decode(el)
    piece = poly.find("Piece")
    pts = _decode(piece.find("Points").find("DataArray"))
    out["points"] = [tuple(pts[i:i + 3]) for i in range(0, len(pts), 3)]
    conn = offs = None
    for el in piece.find("Polys"):
        if el.get("Name") == "connectivity":
            conn = _decode(el)
        elif el.get("Name") == "offsets":
            offs = _decode(el)
    cells, start = [], 0
    for o in offs:
        cells.append(conn[start:o])
        start = o
    out["cells"] = cells
    for el in piece.find("CellData"):
        vals = _decode(el)
        nc = int(el.get("NumberOfComponents", "1"))
        out["cell"][el.get("Name")] = vals if nc == 1 else [tuple(vals[i:i + nc]) for i in range(0, len(vals), nc)]
    return out


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def snapshots(run):
    """[(step, time, path)] from snapshots.pvd (or the snapshots directory)."""
    pvd = os.path.join(run, "snapshots.pvd")
    out = []
    if os.path.exists(pvd):
        for ds in ET.parse(pvd).getroot().iter("DataSet"):
            f = ds.get("file")
            m = re.search(r"step_(\d+)\.vtp", f)
            out.append((int(m.group(1)) if m else -1, float(ds.get("timestep")), os.path.join(run, f)))
    else:
        d = os.path.join(run, "snapshots")
        for f in sorted(os.listdir(d)):
            m = re.search(r"step_(\d+)\.vtp", f)
            if m:
                out.append((int(m.group(1)), float("nan"), os.path.join(d, f)))
    return out


# ---------------------------------------------------------------- geometry

def rot(att):
    """R = Rz(yaw) Ry(pitch) Rx(roll), child -> parent (docs/case-format.md, placement)."""
    r, p, y = (math.radians(a) for a in att)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    return mul(mul(rz, ry), rx)


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mv(a, v):
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))


def mtv(a, v):  # a^T v
    return tuple(sum(a[k][i] * v[k] for k in range(3)) for i in range(3))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def centroid(snap, c):
    p = [snap["points"][i] for i in snap["cells"][c]]
    return tuple(sum(q[k] for q in p) / len(p) for k in range(3))


class Config:
    """Frames from the resolved case in manifest.json (fuselage = first body, rotor = the body
    with a rotor geometry)."""

    def __init__(self, run):
        y = json.load(open(os.path.join(run, "manifest.json")))["case"]["yaml"]
        self.bodies = {}
        for block in re.split(r"\n  - name: ", "\n" + y.split("\nbodies:\n", 1)[1].split("\nsolver:", 1)[0])[1:]:
            name = block.split("\n", 1)[0].strip()
            vec = lambda key, text: [float(v) for v in re.search(key + r": \[([^\]]*)\]", text).group(1).split(",")]
            b = {"position": vec("position", block), "attitude": vec("attitude_deg", block)}
            m = re.search(r"rotation: \{rate_deg_s: ([^,]+), axis: \[([^\]]*)\], point: \[([^\]]*)\]", block)
            b["rate"] = float(m.group(1)) if m else 0.0
            if m:
                b["axis"] = [float(v) for v in m.group(2).split(",")]
                b["point"] = [float(v) for v in m.group(3).split(",")]
            r = re.search(r"type: rotor\n(.*?)(\n\s*- name:|\Z)", block, re.S)
            if r:
                b["radius"] = float(re.search(r"radius: ([^\n]+)", r.group(1)).group(1))
                b["blades"] = int(re.search(r"blades: (\d+)", r.group(1)).group(1))
            self.bodies[name] = b
        names = list(self.bodies)
        self.fuselage = names[0]
        self.rotor = next((n for n in names if "radius" in self.bodies[n]), None)
        f = self.bodies[self.fuselage]
        self.rf = rot(f["attitude"])
        self.of = tuple(f["position"])
        if self.rotor:
            r = self.bodies[self.rotor]
            rr = rot(r["attitude"])
            hub_f = tuple(a + b for a, b in zip(r["position"], mv(rr, r["point"])))
            self.hub_f = hub_f                                  # fuselage frame
            self.hub = tuple(a + b for a, b in zip(mv(self.rf, hub_f), self.of))  # world
            self.axis_f = mv(rr, r["axis"])
            self.axis = mv(self.rf, self.axis_f)
            self.R = r["radius"]
            self.sense = 1.0 if r["rate"] > 0 else -1.0
            self.omega = math.radians(abs(r["rate"]))
            self.nblades = r["blades"]

    def to_body(self, p):
        return mtv(self.rf, sub(p, self.of))


def blade_azimuths(snap, cfg):
    """{component_id: (psi_deg, span unit vector, [cells])} for every blade in the snapshot."""
    names = snap["field"]["component_names"]
    out = {}
    ax = cfg.axis
    xb = mv(cfg.rf, (1, 0, 0))
    yb = cross(ax, xb)  # completes (x_b, y_b, axis) for psi
    xb = cross(yb, ax)
    for cid, name in enumerate(names):
        if not name.startswith(cfg.rotor + "."):
            continue
        cells = [c for c, k in enumerate(snap["cell"]["component_id"]) if k == cid and snap["cell"]["kind"][c] == 0]
        # The span direction is the principal axis of the in-plane centroids (their mean lies
        # behind the span axis by the chordwise offset, which would bias the azimuth).
        uv = []
        for c in cells:
            d = sub(centroid(snap, c), cfg.hub)
            uv.append((dot(d, xb), dot(d, yb)))
        mu_, mv_ = sum(p[0] for p in uv) / len(uv), sum(p[1] for p in uv) / len(uv)
        suu = sum((p[0] - mu_) ** 2 for p in uv)
        svv = sum((p[1] - mv_) ** 2 for p in uv)
        suv = sum((p[0] - mu_) * (p[1] - mv_) for p in uv)
        th = 0.5 * math.atan2(2 * suv, suu - svv)
        du, dv = math.cos(th), math.sin(th)
        if du * mu_ + dv * mv_ < 0:
            du, dv = -du, -dv
        e = tuple(du * a + dv * b for a, b in zip(xb, yb))
        psi = math.degrees(math.atan2(cfg.sense * dv, du)) % 360.0
        out[cid] = (psi, e, cells)
    return out


# ---------------------------------------------------------------- analysis

def harmonics(x, detrend=False):
    n = len(x)
    if detrend:
        tm = (n - 1) / 2.0
        xm = sum(x) / n
        slope = sum((i - tm) * (v - xm) for i, v in enumerate(x)) / sum((i - tm) ** 2 for i in range(n))
        x = [v - slope * (i - tm) for i, v in enumerate(x)]
    m = sum(x) / n
    x = [v - m for v in x]
    amp = []
    for k in range(n // 2 + 1):
        re_ = sum(v * math.cos(2 * math.pi * k * i / n) for i, v in enumerate(x))
        im_ = sum(v * math.sin(2 * math.pi * k * i / n) for i, v in enumerate(x))
        amp.append(2.0 * math.hypot(re_, im_) / n)
    return amp


def centreline(snap, cfg, body_name):
    """[(x_body, phi_deg, cp)] of the fuselage panels within 20 deg of the top, sorted by x."""
    bid = snap["field"]["body_names"].index(body_name)
    rows = []
    for c, b in enumerate(snap["cell"]["body_id"]):
        if b != bid or snap["cell"]["kind"][c] != 0:
            continue
        p = cfg.to_body(centroid(snap, c))
        phi = math.degrees(math.atan2(p[1], p[2]))
        if abs(phi) < 20.0:
            rows.append((p[0], phi, snap["cell"]["cp"][c]))
    rows.sort()
    return rows


def section(snap, cfg, cells, e, r_over_r=0.7):
    """Chordwise Cp of the spanwise strip nearest r/R: [(x/c, 'upper'|'lower', cp)]."""
    ax = cfg.axis
    t = tuple(cfg.sense * v for v in cross(ax, e))  # towards the leading edge (direction of motion)
    cents = {c: sub(centroid(snap, c), cfg.hub) for c in cells}
    target = r_over_r * cfg.R
    best = min(cells, key=lambda c: abs(dot(cents[c], e) - target))
    s0 = dot(cents[best], e)
    strip = [c for c in cells if abs(dot(cents[c], e) - s0) < 2e-3 * cfg.R]
    pts = [sub(snap["points"][i], cfg.hub) for c in strip for i in snap["cells"][c]]
    le = max(dot(p, t) for p in pts)
    te = min(dot(p, t) for p in pts)
    chord = le - te
    zc = sum(dot(p, ax) for p in pts) / len(pts)  # mean camber height
    rows = []
    for c in strip:
        d = cents[c]
        rows.append(((le - dot(d, t)) / chord, "upper" if dot(d, ax) > zc else "lower", snap["cell"]["cp"][c]))
    rows.sort(key=lambda r: (r[1], r[0]))
    return s0 / cfg.R, rows


# ---------------------------------------------------------------- SVG

def svg_plot(path, title, xlabel, ylabel, series, invert_y=False, bars=False):
    """series: [(label, [(x, y)], colour)]."""
    W, H, L, R, T, B = 640, 400, 70, 20, 30, 50
    xs = [p[0] for _, s, _ in series for p in s]
    ys = [p[1] for _, s, _ in series for p in s]
    if not xs:
        return
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    if bars:
        y0 = min(0.0, y0)
    if x1 == x0:
        x1 = x0 + 1
    if y1 == y0:
        y1 = y0 + 1
    pad = 0.05 * (y1 - y0)
    y0, y1 = y0 - pad, y1 + pad
    X = lambda x: L + (x - x0) / (x1 - x0) * (W - L - R)
    Y = (lambda y: T + (y - y0) / (y1 - y0) * (H - T - B)) if invert_y else (lambda y: H - B - (y - y0) / (y1 - y0) * (H - T - B))
    o = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
         '<rect width="100%" height="100%" fill="white"/>',
         '<text x="%d" y="18" font-size="14">%s</text>' % (L, title),
         '<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>' % (L, T, W - L - R, H - T - B)]
    for i in range(6):
        xv = x0 + i * (x1 - x0) / 5
        yv = y0 + i * (y1 - y0) / 5
        o.append('<text x="%.1f" y="%d" text-anchor="middle">%.3g</text>' % (X(xv), H - B + 15, xv))
        o.append('<text x="%d" y="%.1f" text-anchor="end">%.3g</text>' % (L - 4, Y(yv) + 4, yv))
        o.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/>' % (L, W - R, Y(yv), Y(yv)))
    o.append('<text x="%d" y="%d" text-anchor="middle">%s</text>' % ((L + W - R) // 2, H - 12, xlabel))
    o.append('<text x="14" y="%d" transform="rotate(-90 14 %d)" text-anchor="middle">%s</text>' % (H // 2, H // 2, ylabel))
    for n, (label, s, colour) in enumerate(series):
        if bars:
            w = 0.6 * (W - L - R) / max(1, len(s))
            for x, y in s:
                o.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s"/>' % (X(x) - w / 2, min(Y(y), Y(0)), w, abs(Y(y) - Y(0)), colour))
        else:
            o.append('<polyline fill="none" stroke="%s" stroke-width="1.5" points="%s"/>' % (colour, " ".join("%.1f,%.1f" % (X(x), Y(y)) for x, y in s)))
            for x, y in s:
                o.append('<circle cx="%.1f" cy="%.1f" r="2" fill="%s"/>' % (X(x), Y(y), colour))
        o.append('<text x="%d" y="%d" fill="%s">%s</text>' % (W - R - 200, T + 16 + 14 * n, colour, label))
    o.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")


COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(r)


# ---------------------------------------------------------------- main

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--rotor-off", action="append", default=[], help="steady fuselage-alone run directory (repeatable)")
    ap.add_argument("--label", action="append", default=[], help="NAME=RUN_DIR: a further run for the centreline plot")
    ap.add_argument("--out")
    a = ap.parse_args()
    out = a.out or os.path.join(a.run, "figures")
    os.makedirs(out, exist_ok=True)
    cfg = Config(a.run)
    summary = {"run": os.path.abspath(a.run)}
    spr = round(2 * math.pi / cfg.omega / float(re.search(r"\n  dt: ([^\n]+)", json.load(open(os.path.join(a.run, "manifest.json")))["case"]["yaml"]).group(1)))
    summary["steps_per_revolution"] = spr

    # CT history
    loads = read_csv(os.path.join(a.run, "loads.csv"))
    ct = [(i + 1, float(r["time"]), float(r[cfg.rotor + ".CT"])) for i, r in enumerate(loads)]
    write_csv(os.path.join(out, "ct_history.csv"), ["step", "time", "revolution", "CT"],
              [(s, t, t * cfg.omega / (2 * math.pi), c) for s, t, c in ct])
    revs = {}
    for s, t, c in ct:
        revs.setdefault((s - 1) // spr + 1, []).append(c)
    summary["CT_mean_per_revolution"] = {str(k): sum(v) / len(v) for k, v in revs.items() if len(v) == spr}
    summary["CT_last_step"] = ct[-1][2]
    svg_plot(os.path.join(out, "ct_history.svg"), "rotor C_T", "revolutions", "C_T",
             [("C_T", [(t * cfg.omega / (2 * math.pi), c) for s, t, c in ct], COLOURS[0])])

    # transducer
    probes = read_csv(os.path.join(a.run, "probes.csv"))
    col = [k for k in probes[0] if k != "time"][0]
    hist = [(float(r["time"]), float(r[col])) for r in probes]
    write_csv(os.path.join(out, "transducer.csv"), ["time", "revolution", "Cp", "100Cp"],
              [(t, t * cfg.omega / (2 * math.pi), c, 100 * c) for t, c in hist])
    last = [c for _, c in hist[len(hist) - spr:]] if len(hist) >= spr else []
    if last:
        amp = harmonics(last)
        ampd = harmonics(last, detrend=True)
        write_csv(os.path.join(out, "transducer_harmonics.csv"), ["k", "A_100Cp", "A_100Cp_detrended"],
                  [(k, 100 * amp[k], 100 * ampd[k]) for k in range(1, min(len(amp), 13))])
        ranked = sorted(range(1, len(amp)), key=lambda k: -amp[k])
        rankedd = sorted(range(1, len(ampd)), key=lambda k: -ampd[k])
        summary["transducer"] = {
            "probe": col, "mean_100Cp_last_rev": 100 * sum(last) / len(last),
            "peak_k": ranked[0], "next_k": ranked[1], "peak_over_next": amp[ranked[0]] / amp[ranked[1]],
            "peak_k_detrended": rankedd[0], "next_k_detrended": rankedd[1],
            "peak_over_next_detrended": ampd[rankedd[0]] / ampd[rankedd[1]],
            "A_100Cp": [100 * v for v in amp[1:13]], "A_100Cp_detrended": [100 * v for v in ampd[1:13]],
            "min_100Cp_last_rev": 100 * min(last), "max_100Cp_last_rev": 100 * max(last)}
        svg_plot(os.path.join(out, "transducer_harmonics.svg"), col + ": harmonics of Omega, last revolution", "k", "amplitude of 100 Cp",
                 [("mean removed", [(k, 100 * amp[k]) for k in range(1, min(len(amp), 13))], COLOURS[0])], bars=True)
    svg_plot(os.path.join(out, "transducer.svg"), col + " (Fig. 10)", "revolutions", "100 Cp (Ref. 11)",
             [(col, [(t * cfg.omega / (2 * math.pi), 100 * c) for t, c in hist], COLOURS[0])], invert_y=True)

    # snapshots of the last revolution: psi of blade 1 from the geometry
    snaps = snapshots(a.run)
    t_end = ct[-1][1]
    t_rev = 2 * math.pi / cfg.omega
    cand = [s for s in snaps if s[1] >= t_end - t_rev - 1e-9 and s[0] > 0] or snaps
    period = 360.0 / cfg.nblades
    info = []
    for step, t, path in cand:
        snap = read_vtp(path)
        az = blade_azimuths(snap, cfg)
        info.append((step, t, path, snap, az))

    def off(psis, target):
        return min(abs((p - target + period / 2) % period - period / 2) for p in psis)

    # centreline at psi = 45 (mod 90)
    step, t, path, snap, az = min(info, key=lambda i: off([v[0] for v in i[4].values()], 45.0))
    psis = sorted(v[0] for v in az.values())
    series, rows_all = [], []
    on = centreline(snap, cfg, cfg.fuselage)
    summary["centreline_rotor_on"] = {"step": step, "time": t, "blade_psi_deg": psis,
                                      "psi_mod_period_deg": min(p % period for p in psis)}
    series.append(("rotor on, step %d (psi %.0f mod %.0f)" % (step, psis[0] % period, period),
                   [((x - cfg.hub_f[0]) / cfg.R, 100 * c) for x, _, c in on], COLOURS[0]))
    rows_all += [("rotor_on", step, x, (x - cfg.hub_f[0]) / cfg.R, phi, c, 100 * c) for x, phi, c in on]
    others = [("rotor_off" if i == 0 else "rotor_off_%d" % i, d) for i, d in enumerate(a.rotor_off)]
    others += [tuple(l.split("=", 1)) for l in a.label]
    summary["centreline_others"] = {}
    for n, (name, d) in enumerate(others):
        s = snapshots(d)
        pick = s[-1]
        if len(s) > 1:  # an unsteady (rotor-on) run: its snapshot of the last revolution nearest psi = 45
            tl = s[-1][1]
            last_rev = [q for q in s if q[1] >= tl - t_rev - 1e-9 and q[0] > 0]
            pick = min(last_rev, key=lambda q: off([v[0] for v in blade_azimuths(read_vtp(q[2]), cfg).values()], 45.0))
        sn = read_vtp(pick[2])
        rows = centreline(sn, cfg, cfg.fuselage)
        rows_all += [(name, pick[0], x, (x - cfg.hub_f[0]) / cfg.R, phi, c, 100 * c) for x, phi, c in rows]
        series.append((name, [((x - cfg.hub_f[0]) / cfg.R, 100 * c) for x, _, c in rows], COLOURS[(n + 1) % len(COLOURS)]))
        under = [c for x, _, c in rows if abs(x - cfg.hub_f[0]) < cfg.R]
        summary["centreline_others"][name] = {"run": os.path.abspath(d), "step": pick[0],
                                              "mean_100Cp_under_disk": 100 * sum(under) / max(1, len(under))}
    under_on = [c for x, _, c in on if abs(x - cfg.hub_f[0]) < cfg.R]
    summary["centreline_rotor_on"]["mean_100Cp_under_disk"] = 100 * sum(under_on) / max(1, len(under_on))
    write_csv(os.path.join(out, "centreline.csv"), ["run", "step", "x", "x_minus_hub_over_R", "phi_deg", "Cp", "100Cp"], rows_all)
    svg_plot(os.path.join(out, "centreline.svg"), "upper centreline Cp (Fig. 9)", "(x - x_hub)/R", "100 Cp (Ref. 11)", series, invert_y=True)

    # blade sections at psi = 90 / 270
    step, t, path, snap, az = min(info, key=lambda i: off([v[0] for v in i[4].values()], 90.0))
    adv = min(az.items(), key=lambda kv: abs((kv[1][0] - 90.0 + 180) % 360 - 180))
    ret = min(az.items(), key=lambda kv: abs((kv[1][0] - 270.0 + 180) % 360 - 180))
    names = snap["field"]["component_names"]
    rows_all, series = [], []
    summary["blade_sections"] = {"step": step, "time": t}
    for n, (side, (cid, (psi, e, cells))) in enumerate((("advancing", adv), ("retreating", ret))):
        rr, rows = section(snap, cfg, cells, e)
        rows_all += [(side, names[cid], psi, rr, x, s, c) for x, s, c in rows]
        up = sorted((x, c) for x, s, c in rows if s == "upper")
        lo = sorted((x, c) for x, s, c in rows if s == "lower")
        series.append(("%s %s psi=%.0f upper" % (side, names[cid].split(".")[-1], psi), up, COLOURS[2 * n]))
        series.append(("%s lower" % side, lo, COLOURS[2 * n + 1]))
        summary["blade_sections"][side] = {"blade": names[cid], "psi_deg": psi, "r_over_R": rr,
                                           "min_Cp": min(c for _, _, c in rows), "max_Cp": max(c for _, _, c in rows),
                                           "min_Cp_x_c": min(rows, key=lambda r: r[2])[0]}
    write_csv(os.path.join(out, "blade_sections.csv"), ["side", "blade", "psi_deg", "r_over_R", "x_over_c", "surface", "Cp"], rows_all)
    svg_plot(os.path.join(out, "blade_sections.svg"), "blade section Cp at r/R = 0.7 (Fig. 11; local speed)", "x/c", "Cp", series, invert_y=True)

    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    json.dump(summary, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
