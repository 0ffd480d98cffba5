#!/usr/bin/env python3
"""Independent check of a plan JSON against a SOP file: recomputes CEIL_2D/EUC_2D distances,
the tour length and the collected profit from the file alone (no code shared with the C++)."""
import json, math, sys

def read_sop(path):
    coords, sets, hdr, sec = {}, [], {}, None
    for line in open(path):
        t = line.strip()
        if not t or t == 'EOF':
            continue
        if t.startswith('NODE_COORD_SECTION'):
            sec = 'c'; continue
        if t.startswith('GTSP_SET_SECTION'):
            sec = 's'; continue
        if sec is None:
            k, v = t.split(':', 1); hdr[k.strip()] = v.strip(); continue
        f = t.split()
        if sec == 'c':
            coords[int(f[0])] = (float(f[1]), float(f[2]))
        else:
            sets.append((int(f[0]), float(f[1]), [int(x) for x in f[2:]]))
    return hdr, coords, sets

def main(sop, plan_json):
    hdr, coords, sets = read_sop(sop)
    ceil = hdr['EDGE_WEIGHT_TYPE'] == 'CEIL_2D'
    def d(a, b):
        e = math.dist(a, b)
        return math.ceil(e) if ceil else math.floor(e + 0.5)
    depot = coords[[s for s in sets if s[0] == 0][0][2][0]]
    by_id = {str(s[0]): s for s in sets}
    plan = json.load(open(plan_json))
    here, length, profit, seen = depot, 0, 0.0, set()
    for step in plan['plan']:
        s = by_id[step['object']]
        assert step['object'] not in seen, 'set visited twice'
        seen.add(step['object'])
        node = coords[s[2][step['viewpoint']]]
        assert abs(node[0] - step['x']) < 1e-9 and abs(node[1] - step['y']) < 1e-9, 'coordinates differ'
        length += d(here, node); here = node; profit += s[1]
    length += d(here, depot)
    tmax = float(hdr['TMAX'])
    print(f'{sop}: profit {profit:g}, tour {length:g} <= TMAX {tmax:g}: {length <= tmax}; '
          f'JSON says reward {plan["reward"]:g}, mission_time {plan["mission_time"]:g}')
    ok = length <= tmax and abs(profit - plan['reward']) < 1e-6 and abs(length - plan['mission_time']) < 1e-6
    sys.exit(0 if ok else 1)

if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
