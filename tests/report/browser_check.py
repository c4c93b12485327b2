"""Opens a `kiwi report` page in headless Chromium with the network cut
off, and fails on a console error, a request that left the page, a
missing section or figure, a figure without a title or axis labels, a
table without headers, or headings out of order; saves a full-page
screenshot and prints the page to PDF beside the page.

  python3 browser_check.py REPORT.html SECTION[,SECTION..] [CHROMIUM]

Exit 0 when every check passes, 1 with the failures listed, 77 (skip)
when no Chromium is installed."""
import html.parser
import os
import shutil
import subprocess
import sys
import tempfile

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync",
         # the network off: every host unresolvable, every proxy dead
         "--host-resolver-rules=MAP * ~NOTFOUND",
         "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>"]


class Page(html.parser.HTMLParser):
    """The rendered DOM's structure: sections, headings, figures, tables."""

    def __init__(self):
        super().__init__()
        self.sections, self.headings, self.figures = [], [], []
        self.tables, self.stack, self.text_in = [], [], None
        self.external = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href", "xlink:href"):
            value = a.get(key) or ""
            if value and not value.startswith("#"):
                self.external.append(f"<{tag} {key}={value}>")
        if tag in ("link", "script", "img", "iframe", "object"):
            self.external.append(f"<{tag}>")
        if tag == "section":
            self.sections.append(a.get("id"))
        if tag in ("h1", "h2", "h3", "h4"):
            self.headings.append(int(tag[1]))
        if tag == "figure":
            self.figures.append({"id": a.get("id"), "svg": False,
                                 "title": "", "caption": "", "texts": [],
                                 "label": ""})
        if tag == "svg" and self.figures:
            self.figures[-1]["svg"] = True
            self.figures[-1]["label"] = a.get("aria-label", "")
        if tag == "table":
            self.tables.append({"th": 0, "caption": False})
        if tag == "th" and self.tables:
            self.tables[-1]["th"] += 1
        if tag == "caption" and self.tables:
            self.tables[-1]["caption"] = True
        if tag in ("title", "figcaption", "text"):
            self.text_in = tag
        self.stack.append(tag)

    def handle_endtag(self, tag):
        if tag in ("title", "figcaption", "text"):
            self.text_in = None
        if self.stack and self.stack[-1] == tag:
            self.stack.pop()

    def handle_data(self, data):
        if self.text_in is None or not self.figures or not data.strip():
            return
        f = self.figures[-1]
        if self.text_in == "title" and "svg" in self.stack:
            f["title"] += data.strip()
        elif self.text_in == "figcaption":
            f["caption"] += data.strip()
        elif self.text_in == "text":
            f["texts"].append(data.strip())


def chromium(path, binary, *args):
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run(
            [binary, *FLAGS, f"--user-data-dir={profile}", *args,
             "file://" + os.path.abspath(path)],
            capture_output=True, text=True, timeout=300)


def check(page_path, sections, binary):
    failures = []
    dom = chromium(page_path, binary, "--enable-logging=stderr", "--v=0",
                   "--dump-dom")
    if dom.returncode != 0 or "<html" not in dom.stdout:
        return [f"chromium --dump-dom failed ({dom.returncode})"]
    for line in dom.stderr.splitlines():
        if "CONSOLE" in line or "net::ERR" in line:
            failures.append(f"console: {line.strip()}")
    page = Page()
    page.feed(dom.stdout)
    failures += [f"an external resource: {e}" for e in page.external]
    for s in sections:
        if s not in page.sections:
            failures.append(f"section '{s}' missing")
    if not page.headings or page.headings[0] != 1:
        failures.append("the page does not open with an h1")
    for a, b in zip(page.headings, page.headings[1:]):
        if b > a + 1:
            failures.append(f"heading h{b} after h{a}")
    if not page.figures:
        failures.append("no figure")
    for f in page.figures:
        name = f["id"] or "a figure"
        if not f["svg"]:
            failures.append(f"{name}: no inline SVG")
        if not f["title"]:
            failures.append(f"{name}: no title")
        if not f["caption"] or not f["label"]:
            failures.append(f"{name}: no caption or text alternative")
        if len([t for t in f["texts"] if "(" in t and ")" in t]) < 2:
            failures.append(f"{name}: fewer than two axis labels with units")
    for k, t in enumerate(page.tables):
        if t["th"] == 0 or not t["caption"]:
            failures.append(f"table {k + 1}: no header cells or caption")
    stem = os.path.splitext(page_path)[0]
    shot = chromium(page_path, binary, "--hide-scrollbars",
                    "--window-size=1280,12000", f"--screenshot={stem}.png")
    if shot.returncode != 0 or not os.path.getsize(f"{stem}.png"):
        failures.append("no screenshot")
    pdf = chromium(page_path, binary, "--no-pdf-header-footer",
                   f"--print-to-pdf={stem}.pdf")
    if pdf.returncode != 0 or not os.path.exists(f"{stem}.pdf"):
        failures.append("no PDF")
    else:
        with open(f"{stem}.pdf", "rb") as f:
            head = f.read(5)
        if head != b"%PDF-":
            failures.append("the PDF is not one")
    return failures


def main():
    path, sections = sys.argv[1], sys.argv[2].split(",")
    binary = sys.argv[3] if len(sys.argv) > 3 else shutil.which("chromium")
    if binary is None:
        print("no chromium: skipped")
        return 77
    failures = check(path, sections, binary)
    for f in failures:
        print("FAIL", f)
    print(f"{path}: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
