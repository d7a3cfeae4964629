#!/usr/bin/python3
"""The reports checked in a real browser: Debian's headless Chromium, driven
through chromedriver's WebDriver protocol with the standard library alone.

For the experiment's report.html and an estimate's: every figure must decode
(complete, non-zero size), the browser must log no error, and a screenshot of
each page is kept.

usage: check_reports.py BODYSCHEMA_BINARY OUTPUT_DIR
"""
import base64
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


def run(*args, cwd=None):
    result = subprocess.run(list(map(str, args)), capture_output=True, text=True, cwd=cwd)
    if result.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, args))}\n{result.stderr}")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    def __init__(self, port, profile):
        self.base = f"http://127.0.0.1:{port}"
        self.process = subprocess.Popen([CHROMEDRIVER, f"--port={port}"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            try:
                self.call("GET", "/status")
                break
            except (urllib.error.URLError, ConnectionError):
                time.sleep(0.1)
        # as root Chromium needs --no-sandbox; the rest keeps it off the (closed) network
        args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--disable-quic", "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}",
                "--window-size=1400,1000"]
        capabilities = {"browserName": "chrome",
                        "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
                        "goog:loggingPrefs": {"browser": "ALL"}}
        session = self.call("POST", "/session", {"capabilities": {"alwaysMatch": capabilities}})
        self.session = f"/session/{session['sessionId']}"

    def call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        request = urllib.request.Request(self.base + path, data=data, method=method,
                                         headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(request, timeout=60) as response:
            return json.loads(response.read())["value"]

    def open(self, path):
        self.call("POST", self.session + "/url", {"url": "file://" + os.path.abspath(path)})

    def script(self, source):
        return self.call("POST", self.session + "/execute/sync", {"script": source, "args": []})

    def errors(self):
        entries = self.call("POST", self.session + "/se/log", {"type": "browser"})
        return [e for e in entries if e.get("level") == "SEVERE"]

    def screenshot(self, path):
        with open(path, "wb") as f:
            f.write(base64.b64decode(self.call("GET", self.session + "/screenshot")))

    def close(self):
        try:
            self.call("DELETE", self.session)
        finally:
            self.process.terminate()
            self.process.wait(timeout=10)


def check(driver, page, expected_images, screenshot):
    driver.open(page)
    # wait for the embedded images to finish decoding
    for _ in range(100):
        if driver.script("return Array.from(document.images).every(i => i.complete)"):
            break
        time.sleep(0.1)
    images = driver.script("return Array.from(document.images).map("
                           "i => [i.alt, i.complete, i.naturalWidth, i.naturalHeight])")
    problems = []
    if len(images) != expected_images:
        problems.append(f"{len(images)} figures, expected {expected_images}")
    for alt, complete, width, height in images:
        if not complete or width <= 0 or height <= 0:
            problems.append(f"figure {alt} does not decode ({width} x {height})")
    problems += [f"console: {e.get('message')}" for e in driver.errors()]
    driver.screenshot(screenshot)
    if os.path.getsize(screenshot) < 10000:
        problems.append("the screenshot is nearly empty")
    return [f"{page}: {p}" for p in problems]


def main():
    binary, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    os.makedirs(out, exist_ok=True)
    experiment, estimate = os.path.join(out, "experiment"), os.path.join(out, "estimate")
    # both methods (the default): the robust one needs 1,440 steps on the quadruped
    run(binary, "experiment", "all", "--runs", 1, "--steps", 1500, "--out", experiment)
    run(binary, "simulate", "khepera-rotate", "--steps", 3000, "-o", "rec.csv", "--truth",
        "truth.csv", cwd=out)
    run(binary, "estimate", "rec.csv", "--truth", "truth.csv", "--history", "history.csv",
        "--history-every", 20, "--report", estimate, cwd=out)
    # the check itself must see a figure that does not decode and a console error
    broken = os.path.join(out, "broken.html")
    with open(broken, "w") as f:
        f.write('<!DOCTYPE html><html><body><p>' + 'x ' * 4000 + '</p>'
                '<img alt="broken" src="data:image/png;base64,AAAA">'
                '<script>console.error("a deliberate error")</script></body></html>')
    with tempfile.TemporaryDirectory() as profile:
        driver = WebDriver(free_port(), profile)
        try:
            found = check(driver, broken, 1, os.path.join(out, "broken.png"))
            if not any("does not decode" in p for p in found) or \
                    not any("deliberate" in p for p in found):
                sys.exit(f"the check missed the broken page's problems: {found}")
            problems = check(driver, os.path.join(experiment, "report.html"), 5,
                             os.path.join(out, "experiment_report.png"))
            problems += check(driver, os.path.join(estimate, "report.html"), 3,
                              os.path.join(out, "estimate_report.png"))
        finally:
            driver.close()
    for p in problems:
        print(p)
    print(f"browser: 2 reports checked, {len(problems)} problems; screenshots in {out}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
