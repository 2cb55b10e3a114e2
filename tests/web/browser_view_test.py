#!/usr/bin/python3
"""The web view in a real browser: headless Chromium (Debian's, driven by python3-selenium)
loads the page from `imutrack run --http` on an emulated IMU, and the orientation the page shows
(its 3D body and its roll, pitch and yaw) is checked against the daemon's own stream, estimate by
estimate, within 1 degree; then the daemon is restarted and the page must follow.

usage: browser_view_test.py IMUTRACK SOURCE_DIR OUTPUT_DIR   (the screenshot goes to OUTPUT_DIR)
"""
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

IMUTRACK, SOURCE, OUTPUT = sys.argv[1:4]
RECORDING = os.path.join(SOURCE, "recordings/xio_fusion/sensor_data.csv.gz")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def wait_for(what, predicate, timeout_s=20.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    fail("timed out waiting for " + what)


class StreamRecorder:
    """A client of the daemon's line protocol that keeps every ATT estimate by seq."""

    def __init__(self, port):
        self.by_seq = {}
        self.lock = threading.Lock()
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=10)
        self.sock.sendall(b'?WATCH={"enable":true};\n')
        self.thread = threading.Thread(target=self.read, daemon=True)
        self.thread.start()

    def read(self):
        buffered = b""
        try:
            while True:
                chunk = self.sock.recv(65536)
                if not chunk:
                    return
                buffered += chunk
                *lines, buffered = buffered.split(b"\n")
                for line in lines:
                    message = json.loads(line)
                    if message.get("class") == "ATT":
                        with self.lock:
                            self.by_seq[message["seq"]] = message
        except OSError:
            return

    def get(self, seq):
        with self.lock:
            return self.by_seq.get(seq)

    def close(self):
        self.sock.close()


def quaternion_multiply(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def angle_between_deg(a, b):
    """The rotation angle between two unit quaternions, degrees (2·dist, q and -q alike)."""
    dot = abs(sum(x * y for x, y in zip(a, b)))
    return math.degrees(2.0 * math.acos(min(1.0, dot)))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_daemon(link, listen_port, http_port, log):
    return subprocess.Popen(
        [IMUTRACK, "run", "--device", link, "--protocol", "mip",
         "--listen", f"127.0.0.1:{listen_port}", "--http", f"127.0.0.1:{http_port}"],
        stdout=log, stderr=subprocess.STDOUT)


def port_open(port):
    try:
        socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
        return True
    except OSError:
        return False


# What the page shows, read in one script (so nothing changes in between): the estimate's seq,
# the 3D body's quaternion in three.js's world (w, x, y, z), and the numbers beside it.
READ_PAGE = """
const v = window.imutrackView;
if (!v || !v.latest || !v.body) return null;
const q = new THREE.Quaternion();
v.body.getWorldQuaternion(q);
return {seq: v.latest.seq, body: [q.w, q.x, q.y, q.z], connected: v.connected,
        events: v.events, webgl: v.webgl,
        roll: Number(document.getElementById('roll').textContent),
        pitch: Number(document.getElementById('pitch').textContent),
        yaw: Number(document.getElementById('yaw').textContent),
        scale: Number(document.getElementById('scale').textContent),
        status: document.getElementById('status').textContent,
        errors: document.getElementById('errors').textContent,
        device: document.getElementById('device-state').textContent};
"""

# Pixels of the board's blue in the drawn scene: the 3D body is really there.
COUNT_BODY_PIXELS = """
const canvas = document.querySelector('#scene canvas');
const copy = document.createElement('canvas');
copy.width = canvas.width; copy.height = canvas.height;
const ctx = copy.getContext('2d');
ctx.drawImage(canvas, 0, 0);
const d = ctx.getImageData(0, 0, copy.width, copy.height).data;
let n = 0;
for (let i = 0; i < d.length; i += 4) if (d[i + 2] > 90 && d[i + 2] > d[i] + 40) ++n;
return n;
"""

# three.js draws with y up: the page's world group is turned -90 degrees about x.
WORLD_TO_THREE = (math.cos(-math.pi / 4), math.sin(-math.pi / 4), 0.0, 0.0)
THREE_TO_WORLD = (WORLD_TO_THREE[0], -WORLD_TO_THREE[1], 0.0, 0.0)


def check_page_against_stream(driver, stream, rounds):
    worst_body = worst_euler = worst_scale = 0.0
    for _ in range(rounds):
        page = wait_for("the page to show an estimate", lambda: driver.execute_script(READ_PAGE))
        truth = wait_for(f"estimate {page['seq']} in the stream", lambda: stream.get(page["seq"]), 5)
        shown = quaternion_multiply(THREE_TO_WORLD, page["body"])
        worst_body = max(worst_body, angle_between_deg(shown, truth["q"]))
        for axis in ("roll", "pitch"):
            worst_euler = max(worst_euler, abs(page[axis] - truth[axis]))
        yaw_difference = (page["yaw"] - truth["yaw"] + 180.0) % 360.0 - 180.0
        worst_euler = max(worst_euler, abs(yaw_difference))
        # the learned gyro scale error, a fraction in the stream, shown in % to 3 decimals
        # (a page showing no number gives NaN, which the script returns as None)
        shown_scale = page["scale"] if page["scale"] is not None else math.nan
        scale_difference = abs(shown_scale - 100 * truth["scale_error"])
        if not scale_difference <= 0.0006:
            fail(f"the scale error shown is {page['scale']}%, the stream's "
                 f"{100 * truth['scale_error']:.4f}%")
        worst_scale = max(worst_scale, scale_difference)
        # no heading error is shown while the field is rejected: it would be the disturbance's
        if "mag_rejected" in page["status"] and not page["errors"].endswith("–"):
            fail(f"a heading error is shown while the field is rejected: {page['errors']}")
        time.sleep(0.3)
    print(f"page against stream over {rounds} estimates: body within {worst_body:.4f} deg, "
          f"roll/pitch/yaw within {worst_euler:.4f} deg, scale error within {worst_scale:.4f}%")
    if worst_body > 1.0:
        fail(f"the 3D body is {worst_body:.3f} deg from the stream's estimate")
    if worst_euler > 1.0:
        fail(f"roll/pitch/yaw shown are {worst_euler:.3f} deg from the stream's")


def main():
    work = tempfile.mkdtemp(prefix="imutrack-browser-")
    link = os.path.join(work, "imu")
    log = open(os.path.join(work, "daemon.log"), "w")
    listen_port, http_port = free_port(), free_port()
    emulator = subprocess.Popen([IMUTRACK, "emulate", "--protocol", "mip", "--from", RECORDING,
                                 "--link", link, "--loop"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    daemon = None
    driver = None
    try:
        wait_for("the emulated IMU", lambda: os.path.exists(link))
        daemon = start_daemon(link, listen_port, http_port, log)
        # Both ports: the daemon opens them one after the other, and the stream is read at once.
        wait_for("the daemon's web view and stream",
                 lambda: port_open(http_port) and port_open(listen_port))

        options = webdriver.ChromeOptions()
        options.binary_location = "/usr/bin/chromium"
        for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                     "--enable-unsafe-swiftshader", "--disable-dev-shm-usage", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update",
                     "--disable-sync", "--disable-quic", "--window-size=1280,800",
                     "--user-data-dir=" + os.path.join(work, "chromium")):
            options.add_argument(flag)
        driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
        driver.set_script_timeout(10)
        driver.get(f"http://127.0.0.1:{http_port}/")
        stream = StreamRecorder(listen_port)

        first = wait_for("estimates on the page",
                         lambda: (p := driver.execute_script(READ_PAGE)) and p["events"] > 10 and p)
        if not first["webgl"]:
            fail("the page has no WebGL: no 3D body drawn")
        if not first["connected"]:
            fail("the page does not say it is connected")
        wait_for("the device's state on the page",
                 lambda: driver.execute_script(READ_PAGE)["device"].startswith("connected"))
        check_page_against_stream(driver, stream, 8)
        body_pixels = driver.execute_script(COUNT_BODY_PIXELS)
        print(f"body drawn on {body_pixels} pixels")
        if body_pixels < 2000:
            fail(f"the 3D body covers only {body_pixels} pixels of the scene")
        # The camera turns with a drag (three.js's orbit controls).
        camera_at = "return window.imutrackView.controls.object.position.toArray()"
        if not driver.execute_script("return window.imutrackView.controls !== null"):
            fail("the 3D view has no orbit controls")
        before_drag = driver.execute_script(camera_at)
        canvas = driver.find_element(By.CSS_SELECTOR, "#scene canvas")
        ActionChains(driver).move_to_element(canvas).click_and_hold().move_by_offset(200, 0) \
            .release().perform()
        after_drag = wait_for("the camera to turn with the drag",
                              lambda: (p := driver.execute_script(camera_at)) != before_drag and p)
        print(f"camera moved by the drag: {before_drag} -> {after_drag}")
        # The picture for the docs, once the recording's first rest is over and the body turns.
        wait_for("the recording's motion", lambda: driver.execute_script(READ_PAGE) and
                 driver.execute_script("return window.imutrackView.latest.time") > 14.5)
        os.makedirs(OUTPUT, exist_ok=True)
        screenshot = os.path.join(OUTPUT, "web_view.png")
        driver.save_screenshot(screenshot)
        print("screenshot: " + screenshot)
        stream.close()

        # The daemon goes away and comes back on the same ports: the page must say so, then
        # follow the new daemon's estimates.
        daemon.send_signal(signal.SIGTERM)
        daemon.wait(10)
        wait_for("the page to notice the daemon is gone",
                 lambda: not driver.execute_script(READ_PAGE)["connected"])
        before = driver.execute_script(READ_PAGE)["events"]
        daemon = start_daemon(link, listen_port, http_port, log)
        wait_for("the restarted daemon's web view and stream",
                 lambda: port_open(http_port) and port_open(listen_port))
        stream = StreamRecorder(listen_port)
        wait_for("the page to follow the restarted daemon",
                 lambda: (p := driver.execute_script(READ_PAGE))["connected"] and
                 p["events"] > before + 10)
        check_page_against_stream(driver, stream, 4)
        stream.close()
        print("1 passed, 0 failed")
    finally:
        if driver:
            driver.quit()
        for process in (daemon, emulator):
            if process and process.poll() is None:
                process.send_signal(signal.SIGTERM)
                try:
                    process.wait(10)
                except subprocess.TimeoutExpired:
                    process.kill()
        log.close()


if __name__ == "__main__":
    main()
