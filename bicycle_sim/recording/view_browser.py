"""A headless Chromium driven over the DevTools protocol, to look at ``bicycle_sim view`` pages.

Used by the view test (``test/test_view.py``) and by the script that makes the README's
screenshot (``docs/view/make_screenshot.py``): it loads a page, collects every JavaScript
error (``Runtime.exceptionThrown``, ``Log.entryAdded`` and ``console.error`` through
``Runtime.consoleAPICalled``), evaluates expressions and captures screenshots.  Chromium runs
with a private profile directory, ``--headless=new`` and WebGL on SwiftShader (software, no
GPU needed), in its own process group, which :meth:`HeadlessChromium.close` kills whole.
Nothing but the ``websockets`` package (its synchronous client) is needed.
"""

import base64
import json
import os
import pathlib
import shutil
import signal
import subprocess
import time
import urllib.request

#: Executable names tried, in order, by :func:`find_chromium`.
CHROMIUM_NAMES = ('chromium', 'chromium-browser', 'google-chrome', 'google-chrome-stable')


def find_chromium():
    """Path of a Chromium (or Chrome) executable on PATH, or None."""
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


class BrowserError(RuntimeError):
    """Chromium could not be started or did not answer."""


class HeadlessChromium:
    """One headless Chromium with one page, driven over the DevTools protocol.

    ``with HeadlessChromium(profile_dir) as browser: browser.load(url); ...``; every
    JavaScript error reported by the page is in :attr:`errors` (one text each).
    """

    def __init__(self, profile_dir, width=1000, height=700, executable=None, timeout=30.0):
        self.executable = executable or find_chromium()
        if self.executable is None:
            raise BrowserError(f'no Chromium found (tried {", ".join(CHROMIUM_NAMES)})')
        self.profile_dir = pathlib.Path(profile_dir)
        self.width, self.height, self.timeout = int(width), int(height), float(timeout)
        self.errors = []
        self.requests = []   # the URL of every request the page made
        self._id = 0
        self._proc = None
        self._ws = None

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.close()

    def start(self):
        """Start Chromium and connect to its page; BrowserError if it does not come up."""
        self.profile_dir.mkdir(parents=True, exist_ok=True)
        port_file = self.profile_dir / 'DevToolsActivePort'
        if port_file.exists():
            port_file.unlink()
        self._proc = subprocess.Popen(
            [self.executable, '--headless=new', '--no-sandbox', '--no-first-run',
             '--no-default-browser-check', '--disable-extensions', '--mute-audio',
             f'--user-data-dir={self.profile_dir}', '--remote-debugging-port=0',
             '--remote-allow-origins=*', f'--window-size={self.width},{self.height}',
             '--use-angle=swiftshader', '--enable-unsafe-swiftshader', 'about:blank'],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.monotonic() + self.timeout
        while not (port_file.exists() and port_file.read_text().count('\n') >= 1):
            if self._proc.poll() is not None or time.monotonic() > deadline:
                self.close()
                raise BrowserError(f'{self.executable} did not start its DevTools server')
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        self._ws = self._connect(port, deadline)
        for domain in ('Runtime', 'Log', 'Page', 'Network'):
            self.call(f'{domain}.enable')
        self.call('Emulation.setDeviceMetricsOverride', width=self.width, height=self.height,
                  deviceScaleFactor=1, mobile=False)

    def _connect(self, port, deadline):
        from websockets.sync.client import connect
        while True:
            try:
                with urllib.request.urlopen(f'http://127.0.0.1:{port}/json/list',
                                            timeout=5) as reply:
                    pages = [t for t in json.load(reply) if t.get('type') == 'page']
                if pages:   # entered as a context manager (websockets 17), closed by close()
                    return connect(pages[0]['webSocketDebuggerUrl'], max_size=None,
                                   open_timeout=self.timeout).__enter__()
            except OSError:
                pass
            if time.monotonic() > deadline:
                self.close()
                raise BrowserError('Chromium did not offer a page to drive')
            time.sleep(0.1)

    @property
    def pid(self):
        """Process id of Chromium (its process group's id), or None when not running."""
        return None if self._proc is None else self._proc.pid

    def close(self):
        """Disconnect and kill Chromium's whole process group (idempotent)."""
        if self._ws is not None:
            try:
                self._ws.close()
            except Exception:   # noqa: B902 - the browser may already be gone
                pass
            self._ws = None
        if self._proc is not None:
            try:
                os.killpg(self._proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self._proc.wait(timeout=10)
            self._proc = None

    def call(self, method, **params):
        """Send one DevTools command and return its result (events met meanwhile are kept)."""
        self._id += 1
        self._ws.send(json.dumps({'id': self._id, 'method': method, 'params': params}))
        deadline = time.monotonic() + self.timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError(f'no answer to {method} within {self.timeout:g} s')
            message = json.loads(self._ws.recv(timeout=left))
            if message.get('id') == self._id:
                if 'error' in message:
                    raise BrowserError(f'{method}: {message["error"].get("message")}')
                return message.get('result', {})
            self._event(message)

    def _event(self, message):
        method, params = message.get('method'), message.get('params', {})
        if method == 'Network.requestWillBeSent':
            self.requests.append(params.get('request', {}).get('url'))
        elif method == 'Runtime.exceptionThrown':
            details = params.get('exceptionDetails', {})
            text = details.get('exception', {}).get('description') or details.get('text')
            self.errors.append(f'exception: {text}')
        elif method == 'Log.entryAdded' and params.get('entry', {}).get('level') == 'error':
            entry = params['entry']
            self.errors.append(f'log: {entry.get("text")} {entry.get("url", "")}'.strip())
        elif method == 'Runtime.consoleAPICalled' and params.get('type') in ('error', 'assert'):
            args = [a.get('value', a.get('description')) for a in params.get('args', [])]
            self.errors.append('console: ' + ' '.join(str(a) for a in args))

    def evaluate(self, expression):
        """The value of a JavaScript expression (promises awaited); BrowserError if it throws."""
        result = self.call('Runtime.evaluate', expression=expression, returnByValue=True,
                           awaitPromise=True)
        if 'exceptionDetails' in result:
            details = result['exceptionDetails']
            raise BrowserError('evaluate: ' + str(details.get('exception', {}).get(
                'description') or details.get('text')))
        return result['result'].get('value')

    def load(self, url, ready='true'):
        """Navigate to ``url`` and wait until the expression ``ready`` is true."""
        self.call('Page.navigate', url=url)
        self.wait_for(ready)

    def wait_for(self, expression, timeout=None):
        """Wait until a JavaScript expression is truthy; BrowserError on timeout."""
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        while True:
            try:
                if self.evaluate(f'!!({expression})'):
                    return
            except BrowserError:   # the page is still loading
                pass
            if time.monotonic() > deadline:
                raise BrowserError(f'{expression} did not become true; page errors: '
                                   f'{self.errors or "none"}')
            time.sleep(0.05)

    def screenshot(self):
        """PNG bytes of the page's viewport."""
        return base64.b64decode(self.call('Page.captureScreenshot', format='png')['data'])
