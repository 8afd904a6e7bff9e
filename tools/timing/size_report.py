#!/usr/bin/python3
"""size_report.py: `make size`: the static footprint of the controller's state per component.

usage: size_report.py --target NAME FW_ROBOT MANIFEST_O NM [--target ...]

For each target (host, aarch64): the .fw_state section of fw-robot (ld/fw_state.ld) from its
linker symbols: size, budget and use per component, and the objects placed in it; then the
sizeof table of the controller's parts from the size manifest (tools/timing/size_manifest.cc),
side by side for all targets. Everything is read with nm; nothing is run.
"""
import subprocess
import sys

PARTS = ['controller', 'qp', 'planner', 'buffers', 'config', 'other']


def nm(tool, path, sizes=False):
    args = [tool, '-S', '-C'] if sizes else [tool]
    out = subprocess.run(args + [path], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        f = line.split(None, 3 if sizes else 2)
        try:  # undefined symbols have no address (and no size): skipped
            if sizes and len(f) == 4:
                rows.append((int(f[0], 16), int(f[1], 16), f[2], f[3]))
            elif not sizes and len(f) == 3:
                rows.append((int(f[0], 16), f[1], f[2]))
        except ValueError:
            continue
    return rows


def kib(n):
    return '%.1f KiB' % (n / 1024.0)


def section_report(name, robot, tool):
    syms = {s: a for a, _, s in nm(tool, robot)}
    start, end, used = syms['__fw_state_start'], syms['__fw_state_end'], syms['__fw_state_used_end']
    budget = syms.get('__fw_state_budget', 0)
    print('== %s: %s, section .fw_state at 0x%x: %d bytes in use (%s), %d bytes mapped and locked '
          '(page-aligned), budget %s (%.1f %%)' % (name, robot, start, used - start, kib(used - start), end - start,
                                                  kib(budget), 100.0 * (used - start) / budget if budget else 0))
    print('  %-12s %12s %12s %7s' % ('component', 'bytes', 'budget', 'use'))
    for p in PARTS:
        s, e = syms.get('__fw_state_%s_start' % p), syms.get('__fw_state_%s_end' % p)
        if s is None:
            continue
        b = syms.get('__fw_state_budget_%s' % p)
        print('  %-12s %12d %12s %7s' % (p, e - s, b if b is not None else '-',
                                         ('%.1f %%' % (100.0 * (e - s) / b)) if b else '-'))
    print('  objects in the section:')
    for addr, size, _, sym in sorted(nm(tool, robot, sizes=True)):
        if start <= addr < used and size > 0:
            part = next((p for p in PARTS if syms.get('__fw_state_%s_start' % p, -1) <= addr <
                         syms.get('__fw_state_%s_end' % p, -1)), '?')
            print('    %-10s %10d  %s' % (part, size, sym))


def manifest(tool, path):
    table = {}
    for _, size, _, sym in nm(tool, path, sizes=True):
        if sym.startswith('fw_size__'):
            _, comp, part = sym.split('__', 2)
            table[(comp, part)] = size
    return table


def main(argv):
    targets = []
    i = 1
    while i < len(argv):
        if argv[i] != '--target' or i + 5 > len(argv):
            print('usage: size_report.py --target NAME FW_ROBOT MANIFEST_O NM [...]', file=sys.stderr)
            return 2
        targets.append(tuple(argv[i + 1:i + 5]))
        i += 5
    for name, robot, _, tool in targets:
        section_report(name, robot, tool)
        print()
    tables = [(name, manifest(tool, man)) for name, _, man, tool in targets]
    keys = []
    for _, t in tables:
        for k in t:
            if k not in keys:
                keys.append(k)
    print('== sizeof of the controller\'s parts (tools/timing/size_manifest.cc), bytes; the qp rows are inside')
    print('   whole_body_id (the controller slot of .fw_state); planner and middle are not in fw-robot yet')
    print('  %-10s %-26s' % ('component', 'part') + ''.join(' %12s' % n for n, _ in tables))
    for comp, part in keys:
        print('  %-10s %-26s' % (comp, part) + ''.join(' %12s' % t.get((comp, part), '-') for _, t in tables))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
