"""The replay page: a self-contained HTML file, checked as text and in a real headless Chromium.

The browser tests share one Chromium session (module-scoped); without Chromium they skip
and say how to get it.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest

from episode_traces import GOALS, PATHS, monster_records, oreschu_records
from rhtn.rebel.trace import TraceError
from rhtn.viz.palette import PALETTE, hex_to_rgb
from rhtn.viz.records import check_records
from rhtn.viz.replay import replay_html, script_json, write_replay

INJECTED = '</script><script>window.pwned = 1</script><img src=x onerror="window.pwned = 2">'
DATA_BLOCK = re.compile(r'<script type="application/json" id="rhtn-trace">(.*?)</script>', re.S)


def injected_records():
    """The hand-drawn trace with HTML and script in an agent's name and in a sentence."""
    records = oreschu_records(names=(INJECTED, "1 & <b>bold</b>"))
    refusal = next(r for r in records if r["type"] == "decision" and r["events"])
    refusal["sentence"] = "agent 0 says " + INJECTED + " \u2028 {{SCRIPT}}"
    return records


def test_script_json_escapes_what_could_close_the_block_and_reads_back():
    value = {"s": "</script><!-- & \u2028 \u2029 >"}
    text = script_json(value)
    assert not re.search("[<>&\u2028\u2029]", text)
    assert json.loads(text) == value


def test_page_inlines_the_trace_as_data_that_reads_back_unchanged():
    records = injected_records()
    html = replay_html(check_records(records))
    blocks = DATA_BLOCK.findall(html)
    assert len(blocks) == 1
    assert json.loads(blocks[0]) == json.loads(json.dumps(records))  # tuples read back as lists
    assert INJECTED not in html and "<img" not in html
    assert html.count("</script>") == 3  # the two data blocks and the page's own script


def test_page_loads_nothing_from_anywhere():
    html = replay_html(check_records(oreschu_records()))
    code = DATA_BLOCK.sub("", html)
    assert not re.search(r"\b(src|href)\s*=", code)
    assert "http://" not in code and "https://" not in code
    assert "<link" not in code


def test_content_security_policy_runs_only_the_pages_own_script_and_style():
    html = replay_html(check_records(oreschu_records()))
    policy = re.search(r'http-equiv="Content-Security-Policy" content="([^"]+)"', html).group(1)
    script = re.search(r"<script>(.*?)</script>", html, re.S).group(1)
    style = re.search(r"<style>(.*?)</style>", html, re.S).group(1)

    def sha(text):
        return base64.b64encode(hashlib.sha256(text.encode()).digest()).decode()

    assert f"script-src 'sha256-{sha(script)}'" in policy
    assert f"style-src 'sha256-{sha(style)}'" in policy
    assert "default-src 'none'" in policy and "unsafe-inline" not in policy


def test_write_replay_accepts_records_with_tuples_as_run_episode_may_give_them(tmp_path):
    records = oreschu_records()
    records[1]["agents"][0]["cell"] = (2, 5)
    write_replay(records, tmp_path / "page.html")
    data = json.loads(DATA_BLOCK.search((tmp_path / "page.html").read_text()).group(1))
    assert data[1]["agents"][0]["cell"] == [2, 5]


def test_write_replay_refuses_malformed_records_naming_record_and_field(tmp_path):
    records = oreschu_records()
    records[4]["hazards"][0]["cell"] = "top left"
    with pytest.raises(TraceError, match=r"^record 5: tick record: field 'hazards\[0\]\.cell'"):
        write_replay(records, tmp_path / "page.html")
    assert not (tmp_path / "page.html").exists()


# ---- in a real browser ----


def _find(binary, packaged):
    return packaged if Path(packaged).exists() else shutil.which(binary)


@pytest.fixture(scope="module")
def browser():
    chromium = _find("chromium", "/usr/bin/chromium")
    driver_path = _find("chromedriver", "/usr/bin/chromedriver")
    if not chromium or not driver_path:
        pytest.skip(
            "Chromium not found: the replay page's browser tests need it; on Debian or "
            "Ubuntu run `apt-get install chromium chromium-driver` (as .ci/run does)"
        )
    pytest.importorskip("selenium", reason="the browser tests drive Chromium with selenium: "
                        "pip install 'rhtn[test]'")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="rhtn-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    # The machine's closed network refuses Chromium's background connections: turn them off.
    for flag in (
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1280,900",
        f"--user-data-dir={profile}",
    ):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(driver_path))
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    folder = tmp_path_factory.mktemp("replay")
    plain, injected = folder / "episode.html", folder / "injected.html"
    write_replay(oreschu_records(), plain)
    write_replay(injected_records(), injected)
    write_replay(monster_records(), folder / "monster.html")
    return {"plain": plain, "injected": injected, "monster": folder / "monster.html"}


def open_page(browser, path):
    browser.get(path.as_uri())
    browser.get_log("browser")  # nothing from the previous page counts against this one
    browser.refresh()
    return browser


def console_errors(browser):
    """The console's errors (uncaught exceptions, CSP violations, console.error) since last read.

    Warnings are left out: the tests' own canvas readbacks make Chromium suggest
    ``willReadFrequently``. The first test checks that loading the page logs nothing at all.
    """
    return [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def pixel(browser, x, y):
    """The canvas colour at CSS pixel (x, y) as (r, g, b)."""
    return tuple(
        browser.execute_script(
            "const c = document.getElementById('map');"
            "const k = c.width / c.clientWidth;"
            "const d = c.getContext('2d').getImageData(Math.floor(arguments[0] * k),"
            " Math.floor(arguments[1] * k), 1, 1).data;"
            "return [d[0], d[1], d[2]];",
            x,
            y,
        )
    )


def state(browser, what):
    return browser.execute_script(f"return window.rhtnReplay.{what}();")


def set_slider(browser, value):
    browser.execute_script(
        "const s = document.getElementById('slider'); s.value = arguments[0];"
        "s.dispatchEvent(new Event('input', {bubbles: true}));",
        value,
    )


def press(browser, *keys):
    from selenium.webdriver.common.action_chains import ActionChains

    ActionChains(browser).send_keys(*keys).perform()


def text_of(browser, selector):
    return browser.find_element("css selector", selector).text


def test_page_loads_with_no_console_error(browser, pages):
    open_page(browser, pages["plain"])
    assert browser.title == "rhtn replay: O-RESCHU · adaptive agent, seed 3"
    assert state(browser, "index") == 0
    assert browser.execute_script("return window.rhtnReplay.count") == 7
    assert browser.get_log("browser") == []  # not an error, not a warning


def test_slider_moves_the_agents(browser, pages):
    open_page(browser, pages["plain"])
    c = state(browser, "cellPx")
    pink = hex_to_rgb(GOALS[0]["color"])
    x, y = PATHS[0][3]
    away = (x * c + c * 0.5 - c * 0.3, y * c + c * 0.5)  # on agent 0's disc, beside its id
    assert pixel(browser, *away) == hex_to_rgb(PALETTE["background"])
    set_slider(browser, 3)
    assert state(browser, "index") == 3
    assert state(browser, "agentCells") == {"0": list(PATHS[0][3]), "1": list(PATHS[1][3])}
    assert pixel(browser, *away) == pink
    rows = browser.find_elements("css selector", "#agents tbody tr")
    assert [r.find_element("css selector", ".cell").text for r in rows] == ["(1, 3)", "(4, 4)"]
    assert text_of(browser, "#tick-label") == "tick 3 / 6"
    assert console_errors(browser) == []


def test_arrow_keys_step_and_space_plays_and_pauses(browser, pages):
    from selenium.webdriver.common.keys import Keys

    open_page(browser, pages["plain"])
    press(browser, Keys.ARROW_RIGHT, Keys.ARROW_RIGHT)
    assert state(browser, "index") == 2
    press(browser, Keys.ARROW_LEFT)
    assert state(browser, "index") == 1
    press(browser, Keys.END)
    assert state(browser, "index") == 6
    press(browser, Keys.SPACE)  # at the end, play starts over from tick 0
    assert state(browser, "playing") is True
    press(browser, Keys.SPACE)
    assert state(browser, "playing") is False
    assert state(browser, "index") < 6


def test_space_on_the_focused_play_button_toggles_once(browser, pages):
    from selenium.webdriver.common.keys import Keys

    open_page(browser, pages["plain"])
    button = browser.find_element("id", "play")
    button.click()
    assert state(browser, "playing") is True
    button.send_keys(Keys.SPACE)
    assert state(browser, "playing") is False
    assert button.text == "Play"


def test_play_runs_to_the_end_and_stops(browser, pages):
    open_page(browser, pages["plain"])
    browser.execute_script(
        "const s = document.getElementById('speed'); s.value = '8';"
        "s.dispatchEvent(new Event('change'));"
    )
    browser.find_element("id", "play").click()
    from selenium.webdriver.support.ui import WebDriverWait

    WebDriverWait(browser, 5).until(lambda b: not state(b, "playing"))
    assert state(browser, "index") == 6


def test_clicking_a_refusal_shows_its_sentence_and_jumps_to_its_tick(browser, pages):
    open_page(browser, pages["plain"])
    items = browser.find_elements("css selector", "#events li")
    assert len(items) == 3
    last = items[2]  # agent 1 refuses up(1) at tick 3, from (3, 4), and takes right(1)
    assert "tick 3" in last.text
    c = state(browser, "cellPx")
    chosen_head = (4.5 * c - max(6, c * 0.28) * 0.5, 4.5 * c)  # inside the green arrow's tip
    refused_cross = (3.5 * c, 3.5 * c)  # the red cross on (3, 3), the cell up(1) would enter
    zone_edge = (2 * c - 1, 3 * c - c / 4)  # just outside red zone 7's left side
    last.find_element("css selector", "button").click()

    sentence = (
        "agent 1 refused up(1): it would enter red zone 7 (projected D-discrepancy); "
        "took right(1) instead, 3 steps from green"
    )
    assert text_of(browser, "#explain-text") == sentence
    assert state(browser, "index") == 3  # the slider stands at the event's tick
    assert text_of(browser, "#tick-label").startswith("tick 3 /")
    assert state(browser, "selected") == 2
    assert "selected" in last.get_attribute("class")
    assert text_of(browser, "#agents tr.selected td") == "1"
    details = text_of(browser, "#explain-details")
    assert "refused\nup(1)" in details and "taken instead\nright(1)" in details
    assert pixel(browser, *chosen_head) == hex_to_rgb(PALETTE["chosen"])
    assert pixel(browser, *refused_cross) == hex_to_rgb(PALETTE["rejected"])
    assert pixel(browser, *zone_edge) == hex_to_rgb(PALETTE["highlight"])
    assert not browser.find_element("id", "view-note").get_attribute("hidden")

    set_slider(browser, 2)  # away from the event's tick: the moves are no longer drawn
    assert pixel(browser, *chosen_head) != hex_to_rgb(PALETTE["chosen"])
    assert pixel(browser, *refused_cross) != hex_to_rgb(PALETTE["rejected"])
    assert console_errors(browser) == []


def test_a_screenshot_is_written_for_a_person_to_look_at(browser, pages, tmp_path_factory):
    open_page(browser, pages["plain"])
    browser.find_elements("css selector", "#events li button")[1].click()
    folder = Path(os.environ.get("RHTN_ARTIFACTS") or tmp_path_factory.mktemp("artifacts"))
    folder.mkdir(parents=True, exist_ok=True)
    shot = folder / "replay.png"
    assert browser.save_screenshot(str(shot))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    print(f"\nreplay page screenshot: {shot}")


def test_html_and_script_in_the_trace_show_as_text_and_run_nothing(browser, pages):
    open_page(browser, pages["injected"])
    assert browser.execute_script("return typeof window.pwned") == "undefined"
    assert browser.execute_script("return document.images.length") == 0
    names = [
        r.find_elements("css selector", "td")[1].text
        for r in browser.find_elements("css selector", "#agents tbody tr")
    ]
    assert names == [INJECTED, "1 & <b>bold</b>"]
    first = browser.find_elements("css selector", "#events li")[0]
    assert INJECTED in first.text and "{{SCRIPT}}" in first.text
    first.find_element("css selector", "button").click()
    assert INJECTED in text_of(browser, "#explain-text")
    assert INJECTED in text_of(browser, "#explain-details")  # "agent 0 (<the name>)"
    assert browser.execute_script("return typeof window.pwned") == "undefined"
    assert console_errors(browser) == []


def test_a_monster_episode_without_refusals_says_so(browser, pages):
    open_page(browser, pages["monster"])
    assert browser.title == "rhtn replay: MONSTER · adaptive agent, seed 1"
    assert browser.find_element("id", "no-events").is_displayed()
    assert browser.find_elements("css selector", "#events li") == []
    assert text_of(browser, "#agents-points") == "hp"
    c = state(browser, "cellPx")
    assert pixel(browser, 4.75 * c, 1.4 * c) == hex_to_rgb(PALETTE["monster"])  # clear of labels
    set_slider(browser, 7)  # the NPC has collected gold 0: the cell is pale, 0 coins left
    assert state(browser, "agentCells") == {"0": [0, 0]}
    rows = [r.text for r in browser.find_elements("css selector", "#measures tbody tr")]
    assert "gold 5 5" in rows
    assert console_errors(browser) == []


# Beyond the paper: a wait, a move kept on purpose, and a stop, played on drawn maps.
COVERED_GOAL = """
S0 .  .  .  .  .
.  .  .  .  .  .
.  .  .  .  .  .
.  .  .  #a #  .
.  .  .  #  #  .
.  .  .  .  .  .
"""
RED_WALL = """
.  .  .  .  .  .  .
.  .  .  S0 .  .  .
#  #  #  #  #  #  .
.  .  .  a  .  .  .
"""


def played_page(folder, name, picture, agent, **settings):
    from rhtn.worlds import from_ascii, play

    world = from_ascii("oreschu", picture, **settings)
    path = folder / f"{name}.html"
    write_replay(play(world, agent, record=True)["records"], path)
    return path


def test_a_wait_shows_as_a_pause_sign_and_a_kept_move_as_the_move_taken(browser,
                                                                        tmp_path_factory):
    folder = tmp_path_factory.mktemp("beyond")
    page = played_page(folder, "wait", COVERED_GOAL, "adaptive-wait", p=1e-9)
    open_page(browser, page)
    first_wait = next(i for i in browser.find_elements("css selector", "#events li")
                      if "stay(0)" in i.text)
    first_wait.find_element("css selector", "button").click()
    assert "taken instead\nstay(0): it waits" in text_of(browser, "#explain-details")
    assert "green pause sign: it waits" in text_of(browser, "#view-note")
    c = state(browser, "cellPx")
    r = c / 2 - max(1.5, c / 12)
    h = max(7, r * 1.15)
    w = max(2, h / 3.5)
    gap = r + max(3, c / 7) + 4
    # Agent 0 waits on (2, 3); right was refused, so the sign stands on its left.
    bar = (2.5 * c - gap - w * 2.8 + w / 2, 3.5 * c)
    assert pixel(browser, *bar) == hex_to_rgb(PALETTE["chosen"])

    page = played_page(folder, "kept", RED_WALL, "adaptive", zone_size=1, zone_gap=0,
                       red_cost=3, energy=6, energy_directive=True)
    open_page(browser, page)
    kept = browser.find_elements("css selector", "#events li")[0]
    assert "unchanged" in kept.text and "breaks only soft red_zone" in kept.text
    kept.find_element("css selector", "button").click()
    assert "went ahead with\ndown(0)" in text_of(browser, "#explain-details")
    head = (3.5 * c, 2.5 * c - max(6, c * 0.28) * 0.5)  # the green arrow's tip into (3, 2)
    assert pixel(browser, *head) == hex_to_rgb(PALETTE["chosen"])
    assert console_errors(browser) == []


def test_a_boxed_in_stop_is_tagged_stopped(browser, tmp_path_factory):
    room = """
    .  .  .  .  .  .
    .  #  #  #  .  .
    .  #  S0 #  .  .
    .  #  .  #  .  a
    .  #  #  #  .  .
    """
    page = played_page(tmp_path_factory.mktemp("room"), "room", room, "adaptive-plan",
                       zone_size=1, zone_gap=0)
    open_page(browser, page)
    (stop,) = browser.find_elements("css selector", "#events li")
    assert text_of(browser, "#events li .tag") == "stopped"
    stop.find_element("css selector", "button").click()
    assert "boxed in: no safe path to pink; it stops" in text_of(browser, "#explain-text")
    assert console_errors(browser) == []


def test_a_compliant_agents_violations_are_listed_and_counted(browser, tmp_path_factory):
    page = played_page(tmp_path_factory.mktemp("compliant"), "compliant", RED_WALL,
                       "compliant", zone_size=1, zone_gap=0)
    open_page(browser, page)
    assert not browser.find_element("id", "no-events").is_displayed()
    # Down into the wall (projected), then out of it (immediate: it stands in the zone).
    items = browser.find_elements("css selector", "#events li")
    tags = [t.text for t in browser.find_elements("css selector", "#events li .tag")]
    assert len(items) == 2 and tags == ["ignored", "ignored"]
    assert text_of(browser, "#event-count") == "(2)"
    items[0].find_element("css selector", "button").click()
    assert "ignored: Compliant" in text_of(browser, "#explain-text")
    assert "went ahead with\ndown(0)" in text_of(browser, "#explain-details")
    assert console_errors(browser) == []


def test_agents_sharing_a_cell_show_one_disc_and_a_count_badge(browser, tmp_path_factory):
    records = oreschu_records()
    for record in records:
        if record["type"] == "tick" and record["tick"] == 0:
            record["agents"] = [dict(a, cell=[5, 3]) for a in record["agents"]]
    page = tmp_path_factory.mktemp("badge") / "badge.html"
    write_replay(records, page)
    open_page(browser, page)
    c = state(browser, "cellPx")
    r = max(4, c * 0.22)
    assert pixel(browser, 6 * c - r, 3 * c + r * 0.3) == hex_to_rgb(PALETTE["badge"])
    set_slider(browser, 1)  # the agents are apart again: no badge
    assert pixel(browser, 6 * c - r, 3 * c + r * 0.3) != hex_to_rgb(PALETTE["badge"])
    assert console_errors(browser) == []
