#!/usr/bin/python3
"""Generate a large lane-less (sublane) traffic scenario for SUMO.

The scenario mirrors mast's scale benchmark: a straight one-way road along x
(default 20 km x 12 m, 3 lanes of 4 m), cut into consecutive edges, with all
vehicles (default 10,000; 70 % cars 4.5 m x 1.8 m, 30 % motorcycles
2.0 m x 0.8 m) departing at t=0, spread along the whole road.

Only the Python standard library is used.  The network is built from plain
XML nodes/edges with `netconvert` (Debian package `sumo`).

Placement (so that every vehicle can be inserted at t=0):
  * vehicle i (after a seeded shuffle of the classes) goes to lane i % lanes;
  * each lane is filled with "rows" of vehicles standing side by side whose
    SUMO sublane blocks (width --lateral-resolution) do not overlap: with 4 m
    lanes and 0.8 m sublanes a car takes 3 sublanes and a motorcycle 2, so a
    row is car+motorcycle, motorcycle+motorcycle or a single car
    (departPosLat -0.8 for the car / +1.2 for the motorcycle, etc.); vehicles
    sharing a sublane would be leader/follower for SUMO and need
    length + minGap between them;
  * every edge holds m equally spaced row slots (fronts at j*edge_length/m,
    so no vehicle straddles an edge boundary) and the rows of a lane are
    spread evenly over all slots (slot pitch 8.33 m for the default case,
    i.e. >= 3.8 m bumper-to-bumper, above minGap 2.5 m);
  * vehicles are written front-most first so that a leader is always inserted
    before its follower; departSpeed defaults to "max" (the highest speed
    that is safe w.r.t. the vehicle ahead, capped by the vehicle's max speed).
  * the class (car / motorcycle) of every vehicle is drawn with a seeded RNG.
"""

import argparse
import collections
import math
import os
import random
import shutil
import subprocess
import sys
from xml.sax.saxutils import quoteattr

CAR = dict(id="car", vClass="passenger", length=4.5, width=1.8)
MOTO = dict(id="moto", vClass="motorcycle", length=2.0, width=0.8)


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--road-length", type=float, default=20000.0, help="road length [m] (default 20000)")
    p.add_argument("--edge-length", type=float, default=100.0,
                   help="length of each consecutive edge [m] (default 100 -> 200 edges)")
    p.add_argument("--lanes", type=int, default=3, help="number of lanes (default 3)")
    p.add_argument("--lane-width", type=float, default=4.0, help="lane width [m] (default 4.0)")
    p.add_argument("--vehicles", type=int, default=10000, help="number of vehicles (default 10000)")
    p.add_argument("--car-share", type=float, default=0.7, help="share of cars, rest motorcycles (default 0.7)")
    p.add_argument("--speed", type=float, default=10.0,
                   help="preferred/maximum speed of every vehicle [m/s] (default 10)")
    p.add_argument("--road-speed", type=float, default=13.89,
                   help="speed limit of the road [m/s], must be above --speed (default 13.89)")
    p.add_argument("--duration", type=float, default=60.0, help="simulated time [s] (default 60)")
    p.add_argument("--step", type=float, default=0.1, help="step length [s] (default 0.1)")
    p.add_argument("--lateral-resolution", type=float, default=0.8,
                   help="SUMO sublane width [m] (default 0.8)")
    p.add_argument("--seed", type=int, default=1, help="seed for class assignment and SUMO (default 1)")
    p.add_argument("--depart-speed", default="max",
                   help='SUMO departSpeed for all vehicles (default "max"; a number such as 10 '
                        'may make insertions fail because the ~12 m spacing is not '
                        'Krauss-safe at 10 m/s)')
    p.add_argument("--min-gap", type=float, default=None,
                   help="override minGap [m] of both types (default: SUMO defaults, 2.5 m)")
    p.add_argument("--sigma", type=float, default=None,
                   help="override Krauss driver imperfection sigma (default: SUMO default 0.5)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--netconvert", default="netconvert", help="netconvert binary (default: from PATH)")
    return p.parse_args(argv)


def fmt(x):
    return ("%.3f" % x).rstrip("0").rstrip(".")


def main(argv=None):
    a = parse_args(argv)
    if a.road_length <= 0 or a.edge_length <= 0 or a.lanes < 1 or a.lane_width <= 0:
        sys.exit("error: road/edge length, lanes and lane width must be positive")
    if a.vehicles < 1:
        sys.exit("error: --vehicles must be >= 1")
    if not 0.0 <= a.car_share <= 1.0:
        sys.exit("error: --car-share must be in [0, 1]")
    if a.road_speed <= a.speed:
        print("warning: --road-speed %.2f is not above --speed %.2f" % (a.road_speed, a.speed),
              file=sys.stderr)

    os.makedirs(a.out, exist_ok=True)
    nedges = int(round(a.road_length / a.edge_length))
    if nedges < 1 or abs(nedges * a.edge_length - a.road_length) > 1e-6 * a.road_length:
        sys.exit("error: --road-length must be a multiple of --edge-length")

    # ---- network: plain nodes / edges -------------------------------------
    nod = os.path.join(a.out, "road.nod.xml")
    edg = os.path.join(a.out, "road.edg.xml")
    net = os.path.join(a.out, "road.net.xml")
    with open(nod, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<nodes>\n')
        for i in range(nedges + 1):
            f.write('    <node id="n%d" x="%s" y="0" type="priority"/>\n' % (i, fmt(i * a.edge_length)))
        f.write('</nodes>\n')
    with open(edg, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<edges>\n')
        for i in range(nedges):
            # explicit length: the road is exactly road_length long
            f.write('    <edge id="e%d" from="n%d" to="n%d" numLanes="%d" width="%s" speed="%s" '
                    'length="%s" spreadType="center"/>\n'
                    % (i, i, i + 1, a.lanes, fmt(a.lane_width), fmt(a.road_speed), fmt(a.edge_length)))
        f.write('</edges>\n')
    nc = shutil.which(a.netconvert)
    if nc is None:
        sys.exit("error: netconvert not found; install SUMO: apt-get install sumo")
    cmd = [nc, "--node-files", nod, "--edge-files", edg, "--output-file", net,
           "--no-internal-links", "true",      # contiguous road, no junction-internal lanes
           "--no-turnarounds", "true",
           "--offset.disable-normalization", "true",
           "--xml-validation", "never",
           "--no-warnings", "true",
           "--verbose", "false"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout)
        sys.exit("error: netconvert failed (rc=%d)" % r.returncode)

    # ---- placement ---------------------------------------------------------
    # SUMO's sublane model treats two vehicles on the same lane as leader and
    # follower as soon as they share one sublane (width --lateral-resolution,
    # counted from the right lane edge).  So vehicles standing side by side on
    # one lane must occupy disjoint sublane blocks, otherwise the insertion
    # check demands length + minGap between them and insertion fails (and SUMO
    # then skips all further insertions on that edge in that step).
    # Each lane is therefore filled with "rows": a row is a set of vehicles with
    # the same front position whose sublane blocks do not overlap (4 m lane,
    # 0.8 m sublanes -> 5 sublanes: car = 3, motorcycle = 2 -> car+motorcycle
    # or motorcycle+motorcycle per row).
    res = a.lateral_resolution
    if res > 0:
        nsub = max(1, int(math.floor(a.lane_width / res + 1e-9)))
        units = {t["id"]: max(1, int(math.ceil((t["width"] + 0.1) / res - 1e-9))) for t in (CAR, MOTO)}
    else:                                   # no sublanes: one vehicle per row
        nsub, units = 1, {CAR["id"]: 1, MOTO["id"]: 1}

    rng = random.Random(a.seed)
    ncar = int(round(a.car_share * a.vehicles))
    classes = [CAR] * ncar + [MOTO] * (a.vehicles - ncar)
    rng.shuffle(classes)

    maxlen = max(CAR["length"], MOTO["length"])
    min_gap = a.min_gap if a.min_gap is not None else 2.5      # SUMO default minGap
    veh = []
    worst_gap = float("inf")
    for lane in range(a.lanes):
        # best-fit packing into rows, keeping the random order as far as possible
        rows = []                                   # list of [used_units, [vehicle types]]
        open_rows = {}                              # free units -> list of row indices (FIFO)
        for t in classes[lane::a.lanes]:
            u = units[t["id"]]
            if u > nsub:
                u = nsub
            r = None
            for free in range(u, nsub + 1):
                lst = open_rows.get(free)
                if lst:
                    r = lst.popleft()
                    break
            if r is None:
                rows.append([0, []])
                r = len(rows) - 1
            rows[r][0] += u
            rows[r][1].append(t)
            free = nsub - rows[r][0]
            if free > 0:
                open_rows.setdefault(free, collections.deque()).append(r)
        nrows = len(rows)
        if nrows == 0:
            continue
        # Row slots: every edge holds m equally spaced slots, fronts at
        # j*s - 0.01 (j = 1..m, s = edge_length/m), so no vehicle straddles an
        # edge boundary (SUMO 1.15 fails to insert some vehicles whose back
        # hangs into the previous edge) and the spacing is uniform along the
        # road.  The rows are spread evenly over all slots.
        m = int(math.ceil(nrows / float(nedges)))
        s_len = a.edge_length / m
        nslot_tot = nedges * m
        for k, (used, types) in enumerate(rows):
            slot = (k * nslot_tot) // nrows
            e, j = divmod(slot, m)
            rel = (j + 1) * s_len - 0.01
            front = e * a.edge_length + rel
            if k + 1 < nrows:
                nxt = ((k + 1) * nslot_tot) // nrows
                worst_gap = min(worst_gap, (nxt - slot) * s_len - maxlen)
            if s_len < max(t["length"] for t in types) + 0.01:
                worst_gap = min(worst_gap, -1.0)
            # lateral placement: consecutive sublane blocks from the right edge
            first = 0
            for t in types:
                u = min(units[t["id"]], nsub)
                if res > 0:
                    lo = -a.lane_width / 2.0 + first * res
                    hi = min(a.lane_width / 2.0, lo + u * res)
                    lat = 0.5 * (lo + hi)
                    # keep the vehicle inside the lane
                    lat = max(-a.lane_width / 2.0 + t["width"] / 2.0,
                              min(a.lane_width / 2.0 - t["width"] / 2.0, lat))
                else:
                    lat = 0.0
                first += u
                veh.append((front, lane, lat, e, rel, t))
    if worst_gap < min_gap:
        print("warning: smallest bumper-to-bumper gap %.2f m is below minGap %.2f m; "
              "not all vehicles can be inserted" % (worst_gap, min_gap), file=sys.stderr)
    # front-most first: leaders are inserted before their followers
    veh.sort(key=lambda v: (-v[0], v[1], v[2]))
    used_edges = sorted(set(v[3] for v in veh))
    spacing_info = worst_gap

    # ---- routes / vehicles -------------------------------------------------
    rou = os.path.join(a.out, "vehicles.rou.xml")
    with open(rou, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<routes>\n')
        for t in (CAR, MOTO):
            extra = ""
            if a.min_gap is not None:
                extra += ' minGap="%s"' % fmt(a.min_gap)
            if a.sigma is not None:
                extra += ' sigma="%s"' % fmt(a.sigma)
            f.write('    <vType id="%s" vClass="%s" length="%s" width="%s" maxSpeed="%s" '
                    'speedFactor="1" speedDev="0" laneChangeModel="SL2015" latAlignment="arbitrary" '
                    'carFollowModel="Krauss"%s/>\n'
                    % (t["id"], t["vClass"], fmt(t["length"]), fmt(t["width"]), fmt(a.speed), extra))
        for e in used_edges:
            f.write('    <route id="r%d" edges="%s"/>\n'
                    % (e, " ".join("e%d" % j for j in range(e, nedges))))
        for n, (front, lane, lat, e, rel, t) in enumerate(veh):
            f.write('    <vehicle id="v%d" type="%s" route="r%d" depart="0" departPos="%s" '
                    'departLane="%d" departPosLat="%s" departSpeed=%s/>\n'
                    % (n, t["id"], e, fmt(rel), lane, fmt(lat), quoteattr(str(a.depart_speed))))
        f.write('</routes>\n')

    # ---- configuration -----------------------------------------------------
    cfg = os.path.join(a.out, "scale.sumocfg")
    with open(cfg, "w") as f:
        f.write('''<?xml version="1.0" encoding="UTF-8"?>
<configuration>
    <input>
        <net-file value="road.net.xml"/>
        <route-files value="vehicles.rou.xml"/>
    </input>
    <time>
        <begin value="0"/>
        <end value="%s"/>
        <step-length value="%s"/>
    </time>
    <processing>
        <lateral-resolution value="%s"/>
        <max-depart-delay value="0"/>
        <time-to-teleport value="-1"/>
        <collision.action value="warn"/>
        <collision.mingap-factor value="0"/>
    </processing>
    <random_number>
        <seed value="%d"/>
    </random_number>
    <report>
        <no-step-log value="true"/>
        <duration-log.statistics value="true"/>
        <xml-validation value="never"/>
        <xml-validation.net value="never"/>
        <xml-validation.routes value="never"/>
    </report>
</configuration>
''' % (fmt(a.duration), fmt(a.step), fmt(a.lateral_resolution), a.seed))

    print("generated %s: %d edges x %s m, %d lanes x %s m, %d vehicles (%d cars, %d motorcycles), "
          "smallest bumper-to-bumper gap in a lane %.3f m"
          % (a.out, nedges, fmt(a.edge_length), a.lanes, fmt(a.lane_width), a.vehicles, ncar,
             a.vehicles - ncar, spacing_info))
    return 0


if __name__ == "__main__":
    sys.exit(main())
