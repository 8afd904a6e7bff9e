#!/usr/bin/python3
"""check_includes.py: fails when a source file includes across a forbidden arrow of DESIGN.md s3.

usage: check_includes.py [ROOT]   (ROOT defaults to the repository; prints one line per violation)

Project headers are included by their path from the repository root ("firmware/core/types.h").
Rules, by the folder of the including file:
  firmware/ (core)   no drivers/, sim_host/, tools/, tests/, HAL back ends (hal/<backend>/),
                     OS headers, ODE, urdfdom, heap containers, streams or clocks
  firmware/app/      the composition root: may include drivers/, hal/ and its back ends, OS
                     headers; no sim_host/, tools/, tests/, ODE, urdfdom, heap containers
  hal/ (interfaces)  no firmware/, drivers/, sim_host/, tools/, tests/, OS headers, ODE
  hal/<backend>/     as hal/ but OS headers allowed
  drivers/           no firmware/, sim_host/, tools/, tests/, HAL back ends, OS headers, ODE,
                     urdfdom, heap containers
  sim_host/          no tools/, tests/, hal/socketcan/ (the only place ODE may appear)
  sim_host/devices/  the device library, built for every toolchain: no ODE, urdfdom, OS headers,
                     HAL back ends, tools/, tests/, firmware/ beyond its plain types
                     (firmware/core/), sim_host/ beyond itself and sim_host/rng.h
  tools/, tests/     anything
"""
import os
import re
import sys

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')

OS_HEADER_RE = re.compile(
    r'^(unistd\.h|fcntl\.h|poll\.h|pthread\.h|sched\.h|signal\.h|termios\.h|dlfcn\.h|errno\.h|'
    r'time\.h|ctime|chrono|thread|mutex|condition_variable|future|fstream|iostream|cstdio|'
    r'stdio\.h|sys/.*|linux/.*|net/.*|netinet/.*|arpa/.*|asm/.*|ifaddrs\.h)$')
HEAP_HEADER_RE = re.compile(
    r'^(vector|string|map|set|unordered_map|unordered_set|list|deque|forward_list|functional|'
    r'memory|sstream|regex|any|stack|queue|valarray|Eigen/Sparse.*)$')
ODE_RE = re.compile(r'^ode/')
URDF_RE = re.compile(r'^(urdf_model|urdf_parser|urdf_world|urdf_sensor|urdf_exception|urdfdom)')
HAL_BACKEND_RE = re.compile(r'^hal/[^/]+/')

SOURCE_DIRS = ('firmware', 'hal', 'drivers', 'sim_host')
SUFFIXES = ('.h', '.hpp', '.cc', '.cpp', '.inc')


def rules_for(path):
    """Returns a list of (predicate(kind, name), reason) for a repository-relative path."""
    top = path.split('/')[0]
    project = lambda prefixes: (lambda k, n: k == '"' and n.startswith(prefixes))
    system = lambda rx: (lambda k, n: rx.match(n) is not None)
    r = []
    if top == 'firmware' and not path.startswith('firmware/app/'):
        r += [(project(('drivers/', 'sim_host/', 'tools/', 'tests/')), 'firmware core must not depend on it'),
              (lambda k, n: k == '"' and HAL_BACKEND_RE.match(n) is not None, 'firmware core uses only hal/ plain types'),
              (system(OS_HEADER_RE), 'OS, clock and stream headers are not allowed in the firmware core'),
              (system(HEAP_HEADER_RE), 'heap containers are not allowed in the firmware'),
              (system(ODE_RE), 'ODE appears only in sim_host/'),
              (system(URDF_RE), 'urdfdom appears only in tools/ and sim_host/')]
    elif path.startswith('firmware/app/'):
        r += [(project(('sim_host/', 'tools/', 'tests/')), 'the robot main must not depend on it'),
              (system(HEAP_HEADER_RE), 'heap containers are not allowed in the firmware'),
              (system(ODE_RE), 'ODE appears only in sim_host/'),
              (system(URDF_RE), 'urdfdom appears only in tools/ and sim_host/')]
    elif top == 'hal':
        backend = len(path.split('/')) > 2
        r += [(project(('firmware/', 'drivers/', 'sim_host/', 'tools/', 'tests/')), 'hal/ must not depend on it'),
              (system(HEAP_HEADER_RE), 'heap containers are not allowed in the HAL'),
              (system(ODE_RE), 'ODE appears only in sim_host/')]
        if not backend:
            r += [(system(OS_HEADER_RE), 'OS headers belong in a HAL back end (hal/<backend>/)')]
    elif top == 'drivers':
        r += [(project(('firmware/', 'sim_host/', 'tools/', 'tests/')), 'drivers/ depend only on hal/ interfaces'),
              (lambda k, n: k == '"' and HAL_BACKEND_RE.match(n) is not None, 'drivers/ use the HAL interfaces, not a back end'),
              (system(OS_HEADER_RE), 'OS headers belong in a HAL back end'),
              (system(HEAP_HEADER_RE), 'heap containers are not allowed in the drivers'),
              (system(ODE_RE), 'ODE appears only in sim_host/'),
              (system(URDF_RE), 'urdfdom appears only in tools/ and sim_host/')]
    elif path.startswith('sim_host/devices/'):
        outside = lambda k, n: k == '"' and (
            (n.startswith('sim_host/') and not n.startswith('sim_host/devices/') and n != 'sim_host/rng.h') or
            (n.startswith('firmware/') and not n.startswith('firmware/core/')))
        r += [(system(ODE_RE), 'the device library is ODE-free (ODE plants live in sim_host/ outside devices/)'),
              (system(URDF_RE), 'the device library does not read robot descriptions'),
              (project(('tools/', 'tests/')), 'the device library must not depend on it'),
              (lambda k, n: k == '"' and HAL_BACKEND_RE.match(n) is not None, 'the device library uses the HAL interfaces, not a back end'),
              (system(OS_HEADER_RE), 'the device library builds for every toolchain without OS headers'),
              (outside, 'the device library depends only on hal/, drivers/, firmware/core/ types and sim_host/rng.h')]
    elif top == 'sim_host':
        r += [(project(('tools/', 'tests/', 'hal/socketcan/')), 'the simulation must not depend on it')]
    return r


def check(root):
    violations = []
    for top in SOURCE_DIRS:
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith(SUFFIXES):
                    continue
                full = os.path.join(dirpath, f)
                rel = os.path.relpath(full, root)
                rules = rules_for(rel)
                with open(full, encoding='utf-8', errors='replace') as fh:
                    for lineno, line in enumerate(fh, 1):
                        m = INCLUDE_RE.match(line)
                        if not m:
                            continue
                        kind, name = m.group(1), m.group(2)
                        for pred, reason in rules:
                            if pred(kind, name):
                                q = '"%s"' % name if kind == '"' else '<%s>' % name
                                violations.append('%s:%d: includes %s: %s' % (rel, lineno, q, reason))
                                break
    return violations


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..', '..')
    violations = check(os.path.abspath(root))
    for v in violations:
        print('include-direction: ' + v, file=sys.stderr)
    if violations:
        print('include-direction: FAILED: %d forbidden includes (DESIGN.md section 3)' % len(violations),
              file=sys.stderr)
        return 1
    print('include-direction: no forbidden includes')
    return 0


if __name__ == '__main__':
    sys.exit(main())
