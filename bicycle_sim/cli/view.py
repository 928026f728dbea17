"""``bicycle_sim view RUN.mcap``: a recorded run as a 3D web page (three.js, offline).

``bicycle_sim view RUN.mcap [--output DIR] [--open] [--speed FACTOR] [--force]`` writes the
page of :mod:`bicycle_sim.recording.view` to DIR (default ``RUN-view/`` beside the file) and
prints how to open it; ``--open`` serves DIR on a free loopback port and opens the default
browser (until Ctrl-C).
"""

import functools
import http.server
import pathlib
import threading

from bicycle_sim.cli.common import add_force_argument, finite_float


def start_server(directory):
    """An HTTP server of ``directory`` on 127.0.0.1 and a free port, serving in a thread.

    Returns ``(server, url of index.html)``; ``server.shutdown()`` stops it.
    """
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):   # no line per request on the terminal
            pass

    handler = functools.partial(Quiet, directory=str(directory))
    server = http.server.ThreadingHTTPServer(('127.0.0.1', 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f'http://127.0.0.1:{server.server_address[1]}/index.html'


def wait_for_interrupt():
    """Block until Ctrl-C (what ``--open`` does while it serves the page)."""
    threading.Event().wait()


def serve_and_open(directory):
    """Serve the page, open the default browser on it, serve until Ctrl-C; return 0."""
    import webbrowser
    server, url = start_server(directory)
    try:
        print(f'serving {directory} on {url} (Ctrl-C stops)', flush=True)
        if not webbrowser.open(url):
            print(f'no browser could be started: open {url} yourself', flush=True)
        try:
            wait_for_interrupt()
        except KeyboardInterrupt:
            pass
    finally:
        server.shutdown()
        server.server_close()
    return 0


def run(args):
    """Handler of the ``view`` verb: write the page, then print how to open it, or open it."""
    from bicycle_sim.recording import view
    page = view.write_view(args.path, args.output, args.speed, args.force)
    directory = page.parent
    print(f'wrote {page} (with {", ".join(view.PAGE_FILES[1:])} beside it; nothing is fetched '
          'from the internet)')
    if args.open:
        return serve_and_open(directory)
    print(f'open {pathlib.Path(page).resolve().as_uri()} in a browser, or serve it and open '
          f'the default browser: bicycle_sim view {args.path} --output {directory} --open '
          '--force')
    return 0


def add_parser(subparsers):
    """Register the ``view`` verb on an argparse subparsers object; return its parser."""
    parser = subparsers.add_parser('view', help='a recorded run as a 3D web page',
                                   description=__doc__.splitlines()[0])
    parser.add_argument('path', metavar='RUN.mcap', help='the recorded run')
    parser.add_argument('--output', '-o', default=None, metavar='DIR',
                        help='directory of the page (default: RUN-view beside RUN.mcap; '
                        'an existing one is replaced only with --force)')
    parser.add_argument('--open', action='store_true',
                        help='serve the page on a free loopback port and open the default '
                        'browser (until Ctrl-C)')
    parser.add_argument('--speed', type=finite_float, default=1.0, metavar='FACTOR',
                        help='initial playback speed, in [0.01, 100] (1)')
    add_force_argument(parser)
    parser.set_defaults(func=run)
    return parser
