"""Checks what tests/render/make_outputs.sh wrote, in the programs users open it with.

  check_outputs.py video DIR   ffprobe: the MP4 has one H.264 frame per motion frame at 30 FPS and
                               the speech as an AAC track; the PNG sheet has the expected size
  check_outputs.py html DIR    headless Chromium: the viewer draws a body (not a blank page),
                               the animation advances (?t=0.5 and ?t=3.0 differ) and the JMI
                               joints are highlighted inside the tag (t=0.5) and not after (t=3.0)
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

SHEET_SIZE = (4 * 480, 3 * 270)  # host/render/outputs.h: kSheetColumns x kSheetRows cells
VIEW = (800, 600)


def fail(msg):
    sys.exit("check_outputs: FAIL: " + msg)


def frames_of(out):
    return json.loads((out / "demo.json").read_text())["frames"]


def check_video(out):
    frames = frames_of(out)
    probe = subprocess.run(
        ["ffprobe", "-v", "error", "-count_frames", "-show_entries",
         "stream=codec_type,codec_name,nb_read_frames,avg_frame_rate,width,height",
         "-of", "json", str(out / "demo.mp4")], check=True, capture_output=True, text=True)
    streams = {s["codec_type"]: s for s in json.loads(probe.stdout)["streams"]}
    video, audio = streams.get("video"), streams.get("audio")
    if not video or video["codec_name"] != "h264":
        fail(f"expected an H.264 video stream, got {streams}")
    if int(video["nb_read_frames"]) != frames:
        fail(f"expected {frames} video frames, got {video['nb_read_frames']}")
    if video["avg_frame_rate"] != "30/1":
        fail(f"expected 30 FPS, got {video['avg_frame_rate']}")
    if not audio or audio["codec_name"] != "aac":
        fail(f"expected the speech as an AAC track, got {streams}")
    size = Image.open(out / "demo.png").size
    if size != SHEET_SIZE:
        fail(f"contact sheet is {size}, expected {SHEET_SIZE}")
    print(f"check_outputs: video OK: {frames} frames, h264 + aac; sheet {size}")


def screenshot(page, t, work):
    shot = work / f"shot_{t}.png"
    subprocess.run(
        ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
         f"--user-data-dir={work / 'profile'}", f"--window-size={VIEW[0]},{VIEW[1]}",
         "--virtual-time-budget=3000", f"--screenshot={shot}", f"{page.as_uri()}?t={t}"],
        check=True, capture_output=True, timeout=120)
    return np.asarray(Image.open(shot).convert("RGB")).astype(int)


def bone_pixels(img):  # saturated colours: the blue, red and orange bones, not grey or white
    return (img.max(axis=2) - img.min(axis=2)) > 80


def orange_pixels(img):
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 200) & (g > 110) & (g < 190) & (b < 60)


def check_html(out):
    page = out / "demo.html"
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        early, late = screenshot(page, 0.5, work), screenshot(page, 3.0, work)
    scene = slice(0, VIEW[1] - 60)  # above the control bar
    for name, img in (("t=0.5", early), ("t=3.0", late)):
        n = int(bone_pixels(img[scene]).sum())
        if n < 500:
            fail(f"{name}: the page shows no body ({n} coloured pixels)")
    changed = int((np.abs(early[scene] - late[scene]).sum(axis=2) > 60).sum())
    if changed < 300:
        fail(f"the animation does not advance: t=0.5 and t=3.0 differ in {changed} pixels")
    hl_early, hl_late = int(orange_pixels(early).sum()), int(orange_pixels(late).sum())
    if hl_early < 50 or hl_late != 0:
        fail(f"JMI highlight: {hl_early} orange pixels inside the tag, {hl_late} after it")
    print(f"check_outputs: html OK: {changed} pixels changed, {hl_early} highlighted")


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("video", "html"):
        sys.exit(__doc__)
    out = Path(sys.argv[2])
    {"video": check_video, "html": check_html}[sys.argv[1]](out)


main()
