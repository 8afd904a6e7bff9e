#!/usr/bin/python3
"""sweep.py: simulation sweeps as independent jobs: GNU parallel on one machine, Slurm arrays on a cluster.

    sweep.py run SPEC --out DIR [--jobs N] [--limit N]   run the missing jobs locally (GNU parallel)
    sweep.py slurm SPEC --out DIR [--throttle N] [--partition P]   write DIR/sweep.sbatch (Slurm array)
    sweep.py aggregate DIR                               DIR/results.csv, failed.txt and the pictures
    sweep.py table SPEC                                  print the job table
    sweep.py job DIR ID                                  run one job (what parallel and Slurm execute)

A spec (tools/sweep/spec.py, examples in tools/sweep/examples/) expands into DIR/jobs.tsv: one line
per job with its id, its output folder DIR/jobs/ID, its parameters and its full command. A job
writes DIR/jobs/ID/result.kv (the program's result line, renamed into place when complete) or
DIR/jobs/ID/failed (why: exit status without a result line, a crash, the time limit). `run` and
`slurm` schedule only the jobs without result.kv, so a killed sweep restarts where it stopped.
Run with /usr/bin/python3 (Debian's, with matplotlib for the pictures).
"""
import argparse
import json
import os
import shlex
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import spec as specmod  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))  # the repository: jobs run here
PYTHON = '/usr/bin/python3'
# Slurm's default MaxArraySize is 1001: array indices 0..1000. Larger sweeps get several scripts.
SLURM_MAX_ARRAY_INDEX = 1000


def die(msg, status=2):
    print('sweep: ' + msg, file=sys.stderr)
    sys.exit(status)


def write_atomic(path, text):
    tmp = path + '.tmp.%d' % os.getpid()
    with open(tmp, 'w') as f:
        f.write(text)
    os.replace(tmp, path)


def prepare(spec_path, out):
    """Expands the spec into out/jobs.tsv (or checks that out holds this very table)."""
    try:
        spec, text = specmod.load_spec(spec_path)
        jobs = specmod.expand(spec)
        table = specmod.table_text(spec, jobs)
    except specmod.SpecError as e:
        die(str(e))
    os.makedirs(os.path.join(out, 'jobs'), exist_ok=True)
    table_path = os.path.join(out, 'jobs.tsv')
    if os.path.exists(table_path):
        with open(table_path) as f:
            if f.read() != table:
                die('%s holds the job table of another spec (or of an earlier version of %s); '
                    'use a new --out folder' % (out, spec_path))
    else:
        write_atomic(table_path, table)
    meta = {'name': spec['name'], 'spec': os.path.abspath(spec_path), 'root': ROOT, 'result': spec['result'],
            'timeout_s': spec['timeout_s'], 'plots': spec['plots'], 'params': specmod.param_names(spec),
            'axes': [a for a, _ in spec['axes']]}
    write_atomic(os.path.join(out, 'sweep.json'), json.dumps(meta, indent=1) + '\n')
    write_atomic(os.path.join(out, 'spec.txt'), text)
    return spec, jobs


def result_path(out, job_id):
    return os.path.join(out, 'jobs', str(job_id), 'result.kv')


def pending_ids(out, jobs):
    return [j['id'] for j in jobs if not os.path.exists(result_path(out, j['id']))]


def report(out):
    """Prints done / failed / not run counts and the failed jobs' commands; returns the counts."""
    _, jobs = specmod.read_table(os.path.join(out, 'jobs.tsv'))
    done, failed, missing = 0, [], 0
    for j in jobs:
        d = os.path.join(out, 'jobs', str(j['id']))
        if os.path.exists(os.path.join(d, 'result.kv')):
            done += 1
        elif os.path.exists(os.path.join(d, 'failed')):
            with open(os.path.join(d, 'failed')) as f:
                failed.append((j, f.read().strip()))
        else:
            missing += 1
    print('sweep: %d of %d jobs done, %d failed, %d not run (%s)' % (done, len(jobs), len(failed), missing, out))
    for j, why in failed[:20]:
        print('  FAILED job %d: %s\n    %s' % (j['id'], why, j['command'].replace('{out}', os.path.join(out, j['dir']))))
    if len(failed) > 20:
        print('  ... %d more in %s after `sweep.py aggregate`' % (len(failed) - 20, os.path.join(out, 'failed.txt')))
    return done, len(failed), missing


def cmd_run(a):
    spec, jobs = prepare(a.spec, a.out)
    todo = pending_ids(a.out, jobs)
    already = len(jobs) - len(todo)
    if a.limit is not None:
        todo = todo[:a.limit]
    k = 1
    while os.path.exists(os.path.join(a.out, 'joblog-%d.tsv' % k)):
        k += 1
    joblog = os.path.join(a.out, 'joblog-%d.tsv' % k)
    print('sweep %s: %d jobs, %d already done, running %d with GNU parallel on %s (joblog %s)' %
          (spec['name'], len(jobs), already, len(todo), a.jobs or 'all cores', joblog), flush=True)
    if todo:
        ids_path = os.path.join(a.out, 'pending-%d.txt' % k)
        write_atomic(ids_path, ''.join('%d\n' % i for i in todo))
        cmd = ['parallel', '--will-cite', '--joblog', joblog, '--jobs', str(a.jobs) if a.jobs else '100%',
               '--line-buffer', PYTHON, os.path.abspath(__file__), 'job', os.path.abspath(a.out), '{}', '::::', ids_path]
        try:
            subprocess.run(cmd, check=False)
        except FileNotFoundError:
            die("GNU parallel is not installed (apt-get install parallel; tools/setup/debian-packages.txt)")
        except KeyboardInterrupt:
            print('\nsweep: interrupted; run the same command again to finish the missing jobs', file=sys.stderr)
            sys.exit(130)
    report(a.out)
    ran_ok = all(os.path.exists(result_path(a.out, i)) for i in todo)
    return 0 if ran_ok else 1


def ranges(ids):
    """[0,1,2,5,7,8] -> '0-2,5,7-8' (Slurm's --array syntax)."""
    parts, i = [], 0
    while i < len(ids):
        j = i
        while j + 1 < len(ids) and ids[j + 1] == ids[j] + 1:
            j += 1
        parts.append(str(ids[i]) if i == j else '%d-%d' % (ids[i], ids[j]))
        i = j + 1
    return ','.join(parts)


def slurm_time(seconds):
    s = int(seconds + 0.999)
    return '%d:%02d:%02d' % (s // 3600, s // 60 % 60, s % 60)


def cmd_slurm(a):
    spec, jobs = prepare(a.spec, a.out)
    out = os.path.abspath(a.out)
    todo = pending_ids(out, jobs)
    os.makedirs(os.path.join(out, 'slurm'), exist_ok=True)
    for old in os.listdir(out):
        if old.startswith('sweep') and old.endswith('.sbatch'):
            os.remove(os.path.join(out, old))
    if not todo:
        print('sweep %s: all %d jobs are done; nothing to submit' % (spec['name'], len(jobs)))
        return 0
    # The job's own time limit (timeout_s) ends the program first; Slurm's is the backstop for
    # the wrapper itself (start-up, writing the result).
    limit = slurm_time(spec['timeout_s'] + 60)
    chunk = SLURM_MAX_ARRAY_INDEX + 1
    scripts = []
    for c in range(todo[-1] // chunk + 1):
        ids = [i - c * chunk for i in todo if c * chunk <= i < (c + 1) * chunk]
        if not ids:
            continue
        name = 'sweep.sbatch' if todo[-1] < chunk else 'sweep-%d.sbatch' % c
        lines = ['#!/bin/bash',
                 '# %s: Slurm array of sweep %s (tools/sweep/sweep.py slurm %s): %d of its %d jobs.' %
                 (name, spec['name'], a.spec, len(ids), len(jobs)),
                 '# Array index + %d = the job id = the line of jobs.tsv; a job writes jobs/ID/result.kv.' % (c * chunk),
                 '#SBATCH --job-name=%s' % spec['name'],
                 '#SBATCH --array=%s%%%d' % (ranges(ids), a.throttle),
                 '#SBATCH --time=%s' % limit,
                 '#SBATCH --ntasks=1',
                 '#SBATCH --cpus-per-task=1',
                 '#SBATCH --output=%s/slurm/%%A_%%a.out' % out,
                 '#SBATCH --chdir=%s' % ROOT]
        if a.partition:
            lines.append('#SBATCH --partition=%s' % a.partition)
        lines += ['set -eu',
                  'exec %s %s job %s "$((SLURM_ARRAY_TASK_ID + %d))"' %
                  (PYTHON, shlex.quote(os.path.abspath(__file__)), shlex.quote(out), c * chunk)]
        path = os.path.join(out, name)
        write_atomic(path, '\n'.join(lines) + '\n')
        os.chmod(path, 0o755)
        scripts.append(path)
    print('sweep %s: %d jobs, %d to run, at most %d at a time, %s each; submit with:' %
          (spec['name'], len(jobs), len(todo), a.throttle, limit))
    for s in scripts:
        print('  sbatch %s' % s)
    print('then: %s %s aggregate %s' % (PYTHON, os.path.relpath(os.path.abspath(__file__)), a.out))
    return 0


class _Killed(Exception):
    pass


def cmd_job(a):
    out = os.path.abspath(a.dir)
    with open(os.path.join(out, 'sweep.json')) as f:
        meta = json.load(f)
    _, jobs = specmod.read_table(os.path.join(out, 'jobs.tsv'))
    if not 0 <= a.id < len(jobs):
        die('job %d: the table %s has jobs 0..%d' % (a.id, os.path.join(out, 'jobs.tsv'), len(jobs) - 1))
    job = jobs[a.id]
    d = os.path.join(out, job['dir'])
    os.makedirs(d, exist_ok=True)
    for stale in ('failed', 'result.kv'):
        if os.path.exists(os.path.join(d, stale)):
            os.remove(os.path.join(d, stale))
    args = shlex.split(job['command'].replace('{out}', d))
    start = time.monotonic()

    def fail(why):
        write_atomic(os.path.join(d, 'failed'), why + '\n')
        print('job %d: FAILED: %s' % (a.id, why), flush=True)
        return 1

    # parallel (on Ctrl-C) and Slurm (scancel, time limit) send SIGTERM: end the program too.
    def on_term(signum, _frame):
        raise _Killed(signal.Signals(signum).name)
    signal.signal(signal.SIGTERM, on_term)
    signal.signal(signal.SIGINT, on_term)
    try:
        with open(os.path.join(d, 'stdout.txt'), 'w') as so, open(os.path.join(d, 'stderr.txt'), 'w') as se:
            p = subprocess.Popen(args, cwd=meta['root'], stdout=so, stderr=se)
            try:
                rc = p.wait(timeout=meta['timeout_s'])
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
                return fail('timed out after %g s (timeout_s)' % meta['timeout_s'])
            except _Killed as e:
                p.kill()
                p.wait()
                return fail('killed by %s' % e)
    except OSError as e:
        return fail('cannot start %s: %s' % (args[0] if args else '(empty command)', e.strerror))
    except _Killed as e:
        return fail('killed by %s' % e)
    wall = time.monotonic() - start
    line = None
    with open(os.path.join(d, 'stdout.txt')) as f:
        for l in f:
            if l.startswith(meta['result']):
                line = l[len(meta['result']):].strip()
    if line is None:
        return fail('exit status %d and no "%s" line (see %s)' % (rc, meta['result'], os.path.join(d, 'stderr.txt')))
    write_atomic(os.path.join(d, 'result.kv'), '%s job_exit=%d job_wall_s=%.3f\n' % (line, rc, wall))
    keys = dict(kv.split('=', 1) for kv in line.split() if '=' in kv)
    shown = ' '.join('%s=%s' % (k, keys[k]) for k in ('outcome', 'push_recovered', 'recovered', 'steps') if k in keys)
    print('job %d of %d: done in %.1f s, exit %d %s' % (a.id, len(jobs), wall, rc, shown), flush=True)
    return 0


def cmd_aggregate(a):
    import aggregate
    if not os.path.exists(os.path.join(a.dir, 'jobs.tsv')):
        die('%s: no jobs.tsv (not a sweep folder)' % a.dir)
    for path in aggregate.aggregate(a.dir):
        print('  wrote %s' % path)
        if path.endswith('.md'):
            with open(path) as f:
                print(f.read(), end='')
    done, failed, missing = report(a.dir)
    return 0 if done > 0 else 1


def cmd_table(a):
    try:
        spec, _ = specmod.load_spec(a.spec)
        sys.stdout.write(specmod.table_text(spec, specmod.expand(spec)))
    except specmod.SpecError as e:
        die(str(e))
    return 0


def main(argv):
    p = argparse.ArgumentParser(prog='sweep.py', description=__doc__.split('\n')[0])
    sub = p.add_subparsers(dest='cmd', required=True)
    r = sub.add_parser('run', help='run the jobs without a result locally with GNU parallel')
    r.add_argument('spec')
    r.add_argument('--out', required=True)
    r.add_argument('--jobs', type=int, help='parallel jobs (default: one per core)')
    r.add_argument('--limit', type=int, help='run at most N of the missing jobs')
    s = sub.add_parser('slurm', help='write the Slurm array script(s) for the jobs without a result')
    s.add_argument('spec')
    s.add_argument('--out', required=True)
    s.add_argument('--throttle', type=int, default=64, help='at most N array tasks at a time (%%N; default 64)')
    s.add_argument('--partition')
    g = sub.add_parser('aggregate', help='results.csv, failed.txt and pictures of a sweep folder')
    g.add_argument('dir')
    t = sub.add_parser('table', help='print the job table of a spec')
    t.add_argument('spec')
    j = sub.add_parser('job', help='run one job of a sweep folder (parallel and Slurm call this)')
    j.add_argument('dir')
    j.add_argument('id', type=int)
    a = p.parse_args(argv)
    for n in ('jobs', 'limit', 'throttle'):
        if getattr(a, n, None) is not None and getattr(a, n) < (0 if n == 'limit' else 1):
            die('--%s needs a positive integer, got %d' % (n, getattr(a, n)))
    return {'run': cmd_run, 'slurm': cmd_slurm, 'aggregate': cmd_aggregate, 'table': cmd_table,
            'job': cmd_job}[a.cmd](a)


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
