"""The cell page in a real headless Chromium: it draws the chart and follows posted events."""

from __future__ import annotations

import shutil

import pytest
from service_helpers import Server, write_config

pytest.importorskip("selenium", reason="selenium is not installed (pip install '.[test]')")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or DRIVER is None,
    reason="needs Debian's chromium and chromium-driver (apt-get install chromium chromium-driver)",
)


@pytest.fixture
def browser(tmp_path):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1200,900",
        f"--user-data-dir={tmp_path / 'chromium'}",
    ):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    driver.set_page_load_timeout(60)
    try:
        yield driver
    finally:
        driver.quit()


@pytest.fixture
def config(tmp_path):
    """The served run config (the example cell, a small ``ho``)."""
    return write_config(tmp_path)


def bars(browser) -> dict[str, tuple[str, str]]:
    """The chart's bars: task -> (phase, class)."""
    found = browser.execute_script(
        "return Array.from(document.querySelectorAll('#gantt rect.bar')).map(r =>"
        " [r.dataset.task, r.dataset.phase, r.getAttribute('class')]);"
    )
    return {task: (phase, cls) for task, phase, cls in found}


def test_the_page_draws_the_cell_and_follows_its_events(tmp_path, config, browser):
    from selenium.webdriver.support.ui import WebDriverWait

    server = Server(config, tmp_path / "cells.sqlite")
    try:
        with server.client() as c:
            cell = c.post("/cells", json={}).json()["id"]
            browser.get(f"{server.url}/cells/{cell}/view")
            wait = WebDriverWait(browser, 60, poll_frequency=0.2)
            wait.until(lambda b: bars(b))
            first = bars(browser)
            assert {phase for phase, _ in first.values()} == {"planned"}
            assert "panel.glue" in first and "panel.glue/redo" not in first

            post = lambda e: c.post(f"/cells/{cell}/events", json=e)  # noqa: E731
            post({"type": "start", "task": "panel.glue", "agent": "R1", "time": 0})
            wait.until(lambda b: bars(b).get("panel.glue", ("",))[0] == "running")
            post({"type": "fail", "task": "panel.glue", "agent": "R1", "time": 16})
            wait.until(lambda b: "panel.glue/redo" in bars(b))
            now = bars(browser)
            assert now["panel.glue"][0] == "done" and "failure" in now["panel.glue"][1]
            assert "contingency" in now["panel.glue/redo"][1]

            nxt = c.get(f"/cells/{cell}/next").json()
            wait.until(
                lambda b: len(b.find_elements("css selector", "#alternatives tbody tr")) >= 1
            )
            chosen = browser.find_element("css selector", "#alternatives tr.chosen").text
            assert nxt["assignments"][0]["task"] in chosen
            log = browser.find_elements("css selector", "#events tbody tr")
            assert len(log) == 2 and "fail" in log[0].text
    finally:
        server.stop()
