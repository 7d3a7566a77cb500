"""Load a page in headless Chromium and report its console errors and images.

Chromium is driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``: it reads
NUL-terminated JSON on fd 3 and writes on fd 4), so no driver binary or extra package is needed,
only the Debian ``chromium`` package. Headless as root needs ``--no-sandbox``; the other flags
keep it from reaching the network on its own and give it a fresh profile.
"""
import fcntl
import json
import os
import select
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

FLAGS = ('--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
         '--disable-component-update', '--disable-sync', '--no-first-run',
         '--disable-dev-shm-usage', '--remote-debugging-pipe')
REPLY_TIMEOUT_S = 120   # a safety net against a hung browser, not a measured quantity

_IMAGES = ('JSON.stringify(Array.from(document.images, i => '
           '({alt: i.alt, complete: i.complete, width: i.naturalWidth, height: i.naturalHeight})))')


def chromium() -> str | None:
    return next(filter(None, map(shutil.which, ('chromium', 'chromium-browser'))), None)


@dataclass
class PageLoad:
    errors: list = field(default_factory=list)   # console errors, exceptions, failed loads
    images: list = field(default_factory=list)   # {alt, complete, width, height}
    text: str = ''                               # document.body.innerText


def _high_fd(fd: int) -> int:
    """A copy of fd at >= 100, so moving it to 3 or 4 in the child clobbers nothing."""
    high = fcntl.fcntl(fd, fcntl.F_DUPFD, 100)
    os.close(fd)
    return high


class _DevTools:
    def __init__(self, binary: str, profile: Path):
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()
        child_r, child_w = _high_fd(to_child_r), _high_fd(from_child_w)

        def on_fds():
            os.dup2(child_r, 3)
            os.dup2(child_w, 4)

        self.proc = subprocess.Popen([binary, *FLAGS, f'--user-data-dir={profile}', 'about:blank'],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     pass_fds=(3, 4), preexec_fn=on_fds)
        os.close(child_r)
        os.close(child_w)
        self._buffer = b''
        self._next_id = 0
        self.events = []

    def _read_message(self) -> dict:
        while b'\0' not in self._buffer:
            ready, _, _ = select.select([self._from_child], [], [], REPLY_TIMEOUT_S)
            chunk = os.read(self._from_child, 1 << 20) if ready else b''
            if not chunk:
                raise RuntimeError('chromium stopped answering on the DevTools pipe')
            self._buffer += chunk
        raw, self._buffer = self._buffer.split(b'\0', 1)
        return json.loads(raw)

    def call(self, method: str, session: str | None = None, **params) -> dict:
        self._next_id += 1
        message = {'id': self._next_id, 'method': method, 'params': params}
        if session:
            message['sessionId'] = session
        os.write(self._to_child, json.dumps(message).encode() + b'\0')
        while True:
            reply = self._read_message()
            if reply.get('id') == self._next_id:
                if 'error' in reply:
                    raise RuntimeError(f'{method}: {reply["error"]}')
                return reply['result']
            self.events.append(reply)

    def wait_event(self, method: str, session: str) -> None:
        while not any(e.get('method') == method and e.get('sessionId') == session
                      for e in self.events):
            self.events.append(self._read_message())

    def close(self) -> None:
        self.proc.kill()
        self.proc.wait()
        os.close(self._to_child)
        os.close(self._from_child)


def _errors(events: list, session: str) -> list:
    out = []
    for e in (e for e in events if e.get('sessionId') == session):
        method, p = e.get('method'), e.get('params', {})
        if method == 'Runtime.consoleAPICalled' and p['type'] in ('error', 'assert'):
            out.append(' '.join(str(a.get('value', a.get('description'))) for a in p['args']))
        elif method == 'Runtime.exceptionThrown':
            out.append(p['exceptionDetails'].get('text', 'exception'))
        elif method == 'Log.entryAdded' and p['entry']['level'] == 'error':
            out.append(p['entry']['text'])
    return out


def load_page(binary: str, page: Path, profile: Path) -> PageLoad:
    """Open ``page`` in a fresh headless Chromium; console errors and images once loaded."""
    tools = _DevTools(binary, profile)
    try:
        target = tools.call('Target.createTarget', url='about:blank')['targetId']
        session = tools.call('Target.attachToTarget', targetId=target, flatten=True)['sessionId']
        for domain in ('Runtime', 'Log', 'Page'):
            tools.call(f'{domain}.enable', session)
        tools.call('Page.navigate', session, url=Path(page).resolve().as_uri())
        tools.wait_event('Page.loadEventFired', session)

        def evaluate(expression):
            return tools.call('Runtime.evaluate', session, expression=expression,
                              returnByValue=True)['result']['value']

        images = json.loads(evaluate(_IMAGES))
        text = evaluate('document.body.innerText')
        return PageLoad(_errors(tools.events, session), images, text)
    finally:
        tools.close()
