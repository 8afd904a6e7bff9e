#!/usr/bin/env python3
# measure_fps.py: plays a replay at 1x in the viewer page in headless Chromium (software WebGL)
# for some seconds and prints the frames drawn per second and the replay time covered.
import argparse
import os
import pathlib
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import headless  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description='frame rate of the viewer page in headless Chromium')
    ap.add_argument('replay')
    ap.add_argument('--viewer', default='build/host/viewer', help='the assembled page (make viewer)')
    ap.add_argument('--size', default='1280x720', help='window in pixels, WxH')
    ap.add_argument('--seconds', type=float, default=5.0, help='how long to play (wall clock)')
    ap.add_argument('--no-antialias', action='store_true', help='draw without multisampling')
    a = ap.parse_args()
    w, h = (int(v) for v in a.size.split('x'))
    url = (pathlib.Path(a.viewer, 'index.html').resolve().as_uri() + '?bench=%g&replay=%s' %
           (a.seconds, pathlib.Path(a.replay).resolve().as_uri()) + ('&antialias=0' if a.no_antialias else ''))
    try:
        with headless.Browser(width=w, height=h) as b:
            b.navigate(url)
            r = b.wait_for("window.fwViewer && (fwViewer.state == 'error' ? fwViewer.error : "
                           "(fwViewer.bench && fwViewer.bench.done && fwViewer.bench))", timeout_s=60 + a.seconds)
            if not isinstance(r, dict):
                sys.exit('measure_fps: the page refused the replay: %s' % r)
            if b.errors:
                sys.exit('measure_fps: script errors: %s' % '; '.join(b.errors))
    except headless.PageError as e:
        sys.exit('measure_fps: %s' % e)
    print('measure_fps: %s, %s%s: %.1f frames/s (%d frames in %.2f s wall, %.2f s of replay)' %
          (a.replay, a.size, ' no antialias' if a.no_antialias else '', r['fps'], r['frames'], r['wall_s'], r['replay_s']))


if __name__ == '__main__':
    main()
