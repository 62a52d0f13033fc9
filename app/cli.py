"""The ``guidesim`` command line.

    guidesim run SCENARIO|FILE|SESSION --out DIR [--inner NAME|FILE.py:CLASS]
                 [--admittance NAME|FILE.py:CLASS] [--set KEY=VALUE]... [--seed N]
                 [--path NAME|FILE [--data-dir DIR]] [--realism ideal|default|hardware]
    guidesim bench [--json] [--realism NAME] [--cli [--scenario NAME]]
    guidesim render SCENARIO|SESSION --out FILE.mp4|FILE.gif [--fps F] [--size WxH] [--gif]
    guidesim validate-path FILE
    guidesim compare SOURCE --inner a,b,... --out DIR [--realism NAME] [--open-loop]
    guidesim sweep SPEC.json --out DIR [--address ADDR] [--jobs N] [--plot METRIC:X:Y[:line]]
    guidesim sweep-plot TABLE --plot METRIC:X:Y[:line] [--out DIR]

Bad input ends with exit code 2 and one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path as FsPath
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from app.output_children import OutputChildren

EXIT_BAD_INPUT = 2


def _progress_bar(label: str):  # type: ignore[no-untyped-def]
    if not sys.stderr.isatty():
        return None

    def show(i: int, n: int) -> None:
        if i % 1000:
            return
        frac = i / max(n, 1)
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r{label} [{bar:<30}] {100 * frac:5.1f} %")
        if i + 1000 >= n:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def _resolve_run_path(ref: str, data_dir: str | None):  # type: ignore[no-untyped-def]
    """--path: a built-in name, a path file, or a path-library entry (--data-dir)."""
    from app.pathref import resolve_path_ref

    return resolve_path_ref(ref, where="--path", library=True, data_dir=data_dir)


def _cmd_run_session(args: argparse.Namespace) -> int:
    """guidesim run SESSION_FILE: replay a recorded session (app.session)."""
    from app.session import SessionError, load_session, replay, write_replay_outputs

    given = [
        opt
        for opt, val in (
            ("--set", args.set),
            ("--path", args.path),
            ("--inner", args.inner),
            ("--admittance", args.admittance),
            ("--seed", args.seed),
            ("--realism", args.realism),
        )
        if val
    ]
    if given:
        raise SessionError(
            f"{args.scenario}: a session replays its recorded settings; "
            f"{', '.join(given)} cannot be used with a session file"
        )
    session = load_session(args.scenario)
    result = replay(session, _progress_bar(session.name))
    out = FsPath(args.out)
    write_replay_outputs(result, out, plots=not args.no_plots)
    s = result.summary
    print(
        f"{session.name} (session replay, {len(session.events)} events, "
        f"{session.duration_s:.3f} s): path RMSE {s.get('rmse_path_mm', float('nan')):.4f} mm, "
        f"final s {s.get('final_s', float('nan')):.4f} -> {out}"
    )
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    # The output processes start first: they import matplotlib while this one imports
    # MuJoCo and simulates, and write the CSV and the plots (app.output_children); they
    # are stopped if the run fails. Without plots, this process writes the CSV itself.
    from app.output_children import OutputChildren

    children = None if args.no_plots else OutputChildren.start()
    try:
        code = _cmd_run(args, children)
    except BaseException:
        if children is not None:
            children.abandon()
        raise
    return code


def _cmd_run(args: argparse.Namespace, children: OutputChildren | None) -> int:
    from app.plugin_args import resolve_one
    from app.run_figures import REF_SAMPLES
    from app.runner import make_config, run_scenario, write_outputs
    from app.scenario import load_scenario
    from app.session import is_session_file
    from app.settings import parse_set_args

    if is_session_file(args.scenario):  # session recordings replay (app.session)
        if children is not None:
            children.abandon()  # a replay writes its outputs in-process (app.session)
        return _cmd_run_session(args)
    inner = resolve_one(args.inner, "inner", "smc")  # a plug-in is loaded (and checked) here
    admittance = resolve_one(args.admittance, "admittance", "paper")
    scenario = load_scenario(args.scenario)
    overrides = parse_set_args(args.set or [])
    if args.path:
        scenario.path = _resolve_run_path(args.path, args.data_dir)
    config = make_config(
        scenario,
        inner=inner,
        overrides=overrides,
        seed=args.seed,
        admittance=admittance,
        profile_name=args.realism,
    )
    out = FsPath(args.out)
    if children is not None:  # they build the figures while this process simulates
        children.setup(scenario.name, out, scenario.path.sample(REF_SAMPLES))
    result = run_scenario(
        scenario,
        config,
        _progress_bar(scenario.name),
        on_rows=None if children is None else children.rows,
        stream_rows=None if children is None else children.csv_rows,
    )
    write_outputs(result, out, plots=not args.no_plots, children=children)
    s = result.summary
    cart = ", ".join(f"{v:.4f}" for v in s["rmse_cart_mm"])
    print(
        f"{scenario.name} ({config.inner}, realism {config.realism.profile}): "
        f"path RMSE {s['rmse_path_mm']:.4f} mm, "
        f"cart RMSE [{cart}] mm, final s {s['final_s']:.4f}, "
        f"max speed {s['max_speed_mps'] * 1e3:.1f} mm/s, "
        f"{s['wall_s']:.1f} s wall -> {out}"
    )
    if "measured" in s:  # hardware effects on: the errors as the paper measured them too
        m = s["measured"]
        mc = ", ".join(f"{v:.4f}" for v in m["rmse_cart_mm"])
        mj = ", ".join(f"{v:.3f}" for v in m["rmse_joint_mrad"])
        tj = ", ".join(f"{v:.3f}" for v in s["rmse_joint_mrad"])
        print(f"  true (link side, true TCP): joint RMSE [{tj}] mrad, cart RMSE [{cart}] mm")
        print(f"  from the encoders (as the paper measured): joint [{mj}] mrad, cart [{mc}] mm")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    if args.cli:
        from app.bench_cli import format_result, run_bench_cli

        res_cli = run_bench_cli(scenario=args.scenario, runs=args.rounds)
        print(json.dumps(res_cli, indent=2) if args.json else format_result(res_cli))
        return 0
    from app.bench import run_bench

    res = run_bench(rounds=args.rounds, realism=args.realism or "default")
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        floor, loop = res["raw_floor_us"], res["whole_loop_us"]
        print(f"raw floor (mj_step + Pinocchio computeAllTerms): {floor:.1f} us/tick")
        print(
            f"whole loop (plant, sensors, both loops, logging; realism {res['realism']}): "
            f"{loop:.1f} us/tick"
        )
        print(
            f"ratio: {res['ratio']:.2f}  (best of {res['rounds']} rounds; medians "
            f"{res['raw_floor_median_us']:.1f} / {res['whole_loop_median_us']:.1f} us)"
        )
    return 0


def cmd_validate_path(args: argparse.Namespace) -> int:
    from app.reachability import check_reachable, summary_line
    from paths import load_path

    path = load_path(args.file)
    reach = check_reachable(path)
    print(summary_line(path, reach))
    return 0  # a valid file: the summary says whether it is reachable


def add_realism_argument(parser: argparse.ArgumentParser) -> None:
    """``--realism NAME``: a named realism profile (app/realism_profiles.py)."""
    from app.realism_profiles import PROFILES

    parser.add_argument(
        "--realism",
        default=None,
        choices=tuple(PROFILES),
        help="realism profile (default: the scenario's, else 'default'); "
        "--set realism.KEY=VALUE applies after it",
    )


def add_part_options(p: argparse.ArgumentParser, inner_default: str | None) -> None:
    """``--inner`` and ``--admittance``: a registered name or a plug-in FILE.py:CLASS."""
    from controllers.registry import ADMITTANCE_LAWS, INNER_LOOPS

    p.add_argument(
        "--inner",
        default=inner_default,
        metavar="NAME|FILE.py:CLASS",
        help=f"inner-loop controller: {', '.join(INNER_LOOPS)} (default smc), or a plug-in "
        "path/to/file.py:ClassName (docs/plugins.md)",
    )
    p.add_argument(
        "--admittance",
        default=None,
        metavar="NAME|FILE.py:CLASS",
        help=f"admittance law: {', '.join(ADMITTANCE_LAWS)} (default paper), or a plug-in",
    )


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="guidesim",
        description="Compliant human-robot collaboration with accurate path tracking "
        "(HIWIN RA605 in MuJoCo).",
    )
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run a scenario headless and write its results")
    r.add_argument(
        "scenario",
        help="linear, helix-fm, helix-fam, helix-cvf, a scenario file, or a session file",
    )
    r.add_argument("--out", required=True, help="output directory")
    add_part_options(r, inner_default=None)
    r.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a parameter, e.g. admittance.c_min=400 (repeatable)",
    )
    r.add_argument("--seed", type=int, default=0, help="noise and mismatch seed")
    add_realism_argument(r)
    r.add_argument(
        "--path", help="follow this path (built-in name, path file or saved path) instead"
    )
    r.add_argument(
        "--data-dir",
        help="path library directory for --path NAME (default $XDG_DATA_HOME/guidesim/paths)",
    )
    r.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    r.set_defaults(func=cmd_run)

    b = sub.add_parser("bench", help="microseconds per 1 kHz tick: raw floor vs whole loop")
    b.add_argument("--json", action="store_true")
    b.add_argument("--rounds", type=int, default=5)
    add_realism_argument(b)
    b.add_argument(
        "--cli",
        action="store_true",
        help="instead: whole-process wall time of `guidesim --help` and `guidesim run` "
        "(real-time factor of a run, plots included)",
    )
    b.add_argument("--scenario", default="helix-fm", help="the scenario --cli runs")
    b.set_defaults(func=cmd_bench)

    v = sub.add_parser("validate-path", help="check a path file and its reachability")
    v.add_argument("file")
    v.set_defaults(func=cmd_validate_path)

    from app.web.cli import register as _register_web

    _register_web(sub)
    from app.report.cli import register as _register_report

    _register_report(sub)
    from app.compare_cli import register as _register_compare

    _register_compare(sub)
    from app.sweep_cli import register as _register_sweep

    _register_sweep(sub)
    from app.render.cli import register as _register_render

    _register_render(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """The ``guidesim`` entry point. Called without ``argv`` (the installed command), the
    process ends as soon as the command has finished and its output is flushed (see
    :func:`_exit_now`); with ``argv`` (tests, scripts) it returns the exit code."""
    args = build_parser().parse_args(argv)  # --help and usage errors exit here, imports-free
    if argv is None and args.command == "run":
        # One command per process, and `run` renders nothing: MuJoCo need not load an
        # OpenGL library (glfw) when it is imported (~50 ms). Not done for in-process
        # callers, who may render later in the same process (app.render picks EGL then).
        os.environ.setdefault("MUJOCO_GL", "disable")
    code = _main(args)
    if argv is None and not getattr(args, "normal_exit", False):
        _exit_now(code)
    return code


def _exit_now(code: int) -> None:
    """Flush and leave without the interpreter's teardown: unloading numba/LLVM, MuJoCo and
    matplotlib takes 0.2-0.7 s after the work is done, and every file has been closed by
    then. Threads a command started have been joined or are daemons. The server commands
    (``serve``) set ``normal_exit`` and leave through the interpreter's teardown: they join
    every thread they started before returning, so the teardown is safe there."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _main(args: argparse.Namespace) -> int:
    try:
        return int(args.func(args))  # the command imports what it needs when it runs
    except KeyboardInterrupt:
        print("guidesim: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        # Loaded only now: app.errors imports most of the app (MuJoCo too, which must not
        # load before `guidesim render` has chosen its headless OpenGL).
        from app.errors import USER_ERRORS

        if not isinstance(exc, USER_ERRORS):
            raise
        print(f"guidesim: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())  # the exit code is the command's (python -m app.cli soak: 1 on a failure)
