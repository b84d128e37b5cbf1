"""The page of `chaingrasp view` in headless Chromium, against the command line's own answers.

Run by scripts/browser-tests.sh, which sets CHAINGRASP_CLI (the release binary) and SCREENSHOTS
(where each state's screenshot goes). Every test starts its own server on a free loopback port.
"""

import json
import math
import os
import pathlib
import subprocess
import tempfile
import time

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select, WebDriverWait

ROOT = pathlib.Path(__file__).resolve().parents[4]
CLI = os.environ.get("CHAINGRASP_CLI", str(ROOT / "target" / "release" / "chaingrasp"))
SCREENSHOTS = pathlib.Path(os.environ.get("SCREENSHOTS", ROOT / "target" / "browser-screenshots"))
MODEL = "models/stapler.urdf"
# A closed chain of DOF 1 whose three joints are all on its loop.
CLAMP = "models/toggle-clamp.urdf"


def run_cli(*args):
    return subprocess.run([CLI, *args], cwd=ROOT, capture_output=True, text=True, timeout=120)


def cli_report(*options, model=MODEL):
    out = run_cli("analyze", model, "--quiet", *options, "--json", "-")
    assert out.returncode in (0, 1), out.stderr
    report = json.loads(out.stdout)
    report.pop("timings_ms", None)
    return report


def cli_svg(*options):
    out = run_cli("analyze", MODEL, "--quiet", *options, "--svg", "-")
    assert out.returncode in (0, 1), out.stderr
    return out.stdout


def json_after_text(stdout):
    """The JSON report that `--json -` writes after a command's text summary."""
    return json.loads(stdout[stdout.index("{\n"):])


def untimed(text):
    report = json.loads(text)
    report.pop("timings_ms", None)
    return report


def serve(model):
    proc = subprocess.Popen(
        [CLI, "view", model, "--port", "0"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        url = proc.stdout.readline().strip()
        assert url.startswith("http://127.0.0.1:") and url.endswith("/"), url
        yield url
    finally:
        proc.terminate()
        proc.wait(timeout=10)


@pytest.fixture
def server():
    yield from serve(MODEL)


@pytest.fixture
def clamp_server():
    yield from serve(CLAMP)


@pytest.fixture
def driver():
    profile = tempfile.mkdtemp(prefix="chaingrasp-chromium-")
    downloads = tempfile.mkdtemp(prefix="chaingrasp-downloads-")
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for flag in [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        f"--user-data-dir={profile}",
        "--window-size=1280,900",
    ]:
        options.add_argument(flag)
    options.add_experimental_option(
        "prefs", {"download.default_directory": downloads, "download.prompt_for_download": False}
    )
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    d.downloads = pathlib.Path(downloads)
    try:
        yield d
    finally:
        d.quit()


def settle(d, state="ready", timeout=60):
    """Waits until no change is pending or in flight and the page is in `state`."""
    WebDriverWait(d, timeout).until(
        lambda d: d.execute_script(
            "const v = window.chaingraspView;"
            "return !!v && v.idle() && document.body.dataset.state === arguments[0];",
            state,
        )
    )


def shot(d, name):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    path = SCREENSHOTS / f"{name}.png"
    d.save_screenshot(str(path))
    return path


def view(d, key):
    return d.execute_script("return window.chaingraspView[arguments[0]];", key)


def opacity(d, selector):
    return d.execute_script(
        "return getComputedStyle(document.querySelector(arguments[0])).opacity;", selector
    )


def quality_text(report):
    return f"Q = {report['grasp']['quality']:.6f}"


def test_page_loads_with_the_picture_and_q(server, driver):
    driver.get(server)
    settle(driver)
    picture = driver.find_element(By.CSS_SELECTOR, "#picture svg")
    assert picture.is_displayed()
    assert len(driver.find_elements(By.CSS_SELECTOR, "#picture svg g.panel")) >= 1
    report = cli_report()
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=quality]").text == quality_text(report)
    summary = run_cli("analyze", MODEL).stdout.splitlines()
    weakest = next(line for line in summary if line.startswith("weakest region: "))
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=weakest]").text == weakest
    assert untimed(view(driver, "reportText")) == report
    assert view(driver, "svgText") == cli_svg()
    rows = driver.find_elements(By.CSS_SELECTOR, "#contacts tbody tr")
    assert [(r.get_attribute("data-body"), int(r.get_attribute("data-index"))) for r in rows] == [
        (c["body"], c["index"]) for c in report["grasp"]["contacts"]
    ]
    model = json_after_text(run_cli("inspect", MODEL, "--quiet", "--json", "-").stdout)
    for j in model["joints"]:
        slider = driver.find_element(By.CSS_SELECTOR, f"input[type=range][data-joint='{j['name']}']")
        lo, hi = j["limits"]
        assert float(slider.get_attribute("min")) == pytest.approx(lo)
        assert float(slider.get_attribute("max")) == pytest.approx(hi)
    shot(driver, "1-loaded")


def test_a_slider_changes_the_picture_and_q_as_the_command_line_does(server, driver):
    driver.get(server)
    settle(driver)
    before_q = driver.find_element(By.CSS_SELECTOR, "[data-role=quality]").text
    before_svg = view(driver, "svgText")
    slider = driver.find_element(By.CSS_SELECTOR, "input[type=range][data-joint=hinge]")
    start = float(slider.get_attribute("value"))
    # Many quick steps: the debounce and the stale-answer rule must leave the last one shown.
    slider.send_keys(*([Keys.PAGE_UP] * 2 + [Keys.ARROW_RIGHT] * 15))
    settle(driver)
    value = slider.get_attribute("value")
    assert float(value) > start
    assert view(driver, "appliedQuery") == view(driver, "pendingQuery")
    report = cli_report(f"--joint=hinge={value}")
    svg = cli_svg(f"--joint=hinge={value}")
    assert report["model"]["configuration"]["hinge"] == pytest.approx(float(value), abs=0)
    assert view(driver, "svgText") == svg
    assert view(driver, "svgText") != before_svg
    assert untimed(view(driver, "reportText")) == report
    q = driver.find_element(By.CSS_SELECTOR, "[data-role=quality]").text
    assert q == quality_text(report)
    assert q != before_q
    shot(driver, "2-slider-moved")


def test_an_older_answer_never_replaces_a_newer_one(server, driver):
    driver.get(server)
    settle(driver)
    # Answers for seed 2 arrive 1.5 s late and cannot be cancelled.
    driver.execute_script(
        """
        const real = window.fetch;
        window.fetch = (url) => real(url).then((r) => String(url).includes('seed=2')
          ? new Promise((done) => setTimeout(() => done(r), 1500)) : r);
        """
    )
    seed = driver.find_element(By.ID, "seed")
    seed.send_keys(Keys.CONTROL, "a")
    seed.send_keys("2")
    time.sleep(0.5)  # past the debounce: the request for seed 2 is out
    assert view(driver, "inFlight") == 1
    seed.send_keys(Keys.CONTROL, "a")
    seed.send_keys("3")
    settle(driver)  # idle: the late answers for seed 2 have come in too
    assert view(driver, "appliedQuery") == "seed=3"
    report = cli_report("--seed=3")
    assert untimed(view(driver, "reportText")) == report
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=quality]").text == quality_text(report)
    shot(driver, "8-newer-answer-kept")


def test_a_bad_mu_shows_the_error_and_the_page_still_works(server, driver):
    driver.get(server)
    settle(driver)
    mu = driver.find_element(By.ID, "mu")
    mu.send_keys(Keys.CONTROL, "a")
    mu.send_keys("-1")
    settle(driver, "error")
    assert view(driver, "pendingQuery") == "mu=-1"
    error = driver.find_element(By.CSS_SELECTOR, "[data-role=error]")
    assert error.is_displayed()
    cli = run_cli("analyze", MODEL, "--quiet", "--mu=-1")
    assert cli.returncode == 2
    assert error.text == cli.stderr.strip().splitlines()[-1].removeprefix("chaingrasp: ")
    # The last good picture stays, dimmed and marked as not the controls' answer.
    assert driver.find_element(By.CSS_SELECTOR, "#picture svg").is_displayed()
    assert "stale" in driver.find_element(By.ID, "picture").get_attribute("class")
    assert float(opacity(driver, "#picture svg")) < 0.5
    assert float(opacity(driver, "#contacts")) < 0.5
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=stale]").is_displayed()
    shot(driver, "3-bad-mu")
    # An empty field: the page's key, not the command line's option or its --help.
    mu.send_keys(Keys.CONTROL, "a")
    mu.send_keys(Keys.BACK_SPACE)
    settle(driver, "error")
    assert view(driver, "pendingQuery") == "mu="
    assert error.text == "invalid value '' for 'mu': cannot parse float from empty string"
    shot(driver, "3b-empty-mu")
    mu.send_keys("0.4")
    settle(driver)
    assert not error.is_displayed()
    assert "stale" not in driver.find_element(By.ID, "picture").get_attribute("class")
    assert float(opacity(driver, "#picture svg")) == 1
    assert not driver.find_element(By.CSS_SELECTOR, "[data-role=stale]").is_displayed()
    report = cli_report("--mu=0.4")
    assert untimed(view(driver, "reportText")) == report
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=quality]").text == quality_text(report)
    shot(driver, "4-mu-fixed")


def client_point(d, body, index):
    """The viewport position where the final panel draws boundary point BODY:INDEX."""
    return d.execute_script(
        """
        const [body, index] = arguments;
        const v = window.chaingraspView, P = window.ChaingraspPicture;
        const svg = document.querySelector('#picture svg');
        const panels = P.panels(svg);
        const last = panels[panels.length - 1];
        const fit = P.panelFit(last, v.report.grasp.contacts.map((c) => c.point));
        const b = v.boundary.bodies.find((b) => b.name === body);
        const [x, y] = P.toPixel(fit, b.points[index]);
        const p = svg.createSVGPoint();
        p.x = x; p.y = y;
        const q = p.matrixTransform(svg.getScreenCTM());
        return [q.x, q.y];
        """,
        body,
        index,
    )


def click_at(d, element, x, y):
    """Clicks the viewport point (x, y) through `element` (offsets from its centre)."""
    r = d.execute_script("return arguments[0].getBoundingClientRect().toJSON();", element)
    dx = round(x - (r["left"] + r["width"] / 2))
    dy = round(y - (r["top"] + r["height"] / 2))
    ActionChains(d).move_to_element_with_offset(element, dx, dy).click().perform()


def test_clicking_the_boundary_moves_a_contact(server, driver):
    driver.get(server)
    settle(driver)
    report = untimed(view(driver, "reportText"))
    arm = [c["index"] for c in report["grasp"]["contacts"] if c["body"] == "arm"]
    points = next(b for b in view(driver, "boundary")["bodies"] if b["name"] == "arm")["points"]
    # A point of the arm well away from its contacts.
    target = max(range(len(points)), key=lambda i: min(abs(i - k) for k in arm))
    x, y = client_point(driver, "arm", target)
    svg = driver.find_element(By.CSS_SELECTOR, "#picture svg")
    click_at(driver, svg, x, y)
    WebDriverWait(driver, 30).until(
        lambda d: d.find_element(By.CSS_SELECTOR, "[data-role=check]").get_attribute("data-lp")
    )
    moved = driver.find_elements(By.CSS_SELECTOR, "#contacts tbody tr.moved")
    assert len(moved) == 1
    assert moved[0].get_attribute("data-body") == "arm"
    assert abs(int(moved[0].get_attribute("data-index")) - target) <= 2
    assert driver.find_elements(By.CSS_SELECTOR, "#picture svg g.moves circle.moved")
    grasp = [
        f"--contact={r.get_attribute('data-body')}:{r.get_attribute('data-index')}"
        for r in driver.find_elements(By.CSS_SELECTOR, "#contacts tbody tr")
    ]
    out = run_cli("check", MODEL, "--quiet", *grasp, "--json", "-")
    assert out.returncode == 0, out.stderr
    cli = json_after_text(out.stdout)
    check = driver.find_element(By.CSS_SELECTOR, "[data-role=check]")
    assert check.get_attribute("data-hull") == cli["grasp"]["hull"]["verdict"]
    assert check.get_attribute("data-lp") == cli["grasp"]["lp"]["verdict"]
    assert json.loads(json.dumps(view(driver, "check"))) == cli
    shot(driver, "5-contact-moved")


def test_hovering_a_region_names_it_and_the_downloads_are_the_answers(server, driver):
    driver.get(server)
    settle(driver)
    report = untimed(view(driver, "reportText"))
    region = max(report["icrs"], key=lambda r: len(r["indices"]))
    body, index = region["body"], region["indices"][len(region["indices"]) // 2]
    x, y = client_point(driver, body, index)
    svg = driver.find_element(By.CSS_SELECTOR, "#picture svg")
    r = driver.execute_script("return arguments[0].getBoundingClientRect().toJSON();", svg)
    ActionChains(driver).move_to_element_with_offset(
        svg, round(x - (r["left"] + r["width"] / 2)), round(y - (r["top"] + r["height"] / 2))
    ).perform()
    tip = driver.find_element(By.CSS_SELECTOR, "[data-role=hover]")
    WebDriverWait(driver, 10).until(lambda d: tip.is_displayed())
    assert tip.text.startswith(f"c{region['contact'] + 1} on {body}: ")
    assert f"arc length {region['arc_length']:.5f}" in tip.text
    assert f"{100 * region['boundary_fraction']:.2f}%" in tip.text
    shot(driver, "6-region-hover")
    driver.find_element(By.ID, "download-report").click()
    driver.find_element(By.ID, "download-svg").click()
    wanted = {"stapler.json", "stapler.svg"}
    deadline = time.time() + 30
    while time.time() < deadline and not wanted <= {p.name for p in driver.downloads.iterdir()}:
        time.sleep(0.2)
    assert (driver.downloads / "stapler.json").read_text() == view(driver, "reportText")
    assert (driver.downloads / "stapler.svg").read_text() == view(driver, "svgText")


def test_the_html_file_shows_a_region_under_the_pointer(driver, tmp_path):
    page = tmp_path / "stapler.html"
    out = run_cli("analyze", MODEL, "--quiet", "--html", str(page), "--json", "-")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    driver.get(page.as_uri())
    svg = driver.find_element(By.CSS_SELECTOR, "#picture svg")
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=quality]").text == quality_text(report)
    rows = driver.find_elements(By.CSS_SELECTOR, "#contacts tbody tr")
    assert len(rows) == len(report["grasp"]["contacts"])
    region = max(report["icrs"], key=lambda r: len(r["indices"]))
    point = region["points"][len(region["points"]) // 2]
    x, y = driver.execute_script(
        """
        const [point, contacts] = arguments;
        const P = window.ChaingraspPicture;
        const svg = document.querySelector('#picture svg');
        const panels = P.panels(svg);
        const fit = P.panelFit(panels[panels.length - 1], contacts);
        const [x, y] = P.toPixel(fit, point);
        const p = svg.createSVGPoint();
        p.x = x; p.y = y;
        const q = p.matrixTransform(svg.getScreenCTM());
        return [q.x, q.y];
        """,
        point,
        [c["point"] for c in report["grasp"]["contacts"]],
    )
    r = driver.execute_script("return arguments[0].getBoundingClientRect().toJSON();", svg)
    ActionChains(driver).move_to_element_with_offset(
        svg, round(x - (r["left"] + r["width"] / 2)), round(y - (r["top"] + r["height"] / 2))
    ).perform()
    tip = driver.find_element(By.CSS_SELECTOR, "[data-role=hover]")
    WebDriverWait(driver, 10).until(lambda d: tip.is_displayed())
    assert tip.text.startswith(f"c{region['contact'] + 1} on {region['body']}: ")
    assert f"arc length {region['arc_length']:.5f}" in tip.text
    row = driver.find_element(By.CSS_SELECTOR, f"#contacts tr[data-contact='{region['contact']}']")
    assert "hovered" in row.get_attribute("class")
    shot(driver, "7-html-file-hover")


def test_covered_allow_reaches_the_papers_pipeline(server, driver):
    driver.get(server)
    settle(driver)
    Select(driver.find_element(By.ID, "objective")).select_by_value("first")
    Select(driver.find_element(By.ID, "covered")).select_by_value("allow")
    settle(driver)
    assert view(driver, "appliedQuery") == "objective=first&covered=allow"
    report = cli_report("--objective=first", "--covered=allow")
    assert untimed(view(driver, "reportText")) == report
    assert view(driver, "svgText") == cli_svg("--objective=first", "--covered=allow")
    command = driver.find_element(By.CSS_SELECTOR, "[data-role=command]").text
    assert "--objective first --covered allow" in command
    shot(driver, "13-covered-allow")


def along(body, i, j):
    """How far apart points i and j of a body of /api/boundary are along its outline."""
    if body["loop"][i] != body["loop"][j]:
        return float("inf")
    d = abs(body["arc"][i] - body["arc"][j])
    return min(d, body["loop_lengths"][body["loop"][i]] - d)


def test_a_click_moves_the_contact_nearest_along_the_outline(server, driver):
    driver.get(server)
    settle(driver)
    contacts = untimed(view(driver, "reportText"))["grasp"]["contacts"]
    bodies = {b["name"]: b for b in view(driver, "boundary")["bodies"]}
    others = [q for b in bodies.values() for q in b["points"]]
    # A point of a body that lies close, in the plane, to one of the body's contacts (across
    # the body) but nearer along the outline to another, and clear of every other body.
    best = None
    for name, b in bodies.items():
        mine = [k for k, c in enumerate(contacts) if c["body"] == name]
        if len(mine) < 2:
            continue
        clear = [q for q in others if q not in b["points"]]
        for i, q in enumerate(b["points"]):
            straight = min(mine, key=lambda k: math.dist(q, contacts[k]["point"]))
            outline = min(mine, key=lambda k: along(b, i, contacts[k]["index"]))
            if straight == outline or min(math.dist(q, o) for o in clear) < 0.01:
                continue
            ratio = along(b, i, contacts[straight]["index"]) / math.dist(
                q, contacts[straight]["point"]
            )
            if not best or ratio > best[0]:
                best = (ratio, name, i, straight, outline)
    assert best, "the stapler's grasp has a point nearer one contact across its body"
    _, name, target, straight, outline = best
    assert best[0] > 2
    x, y = client_point(driver, name, target)
    click_at(driver, driver.find_element(By.CSS_SELECTOR, "#picture svg"), x, y)
    WebDriverWait(driver, 30).until(
        lambda d: d.find_element(By.CSS_SELECTOR, "[data-role=check]").get_attribute("data-lp")
    )
    moved = driver.find_elements(By.CSS_SELECTOR, "#contacts tbody tr.moved")
    assert [int(r.get_attribute("data-contact")) for r in moved] == [outline]
    assert moved[0].get_attribute("data-body") == name
    assert abs(int(moved[0].get_attribute("data-index")) - target) <= 2
    rows = driver.find_elements(By.CSS_SELECTOR, "#contacts tbody tr")
    kept = rows[straight]
    assert int(kept.get_attribute("data-index")) == contacts[straight]["index"]
    shot(driver, "12-click-along-the-outline")


def joint_state(d):
    """Each slider's joint: its value as shown, whether it drives (None: not on a loop) and
    whether the slider moves."""
    return d.execute_script(
        """
        const out = {};
        for (const s of document.querySelectorAll('input[type=range][data-joint]')) {
          const box = document.querySelector('input[data-drive="' + s.dataset.joint + '"]');
          out[s.dataset.joint] = {
            value: +s.dataset.value, slider: +s.value, enabled: !s.disabled,
            drives: box ? box.checked : null,
            shown: s.closest('label').querySelector('.joint-value').textContent,
          };
        }
        return out;
        """
    )


def shown(v):
    return f"{v:.3f} rad ({math.degrees(v):.1f}°)"


def test_a_closed_chain_drives_by_its_dof_and_shows_the_solved_joints(clamp_server, driver):
    driver.get(clamp_server)
    settle(driver)
    model = json_after_text(run_cli("inspect", CLAMP, "--quiet", "--json", "-").stdout)
    dof = model["loop_closure"]["dof"]
    loop = model["loop_closure"]["solved"]
    assert dof == 1 and len(loop) == 3
    state = joint_state(driver)
    assert [n for n in loop if state[n]["drives"]] == loop[:dof]
    assert all(state[n]["enabled"] == state[n]["drives"] for n in loop)
    assert driver.find_element(By.CSS_SELECTOR, "[data-role=dof]").text.startswith(
        "Closed chain, DOF 1"
    )
    shot(driver, "9-clamp-loaded")

    # Moving the driver: the solved joints' sliders show what the report solved them to.
    first = loop[0]
    slider = driver.find_element(By.CSS_SELECTOR, f"input[type=range][data-joint='{first}']")
    slider.send_keys(*([Keys.ARROW_LEFT] * 40))
    settle(driver)
    value = slider.get_attribute("value")
    assert float(value) < 0
    assert view(driver, "appliedQuery") == f"joint={first}%3D{value}"
    report = cli_report(f"--joint={first}={value}", model=CLAMP)
    assert untimed(view(driver, "reportText")) == report
    solved = report["model"]["configuration"]
    state = joint_state(driver)
    for n in loop[1:]:
        assert abs(solved[n]) > 0.005, (n, solved[n])  # 0.000 on the slider would not do
        assert state[n]["value"] == solved[n]
        assert state[n]["slider"] == pytest.approx(solved[n], abs=0.001)
        assert state[n]["shown"].startswith(shown(solved[n])), state[n]["shown"]
        assert not state[n]["enabled"]
    shot(driver, "10-clamp-driver-moved")

    # Choosing another joint to drive lets go of the first: never two set, no DOF error, and
    # the pose stays where it was.
    second = loop[1]
    driver.find_element(By.CSS_SELECTOR, f"input[data-drive='{second}']").click()
    settle(driver)
    state = joint_state(driver)
    assert [n for n in loop if state[n]["drives"]] == [second]
    assert [n for n in loop if state[n]["enabled"]] == [second]
    assert view(driver, "appliedQuery") == f"joint={second}%3D{solved[second]!r}".replace(
        "=", "%3D"
    ).replace("joint%3D", "joint=")
    after = untimed(view(driver, "reportText"))["model"]["configuration"]
    for n in loop:
        assert after[n] == pytest.approx(solved[n], abs=1e-6), n
    other = driver.find_element(By.CSS_SELECTOR, f"input[type=range][data-joint='{second}']")
    other.send_keys(*([Keys.ARROW_RIGHT] * 60))
    settle(driver)
    assert not driver.find_element(By.CSS_SELECTOR, "[data-role=error]").is_displayed()
    value = other.get_attribute("value")
    assert view(driver, "appliedQuery") == f"joint={second}%3D{value}"
    report = cli_report(f"--joint={second}={value}", model=CLAMP)
    assert untimed(view(driver, "reportText")) == report
    solved = report["model"]["configuration"]
    state = joint_state(driver)
    for n in [loop[0], loop[2]]:
        assert state[n]["value"] == solved[n]
        assert state[n]["shown"].startswith(shown(solved[n]))
        assert not state[n]["enabled"]
    shot(driver, "11-clamp-second-driver")

    # Unticking the driver leaves every loop joint solved.
    driver.find_element(By.CSS_SELECTOR, f"input[data-drive='{second}']").click()
    settle(driver)
    assert view(driver, "appliedQuery") == ""
    state = joint_state(driver)
    assert not any(state[n]["drives"] or state[n]["enabled"] for n in loop)
