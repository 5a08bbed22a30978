#!/usr/bin/env python3
"""Opens the web build in headless Chromium and checks that the app runs there.

Serves SITE (the folder tools/build_web.sh writes) with `python3 -m http.server`, opens it with
Selenium in Debian's chromium through chromium-driver (headless, software WebGL2 by SwiftShader,
no network), and reads the page's state through `window.quadgait.state()`:

1. the simulation advances (simulated time grows; the gait label and phases are there);
2. it measures the page's frame time and simulated-time rate over --measure-s of wall time;
3. θ' set through the page (`window.quadgait.setParams`, which moves the slider) changes the
   legs' step rate: their phase, in turns per simulated second, at --theta-low and --theta-high;
4. it saves a screenshot of the page (--screenshot), whose pixels tests/it/web.rs checks.

Prints one JSON object with the figures on stdout; on a failure, one line saying what failed
on stderr and exit status 1 (2 for bad arguments). Run by tests/it/web.rs; by hand:
    python3 tools/web_check.py --site target/web/site --screenshot page.png
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def fail(why):
    print(f"web_check: {why}", file=sys.stderr)
    sys.exit(1)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--site", required=True, help="the folder tools/build_web.sh wrote")
    p.add_argument("--screenshot", help="write the page's screenshot here (PNG)")
    p.add_argument("--size", default="1280x800", help="window size WIDTHxHEIGHT")
    p.add_argument("--measure-s", type=float, default=10.0, help="wall seconds of measurement")
    p.add_argument("--theta-low", type=float, default=0.6)
    p.add_argument("--theta-high", type=float, default=1.5)
    p.add_argument("--timeout-s", type=float, default=180.0, help="longest wait for any step")
    a = p.parse_args()
    if not os.path.isfile(os.path.join(a.site, "index.html")):
        p.error(f"{a.site} has no index.html; build it: bash tools/build_web.sh {a.site}")
    try:
        w, h = (int(v) for v in a.size.lower().split("x"))
        a.size = (w, h)
    except ValueError:
        p.error(f"--size must be WIDTHxHEIGHT, got {a.size!r}")
    if not 0 < a.theta_low < a.theta_high:
        p.error("need 0 < --theta-low < --theta-high")
    return a


def tools():
    """chromium, chromedriver and selenium, or one line naming what is missing."""
    missing = []
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not chromium:
        missing.append("chromium (apt-get install chromium)")
    if not driver:
        missing.append("chromedriver (apt-get install chromium-driver)")
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append("selenium (pip install selenium)")
    if missing:
        fail("missing " + ", ".join(missing))
    return chromium, driver


def serve(site):
    """`python3 -m http.server` on a free port of 127.0.0.1; returns (process, base URL)."""
    proc = subprocess.Popen(
        [sys.executable, "-u", "-m", "http.server", "0", "--bind", "127.0.0.1",
         "--directory", site],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = proc.stdout.readline()  # "Serving HTTP on 127.0.0.1 port 41234 (http://...)"
    words = line.split()
    if "port" not in words:
        proc.kill()
        fail(f"http.server did not start: {line.strip()!r}")
    port = int(words[words.index("port") + 1])
    return proc, f"http://127.0.0.1:{port}/"


def browser(chromium, driver_path, size, profile):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for flag in ["--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run",
                 "--disable-dev-shm-usage", f"--user-data-dir={profile}",
                 f"--window-size={size[0]},{size[1]}"]:
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # The driver's path given, Selenium Manager has nothing to download (no network here).
    return webdriver.Chrome(service=Service(executable_path=driver_path), options=opts)


class Page:
    def __init__(self, driver, timeout_s):
        self.driver = driver
        self.timeout_s = timeout_s

    def state(self):
        return self.driver.execute_script(
            "return window.quadgait ? window.quadgait.state() : null")

    def console(self):
        try:
            return [e["message"] for e in self.driver.get_log("browser")][-10:]
        except Exception:  # the log is a help for the reader, not part of the check
            return []

    def until(self, what, done):
        """Polls the state until done(state) holds; fails naming `what` after the timeout."""
        deadline = time.monotonic() + self.timeout_s
        s = None
        while time.monotonic() < deadline:
            s = self.state()
            if s and s.get("error"):
                fail(f"the page stopped: {s['error']}; console: {self.console()}")
            if s and s.get("started") and done(s):
                return s
            time.sleep(0.1)  # the polling interval, not a synchronisation
        fail(f"{what}: not within {self.timeout_s:.0f} s; last state {s}; "
             f"console: {self.console()}")

    def set_theta(self, theta_deg):
        self.driver.execute_script("window.quadgait.setParams(arguments[0])", theta_deg)
        return self.until(f"θ' = {theta_deg} on the slider",
                          lambda s: abs(s["theta_deg"] - theta_deg) < 1e-9)

    def phase_rate(self, sim_s):
        """Mean turns per simulated second of the four legs over `sim_s` of simulated time."""
        a = self.state()
        b = self.until(f"{sim_s} s simulated", lambda s: s["t_s"] >= a["t_s"] + sim_s)
        turns = [tb - ta for ta, tb in zip(a["phase_turns"], b["phase_turns"])]
        return sum(turns) / len(turns) / (b["t_s"] - a["t_s"])


def main():
    a = parse_args()
    chromium, driver_path = tools()
    server, url = serve(a.site)
    profile = tempfile.mkdtemp(prefix="quadgait-chromium-")
    driver = None
    try:
        driver = browser(chromium, driver_path, a.size, profile)
        driver.set_script_timeout(30)
        driver.get(url)
        page = Page(driver, a.timeout_s)
        first = page.until("the simulation advancing", lambda s: s["t_s"] > 1.0)
        for key in ["gait", "phases", "phase_turns", "backend"]:
            if key not in first:
                fail(f"the state has no {key!r}: {first}")
        if len(first["phases"]) != 4:
            fail(f"four phases expected: {first['phases']}")

        # Speed, at the opening condition: wall clock against simulated time and frames.
        s0, w0 = page.state(), time.monotonic()
        s1 = page.until("the measurement window",
                        lambda s: time.monotonic() - w0 >= a.measure_s)
        w1 = time.monotonic()
        frames = s1["frames"] - s0["frames"]
        if frames <= 0:
            fail(f"no frame drawn in {w1 - w0:.1f} s")
        speed = {
            "frame_ms": (w1 - w0) * 1e3 / frames,
            "sim_rate": (s1["t_s"] - s0["t_s"]) / (w1 - w0),
            "page_frame_ms": s1["frame_ms"],
            "page_real_time_factor": s1["real_time_factor"],
        }

        # θ' through the page: the step rate (phase turns per simulated second) follows it.
        rates = {}
        for theta in (a.theta_low, a.theta_high):
            page.set_theta(theta)
            page.until("the new θ' settling", lambda s, t=page.state()["t_s"]: s["t_s"] > t + 2)
            rates[theta] = page.phase_rate(4.0)
        low, high = rates[a.theta_low], rates[a.theta_high]
        if not (low > 0 and high > 1.3 * low):
            fail(f"θ' {a.theta_low} → {a.theta_high} should raise the legs' step rate: "
                 f"{low:.4f} → {high:.4f} turns per simulated second")

        last = page.state()
        if a.screenshot:
            if not driver.save_screenshot(a.screenshot):
                fail(f"could not write the screenshot {a.screenshot}")
        print(json.dumps({
            "backend": last["backend"],
            "size": list(a.size),
            "t_s": last["t_s"],
            "gait": last["gait"],
            "phases": last["phases"],
            **{k: round(v, 4) for k, v in speed.items()},
            "turns_per_s": {str(k): round(v, 5) for k, v in rates.items()},
        }))
    finally:
        if driver is not None:
            driver.quit()
        server.kill()
        server.wait()
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    main()
