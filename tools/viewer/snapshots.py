#!/usr/bin/env python3
# snapshots.py: renders a strip of N snapshots of a replay file to a PNG (like thesis Fig. 4.1(a))
# with headless Chromium driving the viewer page (tools/viewer/index.html, ?mode=strip).
import argparse
import os
import pathlib
import sys
import urllib.parse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import headless  # noqa: E402


def strip_url(viewer_dir, replay, frames=None, times=None, panel_w=300, panel_h=420, overlays=True, robot=True):
    query = {"replay": pathlib.Path(replay).resolve().as_uri(), "mode": "strip", "panel_w": str(panel_w),
             "panel_h": str(panel_h), "overlays": "1" if overlays else "0", "robot": "1" if robot else "0"}
    if times:
        query["times"] = ",".join("%g" % t for t in times)
    else:
        query["n"] = str(frames or 6)
    page = pathlib.Path(viewer_dir, "index.html").resolve()
    return page.as_uri() + "?" + urllib.parse.urlencode(query)


def render_strip(browser, viewer_dir, replay, out_png, **kw):
    """Loads the strip page; returns the page's status (panels with the pelvis pixel)."""
    browser.navigate(strip_url(viewer_dir, replay, **kw))
    state = browser.wait_for("window.fwViewer && ['ready','error'].includes(fwViewer.state) && fwViewer.state")
    status = browser.evaluate("JSON.parse(JSON.stringify(window.fwViewer))")
    if state == "error":
        raise headless.PageError("the viewer page refused %s: %s" % (replay, status["error"]))
    if browser.errors:
        raise headless.PageError("script errors in the viewer page: " + "; ".join(browser.errors))
    browser.screenshot(out_png, status["width"], status["height"])
    return status


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("replay", help="replay file (sim --replay-out, csv_to_replay.py)")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--viewer", default="build/host/viewer", help="the assembled page (make viewer)")
    ap.add_argument("--frames", type=int, default=6, help="snapshots evenly spread over the run (default 6)")
    ap.add_argument("--times", help="snapshot times in s, comma separated (instead of --frames)")
    ap.add_argument("--panel", default="300x420", help="panel size in pixels, WxH")
    ap.add_argument("--no-overlays", action="store_true", help="robot and terrain only (no forces, CoM, CoP, steps)")
    a = ap.parse_args()
    if not os.path.isfile(os.path.join(a.viewer, "index.html")):
        sys.exit("snapshots: %s/index.html not found (make viewer assembles it)" % a.viewer)
    if not os.path.isfile(a.replay):
        sys.exit("snapshots: replay file %s not found" % a.replay)
    try:
        pw, ph = (int(v) for v in a.panel.lower().split("x"))
        times = [float(t) for t in a.times.split(",")] if a.times else None
    except ValueError:
        sys.exit("snapshots: --panel is WxH in pixels and --times numbers separated by commas")
    try:
        with headless.Browser(width=1280, height=720) as b:
            st = render_strip(b, a.viewer, a.replay, a.out, frames=a.frames, times=times, panel_w=pw, panel_h=ph,
                              overlays=not a.no_overlays)
    except headless.PageError as e:
        sys.exit("snapshots: %s" % e)
    print("snapshots: %s (%d frames at t = %s s)" % (a.out, len(st["panels"]),
                                                    ", ".join("%.2f" % p["t"] for p in st["panels"])))


if __name__ == "__main__":
    main()
