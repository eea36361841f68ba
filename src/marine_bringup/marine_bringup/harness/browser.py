"""Headless Chromium driven by Selenium, for the console page's check and its screenshot.

Debian's ``chromium`` and ``chromium-driver`` (``scripts/check_console.sh``
installs them where missing). The driver is named, so Selenium never
fetches one of its own.
"""

from __future__ import annotations

import shutil
from typing import Any

CHROMIUM = ("chromium", "chromium-browser")
DRIVER = "chromedriver"


def headless_chromium(width: int = 1400, height: int = 1000) -> Any:
    """A Selenium WebDriver of headless Chromium with a ``width`` x ``height`` px window; RuntimeError
    naming what is missing."""
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as exc:
        raise RuntimeError(f"selenium is missing ({exc}): run scripts/check_console.sh") from None
    browser = next((path for name in CHROMIUM if (path := shutil.which(name))), None)
    driver = shutil.which(DRIVER)
    if browser is None or driver is None:
        raise RuntimeError("chromium and chromedriver are needed: apt-get install chromium chromium-driver")
    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"):
        options.add_argument(arg)
    options.add_argument(f"--window-size={width},{height}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(driver), options=options)


def page_errors(driver: Any) -> list[str]:
    """The browser console's errors since the last call (a script error, a refused resource)."""
    return [e["message"] for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
