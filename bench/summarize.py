#!/usr/bin/env python3
"""Summaries of bench/results/*.csv as Markdown (pasted into bench/README.md)."""
import csv, os, statistics as st, sys
from collections import defaultdict

R = sys.argv[1] if len(sys.argv) > 1 else 'bench/results'

def rows(name):
    p = os.path.join(R, name)
    return [r for r in csv.DictReader(open(p)) if None not in r.values()] if os.path.exists(p) else []  # skip a line being written

def sop_summary(name, title, by_profit=False):
    rs = rows(name)
    if not rs:
        return
    print(f'\n### {title}\n')
    print('| group | files | proven optimal | at best known | max time s | median time s |')
    print('|---|---|---|---|---|---|')
    groups = defaultdict(list)
    for r in rs:
        parts = r['file'].split('.')[0].split('_')
        groups[parts[1] + (' ' + parts[2] if by_profit else '')].append(r)
    for g in sorted(groups, key=lambda s: (int(s.split()[0][1:]), s)):
        v = groups[g]
        times = [float(r['time_s']) for r in v]
        print(f"| {g} | {len(v)} | {sum(r['proven'] == '1' for r in v)} | "
              f"{sum(float(r['reward']) >= float(r['best_known']) - 1e-9 for r in v)} | {max(times):.2f} | {st.median(times):.2f} |")
    times = [float(r['time_s']) for r in rs]
    print(f"| all | {len(rs)} | {sum(r['proven'] == '1' for r in rs)} | "
          f"{sum(float(r['reward']) >= float(r['best_known']) - 1e-9 for r in rs)} | {max(times):.2f} | {st.median(times):.2f} |")

def total_profit(sop_file):
    """Sum of all set profits of a SOP file (the reward of visiting every object)."""
    total, in_sets = 0.0, False
    for line in open(sop_file):
        if line.startswith('GTSP_SET_SECTION'):
            in_sets = True
            continue
        f = line.split()
        if in_sets and len(f) >= 3:
            total += float(f[1])
    return total

def heuristic_summary():
    rs = rows('heuristic_sop.csv')
    if not rs:
        return
    known = [r for r in rs if float(r['best_known']) > 0]
    print(f'\n### heuristic, 10 s per file: the {len(known)} Set1 files with a best known value (T40, T60, T80)\n')
    print('| nodes | files | within 1% of best known | above best known | mean gap % | max gap % |')
    print('|---|---|---|---|---|---|')
    bins = [(0, 100), (101, 200), (201, 500), (501, 1100)]
    for lo, hi in bins:
        v = [r for r in known if lo <= int(r['nodes']) <= hi]
        if not v:
            continue
        gaps = [float(r['gap_pct']) for r in v]
        print(f"| {lo}-{hi} | {len(v)} | {sum(g <= 1 + 1e-9 for g in gaps)} | {sum(g < -1e-9 for g in gaps)} | "
              f"{st.mean(gaps):.2f} | {max(gaps):.2f} |")
    gaps = [float(r['gap_pct']) for r in known]
    print(f"| all | {len(known)} | {sum(g <= 1 + 1e-9 for g in gaps)} | {sum(g < -1e-9 for g in gaps)} | {st.mean(gaps):.2f} | {max(gaps):.2f} |")
    worst = sorted(known, key=lambda r: -float(r['gap_pct']))[:10]
    print('\nLargest gaps: ' + ', '.join(f"{r['file']} {float(r['gap_pct']):.2f}%" for r in worst))
    seeds = {1: {r['file']: r for r in known if int(r['nodes']) > 500}}
    for seed in (2, 3):
        other = {r['file']: r for r in rows(f'heuristic_seed{seed}_large.csv') if float(r['best_known']) > 0}
        if other:
            seeds[seed] = other
    if len(seeds) > 1:
        files = sorted(set.intersection(*(set(v) for v in seeds.values())))
        within = {s: {f for f in files if float(v[f]['gap_pct']) <= 1 + 1e-9} for s, v in seeds.items()}
        per_seed = ', '.join(f'seed {s} {len(w)}' for s, w in within.items())
        every = set.intersection(*within.values())
        worst = max(float(v[f]['gap_pct']) for v in seeds.values() for f in files)
        print(f'\nSeeds on the {len(files)} files of 501-1084 nodes (results/heuristic_seed{{2,3}}_large.csv): within 1%: '
              f'{per_seed}; on every seed {len(every)}; worst gap over all seeds {worst:.2f}%.')
    t100 = [r for r in rs if float(r['best_known']) == 0]
    inst = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'shared', 'benchmarks', 'sop', 'instances')
    if t100 and os.path.isdir(inst):
        shares = []
        for r in t100:
            shares.append(float(r['reward']) / total_profit(os.path.join(inst, r['file'])))
        print(f'\nT100 files (no best known; budget = the best GTSP tour): {len(t100)} files, reward / total profit: '
              f'mean {100 * st.mean(shares):.2f}%, min {100 * min(shares):.2f}%, '
              f'{sum(x >= 1 - 1e-12 for x in shares)} collect everything.')

def fig2():
    rs = rows('fig2_milp_time.csv')
    if not rs:
        return
    print('\n### Fig. 2: MILP.7 solve time (s, mean over seeds) against R_min\n')
    objs = sorted({int(r['objects']) for r in rs})
    for n in objs:
        ms = sorted({int(r['viewpoints']) for r in rs if int(r['objects']) == n})
        print(f'\n{n} objects:\n')
        print('| viewpoints | states | state-actions | ' + ' | '.join(f'R_min={k}' for k in range(1, n + 1)) + ' |')
        print('|---|---|---|' + '---|' * n)
        for m in ms:
            v = [r for r in rs if int(r['objects']) == n and int(r['viewpoints']) == m]
            cells = []
            for k in range(1, n + 1):
                t = [float(r['solve_time_s']) for r in v if int(r['min_reward']) == k]
                cells.append(f'{st.mean(t):.3f}' if t else '-')
            print(f"| {m} | {v[0]['states']} | {v[0]['state_actions']} | " + ' | '.join(cells) + ' |')

def strategies():
    rs = rows('fig2_strategies.csv')
    if not rs:
        return
    print('\n### Alg. 1 strategies and the DP on the same instances (budget: half the all-objects tour)\n')
    print('| objects x viewpoints | instances | dp s | ascending s (MILPs) | descending s (MILPs) | bisect s (MILPs) | direct s | ascending / dp | direct / dp |')
    print('|---|---|---|---|---|---|---|---|---|')
    keys = sorted({(int(r['objects']), int(r['viewpoints'])) for r in rs})
    agree = 0
    total = 0
    for n, m in keys:
        v = [r for r in rs if int(r['objects']) == n and int(r['viewpoints']) == m]
        seeds = sorted({r['seed'] for r in v})
        def t(name):
            x = [float(r['total_time_s']) for r in v if (r['strategy'] or 'dp') == name]
            return st.mean(x) if x else float('nan'), len(x)
        def milps(name):
            x = [int(r['milps']) for r in v if r['strategy'] == name]
            return st.mean(x) if x else float('nan')
        dp, _ = t('dp')
        cells = [f'{t(s)[0]:.2f} ({milps(s):.1f})' for s in ('ascending', 'descending', 'bisect')]
        print(f"| {n} x {m} | {len(seeds)} | {dp:.1e} | " + ' | '.join(cells) + f" | {t('direct')[0]:.2f} | "
              f"{t('ascending')[0] / dp:.0f} | {t('direct')[0] / dp:.0f} |")
        for s in seeds:
            d = [r for r in v if r['seed'] == s and r['solver'] == 'dp'][0]
            for r in v:
                if r['seed'] == s and r['solver'] != 'dp':
                    total += 1
                    agree += abs(float(r['reward']) - float(d['reward'])) < 1e-6 and abs(float(r['mission_time']) - float(d['mission_time'])) < 1e-4
    print(f'\nEvery strategy returned the DP\'s reward and mission time on {agree} of {total} runs.')

if __name__ == '__main__':
    sop_summary('dp_sop.csv', 'dp alone (no heuristic seed), SOP files up to 100 nodes, 60 s limit')
    sop_summary('auto_sop_100.csv', 'auto (default), SOP files up to 100 nodes, T40/T60/T80, 60 s limit')
    sop_summary('auto_sop_200.csv', 'auto (default), SOP files of 101-200 nodes at T40, 60 s limit')
    sop_summary('auto_sop_200_t6080.csv', 'auto (default), SOP files of 101-200 nodes at T60 and T80, 60 s limit', by_profit=True)
    heuristic_summary()
    fig2()
    strategies()
