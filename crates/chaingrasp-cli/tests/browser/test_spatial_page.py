"""The spatial page (`check --html` on a spatial model) in headless Chromium with WebGL.

Run by scripts/browser-tests.sh, which sets CHAINGRASP_CLI (the release binary) and SCREENSHOTS
(where the screenshots go). The page is opened from a file: it must draw with no network, no
console error, and turn when dragged; the view buttons give the front, side and top views.
"""

import json
import os
import pathlib
import subprocess
import tempfile

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

ROOT = pathlib.Path(__file__).resolve().parents[4]
CLI = os.environ.get("CHAINGRASP_CLI", str(ROOT / "target" / "release" / "chaingrasp"))
SCREENSHOTS = pathlib.Path(os.environ.get("SCREENSHOTS", ROOT / "target" / "browser-screenshots"))
# The door's force-closure grasp of models/README.md's gallery: three bodies, two crossed axes.
MODEL = "models/spatial/door-handle.urdf"
CONTACTS = ["frame:1330", "frame:1634", "leaf:7107", "handle:44", "handle:83"]
BLOB = '<script id="picture-data" type="application/json">'
# The background the page clears the canvas to.
BACKGROUND = (251, 251, 251)


def run_cli(*args):
    return subprocess.run([CLI, *args], cwd=ROOT, capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def page():
    """The page of the door's grasp, written by the command line."""
    folder = pathlib.Path(tempfile.mkdtemp(prefix="chaingrasp-page3d-"))
    path = folder / "door.html"
    args = ["check", MODEL, "--quiet", "--html", str(path)]
    for c in CONTACTS:
        args += ["--contact", c]
    out = run_cli(*args)
    assert out.returncode == 0, out.stderr
    return path


def blob(text):
    start = text.index(BLOB) + len(BLOB)
    return json.loads(text[start:text.index("</script>", start)])


@pytest.fixture(scope="module")
def patched(page):
    """The same page with a patch round each contact: the samples a region would hold, a disc of
    points in the contact's tangent plane (the door's contacts are on flat faces)."""
    text = page.read_text()
    data = blob(text)
    patches = []
    for k, c in enumerate(data["contacts"]):
        p, n = c["point"], c["normal"]
        # Two tangents of the normal.
        a = [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0]
        t1 = cross(n, a)
        t1 = [x / norm(t1) for x in t1]
        t2 = cross(n, t1)
        points, normals = [], []
        step = 0.006 * data["size"]
        for i in range(-4, 5):
            for j in range(-4, 5):
                if i * i + j * j <= 16:
                    points += [p[m] + step * (i * t1[m] + j * t2[m]) for m in range(3)]
                    normals += n
        patches.append({"contact": k, "colour": c["colour"], "points": points,
                        "normals": normals, "share": 0.01 * (k + 1), "weakest": k == 0})
    data["patches"] = patches
    start = text.index(BLOB) + len(BLOB)
    end = text.index("</script>", start)
    path = page.with_name("door-patched.html")
    path.write_text(text[:start] + json.dumps(data).replace("<", "\\u003c") + text[end:])
    return path


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(v):
    return sum(x * x for x in v) ** 0.5


@pytest.fixture
def driver():
    profile = tempfile.mkdtemp(prefix="chaingrasp-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for flag in [
        "--headless=new",
        "--no-sandbox",
        # WebGL without a GPU: SwiftShader through ANGLE, which Chromium wants asked for.
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--ignore-gpu-blocklist",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        f"--user-data-dir={profile}",
        "--window-size=1280,900",
        "--force-device-scale-factor=1",
    ]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    try:
        yield d
    finally:
        d.quit()


def open_page(d, path):
    d.get(path.as_uri())
    WebDriverWait(d, 60).until(
        lambda d: d.execute_script("return document.body.dataset.state") in ("ready", "no-webgl")
    )
    assert d.execute_script("return document.body.dataset.state") == "ready", "no WebGL"


def pixels(d):
    """The canvas, read back at 160 x 100 as (r, g, b) triples."""
    data = d.execute_script(
        """
        const c = document.getElementById('scene');
        const t = document.createElement('canvas');
        t.width = 160; t.height = 100;
        const g = t.getContext('2d');
        g.drawImage(c, 0, 0, 160, 100);
        return Array.from(g.getImageData(0, 0, 160, 100).data);
        """
    )
    return [tuple(data[i:i + 3]) for i in range(0, len(data), 4)]


def apart(p, q, by):
    return max(abs(x - y) for x, y in zip(p, q)) > by


def differing(a, b, by=24):
    """The share of the drawn pixels (not the background in one picture or the other) whose
    colours differ by more than `by` in some channel."""
    drawn = [(p, q) for p, q in zip(a, b) if apart(p, BACKGROUND, 12) or apart(q, BACKGROUND, 12)]
    return sum(1 for p, q in drawn if apart(p, q, by)) / max(len(drawn), 1)


def near(colour, pixels, by=40):
    """How many pixels are within `by` of `colour` (`#rrggbb`) in every channel."""
    c = tuple(int(colour[i:i + 2], 16) for i in (1, 3, 5))
    return sum(1 for p in pixels if max(abs(x - y) for x, y in zip(p, c)) <= by)


def shot(d, name):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    d.save_screenshot(str(SCREENSHOTS / f"spatial-{name}.png"))


def click_view(d, name):
    d.find_element(By.CSS_SELECTOR, f'#tools button[data-view="{name}"]').click()
    WebDriverWait(d, 10).until(lambda d: d.execute_script("return document.body.dataset.view") == name)


def test_the_page_draws_from_the_file_alone_with_no_error(driver, page):
    # The browser's own start page makes requests of its own: leave it, and its log, first.
    driver.get("about:blank")
    driver.get_log("performance")
    driver.get_log("browser")
    open_page(driver, page)
    shot(driver, "door-first")
    severe = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not severe, severe
    # No request past the page itself: the performance log's, and the page's own count.
    urls = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            urls.append(message["params"]["request"]["url"])
    assert urls and all(u == page.as_uri() or u.startswith(("data:", "blob:")) for u in urls), urls
    assert driver.execute_script("return performance.getEntriesByType('resource').length") == 0
    # Not blank: much of the canvas is not the background, in many shades.
    px = pixels(driver)
    drawn = sum(1 for p in px if max(abs(x - y) for x, y in zip(p, BACKGROUND)) > 12)
    assert drawn > 0.05 * len(px), drawn
    assert len(set(px)) > 30, len(set(px))
    # The contacts show their colours (dots and arrows), but c2, on the frame's far face, which
    # hides it. A contact on a face turned away from this first view, from (1, -1, 1) (its inward
    # normal has a positive component along it), has a faint label. Every contact is labelled.
    data = blob(page.read_text())
    for c in data["contacts"]:
        if c["name"] != "c2":
            assert near(c["colour"], px) > 0, c
    faint = driver.execute_script(
        "return [...document.querySelectorAll('#labels span')].map(s => s.style.opacity)")
    away = ["0.4" if c["normal"][0] - c["normal"][1] + c["normal"][2] > 0 else "1"
            for c in data["contacts"]]
    assert faint == away and "1" in away and "0.4" in away, (faint, away)
    labels = driver.find_elements(By.CSS_SELECTOR, "#labels span")
    assert [l.text for l in labels] == [c["name"] for c in data["contacts"]]
    assert "force closure, Q = " in driver.find_element(By.ID, "verdict").text


def test_dragging_turns_the_object_and_reset_brings_it_back(driver, page):
    open_page(driver, page)
    before = pixels(driver)
    canvas = driver.find_element(By.ID, "scene")
    ActionChains(driver).move_to_element(canvas).click_and_hold().move_by_offset(160, 40) \
        .move_by_offset(60, 10).release().perform()
    after = pixels(driver)
    shot(driver, "door-dragged")
    assert differing(before, after) > 0.2, differing(before, after)
    click_view(driver, "reset")
    assert differing(before, pixels(driver)) < 0.01


def test_the_view_buttons_give_different_pictures(driver, page):
    open_page(driver, page)
    views = {}
    for name in ["front", "side", "top", "reset"]:
        click_view(driver, name)
        views[name] = pixels(driver)
        shot(driver, f"door-{name}")
    names = list(views)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert differing(views[a], views[b]) > 0.2, (a, b, differing(views[a], views[b]))
    # Each contact shows in some view (from the side and from the top every one does).
    for c in blob(page.read_text())["contacts"]:
        assert any(near(c["colour"], px) > 0 for px in views.values()), c


def test_patches_are_drawn_as_dots_in_their_contacts_colours(driver, page, patched):
    open_page(driver, page)
    click_view(driver, "front")
    plain = pixels(driver)
    open_page(driver, patched)
    assert not [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    click_view(driver, "front")
    dotted = pixels(driver)
    shot(driver, "door-patches-front")
    click_view(driver, "reset")
    shot(driver, "door-patches")
    data = blob(patched.read_text())
    # Seen from the front, the frame's and the leaf's patches face the camera: more pixels of
    # their colours than without them.
    seen = [p for p in data["patches"] if p["normals"][1] > 0.5]
    assert seen, [p["normals"][:3] for p in data["patches"]]
    for patch in seen:
        assert near(patch["colour"], dotted) > near(patch["colour"], plain), patch["contact"]
