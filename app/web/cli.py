"""``guidesim serve`` and ``guidesim bench-serve`` subcommands (registered by app.cli)."""

from __future__ import annotations

import argparse
import json
import os
import sys
import threading

DEFAULT_SCENARIO = "helix-cvf"


def _hand_at(text: str | None) -> tuple[float, float, float]:
    """``--hand-at X,Y,Z`` [m] → a point within 0.5 m of the TCP (one-line error if not)."""
    import math

    from app.settings import SettingError as UserError
    from app.simulation import HAND_AT_TCP

    if text is None:
        return HAND_AT_TCP
    try:
        x, y, z = (float(v) for v in text.split(","))
    except ValueError:
        raise UserError(
            f"--hand-at: expected three numbers X,Y,Z in metres (got {text!r})"
        ) from None
    if not all(math.isfinite(v) for v in (x, y, z)) or math.hypot(x, y, z) > 0.5:
        raise UserError(f"--hand-at: must be finite and within 0.5 m of the TCP (got {text!r})")
    return (x, y, z)


def cmd_serve(args: argparse.Namespace) -> int:
    from app.classroom.cli import cmd_classroom, shared_gate
    from app.classroom.gate import gated_server
    from app.plugin_args import resolve_one
    from app.scenario import load_scenario
    from app.settings import SettingError, parse_set_args
    from app.web.server import WebApp

    if args.classroom:
        if args.set:
            raise SettingError("--set: not available with --classroom")
        return cmd_classroom(args)
    inner = resolve_one(args.inner, "inner", "smc")  # a bad plug-in: one line, exit 2
    admittance = resolve_one(getattr(args, "admittance", None), "admittance", "paper")

    scenario = load_scenario(args.scenario)
    if getattr(args, "path", None):
        from app.web.designer import start_path

        scenario = start_path(scenario, args.path, args.data_dir)
    # a bad key or value: SimEngine's make_config refuses it (one line, exit 2) before the
    # Viser server is built
    overrides = parse_set_args(args.set or [])
    gate = shared_gate(args)  # a non-loopback host: the page and websocket need a code
    import signal
    import threading

    # Ctrl-C and SIGTERM: stop cleanly, exit 0. Installed before anything starts, so a signal
    # that comes while the server is starting up is handled the same way.
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    import contextlib

    with gated_server(gate) if gate is not None else contextlib.nullcontext():
        app = WebApp(
            scenario,
            host=args.host,
            port=args.port,
            inner=inner,
            admittance=admittance,
            data_dir=args.data_dir,
            realism=args.realism,
            hand_at=_hand_at(args.hand_at),
            overrides=overrides,
            shadows=not args.no_shadows,
        ).start()
    url = app.url if gate is None else f"{app.url}/?code={gate.codes.by_role['user']}"
    print(f"guidesim: serving {scenario.name} at {url}  (Ctrl-C to stop)", flush=True)
    try:
        while app.sim_thread.alive and not stop.wait(0.5):
            pass
    finally:
        app.stop()
        saved = getattr(app, "saved_on_stop", None)
        if saved is not None:
            print(f"guidesim: recording in progress saved to {saved}", flush=True)
    print("guidesim: stopped", flush=True)
    # A normal exit: the sim and publisher threads are joined and ViserServer.stop() joins
    # its server thread (viser >= 1.1), so the interpreter's teardown runs with none of them
    # left. Only if one outlived its join timeout (a stalled machine) skip the teardown, as
    # earlier versions always did: finalising MuJoCo/Viser objects under a running thread
    # crashed (SIGSEGV at exit).
    left = [n for n, alive in _threads_left(app).items() if alive]
    if left:
        print(f"guidesim: {', '.join(left)} still running; leaving now", file=sys.stderr)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(0)
    return 0


def _threads_left(app) -> dict[str, bool]:  # type: ignore[no-untyped-def]
    """Threads that must be gone before the interpreter's teardown: Viser's server thread
    and every thread of ours (all named ``guidesim-*``: sim, publisher, path checker,
    recording workers), since any of them may be inside MuJoCo or Pinocchio."""
    viser_thread = getattr(app.server._websock_server, "_server_thread", None)
    left = {
        t.name: t.is_alive()
        for t in threading.enumerate()
        if t.name.startswith("guidesim-") and t is not threading.current_thread()
    }
    left["viser server"] = viser_thread is not None and viser_thread.is_alive()
    return left


def cmd_bench_serve(args: argparse.Namespace) -> int:
    from app.web.bench_serve import format_result, run_bench_serve

    if args.classroom:
        from app.classroom import bench

        r = bench.run_classroom_bench(args.students, args.pushing, args.seconds)
        print(json.dumps(r, indent=2) if args.json else bench.format_result(r))
        return 0

    res = run_bench_serve(clients=args.clients, seconds=args.seconds, browsers=args.browsers)
    print(json.dumps(res, indent=2) if args.json else format_result(res))
    return 0


def cmd_soak(args: argparse.Namespace) -> int:
    from app.web.soak import format_result, run_soak

    res = run_soak(minutes=args.minutes, clients=args.clients, warmup=args.warmup)
    print(json.dumps(res, indent=2) if args.json else format_result(res), flush=True)
    return 0 if res["ok"] else 1


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    s = sub.add_parser("serve", help="interactive simulation in the browser (Viser)")
    s.add_argument("--host", default="127.0.0.1", help="interface to listen on (loopback)")
    s.add_argument("--port", type=int, default=8080)
    s.add_argument(
        "--scenario",
        default=DEFAULT_SCENARIO,
        help="built-in scenario or file: its path and settings (scripted pushes off)",
    )
    from app.cli import add_part_options, add_realism_argument

    add_part_options(s, inner_default="smc")
    add_realism_argument(s)
    s.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="start with this setting, e.g. conditioning.cutoff_hz=10 (repeatable; after the "
        "profile and the scenario's own, and again whenever a scenario is loaded)",
    )
    s.add_argument(
        "--data-dir",
        default=None,
        help="path library directory (default ~/.local/share/guidesim/paths); sessions go to "
        "its sibling sessions/",
    )
    s.add_argument(
        "--path", default=None, help="start on this path: a path file, or a library/built-in name"
    )
    s.add_argument(
        "--hand-at",
        default=None,
        metavar="X,Y,Z",
        help="where the mouse's spring holds the tool: tool frame, metres from the TCP "
        "(default 0,0,-0.08: on the tool body, above the tip)",
    )
    s.add_argument(
        "--no-shadows",
        action="store_true",
        help="pages start without shadows (each page's View folder can switch them): for "
        "computers without a graphics card, where they cost most of a frame",
    )
    from app.classroom.cli import add_arguments

    add_arguments(s)
    s.set_defaults(func=cmd_serve, normal_exit=True)  # joins its threads: a normal exit

    b = sub.add_parser("bench-serve", help="real-time factor and scene refresh rate per client")
    b.add_argument("--clients", type=int, default=5, help="light websocket clients")
    b.add_argument("--browsers", type=int, default=0, help="headless Chromium pages as well")
    b.add_argument("--seconds", type=float, default=60.0)
    b.add_argument("--json", action="store_true")
    b.add_argument("--classroom", action="store_true", help="a session per student instead")
    b.add_argument("--students", type=int, default=30, help="student sessions (--classroom)")
    b.add_argument("--pushing", type=int, default=10, help="students pushing (--classroom)")
    b.set_defaults(func=cmd_bench_serve)

    k = sub.add_parser("soak", help="long server run with scripted clients: leaks, RTF, latency")
    k.add_argument("--minutes", type=float, default=30.0, help="simulated minutes (real time)")
    k.add_argument("--clients", type=int, default=4, help="light websocket clients")
    k.add_argument("--warmup", type=float, default=15.0, help="seconds before the baseline")
    k.add_argument("--json", action="store_true")
    k.set_defaults(func=cmd_soak)
