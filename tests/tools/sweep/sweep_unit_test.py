#!/usr/bin/python3
"""sweep_unit_test.py: unit tests of tools/sweep: spec parsing and expansion into the job table,
the Slurm script, and the aggregation (results.csv, failed.txt, push map, basin, effect table,
pictures) on job folders written here. Prints "N passed, M failed" (tests/run_tests.sh)."""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'tools', 'sweep'))
import aggregate  # noqa: E402
import spec as specmod  # noqa: E402
import sweep  # noqa: E402

SWEEP = os.path.join(ROOT, 'tools', 'sweep', 'sweep.py')


def parse(text):
    return specmod.parse_spec(text, 'test.sweep')


class Expansion(unittest.TestCase):
    def test_product_order_last_axis_fastest_and_repeat(self):
        s = parse('name = t\ncommand = prog --a {a} --b {b} --rep {rep}\nrepeat = 2\n'
                  'axis a = list 1 2\naxis b = list x y z\n')
        jobs = specmod.expand(s)
        self.assertEqual(len(jobs), 12)
        self.assertEqual([j['id'] for j in jobs], list(range(12)))
        self.assertEqual(jobs[0]['command'], 'prog --a 1 --b x --rep 0')
        self.assertEqual(jobs[1]['command'], 'prog --a 1 --b x --rep 1')
        self.assertEqual(jobs[2]['command'], 'prog --a 1 --b y --rep 0')
        self.assertEqual(jobs[11]['command'], 'prog --a 2 --b z --rep 1')

    def test_range_includes_stop_without_accumulating(self):
        self.assertEqual(specmod.axis_values('range', ['10', '100', '10']), list(range(10, 101, 10)))
        v = specmod.axis_values('range', ['0', '1', '0.1'])
        self.assertEqual(len(v), 11)
        self.assertEqual(v[3], 3 * 0.1)  # start + i * step, not 0.1 + 0.1 + 0.1
        self.assertEqual(specmod.axis_values('linspace', ['0', '1', '5']), [0.0, 0.25, 0.5, 0.75, 1.0])

    def test_random_axis_is_seeded_and_in_range(self):
        a = specmod.axis_values('random', 'uniform 0.5 1.0 count 20 seed 7'.split())
        b = specmod.axis_values('random', 'uniform 0.5 1.0 count 20 seed 7'.split())
        c = specmod.axis_values('random', 'uniform 0.5 1.0 count 20 seed 8'.split())
        self.assertEqual(a, b)
        self.assertNotEqual(a, c)
        self.assertTrue(all(0.5 <= x <= 1.0 for x in a))
        n = specmod.axis_values('random', 'normal 0 2 count 2000 seed 1'.split())
        sd = math.sqrt(sum(x * x for x in n) / len(n))
        self.assertAlmostEqual(sd, 2.0, delta=0.15)

    def test_derive_and_exact_axis_directions(self):
        s = parse('name = t\ncommand = p {fx} {fy}\naxis d = range 0 315 45\naxis j = list 40\n'
                  'derive fx = j / 0.1 * cosd(d)\nderive fy = j / 0.1 * sind(d)\n')
        jobs = specmod.expand(s)
        byd = {j['params']['d']: j['params'] for j in jobs}
        self.assertEqual((byd[0]['fx'], byd[0]['fy']), (40 / 0.1, 0.0))
        self.assertEqual((byd[90]['fx'], byd[90]['fy']), (0.0, 40 / 0.1))
        self.assertEqual((byd[180]['fx'], byd[270]['fy']), (-(40 / 0.1), -(40 / 0.1)))
        self.assertAlmostEqual(byd[45]['fx'], 400 * math.sqrt(0.5), places=12)
        # The command holds the shortest round-trip text of each value.
        for j in jobs:
            fx, fy = j['command'].split()[1:]
            self.assertEqual((float(fx), float(fy)), (j['params']['fx'], j['params']['fy']))

    def test_out_placeholder_is_kept_for_the_job(self):
        s = parse('name = t\ncommand = p --log {out}/log.csv --id {id}\naxis a = list 1\n')
        self.assertEqual(specmod.expand(s)[0]['command'], 'p --log {out}/log.csv --id 0')

    def test_comments_and_defaults(self):
        s = parse('# a comment\nname = t   # trailing\ncommand = p {a}\naxis a = list 1 2 # two\n')
        self.assertEqual(s['name'], 't')
        self.assertEqual(s['axes'], [('a', [1, 2])])
        self.assertEqual(s['result'], 'sim-kv:')
        self.assertEqual(s['repeat'], 1)

    def test_errors_name_the_line(self):
        cases = [
            ('name = t\ncommand = p {b}\naxis a = list 1\n', 'placeholder {b}'),
            ('name = t\ncommand = p\naxis a = range 1 0 1\n', 'test.sweep:3'),
            ('name = t\ncommand = p\naxis a = list 1\naxis a = list 2\n', 'test.sweep:4'),
            ('name = t\ncommand = p\nderive x = y * 2\n', "unknown name 'y'"),
            ('name = t\ncommand = p\naxis a = list 1\nderive x = __import__("os")\n', 'not allowed'),
            ('name = t\ncommand = p\ntimeout_s = -1\n', 'timeout_s'),
            ('name = t\ncommand = p\nbogus = 1\n', "unknown key 'bogus'"),
            ('name = t\ncommand = p\nplot polar angle=a\n', 'radius='),
            ('command = p\n', 'no name'),
            ('name = t\ncommand = p\naxis a = random uniform 0 1 count 3\n', 'random needs'),
        ]
        for text, msg in cases:
            with self.assertRaises(specmod.SpecError) as e:
                specmod.expand(parse(text))
            self.assertIn(msg, str(e.exception), text)

    def test_table_round_trip(self):
        s = parse('name = t\ncommand = p {a} {b}\naxis a = list 1 2\naxis b = linspace 0 1 3\n')
        jobs = specmod.expand(s)
        d = tempfile.mkdtemp()
        try:
            path = os.path.join(d, 'jobs.tsv')
            with open(path, 'w') as f:
                f.write(specmod.table_text(s, jobs))
            names, back = specmod.read_table(path)
            self.assertEqual(names, ['a', 'b', 'rep'])
            self.assertEqual([j['command'] for j in back], [j['command'] for j in jobs])
            self.assertEqual(back[5]['dir'], 'jobs/5')
            self.assertEqual(back[5]['params'], {'a': '2', 'b': '1.0', 'rep': '0'})
        finally:
            shutil.rmtree(d)

    def test_example_specs_expand(self):
        ex = os.path.join(ROOT, 'tools', 'sweep', 'examples')
        push, _ = specmod.load_spec(os.path.join(ex, 'push_map_stand.sweep'))
        self.assertEqual(len(specmod.expand(push)), 80)  # 8 directions x 10 impulses
        walk, _ = specmod.load_spec(os.path.join(ex, 'push_map_walk.sweep'))
        self.assertEqual(len(specmod.expand(walk)), 4 * 8 * 6)  # push times x directions x impulses
        basin, _ = specmod.load_spec(os.path.join(ex, 'basin_x_both.sweep'))
        jobs = specmod.expand(basin)
        self.assertEqual(len(jobs), 20 * 41)
        # The experiment's grid (basin_experiment.cc): phase = cycle * i / n, dv = -max + 2 max j / (n - 1).
        self.assertEqual(jobs[41 * 3 + 7]['params']['phase_s'], 0.5 * 3 / 20)
        self.assertEqual(jobs[41 * 3 + 7]['params']['dv_mps'], -3.0 + 2.0 * 3.0 * 7 / 40)


class Slurm(unittest.TestCase):
    def test_ranges(self):
        self.assertEqual(sweep.ranges([0, 1, 2, 5, 7, 8]), '0-2,5,7-8')
        self.assertEqual(sweep.ranges([4]), '4')
        self.assertEqual(sweep.slurm_time(3725.2), '1:02:06')

    def test_script_covers_only_missing_jobs(self):
        d = tempfile.mkdtemp()
        try:
            sp = os.path.join(d, 't.sweep')
            with open(sp, 'w') as f:
                f.write('name = tiny\ncommand = /bin/echo sim-kv: a={a}\ntimeout_s = 30\naxis a = range 0 9 1\n')
            out = os.path.join(d, 'out')
            run = lambda *a: subprocess.run([sys.executable, SWEEP] + list(a), capture_output=True, text=True)
            r = run('slurm', sp, '--out', out, '--throttle', '3')
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, 'sweep.sbatch')) as f:
                text = f.read()
            self.assertIn('#SBATCH --array=0-9%3\n', text)
            self.assertIn('#SBATCH --time=0:01:30\n', text)  # timeout_s + 60 s
            self.assertIn('job %s "$((SLURM_ARRAY_TASK_ID + 0))"' % out, text)
            for i in (2, 3, 7):  # as if these had finished
                os.makedirs(os.path.join(out, 'jobs', str(i)), exist_ok=True)
                with open(os.path.join(out, 'jobs', str(i), 'result.kv'), 'w') as f:
                    f.write('a=%d\n' % i)
            r = run('slurm', sp, '--out', out)
            with open(os.path.join(out, 'sweep.sbatch')) as f:
                self.assertIn('#SBATCH --array=0-1,4-6,8-9%64\n', f.read())
            # The job wrapper runs one line of the table like an array task would.
            r = run('job', out, '4')
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(out, 'jobs', '4', 'result.kv')) as f:
                self.assertTrue(f.read().startswith('a=4 job_exit=0 '))
            # An edited spec does not mix into the old folder.
            with open(sp, 'a') as f:
                f.write('axis b = list 1 2\n')
            r = run('slurm', sp, '--out', out)
            self.assertEqual(r.returncode, 2)
            self.assertIn('another spec', r.stderr)
        finally:
            shutil.rmtree(d)


def write_job(out, i, kv=None, failed=None):
    d = os.path.join(out, 'jobs', str(i))
    os.makedirs(d, exist_ok=True)
    if kv is not None:
        with open(os.path.join(d, 'result.kv'), 'w') as f:
            f.write(' '.join('%s=%s' % kv_ for kv_ in kv.items()) + '\n')
    if failed is not None:
        with open(os.path.join(d, 'failed'), 'w') as f:
            f.write(failed + '\n')


class Aggregation(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp()
        self.spec = os.path.join(self.d, 'p.sweep')
        with open(self.spec, 'w') as f:
            f.write('name = pm\ncommand = prog {d} {j}\naxis d = list 0 90 180\naxis j = list 10 20 30\n'
                    'plot polar angle=d radius=j success=ok\n'
                    'plot basin x=d y=j value=steps success=ok\n'
                    'plot effect param=d metric=dev success=ok\n')
        self.out = os.path.join(self.d, 'out')
        sweep.prepare(self.spec, self.out)

    def tearDown(self):
        shutil.rmtree(self.d)

    def fill(self):
        # d = 0: all recovered; d = 90: 10 only; d = 180: 10 recovered, 20 failed, 30 timed out.
        oks = {0: [1, 1, 1], 90: [1, 0, 0], 180: [1, 0, None]}
        for a, d in enumerate((0, 90, 180)):
            for b, j in enumerate((10, 20, 30)):
                i = 3 * a + b
                if oks[d][b] is None:
                    write_job(self.out, i, failed='timed out after 5 s (timeout_s)')
                else:
                    write_job(self.out, i, kv={'ok': oks[d][b], 'dev': 0.01 * j + d * 1e-4, 'steps': b,
                                               'outcome': 'standing'})

    def test_results_csv_rows_columns_and_failed_list(self):
        self.fill()
        aggregate.aggregate(self.out)
        with open(os.path.join(self.out, 'results.csv')) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 8)
        self.assertEqual(list(rows[0].keys())[:4], ['id', 'd', 'j', 'rep'])
        self.assertEqual(rows[4]['d'], '90')
        self.assertEqual(rows[4]['j'], '20')
        self.assertEqual(rows[4]['ok'], '0')
        with open(os.path.join(self.out, 'failed.txt')) as f:
            lines = [l for l in f if not l.startswith('#')]
        self.assertEqual(len(lines), 1)
        self.assertTrue(lines[0].startswith('8\ttimed out after 5 s'))
        self.assertTrue(lines[0].rstrip().endswith('prog 180 30'))

    def test_push_map_largest_recovered(self):
        self.fill()
        aggregate.aggregate(self.out)
        with open(os.path.join(self.out, 'push_map.csv')) as f:
            m = {r['d']: r for r in csv.DictReader(f)}
        self.assertEqual((m['0']['largest_recovered'], m['0']['smallest_failed']), ('30', ''))
        self.assertEqual((m['90']['largest_recovered'], m['90']['smallest_failed']), ('10', '20'))
        self.assertEqual((m['180']['largest_recovered'], m['180']['points']), ('10', '2'))
        for png in ('push_map.png', 'basin.png'):
            with open(os.path.join(self.out, png), 'rb') as f:
                self.assertEqual(f.read(8), b'\x89PNG\r\n\x1a\n')

    def test_basin_and_effect(self):
        self.fill()
        aggregate.aggregate(self.out)
        with open(os.path.join(self.out, 'basin.csv')) as f:
            cells = {(r['d'], r['j']): r for r in csv.DictReader(f)}
        self.assertEqual(len(cells), 8)
        self.assertEqual(cells[('90', '20')]['success_fraction'], '0')
        self.assertEqual(cells[('0', '30')]['mean_steps'], '2')
        t = aggregate.effect(aggregate.load(self.out)[2], 'd', 'dev', 'ok')
        self.assertEqual([r[0] for r in t], ['0', '90', '180'])  # numeric order
        self.assertEqual(t[1][1:3], (3, 1 / 3))
        self.assertAlmostEqual(t[0][3], 0.2)
        self.assertAlmostEqual(t[2][4], 0.1 + 0.018)

    def test_result_key_named_like_a_parameter_is_renamed(self):
        write_job(self.out, 0, kv={'d': 5, 'ok': 1, 'dev': 0, 'steps': 0})
        _, _, rows, _ = aggregate.load(self.out)
        self.assertEqual((rows[0]['d'], rows[0]['result_d']), ('0', '5'))


if __name__ == '__main__':
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    result = unittest.TextTestRunner(stream=sys.stdout, verbosity=1).run(suite)
    bad = len(result.failures) + len(result.errors)
    print('%d passed, %d failed' % (result.testsRun - bad, bad))
    sys.exit(1 if bad else 0)
