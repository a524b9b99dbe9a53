#!/usr/bin/env python3
"""Opens a validation report's index.html in headless Chromium and checks that people see it whole.

Usage: html_check.py REPORT_FIXTURE WORK_DIR [--screenshot PNG]

REPORT_FIXTURE writes a synthetic report folder (tests/validation/report_fixture.h) into
WORK_DIR/report. Then:
  * statically: every src/href of index.html is a relative path inside the folder to a file that
    exists (or an anchor of the page), and the page loads nothing else (no script, no stylesheet
    link, no url() in CSS);
  * in Chromium: a copy of the page with a probe script added is loaded; once the load event has
    fired (every image loaded or failed) the probe writes each <img>'s naturalWidth/Height into
    the DOM, which --dump-dom prints. Every image must have loaded, at the size its scene's
    report.json gives (the heatmap is taller by its legend strip);
  * and the check must be able to fail: one image is deleted and both checks must then name it.
Exit 0 on success, 1 on a failure, 77 (skipped) without Chromium (1 under CI=true).
"""
import html.parser
import json
import os
import shutil
import subprocess
import sys
import tempfile
import urllib.parse

PROBE = """<script>
window.addEventListener('load', function () {
  var lines = [];
  document.querySelectorAll('img').forEach(function (img) {
    lines.push((img.complete && img.naturalWidth > 0 ? 'ok ' : 'broken ') + img.naturalWidth + ' ' +
               img.naturalHeight + ' ' + img.getAttribute('src'));
  });
  var pre = document.createElement('pre');
  pre.id = 'phong-image-check';
  pre.textContent = 'IMAGES ' + lines.length + '\\n' + lines.join('\\n') + '\\nEND';
  document.body.appendChild(pre);
});
</script>
"""


class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs = []  # (tag, attribute, value)
        self.ids = set()
        self.forbidden = []
        self.images = 0
        self.in_style = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag in ("script", "link", "iframe", "object", "embed"):
            self.forbidden.append(f"<{tag}>")
        if tag == "img":
            self.images += 1
        for name in ("src", "href", "srcset", "poster", "data"):
            if name in a:
                self.refs.append((tag, name, a[name]))
        if "url(" in a.get("style", ""):
            self.forbidden.append(f"url() in a style attribute of <{tag}>")
        self.in_style = tag == "style"

    def handle_endtag(self, tag):
        if tag == "style":
            self.in_style = False

    def handle_data(self, data):
        if self.in_style and ("url(" in data or "@import" in data):
            self.forbidden.append("url() or @import in <style>")


def static_problems(index):
    folder = os.path.dirname(os.path.abspath(index))
    parser = Links()
    with open(index, encoding="utf-8") as f:
        parser.feed(f.read())
    problems = list(parser.forbidden)
    for tag, attr, value in parser.refs:
        where = f'<{tag} {attr}="{value}">'
        if value.startswith("#"):
            if value[1:] not in parser.ids:
                problems.append(f"{where}: no element with that id")
            continue
        parts = urllib.parse.urlsplit(value)
        if parts.scheme or parts.netloc or value.startswith("/"):
            problems.append(f"{where}: not a relative link into the report folder")
            continue
        path = os.path.normpath(os.path.join(folder, urllib.parse.unquote(parts.path)))
        if os.path.relpath(path, folder).startswith(".."):
            problems.append(f"{where}: leaves the report folder")
        elif not os.path.isfile(path):
            problems.append(f"{where}: no such file")
    return problems, parser.images


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def browser_args(browser, profile):
    return [browser, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run", "--disable-extensions",
            "--hide-scrollbars", f"--user-data-dir={profile}", "--run-all-compositor-stages-before-draw",
            "--virtual-time-budget=15000"]


def loaded_images(browser, index):
    """What Chromium loaded of each <img> of index: [(ok, width, height, src)], or None if the probe never ran."""
    folder = os.path.dirname(os.path.abspath(index))
    probe_page = os.path.join(folder, ".html-check.html")  # beside index.html, so relative paths resolve alike
    with open(index, encoding="utf-8") as f:
        page = f.read()
    if "</body>" not in page:
        return None
    with open(probe_page, "w", encoding="utf-8") as f:
        f.write(page.replace("</body>", PROBE + "</body>", 1))
    try:
        with tempfile.TemporaryDirectory() as profile:
            out = subprocess.run(browser_args(browser, profile) + ["--dump-dom", "file://" + probe_page],
                                 capture_output=True, text=True, timeout=120).stdout
    finally:
        os.remove(probe_page)
    start = out.find('<pre id="phong-image-check">')
    if start < 0:
        return None
    body = out[start:out.find("</pre>", start)].split("\n")
    images = []
    for line in body[1:]:
        if line == "END":
            return images
        status, width, height, src = line.split(" ", 3)
        images.append((status == "ok", int(width), int(height), html.unescape(src)))
    return None


def image_problems(browser, index):
    folder = os.path.dirname(os.path.abspath(index))
    images = loaded_images(browser, index)
    if images is None:
        return ["Chromium did not run the probe (no result in the dumped DOM)"], 0
    problems = []
    for ok, width, height, src in images:
        if not ok:
            problems.append(f"<img src=\"{src}\">: did not load in Chromium")
            continue
        scene, _, file = urllib.parse.unquote(src).rpartition("/")
        with open(os.path.join(folder, scene, "report.json"), encoding="utf-8") as f:
            report = json.load(f)
        tall_enough = height >= report["height"] if file == "heatmap.png" else height == report["height"]
        if width != report["width"] or not tall_enough:
            problems.append(f"<img src=\"{src}\">: {width}×{height} pixels, but its scene is "
                            f"{report['width']}×{report['height']}")
    return problems, len(images)


def main():
    args = sys.argv[1:]
    screenshot = None
    if "--screenshot" in args:
        i = args.index("--screenshot")
        screenshot = args[i + 1]
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    fixture, work = args
    browser = chromium()
    if not browser:
        if os.environ.get("CI") == "true":
            print("FAIL: no chromium on PATH in CI (setup.sh installs the Debian package chromium)")
            return 1
        print("skipped: no chromium on PATH (Debian package chromium)")
        return 77
    report_dir = os.path.join(work, "report")
    subprocess.run([fixture, report_dir], check=True, stdout=subprocess.DEVNULL)
    index = os.path.join(report_dir, "index.html")

    failures = []
    problems, images_in_page = static_problems(index)
    failures += problems
    problems, images_loaded = image_problems(browser, index)
    failures += problems
    if images_loaded != images_in_page:
        failures.append(f"the page has {images_in_page} <img>, Chromium reported on {images_loaded}")
    if images_in_page == 0:
        failures.append("the page shows no image at all")
    print(f"index.html: {images_in_page} images, Chromium reported on {images_loaded}, {len(failures)} problems")
    if screenshot:
        with tempfile.TemporaryDirectory() as profile:
            subprocess.run(browser_args(browser, profile) + [f"--screenshot={os.path.abspath(screenshot)}",
                           "--window-size=1200,1600", "file://" + os.path.abspath(index)],
                           capture_output=True, timeout=120)
    if failures:
        print("\n".join(failures))
        return 1

    # The check must see a missing image: delete one the page shows, and both parts must name it.
    victim = os.path.join(report_dir, "02-fail", "heatmap.png")
    os.remove(victim)
    static_after, _ = static_problems(index)
    images_after, _ = image_problems(browser, index)
    named = [p for p in static_after + images_after if "02-fail/heatmap.png" in p]
    print("after deleting 02-fail/heatmap.png:\n  " + "\n  ".join(static_after + images_after))
    if not any(p in static_after for p in named) or not any(p in images_after for p in named):
        print("the check did not notice the deleted image")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
