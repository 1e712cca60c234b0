#!/usr/bin/env python3
"""Plain Python + NumPy port of one Monte Carlo rollout loop of the transition estimator, for comparison with the
C++ benchmark BM_StepsPaperRoomTruePose (bench/planning_bench.cpp).

What is ported (include/uav_mdp_nav/core): closed_loop.h's flyClosedLoop with the switching controller
(switching_controller.h: DFL of eqs. 8/18/19 with the compensator floor and anti-windup, the heading controller of
eq. 9 with the stable sign, eq. 7's switching with the approach radius and the Arrived hysteresis), the per-step
noise of eqs. 3-4 folded into the velocity (unicycle_model.h), and the footprint check as one lookup in a
clearance field (footprint_collision.h's DistanceFieldChecker: 2x supersampled, the same conservative bound).

Settings as in the C++ benchmark: default noise (eta 0.1, sigma 0.01, per step), dt 0.05 s, 60 s limit, the
controller sees the true pose (belief error off), every directed hop of paper_room in turn, stop at the first
collision. The random numbers differ (NumPy's PCG64 + its ziggurat instead of xoshiro256+ + Boost's), so the
figures are statistical, not bit-for-bit; steps per rollout is printed to check the port flies the same loop.

Two versions, both timed in CPU time (time.process_time) over the rollout loop only (the field is built first):
  scalar  one rollout at a time, one Python iteration per step (math on floats; the step's two normals pre-drawn
          per rollout as one NumPy array, the natural way to avoid a Python-level RNG call per draw);
  batch   the rollouts of one hop as arrays, one vectorised NumPy step for all rollouts still flying.

Usage: /usr/bin/python3 scripts/bench_numpy_rollouts.py [--rollouts-scalar 20] [--rollouts-batch 1000] [--repeat 3]
"""
import argparse
import math
import os
import re
import sys
import time

import numpy as np

try:
    from scipy import ndimage
except ImportError:  # pragma: no cover - the field then comes from a brute-force NumPy transform
    ndimage = None

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# ControllerParams defaults (switching_controller.h)
KP1 = KP2 = 0.5
KD1 = KD2 = 1.4142135623730951
MIN_XI = 0.02
HEADING_GAIN = 0.5
HEADING_SHAPE = 2.0
SWITCH_RADIUS = 0.1
APPROACH_RADIUS = 0.05
HEADING_TOL = 0.01
V_MAX = 0.4
W_MAX = 0.5
# MotionNoiseParams defaults (unicycle_model.h), per step
ETA_V = ETA_W = 0.1
SIGMA_V = SIGMA_W = 0.01
DT = 0.05
MAX_TIME = 60.0
FOOTPRINT_RADIUS = 0.25
SUPERSAMPLING = 2

IDLE, DFL, HEADING, ARRIVED = 0, 1, 2, 3
TWO_PI = 2.0 * math.pi


# ----------------------------------------------------------------------------------------------- map and field
def read_map_yaml(path):
    text = open(path).read()
    get = lambda key: re.search(r"^%s:\s*(.+)$" % key, text, re.M).group(1).strip()
    origin = [float(v) for v in re.findall(r"[-+0-9.eE]+", get("origin"))]
    return {
        "image": os.path.join(os.path.dirname(path), get("image")),
        "resolution": float(get("resolution")),
        "origin": origin[:2],
        "negate": int(get("negate")),
        "free_thresh": float(get("free_thresh")),
    }


def read_pgm(path):
    data = open(path, "rb").read()
    tokens, pos = [], 0
    while len(tokens) < 4:  # magic, width, height, maxval; comments start with '#'
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        tokens.append(data[pos:end])
        pos = end
    pos += 1  # the single whitespace before the raster
    assert tokens[0] == b"P5" and int(tokens[3]) < 256, "only 8-bit binary PGM"
    width, height = int(tokens[1]), int(tokens[2])
    return np.frombuffer(data, np.uint8, width * height, pos).reshape(height, width)


def brute_force_edt(free):
    """Distance from every cell centre to the nearest blocked cell centre (in cells), vectorised in chunks."""
    blocked = np.argwhere(~free).astype(np.float64)
    out = np.zeros(free.shape)
    cells = np.argwhere(free).astype(np.float64)
    for i in range(0, len(cells), 2048):
        c = cells[i:i + 2048]
        d2 = ((c[:, None, :] - blocked[None, :, :]) ** 2).sum(-1).min(1)
        out[tuple(cells[i:i + 2048].astype(int).T)] = np.sqrt(d2)
    return out


class ClearanceField:
    """DistanceFieldChecker: clearance of every sub-cell, a lower bound; isFree = clearance > radius."""

    def __init__(self, map_yaml):
        meta = read_map_yaml(map_yaml)
        pixels = read_pgm(meta["image"]).astype(np.float64)
        if meta["negate"]:
            pixels = 255.0 - pixels
        free_cells = ((255.0 - pixels) / 255.0) < meta["free_thresh"]  # anything but free is blocked
        free_cells = free_cells[::-1, :]  # row 0 of the image is the top (largest y)
        s = SUPERSAMPLING
        sub = np.kron(free_cells, np.ones((s, s), dtype=bool))
        padded = np.zeros((sub.shape[0] + 2, sub.shape[1] + 2), dtype=bool)  # outside the map is blocked
        padded[1:-1, 1:-1] = sub
        dist = ndimage.distance_transform_edt(padded) if ndimage is not None else brute_force_edt(padded)
        dist = dist[1:-1, 1:-1]
        sub_cell = meta["resolution"] / s
        margin = math.sqrt(2.0) * sub_cell + 1e-6
        self.clearance = np.where(dist > 0, dist * sub_cell - margin, -sub_cell).astype(np.float32)
        self.rows, self.cols = self.clearance.shape
        self.origin_x, self.origin_y = meta["origin"]
        self.inv_cell = s / meta["resolution"]
        self.radius = np.float32(FOOTPRINT_RADIUS)
        self.free_flat = (self.clearance > self.radius).ravel().tolist()  # Python list: fast scalar indexing
        self.free_grid = self.clearance > self.radius

    def is_free(self, x, y):
        fx = (x - self.origin_x) * self.inv_cell
        fy = (y - self.origin_y) * self.inv_cell
        if not (fx >= 0.0 and fy >= 0.0 and fx < self.cols and fy < self.rows):
            return False
        return self.free_flat[int(fy) * self.cols + int(fx)]

    def is_free_many(self, x, y):
        fx = (x - self.origin_x) * self.inv_cell
        fy = (y - self.origin_y) * self.inv_cell
        inside = (fx >= 0.0) & (fy >= 0.0) & (fx < self.cols) & (fy < self.rows)
        ix = np.where(inside, fx, 0.0).astype(np.intp)
        iy = np.where(inside, fy, 0.0).astype(np.intp)
        return inside & self.free_grid[iy, ix]


def read_hops(roadmap_yaml):
    text = open(roadmap_yaml).read()
    nodes = {int(i): (float(x), float(y))
             for i, x, y in re.findall(r"\{id:\s*(-?\d+),\s*x:\s*([-+0-9.eE]+),\s*y:\s*([-+0-9.eE]+)", text)}
    hops = []
    for a, b in re.findall(r"\{from:\s*(-?\d+),\s*to:\s*(-?\d+)", text):  # both directions, as directedHops
        a, b = int(a), int(b)
        hops.append((a, b, nodes[a], nodes[b]))
        hops.append((b, a, nodes[b], nodes[a]))
    return hops


# ----------------------------------------------------------------------------------------------- scalar rollout
def wrap(a):
    if -math.pi <= a < math.pi:
        return a
    w = math.fmod(a + math.pi, TWO_PI)
    if w < 0.0:
        w += TWO_PI
    return w - math.pi


def clamp(v, limit):
    return limit if v > limit else (-limit if v < -limit else v)


def fly_scalar(start, target, field, normals, max_steps):
    """flyClosedLoop(Switching, true pose, per-step noise) with the collision visitor; returns steps flown."""
    x, y, th = start
    tx, ty, tth = target
    ct, st = math.cos(tth), math.sin(tth)
    scale = 1.0 / math.sqrt(DT)
    mode = IDLE
    xi = MIN_XI if (tx - x) * math.cos(th) + (ty - y) * math.sin(th) >= 0.0 else -MIN_XI
    steps = 0
    for step in range(max_steps):
        # targetError (eq. 8)
        dx, dy = x - tx, y - ty
        ex = ct * dx + st * dy
        ey = -st * dx + ct * dy
        eth = wrap(th - tth)
        ep = math.sqrt(dx * dx + dy * dy)
        # SwitchingController::update (eq. 7)
        handover = APPROACH_RADIUS if (mode == IDLE or mode == DFL) else SWITCH_RADIUS
        if ep >= handover:
            if mode != DFL:
                xi = MIN_XI if (tx - x) * math.cos(th) + (ty - y) * math.sin(th) >= 0.0 else -MIN_XI
            mode = DFL
            c, s = math.cos(eth), math.sin(eth)
            u1 = -KP1 * ex - KD1 * xi * c  # eq. 19
            u2 = -KP2 * ey - KD2 * xi * s
            w = (u2 * c - u1 * s) / xi  # eq. 18
            xi_next = xi + (u1 * c + u2 * s) * DT
            if abs(xi_next) < MIN_XI:
                xi_next = math.copysign(MIN_XI, xi)
            xi = clamp(xi_next, V_MAX)
            v, w = xi, clamp(w, W_MAX)
        else:
            band = 2.0 * HEADING_TOL if mode == ARRIVED else HEADING_TOL
            mode = ARRIVED if abs(eth) < band else HEADING
            if mode == ARRIVED:
                break
            v, w = 0.0, clamp(-HEADING_GAIN * math.tanh(HEADING_SHAPE * eth), W_MAX)  # eq. 9
        # NoisyUnicycle::step (eqs. 3-4, per step, folded into the velocity)
        va = v + normals[step, 0] * (ETA_V * abs(v) + SIGMA_V) * scale
        wa = w + normals[step, 1] * (ETA_W * abs(w) + SIGMA_W) * scale
        d = va * DT
        x, y, th = x + d * math.cos(th), y + d * math.sin(th), wrap(th + wa * DT)
        steps = step + 1
        if not field.is_free(x, y):
            break
    return steps


# ----------------------------------------------------------------------------------------------- batch rollouts
def fly_batch(start, target, field, n, max_steps, rng):
    """n rollouts of one hop in lock-step as arrays; returns the total number of steps flown."""
    x = np.full(n, start[0])
    y = np.full(n, start[1])
    th = np.full(n, start[2])
    tx, ty, tth = target
    ct, st = math.cos(tth), math.sin(tth)
    scale = 1.0 / math.sqrt(DT)
    mode = np.full(n, IDLE, dtype=np.int8)
    xi = np.where((tx - x) * np.cos(th) + (ty - y) * np.sin(th) >= 0.0, MIN_XI, -MIN_XI)
    flying = np.ones(n, dtype=bool)
    total = 0
    for _ in range(max_steps):
        idx = np.flatnonzero(flying)
        if idx.size == 0:
            break
        px, py, pth, pm, pxi = x[idx], y[idx], th[idx], mode[idx], xi[idx]
        dx, dy = px - tx, py - ty
        ex = ct * dx + st * dy
        ey = -st * dx + ct * dy
        eth = np.mod(pth - tth + math.pi, TWO_PI) - math.pi
        ep = np.sqrt(dx * dx + dy * dy)
        approaching = (pm == IDLE) | (pm == DFL)
        dfl = ep >= np.where(approaching, APPROACH_RADIUS, SWITCH_RADIUS)
        restart = dfl & (pm != DFL)
        ahead = (tx - px) * np.cos(pth) + (ty - py) * np.sin(pth)
        pxi = np.where(restart, np.where(ahead >= 0.0, MIN_XI, -MIN_XI), pxi)
        c, s = np.cos(eth), np.sin(eth)
        u1 = -KP1 * ex - KD1 * pxi * c
        u2 = -KP2 * ey - KD2 * pxi * s
        w_dfl = (u2 * c - u1 * s) / pxi
        xi_next = pxi + (u1 * c + u2 * s) * DT
        xi_next = np.where(np.abs(xi_next) < MIN_XI, np.copysign(MIN_XI, pxi), xi_next)
        xi_next = np.clip(xi_next, -V_MAX, V_MAX)
        band = np.where(pm == ARRIVED, 2.0 * HEADING_TOL, HEADING_TOL)
        new_mode = np.where(dfl, DFL, np.where(np.abs(eth) < band, ARRIVED, HEADING)).astype(np.int8)
        v = np.where(dfl, xi_next, 0.0)
        w = np.where(dfl, np.clip(w_dfl, -W_MAX, W_MAX),
                     np.clip(-HEADING_GAIN * np.tanh(HEADING_SHAPE * eth), -W_MAX, W_MAX))
        xi[idx] = np.where(dfl, xi_next, pxi)
        mode[idx] = new_mode
        moving = new_mode != ARRIVED  # arrived rollouts stop before the step, as in flyClosedLoop
        z = rng.standard_normal((2, idx.size))
        va = v + z[0] * (ETA_V * np.abs(v) + SIGMA_V) * scale
        wa = w + z[1] * (ETA_W * np.abs(w) + SIGMA_W) * scale
        d = va * DT
        nx = px + d * np.cos(pth)
        ny = py + d * np.sin(pth)
        nth = np.mod(pth + wa * DT + math.pi, TWO_PI) - math.pi
        x[idx] = np.where(moving, nx, px)
        y[idx] = np.where(moving, ny, py)
        th[idx] = np.where(moving, nth, pth)
        total += int(moving.sum())
        hit = moving & ~field.is_free_many(nx, ny)
        flying[idx] = moving & ~hit
    return total


def hop_poses(hop):
    _, _, (fx, fy), (tx, ty) = hop
    heading = math.atan2(ty - fy, tx - fx)
    return (fx, fy, heading), (tx, ty, heading)


def run_scalar(field, hops, rollouts_per_hop, seed):
    rng = np.random.default_rng(seed)
    max_steps = int(MAX_TIME / DT + 0.5)
    steps = rollouts = 0
    t0 = time.process_time()
    for _ in range(rollouts_per_hop):
        for hop in hops:  # every hop in turn, as the C++ benchmark
            start, target = hop_poses(hop)
            normals = rng.standard_normal((max_steps, 2))
            steps += fly_scalar(start, target, field, normals, max_steps)
            rollouts += 1
    return steps, rollouts, time.process_time() - t0


def run_batch(field, hops, rollouts_per_hop, seed):
    rng = np.random.default_rng(seed)
    max_steps = int(MAX_TIME / DT + 0.5)
    steps = 0
    t0 = time.process_time()
    for hop in hops:
        start, target = hop_poses(hop)
        steps += fly_batch(start, target, field, rollouts_per_hop, max_steps, rng)
    return steps, rollouts_per_hop * len(hops), time.process_time() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--map", default=os.path.join(ROOT, "maps", "paper_room.yaml"))
    parser.add_argument("--roadmap", default=os.path.join(ROOT, "maps", "paper_room_roadmap.yaml"))
    parser.add_argument("--rollouts-scalar", type=int, default=20, help="rollouts per hop, scalar loop")
    parser.add_argument("--rollouts-batch", type=int, default=1000, help="rollouts per hop, batch version")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    t0 = time.process_time()
    field = ClearanceField(args.map)
    hops = read_hops(args.roadmap)
    print("field %dx%d (%s), %d directed hops, built in %.2f s CPU" %
          (field.cols, field.rows, "scipy EDT" if ndimage is not None else "numpy brute force", len(hops),
           time.process_time() - t0))
    for name, run, n in (("scalar", run_scalar, args.rollouts_scalar), ("batch", run_batch, args.rollouts_batch)):
        rates = []
        for r in range(args.repeat):
            steps, rollouts, cpu = run(field, hops, n, args.seed + r)
            rates.append(steps / cpu)
            print("%-6s run %d: %d rollouts, %d steps (%.1f per rollout), %.2f s CPU, %.3g steps/s" %
                  (name, r + 1, rollouts, steps, steps / rollouts, cpu, steps / cpu))
            sys.stdout.flush()
        print("%-6s median: %.3g steps/s" % (name, sorted(rates)[len(rates) // 2]))


if __name__ == "__main__":
    main()
