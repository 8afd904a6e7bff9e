#!/usr/bin/python3
"""teleop_oracle_test.py: the operator message format against an independent implementation.

Python's hashlib/hmac and struct, written from the layout table in firmware/operator/README.md,
check what fw-teleop encodes (--print-hex: header fields, payload values, the HMAC-SHA256 tag)
for random keys and values, and build datagrams that fw-teleop must verify (--decode-hex), so a
byte-order, offset or MAC mistake on either side fails. Also: a wrong key or one flipped bit is
rejected. Prints "N passed, M failed"; exits non-zero on a failure.
"""
import hashlib
import hmac
import os
import random
import struct
import subprocess
import sys

BUILD = os.environ.get('BUILD', 'build/host')
TELEOP = os.path.join(BUILD, 'bin', 'fw-teleop')
WORK = os.path.join(BUILD, 'tests', 'teleop_oracle')
passed = failed = 0


def report(ok, what):
    global passed, failed
    if ok:
        passed += 1
        print('ok   ' + what)
    else:
        failed += 1
        print('FAIL ' + what)


def key_file(name, key):
    path = os.path.join(WORK, name)
    with open(path, 'w') as f:
        f.write(key.hex() + '\n')
    os.chmod(path, 0o600)
    return path


def teleop(*args):
    r = subprocess.run([TELEOP] + list(args), capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def seal(key, type_, seq, payload):
    head = b'FWOP' + struct.pack('<BBHQ', 1, type_, len(payload), seq)
    return head + payload + hmac.new(key, head + payload, hashlib.sha256).digest()


def main():
    os.makedirs(WORK, exist_ok=True)
    rng = random.Random(22)
    # 1. What fw-teleop encodes, checked by Python.
    for trial in range(20):
        key = bytes(rng.randrange(256) for _ in range(rng.choice([16, 32, 64])))
        kf = key_file('k%d' % trial, key)
        vx, vy, wz = rng.uniform(-2, 2), rng.uniform(-1, 1), rng.uniform(-1, 1)
        st, dist = rng.choice([0.0, rng.uniform(0.4, 1.5)]), rng.uniform(0, 5)
        seq = rng.randrange(1, 2**63)
        rc, out, err = teleop('--key', kf, '--print-hex', '--seq', str(seq - 1), 'walk', 'vx=%.17g' % vx,
                              'vy=%.17g' % vy, 'wz=%.17g' % wz, 'step_time=%.17g' % st, 'distance=%.17g' % dist)
        if rc != 0:
            report(False, 'trial %d: fw-teleop --print-hex: %s' % (trial, err.strip()))
            continue
        d = bytes.fromhex(out.strip())
        ok = len(d) == 16 + 40 + 32 and d[:4] == b'FWOP'
        ver, typ, plen, s = struct.unpack_from('<BBHQ', d, 4)
        ok = ok and (ver, typ, plen, s) == (1, 3, 40, seq)
        ok = ok and struct.unpack_from('<5d', d, 16) == (vx, vy, wz, st, dist)
        ok = ok and hmac.compare_digest(d[-32:], hmac.new(key, d[:-32], hashlib.sha256).digest())
        report(ok, 'trial %d: walk datagram: header, values and HMAC-SHA256 match Python' % trial)

    key = bytes(range(32))
    kf = key_file('k', key)
    rc, out, _ = teleop('--key', kf, '--print-hex', '--seq', '9', 'reach', 'hand=right', 'x=0.5', 'y=-0.25', 'z=1.125',
                        'qw=0', 'qx=0', 'qy=1', 'qz=0', 'orient=yes', 'duration=1.5')
    d = bytes.fromhex(out.strip()) if rc == 0 else b''
    ok = len(d) == 16 + 72 + 32 and d[5] == 6 and d[16] == 1 and d[17] == 1 and d[18:24] == bytes(6)
    ok = ok and struct.unpack_from('<8d', d, 24) == (0.5, -0.25, 1.125, 0.0, 0.0, 1.0, 0.0, 1.5)
    ok = ok and hmac.compare_digest(d[-32:], hmac.new(key, d[:-32], hashlib.sha256).digest())
    report(ok, 'reach datagram matches the layout and the HMAC')

    rc, out, _ = teleop('--key', kf, '--print-hex', '--seq', '1', 'footsteps', 'left:0.3:0.1', 'right:0.6:-0.1:0.05:0.7')
    d = bytes.fromhex(out.strip()) if rc == 0 else b''
    ok = len(d) == 16 + 776 + 32 and d[5] == 4 and d[16] == 2 and d[17:24] == bytes(7)
    s0 = struct.unpack_from('<4dB7xd', d, 24)
    s1 = struct.unpack_from('<4dB7xd', d, 24 + 48)
    ok = ok and s0 == (0.3, 0.1, 0.0, 0.0, 0, 0.0) and s1 == (0.6, -0.1, 0.0, 0.05, 1, 0.7)
    ok = ok and d[24 + 96:16 + 776] == bytes(776 - 8 - 96)
    ok = ok and hmac.compare_digest(d[-32:], hmac.new(key, d[:-32], hashlib.sha256).digest())
    report(ok, 'footsteps datagram matches the layout and the HMAC (unused steps zero)')

    # 2. What Python builds, checked by fw-teleop.
    payload = struct.pack('<QqQ', 1234, 1234000000, 77) + bytes([3, 1, 1, 1, 0, 0, 2, 3, 1, 0, 1, 0])
    payload += struct.pack('<I3d3dII', 0, 0.5, -0.25, 0.875, 0.0, 0.0, 0.0, 42, 0)
    payload += struct.pack('<16I', *range(16))
    good = seal(key, 64, 5, payload)
    rc, out, _ = teleop('--key', kf, '--decode-hex', good.hex())
    report(rc == 0 and 'seq=5 status cycle=1234 t=1.234' in out and 'mode=balance' in out and 'behaviour=walk' in out
           and 'pelvis=(0.500,-0.250,0.875)' in out and 'accepted=42' in out and 'bad_mac=7' in out,
           'a status sealed by Python decodes in fw-teleop with its fields')
    rc, out, _ = teleop('--key', kf, '--decode-hex', seal(key, 3, 8, struct.pack('<5d', 0.25, 0, 0, 0, 0)).hex())
    report(rc == 0 and out.startswith('command walk_velocity seq=8 vx=0.25 '), 'a walk command sealed by Python verifies')
    other = key_file('other', bytes(32))
    rc, out, _ = teleop('--key', other, '--decode-hex', good.hex())
    report(out.strip() == 'rejected bad_mac', 'another key: rejected bad_mac')
    for byte in (6, 12, 40, len(good) - 1):
        bad = bytearray(good)
        bad[byte] ^= 0x04
        rc, out, _ = teleop('--key', kf, '--decode-hex', bytes(bad).hex())
        want = 'rejected bad_length' if byte == 6 else 'rejected bad_mac'
        report(out.strip() == want, 'bit flipped in byte %d: %s' % (byte, want))
    bad = seal(key, 64, 5, payload)[:-1]
    rc, out, _ = teleop('--key', kf, '--decode-hex', bad.hex())
    report(out.strip() == 'rejected bad_length', 'one byte short: rejected bad_length')
    # 3. Key files: permissions and content are checked, the error names the file.
    loose = os.path.join(WORK, 'loose')
    with open(loose, 'w') as f:
        f.write(key.hex())
    os.chmod(loose, 0o644)
    rc, _, err = teleop('--key', loose, 'stop')
    report(rc == 2 and 'chmod 600' in err and loose in err, 'a group/other-readable key file is refused by name')
    short = key_file('short', bytes(8))
    rc, _, err = teleop('--key', short, 'stop')
    report(rc == 2 and 'hex digits' in err, 'an 8-byte key is refused')
    print('%d passed, %d failed' % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == '__main__':
    sys.exit(main())
