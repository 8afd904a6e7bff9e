"""aggregate.py: a sweep folder's results as one CSV, the failed jobs, and the summaries the spec's
`plot` lines ask for: the push-recovery map (largest impulse recovered per direction, polar), a
basin map on a grid, and a parameter-effect table.

    results.csv     one row per finished job: id, the parameters, the result keys (union, in order)
    failed.txt      id, why, command of every job that ran and left no result (rerun: `sweep.py run`)
    push_map.csv    per direction (and group): largest recovered, smallest failed, points
    push_map.png    polar plot of it, with every grid point (green recovered, red not)
    basin.csv/.png  value per grid cell (mean over repetitions), unrecovered cells marked
    effect_P.csv/.md per value of parameter P: jobs, success rate, mean/min/max of the metric
"""
import csv
import json
import math
import os

import spec as specmod


def number(text):
    v = specmod.number(text) if isinstance(text, str) else text
    return v


def load(out):
    """(meta, param names, rows, failed): rows are dicts of parameters and result keys."""
    with open(os.path.join(out, 'sweep.json')) as f:
        meta = json.load(f)
    names, jobs = specmod.read_table(os.path.join(out, 'jobs.tsv'))
    rows, failed = [], []
    for j in jobs:
        d = os.path.join(out, j['dir'])
        rp = os.path.join(d, 'result.kv')
        if os.path.exists(rp):
            with open(rp) as f:
                kv = [w.split('=', 1) for w in f.read().split() if '=' in w]
            row = {'id': j['id']}
            row.update(j['params'])
            for k, v in kv:
                row[k if k not in j['params'] and k != 'id' else 'result_' + k] = v
            rows.append(row)
        elif os.path.exists(os.path.join(d, 'failed')):
            with open(os.path.join(d, 'failed')) as f:
                failed.append((j['id'], f.read().strip(), j['command'].replace('{out}', os.path.abspath(d))))
    return meta, names, rows, failed


def write_results(out, names, rows):
    columns = ['id'] + names
    for r in rows:
        for k in r:
            if k not in columns:
                columns.append(k)
    path = os.path.join(out, 'results.csv')
    with open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([r.get(c, '') for c in columns])
    return path


def truthy(v):
    n = number(v)
    if n is not None:
        return n > 0
    return v in ('true', 'yes', 'ok', 'standing', 'walked')


def value(row, key):
    if key not in row:
        raise KeyError("no key '%s' in the results (keys: %s)" % (key, ', '.join(sorted(row))))
    return row[key]


def push_map(rows, angle, radius, success, group=None):
    """{group: [(angle, largest recovered or None, smallest failed or None, [(radius, ok)])]}."""
    out = {}
    for r in rows:
        g = value(r, group) if group else ''
        a, m = float(number(value(r, angle))), float(number(value(r, radius)))
        out.setdefault(g, {}).setdefault(a, []).append((m, truthy(value(r, success))))
    result = {}
    for g, by_angle in out.items():
        lines = []
        for a in sorted(by_angle):
            pts = sorted(by_angle[a])
            ok = [m for m, s in pts if s]
            bad = [m for m, s in pts if not s]
            lines.append((a, max(ok) if ok else None, min(bad) if bad else None, pts))
        result[g] = lines
    return result


def basin(rows, x, y, val, success=None):
    """{(x, y): (mean value, fraction successful, jobs)} over the grid cells."""
    cells = {}
    for r in rows:
        key = (float(number(value(r, x))), float(number(value(r, y))))
        v = float(number(value(r, val)))
        ok = truthy(value(r, success)) if success else v >= 0
        cells.setdefault(key, []).append((v, ok))
    return {k: (sum(v for v, _ in c) / len(c), sum(1 for _, ok in c if ok) / len(c), len(c)) for k, c in cells.items()}


def effect(rows, param, metric, success=None):
    """[(param value, jobs, success rate or None, mean, min, max of metric)], sorted by value."""
    groups = {}
    for r in rows:
        groups.setdefault(value(r, param), []).append(r)

    def order(k):
        n = number(k)
        return (0, n, '') if n is not None else (1, 0, k)
    table = []
    for k in sorted(groups, key=order):
        g = groups[k]
        m = [float(number(value(r, metric))) for r in g]
        rate = sum(1 for r in g if truthy(value(r, success))) / len(g) if success else None
        table.append((k, len(g), rate, sum(m) / len(m), min(m), max(m)))
    return table


def fmt(v):
    return '' if v is None else ('%.6g' % v if isinstance(v, float) else str(v))


def aggregate(out, pictures=True):
    """Writes every file of the module docstring; returns the list of files written."""
    meta, names, rows, failed = load(out)
    written = [write_results(out, names, rows)]
    path = os.path.join(out, 'failed.txt')
    with open(path, 'w') as f:
        f.write('# id\twhy\tcommand (rerun all of them: sweep.py run SPEC --out %s)\n' % out)
        for i, why, cmd in failed:
            f.write('%d\t%s\t%s\n' % (i, why, cmd))
    written.append(path)
    if not rows:
        return written
    import plots
    for p in meta['plots']:
        kind = p['kind']
        if kind == 'polar':
            m = push_map(rows, p['angle'], p['radius'], p['success'], p.get('group'))
            path = os.path.join(out, 'push_map.csv')
            with open(path, 'w', newline='') as f:
                w = csv.writer(f)
                w.writerow(([p['group']] if p.get('group') else []) +
                           [p['angle'], 'largest_recovered', 'smallest_failed', 'points', 'recovered_points'])
                for g, lines in m.items():
                    for a, hi, lo, pts in lines:
                        w.writerow(([g] if p.get('group') else []) + [fmt(a), fmt(hi), fmt(lo), len(pts),
                                                                      sum(1 for _, s in pts if s)])
            written.append(path)
            if pictures:
                written.append(plots.polar(os.path.join(out, 'push_map.png'), m, p, meta['name']))
        elif kind == 'basin':
            cells = basin(rows, p['x'], p['y'], p['value'], p.get('success'))
            path = os.path.join(out, 'basin.csv')
            with open(path, 'w', newline='') as f:
                w = csv.writer(f)
                w.writerow([p['x'], p['y'], 'mean_' + p['value'], 'success_fraction', 'jobs'])
                for (x, y), (v, s, n) in sorted(cells.items()):
                    w.writerow([fmt(x), fmt(y), fmt(v), fmt(s), n])
            written.append(path)
            if pictures:
                written.append(plots.basin(os.path.join(out, 'basin.png'), cells, p, meta['name']))
        elif kind == 'effect':
            t = effect(rows, p['param'], p['metric'], p.get('success'))
            base = os.path.join(out, 'effect_%s' % p['param'])
            with open(base + '.csv', 'w', newline='') as f:
                w = csv.writer(f)
                w.writerow([p['param'], 'jobs', 'success_rate', 'mean_' + p['metric'], 'min', 'max'])
                for row in t:
                    w.writerow([fmt(c) for c in row])
            with open(base + '.md', 'w') as f:
                f.write('| %s | jobs | %s | mean %s | min | max |\n|---|---|---|---|---|---|\n' %
                        (p['param'], 'success (%s)' % p['success'] if p.get('success') else '-', p['metric']))
                for k, n, rate, mean, lo, hi in t:
                    f.write('| %s | %d | %s | %.6g | %.6g | %.6g |\n' %
                            (k, n, '%.0f %%' % (100 * rate) if rate is not None else '-', mean, lo, hi))
            written += [base + '.csv', base + '.md']
    return written
