#!/usr/bin/env python3
"""The web viewer in headless Chromium, driven through chromedriver (WebDriver, with
chromedriver's CDP passthrough for one call), Python standard library only.

scripts/web.sh test builds the page and runs this; docs/web.md describes it. It serves the
built page over HTTP (ES modules do not load from file://), loads it with a fixed number of
frames at a fixed time, and checks:
  - the adapter is the browser's WebGPU (wgpu's BrowserWebGpu backend);
  - no console error, uncaught exception or unhandled rejection, from load to the end;
  - the canvas's screenshot is within a mean-FLIP bound of `water-ssr render` at the same
    camera, time and size (the repository's FLIP: water-ssr-reference's `flip` example);
  - a simulated mouse drag turns the camera and changes the image;
  - a bad URL query and a bad dropped model are reported in the page, not panicked on, and a
    good dropped model is loaded.
Then it loads the page once more in a Chromium without a WebGPU adapter (WebGL2 on ANGLE's
SwiftShader) and checks that it runs on WebGL2 (wgpu's Gl backend): frames presented,
no validation or console error, Hi-Z not offered and the panel saying why, and the screenshot
within the same FLIP bound of `water-ssr render --method dda --no-exact` (docs/web.md, "WebGL2").
Exit status 0 when every check passes; a one-line reason per failure otherwise.
"""

import argparse
import base64
import functools
import http.server
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The flags that gave a WebGPU adapter (SwiftShader's Vulkan) in headless Chromium here, and
# the last two: without ANGLE on SwiftShader for the compositor's GL, Chromium 156 cannot
# create the canvas's swap-chain images ("Could not find SharedImageBackingFactory") after a
# few seconds and loses the device.
CHROMIUM_FLAGS = [
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-webgpu",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
    "--use-webgpu-adapter=swiftshader",
    "--enable-unsafe-swiftshader",
    "--use-gl=angle",
    "--use-angle=swiftshader",
]

# The same Chromium without the flags that give it a WebGPU adapter: navigator.gpu is there,
# but requestAdapter() gives none (as in Chromium on Linux by default), and WebGL2 is ANGLE on
# SwiftShader. The page must fall back to WebGL2.
WEBGL2_FLAGS = [
    "--headless=new",
    "--no-sandbox",
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]

# Runs before the page's own scripts: every console.error, uncaught exception and unhandled
# rejection is kept in window.__errors (the browser's log, read at the end, has the rest).
RECORD_ERRORS = """
window.__errors = [];
const original = console.error.bind(console);
console.error = (...args) => { window.__errors.push(args.map(String).join(' ')); original(...args); };
window.addEventListener('error', (e) => window.__errors.push('uncaught: ' + e.message));
window.addEventListener('unhandledrejection', (e) => window.__errors.push('unhandled rejection: ' + e.reason));
"""

# A tetrahedron: the smallest closed boat the loader accepts.
TETRA_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n"


class Failure(Exception):
    pass


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map, ".wasm": "application/wasm", ".js": "text/javascript"}

    def log_message(self, *args):
        pass


def serve(site):
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Handler, directory=site))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


class WebDriver:
    """The few W3C WebDriver calls the test needs, over chromedriver's HTTP interface."""

    def __init__(self, chromedriver, chromium, width, height, log_dir, flags=CHROMIUM_FLAGS, log_name="chromedriver.log"):
        self.port = free_port()
        self.log = open(os.path.join(log_dir, log_name), "w")
        self.process = subprocess.Popen([chromedriver, f"--port={self.port}"], stdout=self.log, stderr=subprocess.STDOUT)
        self.base = f"http://127.0.0.1:{self.port}"
        for _ in range(100):
            try:
                self.call("GET", "/status")
                break
            except OSError:
                time.sleep(0.1)
        else:
            raise Failure("chromedriver did not start")
        caps = {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": chromium, "args": flags + [f"--window-size={width + 200},{height + 200}"]},
            "goog:loggingPrefs": {"browser": "ALL"},
        }
        self.session = self.call("POST", "/session", {"capabilities": {"alwaysMatch": caps}})["sessionId"]
        self.s = f"/session/{self.session}"

    def call(self, method, path, body=None, timeout=300):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(self.base + path, data=data, method=method, headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=timeout) as r:
                return json.loads(r.read() or b"null").get("value")
        except urllib.error.HTTPError as e:
            raise Failure(f"WebDriver {method} {path}: {e.read().decode(errors='replace')[:500]}") from None

    def cdp(self, cmd, params):
        return self.call("POST", f"{self.s}/goog/cdp/execute", {"cmd": cmd, "params": params})

    def run(self, script, *args):
        return self.call("POST", f"{self.s}/execute/sync", {"script": script, "args": list(args)})

    def run_async(self, script, *args):
        return self.call("POST", f"{self.s}/execute/async", {"script": script, "args": list(args)})

    def open(self, url):
        self.call("POST", f"{self.s}/url", {"url": url})

    def element(self, css):
        value = self.call("POST", f"{self.s}/element", {"using": "css selector", "value": css})
        return next(iter(value.values()))

    def screenshot(self, element, path):
        png = base64.b64decode(self.call("GET", f"{self.s}/element/{element}/screenshot"))
        with open(path, "wb") as f:
            f.write(png)

    def drag(self, element, dx, steps=8):
        moves = [{"type": "pointerMove", "duration": 0, "origin": {"element-6066-11e4-a52e-4f735466cecf": element}, "x": 0, "y": 0},
                 {"type": "pointerDown", "button": 0}]
        moves += [{"type": "pointerMove", "duration": 50, "origin": "pointer", "x": dx // steps, "y": 0} for _ in range(steps)]
        moves += [{"type": "pointerUp", "button": 0}]
        self.call("POST", f"{self.s}/actions", {"actions": [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"}, "actions": moves}]})
        self.call("DELETE", f"{self.s}/actions")

    def browser_log(self):
        return self.call("POST", f"{self.s}/se/log", {"type": "browser"}) or []

    def close(self):
        try:
            self.call("DELETE", self.s, timeout=30)
        except (Failure, OSError):
            pass
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        self.log.close()


def wait_for(driver, what, predicate, timeout):
    """Polls window.waterSsr until `predicate` holds; fails on a failed page or the timeout."""
    end = time.time() + timeout
    state = None
    while time.time() < end:
        state = driver.run("return window.waterSsr || null;")
        if state and state.get("state") == "failed":
            raise Failure(f"the page failed: {state.get('error')}")
        if state and predicate(state):
            return state
        time.sleep(0.25)
    raise Failure(f"{what}: not within {timeout} s (last state: {state}; page message: {page_message(driver)!r})")


def page_message(driver):
    return driver.run("const m = document.getElementById('water-ssr-message'); return m ? m.textContent : null;")


def f32(x):
    """`x` rounded to the nearest f32, as Rust's `f32` arithmetic rounds each result."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def f32_time(start, frames):
    """The animation time of a scripted run's last frame as the viewer adds it up in f32
    (t += 1/60 * speed after each frame before the last), printed so that Rust parses it
    back to the same f32."""
    t, step = f32(start), f32(f32(1.0) / f32(60.0))
    for _ in range(frames - 1):
        t = f32(t + f32(step * f32(1.0)))
    return repr(t)


def page_screenshot(driver, base, t, path):
    """Loads the page with its panel at 960x540 (3 frames from `t`) and saves its screenshot."""
    driver.open(f"{base}?frames=3&time={t}&width=960&height=540")
    wait_for(driver, "the page with its panel", lambda s: s.get("state") == "done", 180)
    time.sleep(0.5)
    driver.screenshot(driver.element("#water-ssr"), path)


def console_errors(driver):
    """Console errors, uncaught exceptions and unhandled rejections so far, and the browser
    log's warnings."""
    errors = driver.run("return window.__errors;") or []
    logs = driver.browser_log()
    severe = [e.get("message", "") for e in logs if e.get("level") == "SEVERE"]
    warnings = [e.get("message", "") for e in logs if e.get("level") == "WARNING"]
    return errors + severe, warnings


def flip_against_native(a, water_ssr, flip, shot, name, extra):
    """Renders the page's view natively (the default camera, the page's size, the time of its
    last frame) with `extra` options; returns the command and the mean FLIP against `shot`."""
    t = f32_time(a.time, a.frames)
    native = os.path.join(a.out, name)
    cmd = [water_ssr, "render", "--width", str(a.width), "--height", str(a.height), "--time", t, "--out", native, "--force", *extra]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    mean_flip = float(subprocess.run([flip, native, shot], check=True, capture_output=True, text=True).stdout)
    return " ".join(["water-ssr"] + cmd[1:]), mean_flip


def webgl2_run(a, base, water_ssr, flip, failures):
    """The page in a Chromium without WebGPU: it must run on WebGL2 with what works there."""
    report = {"flags": WEBGL2_FLAGS}
    driver = WebDriver(a.chromedriver, a.chromium, max(a.width, 960), max(a.height, 540), a.out, WEBGL2_FLAGS, "chromedriver-webgl2.log")
    try:
        driver.cdp("Page.addScriptToEvaluateOnNewDocument", {"source": RECORD_ERRORS})
        driver.open(f"{base}?frames={a.frames}&time={a.time}&width={a.width}&height={a.height}&hide_panel=1")
        state = wait_for(driver, f"WebGL2: {a.frames} frames drawn", lambda s: s.get("state") == "done", 180)
        report["page_state"] = state
        report["navigator_gpu"] = driver.run_async(
            "const done = arguments[arguments.length - 1];"
            "if (!navigator.gpu) { done('navigator.gpu undefined'); } else { navigator.gpu.requestAdapter().then(a => done(a ? 'an adapter' : 'no adapter'), e => done('error: ' + e)); }"
        )
        adapter = state.get("adapter", "")
        print(f"WebGL2: adapter {adapter} (WebGPU: {report['navigator_gpu']}); methods {state.get('methods')}, notes {state.get('notes')}")
        if report["navigator_gpu"] == "an adapter":
            failures.append("WebGL2 run: the browser has a WebGPU adapter, so WebGL2 is not tested")
        if not adapter.endswith("(Gl)"):
            failures.append(f"WebGL2 run: the adapter is not wgpu's WebGL2 (Gl) backend: {adapter!r}")
        if state.get("frames") != a.frames:
            failures.append(f"WebGL2 run: {state.get('frames')} frames presented, {a.frames} asked for")
        if state.get("validationErrors"):
            failures.append(f"WebGL2 run: {state['validationErrors']} wgpu validation error(s)")
        if state.get("compute") or state.get("methods") != ["linear", "dda"] or state.get("method") != "dda":
            failures.append(f"WebGL2 run: expected no compute, methods linear and dda, dda traced: {state.get('compute')}, {state.get('methods')}, {state.get('method')}")
        notes = state.get("notes") or []
        if not any("Hi-Z" in n and "WebGL2" in n for n in notes):
            failures.append(f"WebGL2 run: the panel does not say that Hi-Z is off and why: {notes}")
        shot = os.path.join(a.out, "webgl2.png")
        driver.screenshot(driver.element("#water-ssr"), shot)
        # What the page draws there: dda (the panel's method without Hi-Z), no exact test.
        report["native_command"], mean_flip = flip_against_native(a, water_ssr, flip, shot, "native-dda.png", ["--method", "dda", "--no-exact"])
        report["mean_flip"] = mean_flip
        print(f"WebGL2: mean FLIP against `{report['native_command']}`: {mean_flip:.4f} (bound {a.flip_bound})")
        if not mean_flip <= a.flip_bound:
            failures.append(f"WebGL2 run: mean FLIP {mean_flip:.4f} against the native render is over {a.flip_bound}")
        if a.webgl2_page_screenshot_to:
            page_screenshot(driver, base, a.time, a.webgl2_page_screenshot_to)
        errors, warnings = console_errors(driver)
        report["console_errors"], report["console_warnings"] = errors, warnings
        for w in warnings:
            print(f"WebGL2 console warning: {w}")
        for e in errors:
            failures.append(f"WebGL2 run: console error: {e}")
    except Failure as e:
        failures.append(f"WebGL2 run: {e}")
    finally:
        driver.close()
    return report


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--site", default=os.path.join(ROOT, "target-web", "site"), help="the built page (scripts/web.sh build)")
    p.add_argument("--out", default=os.path.join(ROOT, "target-web", "test"), help="where screenshots and the report go")
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=180)
    p.add_argument("--frames", type=int, default=5)
    p.add_argument("--time", type=float, default=2.0)
    p.add_argument("--flip-bound", type=float, default=0.05, help="largest mean FLIP allowed against `water-ssr render`")
    p.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    p.add_argument("--chromedriver", default=shutil.which("chromedriver") or "/usr/bin/chromedriver")
    p.add_argument("--screenshot-to", help="also copy the canvas's screenshot (no panel) here")
    p.add_argument("--page-screenshot-to", help="also load the page with its panel at 960x540 and save its screenshot here (docs/web.md's)")
    p.add_argument("--webgl2-page-screenshot-to", help="the same on WebGL2 (docs/web.md's second image)")
    a = p.parse_args()

    started = time.time()
    os.makedirs(a.out, exist_ok=True)
    failures = []
    report = {"flags": CHROMIUM_FLAGS, "size": [a.width, a.height], "frames": a.frames, "time": a.time}
    wasm = os.path.join(a.site, "water_ssr_web_bg.wasm")
    if not os.path.exists(wasm):
        print(f"FAIL: {wasm} is missing: run scripts/web.sh build first", file=sys.stderr)
        return 1
    report["wasm_bytes"] = os.path.getsize(wasm)

    # The native side first: the reference image and the FLIP tool.
    for args in (["-p", "water-ssr-cli"], ["-p", "water-ssr-reference", "--example", "flip"]):
        subprocess.run(["cargo", "build", "--release", "--quiet", *args], cwd=ROOT, check=True)
    water_ssr = os.path.join(ROOT, "target", "release", "water-ssr")
    flip = os.path.join(ROOT, "target", "release", "examples", "flip")

    server = serve(a.site)
    base = f"http://127.0.0.1:{server.server_address[1]}/index.html"
    driver = WebDriver(a.chromedriver, a.chromium, max(a.width, 960), max(a.height, 540), a.out)
    try:
        driver.cdp("Page.addScriptToEvaluateOnNewDocument", {"source": RECORD_ERRORS})
        query = f"frames={a.frames}&time={a.time}&width={a.width}&height={a.height}&hide_panel=1"
        driver.open(f"{base}?{query}")
        state = wait_for(driver, f"{a.frames} frames drawn", lambda s: s.get("state") == "done", 180)
        report["page_state"] = state
        adapter = state.get("adapter", "")
        browser_adapter = driver.run_async(
            "const done = arguments[arguments.length - 1];"
            "navigator.gpu.requestAdapter().then(a => done(a ? [a.info.vendor, a.info.architecture, a.info.device, a.info.description].filter(x => x).join(' ') : null), e => done('error: ' + e));"
        )
        report["adapter"] = adapter
        report["navigator_gpu_adapter"] = browser_adapter
        print(f"adapter: {adapter} (navigator.gpu: {browser_adapter}); timestamps {state.get('timestamps')}, primitive index {state.get('primitiveIndex')}")
        if "BrowserWebGpu" not in adapter:
            failures.append(f"the adapter is not the browser's WebGPU: {adapter!r}")
        if state.get("frames") != a.frames:
            failures.append(f"{state.get('frames')} frames presented, {a.frames} asked for")
        if state.get("validationErrors"):
            failures.append(f"{state['validationErrors']} wgpu validation error(s)")

        canvas = driver.element("#water-ssr")
        shot = os.path.join(a.out, "web.png")
        driver.screenshot(canvas, shot)

        # The native render of the same view: same camera (the default), size and time; the
        # exact hit test off where the browser has no primitive index, as the page has it.
        extra = [] if state.get("primitiveIndex") else ["--no-exact"]
        report["native_command"], mean_flip = flip_against_native(a, water_ssr, flip, shot, "native.png", extra)
        report["mean_flip"] = mean_flip
        print(f"mean FLIP against `{report['native_command']}`: {mean_flip:.4f} (bound {a.flip_bound})")
        if not mean_flip <= a.flip_bound:
            failures.append(f"mean FLIP {mean_flip:.4f} against the native render is over {a.flip_bound}")
        if a.screenshot_to:
            shutil.copyfile(shot, a.screenshot_to)

        # A drag turns the camera: the page draws again and the image changes.
        eye = state.get("cameraEye")
        frames = state["frames"]
        driver.drag(canvas, a.width // 3)
        state = wait_for(driver, "a frame after the drag", lambda s: s.get("frames", 0) > frames and s.get("cameraEye") != eye, 60)
        time.sleep(0.5)
        dragged = os.path.join(a.out, "web-dragged.png")
        driver.screenshot(canvas, dragged)
        changed = float(subprocess.run([flip, shot, dragged], check=True, capture_output=True, text=True).stdout)
        report["drag"] = {"eye_before": eye, "eye_after": state.get("cameraEye"), "mean_flip_after_drag": changed}
        print(f"drag: eye {eye} -> {state.get('cameraEye')}, mean FLIP between before and after {changed:.4f}")
        # The view turns by about a third of the canvas's width: far more than the bound that
        # calls two renderers' images the same.
        if not changed > a.flip_bound:
            failures.append(f"the drag did not change the image (mean FLIP {changed:.4f} between before and after)")

        # GPU times: read back asynchronously in the browser, so they are only reported (a
        # few frames may not have any yet).
        report["gpu_ms"] = state.get("gpuMs")
        print(f"GPU time of the last frames read back: {state.get('gpuMs')} ms")

        # A resize of the canvas (the page's layout changing) rebuilds the targets: the next
        # frame is drawn at the new size.
        driver.run("const c = document.getElementById('water-ssr'); c.style.width = '240px'; c.style.height = '120px';")
        state = wait_for(driver, "a frame at the new canvas size", lambda s: s.get("surface") == [240, 120] and s.get("render") == [240, 120], 60)
        report["resized"] = {"surface": state.get("surface"), "render": state.get("render")}

        # Dropped models: a bad one is refused with the loader's error, in the page; a good one
        # replaces the boat.
        driver.run("window.waterSsrDropModel('broken.glb', new Uint8Array([1, 2, 3]));")
        state = wait_for(driver, "the bad model's error", lambda s: (s.get("model") or "").find("broken.glb") >= 0, 30)
        message = page_message(driver)
        report["bad_model_message"] = message
        if "broken.glb" not in (message or "") or "glTF" not in message:
            failures.append(f"a bad dropped model is not reported in the page: {message!r}")
        driver.run("window.waterSsrDropModel('tetra.obj', new TextEncoder().encode(arguments[0]));", TETRA_OBJ)
        state = wait_for(driver, "the dropped model", lambda s: (s.get("model") or "").startswith("model tetra.obj"), 60)
        report["good_model"] = state.get("model")

        errors, warnings = console_errors(driver)
        report["console_errors"] = errors
        report["console_warnings"] = warnings
        for w in warnings:
            print(f"console warning: {w}")
        for e in errors:
            failures.append(f"console error: {e}")

        # A bad address is explained in the page (and, as an error, in the console).
        driver.open(f"{base}?frames=0")
        time.sleep(2)
        message = page_message(driver) or ""
        report["bad_query_message"] = message
        if "--frames must be at least 1" not in message:
            failures.append(f"a bad URL query is not explained in the page: {message!r}")
        if a.page_screenshot_to:
            page_screenshot(driver, base, a.time, a.page_screenshot_to)
    except Failure as e:
        failures.append(str(e))
    finally:
        driver.close()
    try:
        report["webgl2"] = webgl2_run(a, base, water_ssr, flip, failures)
    finally:
        server.shutdown()

    report["seconds"] = round(time.time() - started, 1)
    report["failures"] = failures
    with open(os.path.join(a.out, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    for failure in failures:
        print(f"FAIL: {failure}", file=sys.stderr)
    print(f"web test: {'FAILED' if failures else 'passed'} in {report['seconds']} s; report in {os.path.relpath(os.path.join(a.out, 'report.json'), ROOT)}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
