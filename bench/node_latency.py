#!/usr/bin/env python3
"""Call latency and peak memory of the planner node against the number of candidates.

For each count N (and each solver, each timeout): a synthetic 60 x 60 m office map (rooms, doors,
0.05 m cells) and N candidates in free space are published by object_search_scenario_publisher; a
fresh object_search_planner_node (config/planner.yaml: max_memory_mb 1024) gets one plan_search
call with the given planning_timeout, then two replans (unless --no-replans); the wall time of
the call, its answer, the node's peak resident memory (VmHWM of /proc/<pid>/status) and the peak
of its largest solver child (CBC/CLP; /diagnostics, "peak memory of a solver child") are recorded.

  bench/node_latency.py [--counts 10,100,500,1000,2000] [--timeout 10 | --timeouts 10,30]
                        [--budget 600] [--seed 1] [--solver auto | --solvers auto,heuristic,dp]
                        [--no-replans] [--table latency|memory] [--map MAP.yaml --start X,Y]
                        [--param NAME=VALUE ...] [--robots 1,3,5]
                        [--out bench/results/node_latency.csv]

--table memory writes the peak-memory table (one row per count, solver and timeout) instead of
the latency one. --map plans on a real map (e.g. data/maps/turtlebot3_office_real/map_office_raw.yaml)
with candidates drawn in its free space, at least 0.3 m from anything not free.

--robots M1,M2,... measures team calls instead (issue 24): per robots count M and candidate count
a fresh node gets one plan_team call for robot_0..robot_<M-1> (use_start: robot_0 at the
candidates' start, the others drawn from --seed in free cells 8 m apart; time_budget --budget
each; solver --solver/--solvers, where auto is the default ~team_solver), then two background
replans: an IDENTIFIED ObservationResult for robot_0's first planned viewpoint (robot_id,
viewpoint_id) published on /observation_results, timed until the latched ~team_plan with a larger
`replans` arrives. Peak RSS covers all three; the team table replaces the latency one.

Needs a built workspace (scripts/build); runs its own roscore on a free port.
"""
import argparse
import csv
import math
import os
import random
import re
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEVEL = os.path.join(ROOT, "build/.catkin_ws", "devel")
BIN = os.path.join(DEVEL, "lib", "object_search_planner")

SIZE_M, RES = 60.0, 0.05


def office_map(rng):
    """Cells: 0 free, 1 wall. 6 x 6 rooms of 10 m with 1.2 m doors, 0.15 m walls."""
    n = int(SIZE_M / RES)
    cells = bytearray(n * n)
    wall = int(0.15 / RES)
    door = int(1.2 / RES)
    room = int(10.0 / RES)

    def block(x0, y0, x1, y1):
        for y in range(max(0, y0), min(n, y1)):
            cells[y * n + max(0, x0):y * n + min(n, x1)] = b"\x01" * (min(n, x1) - max(0, x0))

    for k in range(0, n + 1, room):
        block(k - wall, 0, k + wall, n)  # vertical walls
        block(0, k - wall, n, k + wall)  # horizontal walls
    for i in range(6):
        for j in range(6):
            cx, cy = i * room + room // 2, j * room + room // 2
            # doors east and north of each room
            for y in range(cy - door // 2, cy + door // 2):
                for x in range((i + 1) * room - wall, (i + 1) * room + wall):
                    if 0 < x < n - wall and 0 <= y < n:
                        cells[y * n + x] = 0
            for x in range(cx - door // 2, cx + door // 2):
                for y in range((j + 1) * room - wall, (j + 1) * room + wall):
                    if 0 < y < n - wall and 0 <= x < n:
                        cells[y * n + x] = 0
            # a table in each room
            tx, ty = cx + rng.randint(-60, 60), cy + rng.randint(-60, 60)
            block(tx - 10, ty - 6, tx + 10, ty + 6)
    return n, cells


def write_map(dirname, n, cells):
    pgm = os.path.join(dirname, "office60.pgm")
    with open(pgm, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (n, n))
        # map_server: row 0 of the image is the top (largest y)
        for y in range(n - 1, -1, -1):
            f.write(bytes(0 if c else 254 for c in cells[y * n:(y + 1) * n]))
    yml = os.path.join(dirname, "office60.yaml")
    with open(yml, "w") as f:
        f.write("image: office60.pgm\nresolution: %.3f\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n" % RES)
    return yml


class Grid:
    """Cells row by row from the bottom (y up): 0 free, 1 not free (wall or unknown)."""

    def __init__(self, w, h, res, ox, oy, cells):
        self.w, self.h, self.res, self.ox, self.oy, self.cells = w, h, res, ox, oy, cells


def read_map(yaml_path):
    """A map_server YAML + PGM (P5) as a Grid: free where the occupancy is below free_thresh."""
    keys = {}
    with open(yaml_path) as f:
        for line in f:
            if ":" in line:
                k, v = line.split(":", 1)
                keys[k.strip()] = v.strip()
    origin = [float(v) for v in keys["origin"].strip("[]").split(",")]
    res, negate, free_thresh = float(keys["resolution"]), int(keys.get("negate", "0")), float(keys["free_thresh"])
    with open(os.path.join(os.path.dirname(yaml_path), keys["image"]), "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, maxval; comments skipped
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    if fields[0] != b"P5":
        sys.exit("node_latency: %s: only binary PGM (P5) maps" % keys["image"])
    w, h, maxval = int(fields[1]), int(fields[2]), int(fields[3])
    pixels = data[pos + 1:pos + 1 + w * h]
    cells = bytearray(w * h)
    for y in range(h):  # image row 0 is the top (largest y)
        row = pixels[(h - 1 - y) * w:(h - y) * w]
        for x, p in enumerate(row):
            occ = p / maxval if negate else (maxval - p) / maxval
            cells[y * w + x] = 0 if occ < free_thresh else 1
    return Grid(w, h, res, origin[0], origin[1], cells)


def free_far_from_walls(g, x, y, clearance):
    r = int(clearance / g.res)
    cx, cy = int((x - g.ox) / g.res), int((y - g.oy) / g.res)
    for yy in range(cy - r, cy + r + 1):
        for xx in range(cx - r, cx + r + 1):
            if not (0 <= xx < g.w and 0 <= yy < g.h) or g.cells[yy * g.w + xx]:
                return False
    return True


def write_candidates(dirname, g, count, rng, start):
    path = os.path.join(dirname, "cands_%d.yaml" % count)
    with open(path, "w") as f:
        f.write("frame_id: map\nstart: {x: %.2f, y: %.2f, yaw: 0.0}\ncandidates:\n" % start)
        k = 0
        while k < count:
            x = rng.uniform(g.ox + 0.5, g.ox + g.w * g.res - 0.5)
            y = rng.uniform(g.oy + 0.5, g.oy + g.h * g.res - 0.5)
            if not free_far_from_walls(g, x, y, 0.3):
                continue
            f.write("  - {id: c%d, label: cup, x: %.3f, y: %.3f, z: 0.75, score: %.2f}\n"
                    % (k, x, y, rng.uniform(0.5, 1.0)))
            k += 1
    return path


def free_port():
    s = socket.socket()
    s.bind(("", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def peak_rss_mb(pid):
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def write_memory_markdown(rows, path):
    with open(path, "w") as f:
        f.write("| candidates | solver | timeout s | call s | status | objects planned | node peak RSS MB (VmHWM) "
                "| RSS before the call MB | solver child peak MB | memory limit hit | note |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            msg = r["message"]
            note = "" if r["status"] == "optimal" else msg[:110].replace("|", "/")
            f.write("| %s | %s | %g | %.2f | %s | %s | %.0f | %.0f | %s | %s | %s |\n" % (
                r["candidates"], r["solver"], r["timeout_s"], r["latency_s"], r["status"], r["planned_objects"],
                r["peak_rss_mb"], r["rss_before_call_mb"],
                "%.0f" % r["child_peak_rss_mb"] if r["child_peak_rss_mb"] == r["child_peak_rss_mb"] else "?",
                "yes" if r["memory_limit_hit"] else "no", note))


def write_markdown(rows, path):
    with open(path, "w") as f:
        f.write("| candidates | first call s | within timeout + 1 s | build s | solve s | status | objects planned "
                "| peak RSS MB | replan call s | replan build s | 2nd replan build s | note |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            note = r["message"].split("[", 1)[1].rstrip("]").replace("] [", "; ") if "[" in r["message"] else ""
            f.write("| %s | %.2f | %s | %s | %s | %s | %s | %.0f | %.2f | %s | %s | %s |\n" % (
                r["candidates"], r["latency_s"], "yes" if r["within_timeout_plus_1s"] else "**no**",
                r["build_s"], r["solve_s"], r["status"], r["planned_objects"], r["peak_rss_mb"],
                r["replan_latency_s"], r["replan_build_s"], r.get("replan2_build_s", "nan"), note))


def team_starts(g, start, count, rng):
    """Robot starts: robot_0 at the candidates' start, the others drawn (from --seed) in free cells
    0.3 m from anything not free and at least 8 m from every other start (fewer tries: 4 m)."""
    starts = [(start[0], start[1], 0.0)]
    tries = 0
    while len(starts) < count:
        tries += 1
        x = rng.uniform(g.ox + 0.5, g.ox + g.w * g.res - 0.5)
        y = rng.uniform(g.oy + 0.5, g.oy + g.h * g.res - 0.5)
        sep = 8.0 if tries < 5000 else 4.0
        if free_far_from_walls(g, x, y, 0.3) and all(math.hypot(x - sx, y - sy) >= sep for sx, sy, _ in starts):
            starts.append((round(x, 2), round(y, 2), round(rng.uniform(-math.pi, math.pi), 3)))
    return starts


def team_runs(a, rospy, launch, child_peak, stop, rows, counts, solvers, timeouts, robots_counts, starts):
    """--robots: per robots count M, candidate count, solver and timeout a fresh node, one plan_team
    call for robot_0..robot_<M-1> (use_start, budget --budget each), then two background replans:
    an IDENTIFIED ObservationResult for robot_0's first planned viewpoint (robot_id, viewpoint_id)
    on /observation_results, timed from the publish to the latched ~team_plan whose `replans` grew."""
    import threading
    from geometry_msgs.msg import Pose
    from object_search_planner.msg import ObservationResult, RobotRequest, TeamPlan
    from object_search_planner.srv import PlanTeam, PlanTeamRequest
    obs_pub = rospy.Publisher("/observation_results", ObservationResult, queue_size=10)
    runs = [(m, c, s, t) for m in robots_counts for c in counts for s in solvers for t in timeouts]
    for run, (m, count, solver, timeout) in enumerate(runs):
        h = launch(run, count)
        name, planner = h["name"], h["planner"]
        got = {"plan": None}
        cv = threading.Condition()

        def on_plan(msg):
            with cv:
                got["plan"] = msg
                cv.notify_all()

        sub = rospy.Subscriber("/%s/team_plan" % name, TeamPlan, on_plan)
        for _ in range(100):  # the node's subscription to our results publisher
            if obs_pub.get_num_connections() > 0:
                break
            time.sleep(0.1)
        robots = []
        for k in range(m):
            pose = Pose()
            pose.position.x, pose.position.y = starts[k][0], starts[k][1]
            pose.orientation.z, pose.orientation.w = math.sin(starts[k][2] / 2), math.cos(starts[k][2] / 2)
            robots.append(RobotRequest(id="robot_%d" % k, time_budget=a.budget, use_start=True, start=pose))
        call = rospy.ServiceProxy("/%s/plan_team" % name, PlanTeam)
        base_rss = peak_rss_mb(planner.pid)
        t0 = time.monotonic()
        r = call(PlanTeamRequest(robots=robots, solver=solver, planning_timeout=timeout))
        latency = time.monotonic() - t0
        first_rss = peak_rss_mb(planner.pid)
        row = {"robots": m, "candidates": count, "solver": solver, "timeout_s": timeout, "budget_s": a.budget,
               "latency_s": round(latency, 3), "within_timeout_plus_1s": latency <= timeout + 1.0,
               "success": r.success, "status": r.plan.status, "planned_objects": r.plan.objects,
               "makespan_s": round(r.plan.makespan, 1), "expected_reward": round(r.plan.expected_reward, 3),
               "robots_with_views": sum(1 for p in r.plan.plans if p.viewpoints),
               "first_call_peak_rss_mb": round(first_rss, 1), "rss_before_call_mb": round(base_rss, 1)}
        plan = r.plan
        for k in (1, 2):  # two background replans
            lat, res = float("nan"), None
            ids = list(plan.robot_ids)
            order = [ids.index("robot_0")] if "robot_0" in ids else []
            order += [i for i in range(len(ids)) if i not in order]
            views = [(ids[i], plan.plans[i].viewpoints[0]) for i in order if plan.plans[i].viewpoints]
            if r.success and views:
                robot, v = views[0]  # robot_0's first viewpoint (another robot's if robot_0 has none)
                before = plan.replans
                obs = ObservationResult(object_id=v.object_id, robot_id=robot, viewpoint_id=v.viewpoint_id,
                                        result=ObservationResult.IDENTIFIED)
                obs.header.stamp = rospy.Time.now()
                t1 = time.monotonic()
                obs_pub.publish(obs)
                with cv:
                    cv.wait_for(lambda: got["plan"] is not None and got["plan"].replans > before,
                                timeout=timeout + 30.0)
                    if got["plan"] is not None and got["plan"].replans > before:
                        lat, res = time.monotonic() - t1, got["plan"]
            row["replan%d_s" % k] = round(lat, 3)
            row["replan%d_within" % k] = lat <= timeout + 1.0
            row["replan%d_status" % k] = res.status if res else "no plan"
            row["replan%d_objects" % k] = res.objects if res else 0
            row["replan%d_makespan_s" % k] = round(res.makespan, 1) if res else float("nan")
            if res is None:
                break
            plan = res
        for k in (1, 2):
            row.setdefault("replan%d_s" % k, float("nan"))
            row.setdefault("replan%d_within" % k, False)
            row.setdefault("replan%d_status" % k, "not run")
            row.setdefault("replan%d_objects" % k, 0)
            row.setdefault("replan%d_makespan_s" % k, float("nan"))
        called = time.monotonic()
        row["peak_rss_mb"] = round(peak_rss_mb(planner.pid), 1)
        row["child_peak_rss_mb"] = child_peak(name, called)
        child = row["child_peak_rss_mb"] if row["child_peak_rss_mb"] == row["child_peak_rss_mb"] else 0.0
        row["under_1gb"] = row["peak_rss_mb"] + child < 1024.0
        row["memory_limit_hit"] = "memory limit" in r.message
        row["message"] = r.message[:200]
        sub.unregister()
        text = stop(h)
        row["warnings"] = len(re.findall(r"WARN", text))
        rows.append(row)
        print(row, flush=True)


def write_team_markdown(rows, path):
    with open(path, "w") as f:
        f.write("| robots | candidates | solver | first call s | within timeout + 1 s | status | objects planned "
                "| robots with views | makespan s | replan 1 s | replan 2 s | replans within timeout + 1 s "
                "| replan objects | node peak RSS MB | solver child peak MB | node + child < 1 GB | note |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            note = r["message"].split("[", 1)[1].rstrip("]").replace("] [", "; ") if "[" in r["message"] else ""
            if not r["success"]:
                note = r["message"]
            within = r["replan1_within"] and r["replan2_within"]
            f.write("| %d | %d | %s | %.2f | %s | %s | %d | %d/%d | %.0f | %.2f | %.2f | %s | %s, %s | %.0f | %s | %s | %s |\n" % (
                r["robots"], r["candidates"], r["solver"], r["latency_s"],
                "yes" if r["within_timeout_plus_1s"] else "**no**", r["status"], r["planned_objects"],
                r["robots_with_views"], r["robots"], r["makespan_s"], r["replan1_s"], r["replan2_s"],
                "yes" if within else "**no**", r["replan1_objects"], r["replan2_objects"], r["peak_rss_mb"],
                "%.0f" % r["child_peak_rss_mb"] if r["child_peak_rss_mb"] == r["child_peak_rss_mb"] else "?",
                "yes" if r["under_1gb"] else "**no**", note[:120].replace("|", "/")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--counts", default="10,100,500,1000,2000")
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--timeouts", default="", help="several timeouts, e.g. 10,30 (overrides --timeout)")
    ap.add_argument("--budget", type=float, default=600.0)
    ap.add_argument("--solver", default="auto")
    ap.add_argument("--solvers", default="", help="several solvers, e.g. auto,heuristic,dp (overrides --solver)")
    ap.add_argument("--no-replans", action="store_true", help="only the first call per node")
    ap.add_argument("--table", choices=["latency", "memory"], default="latency")
    ap.add_argument("--map", default="", help="a map_server YAML instead of the synthetic 60 x 60 m office")
    ap.add_argument("--start", default="-0.38,0.98", help="with --map: the robot's start x,y (default: the "
                    "office map's, config/candidates/office.yaml)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="a planner parameter over config/planner.yaml, e.g. max_viewpoints_total=6000 (repeatable)")
    ap.add_argument("--robots", default="", help="team calls (plan_team) with these robot counts, e.g. 1,3,5: "
                    "per count of robots and candidates one call, then two background replans (team table)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "node_latency.csv"))
    a = ap.parse_args()
    counts = [int(c) for c in a.counts.split(",")]
    robots_counts = [int(m) for m in a.robots.split(",")] if a.robots else []
    solvers = a.solvers.split(",") if a.solvers else [a.solver]
    timeouts = [float(t) for t in a.timeouts.split(",")] if a.timeouts else [a.timeout]
    if not os.path.exists(os.path.join(BIN, "object_search_planner_node")):
        sys.exit("node_latency: build first (scripts/build)")
    rng = random.Random(a.seed)
    tmp = tempfile.mkdtemp(prefix="osp_latency_")
    if a.map:
        map_yaml = os.path.abspath(a.map)
        grid = read_map(map_yaml)
        start = tuple(float(v) for v in a.start.split(","))
        if not free_far_from_walls(grid, start[0], start[1], 0.0):
            sys.exit("node_latency: --start %s is not in free space of %s" % (a.start, a.map))
    else:
        n, cells = office_map(rng)
        map_yaml = write_map(tmp, n, cells)
        grid, start = Grid(n, n, RES, 0.0, 0.0, cells), (5.0, 5.0)

    port = free_port()
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://localhost:%d" % port
    env["ROS_HOME"] = os.path.join(tmp, "ros_home")
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    env["ROSCONSOLE_STDOUT_LINE_BUFFERED"] = "1"  # the node's log lines reach its file at once
    # The devel space's environment, for the package's messages and rospack.
    out = subprocess.run(["bash", "-c", "source %s/setup.bash && env -0" % DEVEL], env=env, capture_output=True, check=True)
    for item in out.stdout.split(b"\0"):
        if b"=" in item:
            k, v = item.split(b"=", 1)
            env[k.decode()] = v.decode()
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rows = []
    try:
        time.sleep(3)
        sys.path[:0] = [p for p in env.get("PYTHONPATH", "").split(":") if p]
        os.environ.update(env)
        import rospy  # noqa: E402
        from object_search_planner.srv import PlanSearch, PlanSearchRequest  # noqa: E402
        rospy.init_node("node_latency_bench", anonymous=True, disable_signals=True)
        from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
        diagnostics = {}  # status name -> (receipt time, {key: value})

        def on_diagnostics(m):
            for st in m.status:
                diagnostics[st.name] = (time.monotonic(), {kv.key: kv.value for kv in st.values})

        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics)
        # One candidate set per count (drawn in the order of --counts, as before --solvers), shared by its runs.
        cand_files = {}
        for count in counts:
            cand_files[count] = write_candidates(tmp, grid, count, rng, start)
        def launch(run, count):
            """A scenario publisher and a fresh planner node for one run, ready (map and candidates in)."""
            ns = "/bench_%d" % run
            name = "planner_%d" % run
            pub = subprocess.Popen([os.path.join(BIN, "object_search_scenario_publisher"), "__name:=scenario_%d" % run,
                                    "_map_yaml:=" + map_yaml, "_candidates_file:=" + cand_files[count], "_rate:=0.2",
                                    "map:=%s/map" % ns, "candidates:=%s/candidates" % ns],
                                   env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", "planner.yaml"), "/" + name],
                           env=env, check=True)
            for item in a.param:
                key, _, value = item.partition("=")
                if not key or not value:
                    sys.exit("node_latency: --param wants NAME=VALUE, got '%s'" % item)
                subprocess.run(["rosparam", "set", "/%s/%s" % (name, key), value], env=env, check=True)
            log_path = os.path.join(tmp, name + ".log")
            log = open(log_path, "w")
            planner = subprocess.Popen([os.path.join(BIN, "object_search_planner_node"), "__name:=" + name,
                                        "map:=%s/map" % ns, "candidates:=%s/candidates" % ns],
                                       env=env, stdout=log, stderr=subprocess.STDOUT)
            srv = "/%s/plan_search" % name
            rospy.wait_for_service(srv, timeout=60)
            call = rospy.ServiceProxy(srv, PlanSearch)
            # Ready: map and candidates arrived. Every candidate excluded, so nothing is built
            # or cached before the measured call.
            ids = ["c%d" % k for k in range(count)]
            for _ in range(240):
                r = call(PlanSearchRequest(time_budget=1.0, planning_timeout=1.0, exclude_objects=ids))
                if "no map" not in r.message and "no candidates" not in r.message:
                    break
                time.sleep(0.5)
            return {"name": name, "planner": planner, "pub": pub, "log": log, "log_path": log_path, "call": call}

        def child_peak(name, called):
            """The node's /diagnostics (once a second) after the calls: its largest solver child."""
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:
                got = [v for k, v in diagnostics.items() if k.startswith(name + ":")]
                if got and got[0][0] > called + 0.1:
                    return float(got[0][1].get("peak memory of a solver child [MB]", "nan"))
                time.sleep(0.2)
            return float("nan")

        def stop(h):
            """Ends the run's processes; the node's log (its stdout is flushed when it ends)."""
            for p in (h["planner"], h["pub"]):
                p.terminate()
                p.wait()
            h["log"].close()
            with open(h["log_path"]) as f:
                return f.read()

        if robots_counts:
            team_runs(a, rospy, launch, child_peak, stop, rows, counts, solvers, timeouts, robots_counts,
                      team_starts(grid, start, max(robots_counts), rng))
        runs = [] if robots_counts else [(c, s, t) for c in counts for s in solvers for t in timeouts]
        for run, (count, solver, timeout) in enumerate(runs):
            h = launch(run, count)
            name, planner, call = h["name"], h["planner"], h["call"]
            base_rss = peak_rss_mb(planner.pid)
            t0 = time.monotonic()
            r = call(PlanSearchRequest(time_budget=a.budget, planning_timeout=timeout, solver=solver))
            latency = time.monotonic() - t0
            rss = peak_rss_mb(planner.pid)
            called = time.monotonic()
            replan_latency = replan2_latency = float("nan")
            r2_success = False
            if not a.no_replans:
                # A replan after one observation: the first planned object excluded, the rest cached.
                first = [r.plan.viewpoints[0].object_id] if r.plan.viewpoints else []
                t1 = time.monotonic()
                r2 = call(PlanSearchRequest(time_budget=a.budget, planning_timeout=timeout, solver=solver,
                                            exclude_objects=first))
                replan_latency = time.monotonic() - t1
                r2_success = r2.success
                # A second replan (two objects done): the steady state once the caches hold everything
                # the first calls measured.
                second = first + ([r2.plan.viewpoints[0].object_id] if r2.plan.viewpoints else [])
                t2 = time.monotonic()
                call(PlanSearchRequest(time_budget=a.budget, planning_timeout=timeout, solver=solver,
                                       exclude_objects=second))
                replan2_latency = time.monotonic() - t2
                rss = max(rss, peak_rss_mb(planner.pid))
            child = child_peak(name, called)
            rows.append({"candidates": count, "solver": solver, "timeout_s": timeout, "budget_s": a.budget,
                         "latency_s": round(latency, 3),
                         "within_timeout_plus_1s": latency <= timeout + 1.0, "success": r.success,
                         "status": r.plan.status, "planned_objects": r.plan.objects,
                         "expected_reward": round(r.plan.expected_reward, 3),
                         "mission_time_s": round(r.plan.mission_time, 1), "peak_rss_mb": round(rss, 1),
                         "rss_before_call_mb": round(base_rss, 1), "child_peak_rss_mb": child,
                         "memory_limit_hit": "memory limit" in r.message,
                         "build_s": float("nan"), "solve_s": float("nan"), "replan_build_s": float("nan"),
                         "replan_latency_s": round(replan_latency, 3), "replan_success": r2_success,
                         "replan2_build_s": float("nan"), "replan2_latency_s": round(replan2_latency, 3),
                         "message": r.message[:160]})
            text = stop(h)
            built = re.findall(r"built in ([0-9.]+) s .*?, solved in ([0-9.]+) s", text)
            if len(built) >= 3:
                rows[-1]["build_s"], rows[-1]["solve_s"] = float(built[-3][0]), float(built[-3][1])
                rows[-1]["replan_build_s"] = float(built[-2][0])
                rows[-1]["replan2_build_s"] = float(built[-1][0])
            elif built:
                rows[-1]["build_s"], rows[-1]["solve_s"] = float(built[-1][0]), float(built[-1][1])
            print(rows[-1], flush=True)
    finally:
        core.terminate()
        core.wait()
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    md = os.path.splitext(a.out)[0] + ".md"
    if robots_counts:
        write_team_markdown(rows, md)
    else:
        (write_memory_markdown if a.table == "memory" else write_markdown)(rows, md)
    print("wrote", a.out, "and", md)


if __name__ == "__main__":
    main()
