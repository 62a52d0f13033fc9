"""``guidesim serve`` and ``guidesim bench-serve`` subcommands (registered by app.cli)."""

from __future__ import annotations

import argparse
import json
import sys
import time

from controllers import INNER_LOOPS

DEFAULT_SCENARIO = "helix-cvf"


def cmd_serve(args: argparse.Namespace) -> int:
    from app.scenario import load_scenario
    from app.web.server import WebApp

    scenario = load_scenario(args.scenario)
    if args.host not in ("127.0.0.1", "localhost", "::1"):
        print(
            f"guidesim: warning: serving on {args.host}: anyone who can reach this port "
            "can push the simulated robot and change its settings",
            file=sys.stderr,
        )
    app = WebApp(scenario, host=args.host, port=args.port, inner=args.inner).start()
    print(f"guidesim: serving {scenario.name} at {app.url}  (Ctrl-C to stop)", flush=True)
    try:
        while app.sim_thread.alive:
            time.sleep(0.5)
    finally:
        app.stop()
    return 0


def cmd_bench_serve(args: argparse.Namespace) -> int:
    from app.web.bench_serve import format_result, run_bench_serve

    res = run_bench_serve(clients=args.clients, seconds=args.seconds, browsers=args.browsers)
    print(json.dumps(res, indent=2) if args.json else format_result(res))
    return 0


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    s = sub.add_parser("serve", help="interactive simulation in the browser (Viser)")
    s.add_argument("--host", default="127.0.0.1", help="interface to listen on (loopback)")
    s.add_argument("--port", type=int, default=8080)
    s.add_argument(
        "--scenario",
        default=DEFAULT_SCENARIO,
        help="built-in scenario or file: its path and settings (scripted pushes off)",
    )
    s.add_argument("--inner", default="smc", choices=INNER_LOOPS, help="inner-loop controller")
    s.set_defaults(func=cmd_serve)

    b = sub.add_parser("bench-serve", help="real-time factor and scene refresh rate per client")
    b.add_argument("--clients", type=int, default=5, help="light websocket clients")
    b.add_argument("--browsers", type=int, default=0, help="headless Chromium pages as well")
    b.add_argument("--seconds", type=float, default=60.0)
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=cmd_bench_serve)
