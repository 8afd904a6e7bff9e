#!/usr/bin/python3
"""page_test.py: the viewer page in headless Chromium: a replay's snapshot strip renders without a
script error and shows the robot where its pelvis projects; the interactive page plays it (the
frame rate is printed, not judged); bad replay files give a message naming the problem.

usage: page_test.py VIEWER_DIR REPLAY.json WORK_DIR     (prints ok/FAIL lines, "N passed, M failed")
"""
import json
import os
import pathlib
import struct
import sys
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'tools', 'viewer'))
import headless  # noqa: E402
import snapshots  # noqa: E402

passed = failed = 0


def report(ok, what, detail=''):
    global passed, failed
    if ok:
        passed += 1
        print('ok   ' + what)
    else:
        failed += 1
        print('FAIL ' + what + (': ' + detail if detail else ''))


def read_png(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB/RGBA non-interlaced PNG."""
    data = open(path, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
    pos, idat, w = 8, b'', 0
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, 'unsupported PNG layout'
            bpp = 3 if ctype == 2 else 4
        elif kind == b'IDAT':
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def distance(c1, c2):
    return sum((a - b) ** 2 for a, b in zip(c1, c2)) ** 0.5


def main():
    viewer, replay, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    with headless.Browser(width=960, height=540) as b:
        # 1. The snapshot strip of robot and terrain (no overlays: the CoM marker sits near the
        #    pelvis), against the same strip without the robot: the robot's pixels must be where
        #    the page projects the pelvis, and nowhere near the panel corners.
        png, ref = os.path.join(work, 'strip.png'), os.path.join(work, 'strip_no_robot.png')
        try:
            st = snapshots.render_strip(b, viewer, replay, png, frames=3, panel_w=240, panel_h=320, overlays=False)
            snapshots.render_strip(b, viewer, replay, ref, frames=3, panel_w=240, panel_h=320, overlays=False, robot=False)
            report(True, 'strip page renders without a script error')
        except headless.PageError as e:
            report(False, 'strip page renders without a script error', str(e))
            st = None
        if st:
            w, h, px = read_png(png)
            _, _, bare = read_png(ref)
            report(w == st['width'] and h == st['height'], 'strip PNG is %dx%d' % (w, h))
            for k, panel in enumerate(st['panels']):
                x, y = (int(round(v)) for v in panel['pelvis_px'])
                inside = 0 <= x < w and 0 <= y < h
                c, c0 = (px[y][x], bare[y][x]) if inside else (None, None)
                corners = [(k * 240 + 3, 40), (k * 240 + 236, 40), (k * 240 + 3, h - 3), (k * 240 + 236, h - 3)]
                same_corners = all(distance(px[cy][cx], bare[cy][cx]) < 3 for cx, cy in corners)
                # the robot's material is a blue-grey (0x8aa0b8): blue above red under white light
                ok = inside and distance(c, c0) > 40 and c[2] - c[0] > 10 and same_corners
                report(ok, 'snapshot %d (t = %.2f s): the robot is drawn where the pelvis projects (%d, %d)' % (k, panel['t'], x, y),
                       'pixel %s, without the robot %s, corners unchanged %s' % (c, c0, same_corners))
        # 2. The interactive page plays the replay; frames counted over 2 s of playing.
        url = pathlib.Path(viewer, 'index.html').resolve().as_uri() + '?bench=2&replay=' + pathlib.Path(replay).resolve().as_uri()
        b.errors.clear()
        b.navigate(url)
        try:
            bench = b.wait_for("window.fwViewer && (fwViewer.state == 'error' ? fwViewer.error : "
                               "(fwViewer.bench && fwViewer.bench.done && fwViewer.bench))", timeout_s=60)
            ok = isinstance(bench, dict) and bench['frames'] > 0 and not b.errors
            report(ok, 'interactive page plays the replay without a script error', '%s %s' % (bench, b.errors))
            if isinstance(bench, dict):
                print('     headless Chromium (SwiftShader, 960x540): %.1f frames/s, %.2f s of replay in %.2f s' %
                      (bench['fps'], bench['replay_s'], bench['wall_s']))
        except headless.PageError as e:
            report(False, 'interactive page plays the replay', str(e))
        # 3. Bad files: a message that names the problem, no script error.
        good = json.load(open(replay))
        cut = dict(good, frames=[dict(good['frames'][0], links=good['frames'][0]['links'][:-7])])
        cases = [('not_json.json', 'this is not json {', 'is not JSON'),
                 ('wrong_format.json', json.dumps({'format': 'something', 'version': 1}), "'format' is \"something\""),
                 ('new_version.json', json.dumps(dict(good, version=7)), 'version 7 is not supported'),
                 ('short_frame.json', json.dumps(cut), "frame 0: 'links' must hold"),
                 ('missing.json', None, 'cannot read')]
        for name, text, expected in cases:
            path = os.path.join(work, name)
            if text is None:
                if os.path.exists(path):
                    os.remove(path)
            else:
                with open(path, 'w') as f:
                    f.write(text)
            b.errors.clear()
            b.navigate(pathlib.Path(viewer, 'index.html').resolve().as_uri() + '?replay=' + pathlib.Path(path).resolve().as_uri())
            try:
                err = b.wait_for("window.fwViewer && fwViewer.state == 'error' && fwViewer.error", timeout_s=30)
                shown = b.evaluate("getComputedStyle(document.getElementById('message')).display != 'none' && "
                                   "document.getElementById('message').textContent")
                ok = expected in err and shown and expected in shown and not b.errors
                report(ok, 'bad replay %s: the page says "%s"' % (name, err), 'shown %r, errors %s' % (shown, b.errors))
            except headless.PageError as e:
                report(False, 'bad replay %s gives a message' % name, str(e))
    print('%d passed, %d failed' % (passed, failed))
    sys.exit(1 if failed else 0)


if __name__ == '__main__':
    main()
