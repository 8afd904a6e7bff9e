"""spec.py: sweep specs (a small text format) and their expansion into a job table.

A spec is a text file of `key = value` lines (`#` at a line's start or after a blank starts a
comment):

    name      = push_map_stand            # the sweep's name (Slurm job name)
    command   = build/host/bin/sim --scenario stand --push t=3,fx={fx},fy={fy},fz=0,dur=0.1 --summary-kv
    result    = sim-kv:                   # prefix of the job's result line (default sim-kv:)
    timeout_s = 120                       # per-job time limit, s (local and Slurm)
    repeat    = 1                         # runs per grid point (seed axis: see {rep})
    axis direction_deg = list 0 90 180 270
    axis impulse_Ns    = range 10 100 10  # start stop step, stop included
    axis scale         = linspace 0.9 1.1 5
    axis mu            = random uniform 0.5 1.0 count 4 seed 7
    derive fx          = impulse_Ns / 0.1 * cosd(direction_deg)
    plot polar angle=direction_deg radius=impulse_Ns success=push_recovered
    plot basin x=phase_s y=dv_mps value=steps success=recovered
    plot effect param=mu metric=push_max_pelvis_dev_m success=push_recovered

The grid is the product of the axes in the order given (the last axis varies fastest), times
`repeat` (placeholder {rep} = 0 .. repeat-1). `derive` lines compute values from earlier
axes and derives with + - * / ** ( ), numbers, the names and abs min max round sqrt sin cos
radians degrees cosd sind (cosd/sind are exact at multiples of 90 degrees). Placeholders
{name} in the command take axis, derive, {rep} and {out} (the job's output folder) values;
numbers are written in Python's shortest round-trip form, so a value reaches the program
exactly. Random axes are seeded and drawn once at expansion: the table is a pure function of
the spec. Every error names the file, the line and what is wrong.
"""
import ast
import math
import random
import re

DEFAULT_RESULT_PREFIX = 'sim-kv:'
MAX_JOBS = 1000000  # a spec that expands beyond this is a typo


class SpecError(Exception):
    pass


def cosd(deg):
    """cos of degrees, exact (0, +-1) at multiples of 90 degrees."""
    if float(deg) % 90.0 == 0.0:
        return [1.0, 0.0, -1.0, 0.0][int(float(deg) // 90.0) % 4]
    return math.cos(math.radians(deg))


def sind(deg):
    """sin of degrees, exact (0, +-1) at multiples of 90 degrees."""
    if float(deg) % 90.0 == 0.0:
        return [0.0, 1.0, 0.0, -1.0][int(float(deg) // 90.0) % 4]
    return math.sin(math.radians(deg))


FUNCTIONS = {'abs': abs, 'min': min, 'max': max, 'round': round, 'sqrt': math.sqrt, 'sin': math.sin,
             'cos': math.cos, 'radians': math.radians, 'degrees': math.degrees, 'cosd': cosd, 'sind': sind}
BINARY = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
          ast.Div: lambda a, b: a / b, ast.Pow: lambda a, b: a ** b}


def evaluate(text, names):
    """Evaluates a derive expression over `names` (no attribute access, no calls but FUNCTIONS)."""
    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in names:
                raise SpecError("unknown name '%s' (known: %s)" % (node.id, ', '.join(sorted(names)) or 'none'))
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in BINARY:
            return BINARY[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS \
                and not node.keywords:
            return FUNCTIONS[node.func.id](*[ev(a) for a in node.args])
        raise SpecError("not allowed in an expression: '%s'" % ast.unparse(node))
    try:
        tree = ast.parse(text, mode='eval')
    except SyntaxError:
        raise SpecError("cannot parse expression '%s'" % text)
    try:
        value = ev(tree)
    except (ZeroDivisionError, OverflowError, ValueError, TypeError) as e:
        raise SpecError("expression '%s': %s" % (text, e))
    if isinstance(value, float) and not math.isfinite(value):
        raise SpecError("expression '%s' is not finite" % text)
    return value


def number(text):
    """int or float from text, else None (strict: no inf/nan)."""
    if re.fullmatch(r'[+-]?\d+', text):
        return int(text)
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def format_value(v):
    """A value as it goes into a command: ints as ints, floats in shortest round-trip form."""
    if isinstance(v, bool):
        return '1' if v else '0'
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _numbers(words, what):
    out = []
    for w in words:
        v = number(w)
        if v is None:
            raise SpecError("%s needs numbers, got '%s'" % (what, w))
        out.append(v)
    return out


def axis_values(kind, words):
    """The values of one axis line after `axis NAME =`."""
    if kind == 'list':
        if not words:
            raise SpecError('list needs at least one value')
        return [number(w) if number(w) is not None else w for w in words]
    if kind == 'range':
        if len(words) != 3:
            raise SpecError('range needs START STOP STEP')
        start, stop, step = _numbers(words, 'range')
        if step <= 0 or stop < start:
            raise SpecError('range needs STEP > 0 and STOP >= START')
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        if count > MAX_JOBS:
            raise SpecError('range has %d values' % count)
        if all(isinstance(x, int) for x in (start, stop, step)):
            return [start + i * step for i in range(count)]
        # start + i * step, not repeated addition: the same value every time for the same i.
        return [float(start) + i * float(step) for i in range(count)]
    if kind == 'linspace':
        if len(words) != 3:
            raise SpecError('linspace needs START STOP COUNT')
        start, stop, count = _numbers(words, 'linspace')
        if not isinstance(count, int) or count < 1 or count > MAX_JOBS:
            raise SpecError('linspace COUNT must be an integer >= 1')
        if count == 1:
            return [float(start)]
        return [start + (stop - start) * i / (count - 1) for i in range(count)]
    if kind == 'random':
        # random uniform LO HI count N seed S | random normal MEAN SD count N seed S
        if len(words) != 7 or words[0] not in ('uniform', 'normal') or words[3] != 'count' or words[5] != 'seed':
            raise SpecError('random needs: uniform|normal A B count N seed S')
        a, b, count, seed = _numbers([words[1], words[2], words[4], words[6]], 'random')
        if not isinstance(count, int) or count < 1 or count > MAX_JOBS or not isinstance(seed, int):
            raise SpecError('random needs an integer count >= 1 and an integer seed')
        rng = random.Random(seed)  # Mersenne Twister: the same draws on every Python 3
        if words[0] == 'uniform':
            return [rng.uniform(a, b) for _ in range(count)]
        return [rng.gauss(a, b) for _ in range(count)]
    raise SpecError("unknown axis kind '%s' (list, range, linspace, random)" % kind)


def parse_plot(words):
    """`plot KIND key=value ...` -> dict with 'kind'."""
    kinds = {'polar': ('angle', 'radius', 'success'), 'basin': ('x', 'y', 'value'),
             'effect': ('param', 'metric')}
    if not words or words[0] not in kinds:
        raise SpecError('plot needs a kind: %s' % ', '.join(kinds))
    plot = {'kind': words[0]}
    for w in words[1:]:
        if '=' not in w:
            raise SpecError("plot option '%s' needs key=value" % w)
        k, v = w.split('=', 1)
        plot[k] = v
    missing = [k for k in kinds[words[0]] if k not in plot]
    if missing:
        raise SpecError('plot %s needs %s' % (words[0], ', '.join(k + '=' for k in missing)))
    return plot


def parse_spec(text, path='spec'):
    """Parses a spec's text into a dict: name, command, result, timeout_s, repeat, axes, derives, plots."""
    spec = {'name': None, 'command': None, 'result': DEFAULT_RESULT_PREFIX, 'timeout_s': 600.0, 'repeat': 1,
            'axes': [], 'derives': [], 'plots': []}
    seen = set()
    for n, raw in enumerate(text.splitlines(), 1):
        line = re.sub(r'(^|\s)#.*', '', raw).strip()  # '#' at the start or after a blank: comment
        if not line:
            continue
        where = '%s:%d' % (path, n)
        if line.split()[0] == 'plot':
            try:
                spec['plots'].append(parse_plot(line.split()[1:]))
            except SpecError as e:
                raise SpecError('%s: %s' % (where, e))
            continue
        if '=' not in line:
            raise SpecError('%s: expected key = value, got %r' % (where, raw.strip()))
        key, value = (s.strip() for s in line.split('=', 1))
        words = key.split()
        try:
            if words[0] in ('axis', 'derive'):
                if len(words) != 2 or not re.fullmatch(r'[A-Za-z_][A-Za-z0-9_]*', words[1]):
                    raise SpecError('%s needs one name made of letters, digits and _' % words[0])
                name = words[1]
                if name in seen or name in ('rep', 'out', 'id'):
                    raise SpecError("name '%s' is used twice or reserved (rep, out, id)" % name)
                seen.add(name)
                if words[0] == 'axis':
                    parts = value.split()
                    if not parts:
                        raise SpecError('axis %s has no values' % name)
                    spec['axes'].append((name, axis_values(parts[0], parts[1:])))
                else:
                    names = {a: 1.0 for a in seen}
                    evaluate(value, names)  # checks names and syntax now, with the line number
                    spec['derives'].append((name, value))
            elif key in ('name', 'command', 'result'):
                if not value:
                    raise SpecError('%s is empty' % key)
                spec[key] = value
            elif key == 'timeout_s':
                v = number(value)
                if v is None or v <= 0:
                    raise SpecError("timeout_s needs a number of seconds > 0, got '%s'" % value)
                spec['timeout_s'] = float(v)
            elif key == 'repeat':
                v = number(value)
                if not isinstance(v, int) or v < 1:
                    raise SpecError("repeat needs an integer >= 1, got '%s'" % value)
                spec['repeat'] = v
            else:
                raise SpecError("unknown key '%s' (name, command, result, timeout_s, repeat, axis, derive, plot)" % key)
        except SpecError as e:
            raise SpecError('%s: %s' % (where, e))
    for k in ('name', 'command'):
        if spec[k] is None:
            raise SpecError('%s: no %s = ... line' % (path, k))
    known = {a for a, _ in spec['axes']} | {d for d, _ in spec['derives']} | {'rep', 'out', 'id'}
    for ph in re.findall(r'\{([^{}]*)\}', spec['command']):
        if ph not in known:
            raise SpecError("%s: the command's placeholder {%s} is no axis or derive" % (path, ph))
    return spec


def load_spec(path):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise SpecError('%s: cannot read (%s)' % (path, e.strerror))
    return parse_spec(text, path), text


def expand(spec):
    """The job table: a list of dicts {id, params (ordered dict of axis, rep, derive values), command}.
    The command still holds {out} (the job folder is known only where it runs)."""
    combos = [[]]
    for name, values in spec['axes']:
        combos = [c + [(name, v)] for c in combos for v in values]
        if len(combos) * spec['repeat'] > MAX_JOBS:
            raise SpecError('the spec expands beyond %d jobs' % MAX_JOBS)
    jobs = []
    for combo in combos:
        for rep in range(spec['repeat']):
            params = dict(combo)
            params['rep'] = rep
            for name, expr in spec['derives']:
                params[name] = evaluate(expr, params)
            values = {k: format_value(v) for k, v in params.items()}
            values['id'] = str(len(jobs))
            values['out'] = '{out}'
            command = re.sub(r'\{([^{}]*)\}', lambda m: values[m.group(1)], spec['command'])
            jobs.append({'id': len(jobs), 'params': params, 'command': command})
    return jobs


def param_names(spec):
    return [a for a, _ in spec['axes']] + ['rep'] + [d for d, _ in spec['derives']]


def table_text(spec, jobs):
    """The job table as TSV: id, dir, the parameters, command (tabs and newlines are refused)."""
    names = param_names(spec)
    lines = ['\t'.join(['id', 'dir'] + names + ['command'])]
    for j in jobs:
        cells = [str(j['id']), 'jobs/%d' % j['id']] + [format_value(j['params'][n]) for n in names] + [j['command']]
        for c in cells:
            if '\t' in c or '\n' in c:
                raise SpecError('job %d: a value holds a tab or newline: %r' % (j['id'], c))
        lines.append('\t'.join(cells))
    return '\n'.join(lines) + '\n'


def read_table(path):
    """jobs.tsv -> (param names, list of dicts with id, dir, params (strings), command)."""
    with open(path) as f:
        rows = [l.rstrip('\n').split('\t') for l in f if l.strip()]
    header = rows[0]
    if header[:2] != ['id', 'dir'] or header[-1] != 'command':
        raise SpecError('%s: not a job table (header %r)' % (path, header))
    names = header[2:-1]
    jobs = []
    for r in rows[1:]:
        if len(r) != len(header):
            raise SpecError('%s: line of job %s has %d cells, expected %d' % (path, r[0], len(r), len(header)))
        jobs.append({'id': int(r[0]), 'dir': r[1], 'params': dict(zip(names, r[2:-1])), 'command': r[-1]})
    return names, jobs
