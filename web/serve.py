"""Serves the playground (web/) on 127.0.0.1: each file with its MIME type, sent as its
precompressed .br or .gz copy (web/build.sh writes them) when the browser accepts that encoding,
with Vary, an ETag and Cache-Control: no-cache (the browser keeps the files and asks whether
they changed). Usage: python3 web/serve.py [PORT]; port 0 picks a free one. The first line
printed is the address."""

import email.utils
import http.server
import os
import sys

ROOT = os.path.dirname(os.path.abspath(__file__))
TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".mjs": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".wasm": "application/wasm",
    ".json": "application/json",
    ".toml": "text/plain; charset=utf-8",
    ".png": "image/png",
}
ENCODINGS = [("br", ".br"), ("gzip", ".gz")]


def accepted(header):
    """The encodings the Accept-Encoding header allows (q > 0)."""
    out = set()
    for part in (header or "").split(","):
        name, _, params = part.strip().partition(";")
        q = params.strip()
        if q.startswith("q="):
            try:
                if float(q[2:]) <= 0:
                    continue
            except ValueError:
                continue
        out.add(name.strip().lower())
    return out


class Handler(http.server.BaseHTTPRequestHandler):
    server_version = "waylay-serve"

    def resolve(self):
        path = self.path.split("?", 1)[0].split("#", 1)[0]
        path = os.path.normpath(os.path.join(ROOT, *[p for p in path.split("/") if p not in ("", ".", "..")]))
        if os.path.isdir(path):
            path = os.path.join(path, "index.html")
        if not path.startswith(ROOT + os.sep) or not os.path.isfile(path):
            return None
        return path

    def do_HEAD(self):
        self.send(head=True)

    def do_GET(self):
        self.send(head=False)

    def send(self, head):
        path = self.resolve()
        if path is None:
            self.send_error(404)
            return
        kind = TYPES.get(os.path.splitext(path)[1], "application/octet-stream")
        body_path, encoding = path, None
        allowed = accepted(self.headers.get("Accept-Encoding"))
        for name, ext in ENCODINGS:
            if name in allowed and os.path.isfile(path + ext):
                body_path, encoding = path + ext, name
                break
        st = os.stat(body_path)
        etag = '"%x-%x-%s"' % (st.st_size, int(st.st_mtime * 1e6), encoding or "identity")
        if self.headers.get("If-None-Match") == etag:
            self.send_response(304)
            self.send_header("ETag", etag)
            self.end_headers()
            return
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(st.st_size))
        if encoding:
            self.send_header("Content-Encoding", encoding)
        self.send_header("Vary", "Accept-Encoding")
        self.send_header("ETag", etag)
        self.send_header("Last-Modified", email.utils.formatdate(st.st_mtime, usegmt=True))
        self.send_header("Cache-Control", "no-cache")
        self.end_headers()
        if not head:
            with open(body_path, "rb") as f:
                try:
                    self.wfile.write(f.read())
                except (BrokenPipeError, ConnectionResetError):
                    pass

    def log_message(self, fmt, *args):
        if os.environ.get("WAYLAY_SERVE_LOG"):
            super().log_message(fmt, *args)


def main():
    port = int(sys.argv[1]) if len(sys.argv) > 1 else 8000
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", port), Handler)
    print(f"serving {ROOT} on http://127.0.0.1:{httpd.server_address[1]}/", flush=True)
    try:
        httpd.serve_forever()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
